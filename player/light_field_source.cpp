#include "light_field_source.h"

#include "cslf/analytic_scene.h"
#include "cslf/error.h"

namespace cslf {

LoadedLightField loadAnalytic(const std::string& name, Resolution res) {
    const auto scene = makeAnalyticScene(name);
    const LightField lf = captureAnalytic(*scene, scene->box(), res);
    return {std::make_unique<GpuLightField>(lf), "analytic " + name};
}

LoadedLightField loadLightFieldFile(const std::filesystem::path& file) {
    throw Error(file.string() + ": reading .cslf files is not there yet");
}

}  // namespace cslf
