// The CPU decode of a file: what the shader reads from each texel before it interpolates.
#include <algorithm>

#include "atlas_layout.h"
#include "cslf/error.h"
#include "cslf/light_field_file.h"
#include "cslf/parallel.h"
#include "file_validation.h"
#include "texel_codecs.h"

namespace cslf {

TexelCurve LightFieldFile::texelCurve() const {
    return colourEncoding == ColourEncoding::Log2 ? TexelCurve::log2(log2Range)
                                                  : TexelCurve::srgb();
}

void decodeView(const LightFieldFile& f, int g, std::span<glm::vec4> out) {
    if (f.viewState(g) != ViewState::Stored) {
        std::fill(out.begin(), out.end(), glm::vec4(0.0f));
        return;
    }
    const TileLocation t = f.tile(g);
    const TileRows r = tileRows(f, t);
    const std::byte* layer = f.layer(t.layer).data() + r.first;
    thread_local std::vector<std::byte> tile;
    tile.resize(r.rows * r.rowBytes);
    for (std::size_t row = 0; row < r.rows; ++row) {
        std::copy_n(layer + row * r.layerRowBytes, r.rowBytes, tile.data() + row * r.rowBytes);
    }
    decodeTile(f.codec, f.res.spatial, tile.data(), f.texelCurve(), out);
}

LightField decodeLightField(const LightFieldFile& f, int threads) {
    LightField lf(f.box, f.res);
    for (int g = 0; g < f.views(); ++g) {
        if (f.viewState(g) != ViewState::Stored)
            lf.setViewState(viewOfGlobalIndex(g, f.res), f.viewState(g));
    }
    if (f.depthResolution > 0) lf.allocateDepth(f.depthResolution);  // +inf: nothing hit
    parallelFor(
        f.views(),
        [&](int g) {
            const ViewId v = viewOfGlobalIndex(g, f.res);
            decodeView(f, g, lf.view(v));
            if (f.depthResolution == 0) return;
            decodeViewDepth(f, g, lf.viewDepth(v));
        },
        threads);
    return lf;
}

EnvironmentMap decodeEnvironment(const LightFieldFile& f) {
    EnvironmentMap map;
    map.width = f.environmentWidth;
    map.height = f.environmentHeight();
    map.texels.resize(f.environment.size() / 3);
    for (std::size_t k = 0; k < map.texels.size(); ++k) {
        for (std::size_t c = 0; c < 3; ++c)
            map.texels[k][int(c)] = halfToFloat(f.environment[3 * k + c]);
    }
    return map;
}

void setEnvironment(LightFieldFile& f, const EnvironmentMap& map) {
    throwIfProblem(environmentSizeProblem(map.width, map.height));
    if (map.texels.size() != std::size_t(map.width) * std::size_t(map.height)) {
        throw Error("environment map " + std::to_string(map.width) + "x" +
                    std::to_string(map.height) + " has " + std::to_string(map.texels.size()) +
                    " texels");
    }
    f.environmentWidth = map.width;
    f.environment.resize(map.texels.size() * 3);
    for (std::size_t k = 0; k < map.texels.size(); ++k) {
        for (std::size_t c = 0; c < 3; ++c) {
            f.environment[3 * k + c] = floatToHalf(sanitizeColour(map.texels[k][int(c)], 65504.0f));
        }
    }
}

}  // namespace cslf
