#include "light_field_source.h"

#include "cslf/analytic_scene.h"
#include "cslf/error.h"

namespace cslf {

LightField LightFieldSource::decoded() const { return file ? decodeLightField(*file) : *exact; }

LightFieldSource analyticSource(const std::string& name, Resolution res, std::optional<Codec> codec,
                                DepthStorage depth) {
    const auto scene = makeAnalyticScene(name);
    if (!codec)
        return {std::nullopt, captureAnalytic(*scene, scene->box(), res), "analytic " + name};
    return {packAnalytic(*scene, res, *codec, depth.divisor, depth.codec), std::nullopt,
            "analytic " + name + " as " + std::string(codecName(*codec))};
}

LightFieldSource fileSource(const std::filesystem::path& file) {
    LightFieldFile f = readLightFieldFile(file);
    const std::string description =
        std::string(codecName(f.codec)) + " file " + file.filename().string();
    return {std::move(f), std::nullopt, description};
}

std::optional<LayoutChoice> parseLayoutChoice(const std::string& name) {
    if (name == "auto") return LayoutChoice::Auto;
    if (name == "atlas") return LayoutChoice::Atlas;
    if (name == "volume") return LayoutChoice::Volume;
    return std::nullopt;
}

GpuLayout resolveLayout(LayoutChoice choice, const LightFieldSource& source) {
    switch (choice) {
        case LayoutChoice::Atlas: return GpuLayout::Atlas;
        case LayoutChoice::Volume: return GpuLayout::Volume;
        case LayoutChoice::Auto: break;
    }
    // block codecs and log2 codes need the atlas (GpuLightField)
    const bool compressed = source.file && (isBlockCodec(source.file->codec) ||
                                            source.file->colourEncoding == ColourEncoding::Log2);
    const Resolution res = source.file ? source.file->res : source.exact->resolution();
    return !compressed && volumeLayoutFits(res) ? GpuLayout::Volume : GpuLayout::Atlas;
}

std::unique_ptr<GpuLightField> upload(const LightFieldSource& source, GpuLayout layout) {
    if (source.file) return std::make_unique<GpuLightField>(*source.file, layout);
    return std::make_unique<GpuLightField>(*source.exact, layout);
}

}  // namespace cslf
