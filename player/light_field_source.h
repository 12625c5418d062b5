// Where a light field comes from: a packed .cslf file, or an analytic scene sampled on the
// spot (no Blender needed), optionally through a codec as the packer would store it.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "cslf/light_field.h"
#include "cslf/light_field_file.h"
#include "gpu_light_field.h"

namespace cslf {

struct LightFieldSource {
    std::optional<LightFieldFile> file;  // packed (a file, or an analytic scene encoded)
    std::optional<LightField> exact;     // analytic without a codec: float RGBA
    std::string description;             // e.g. "bc1 file scene.cslf", "analytic glossy"

    LightField decoded() const;  // what the GPU samples, for the CPU reference renderer
};

LightFieldSource analyticSource(const std::string& name, Resolution res, std::optional<Codec> codec,
                                DepthStorage depth = {});
LightFieldSource fileSource(const std::filesystem::path& file);

// The layout a player uses unless told otherwise: volume when uncompressed and within the
// GPU's 3D texture size (fewer fetches), else atlas. Needs a current GL context.
enum class LayoutChoice { Auto, Atlas, Volume };
std::optional<LayoutChoice> parseLayoutChoice(const std::string& name);
GpuLayout resolveLayout(LayoutChoice choice, const LightFieldSource& source);

std::unique_ptr<GpuLightField> upload(const LightFieldSource& source, GpuLayout layout);

}  // namespace cslf
