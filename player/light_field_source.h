// Where the player's light field comes from: a packed .cslf file, or an analytic scene
// sampled on the spot (no Blender needed).
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "gpu_light_field.h"

namespace cslf {

struct LoadedLightField {
    std::unique_ptr<GpuLightField> gpu;
    std::string description;  // e.g. "bc1 file scene.cslf" or "analytic glossy"
};

LoadedLightField loadAnalytic(const std::string& name, Resolution res);
LoadedLightField loadLightFieldFile(const std::filesystem::path& file);

}  // namespace cslf
