// A Blender view transform as OpenColorIO builds it from a config: scene-linear Rec.709 in,
// display-referred values out (docs/conventions.md, "Colour"). The CPU applies it through
// OCIO's CPU processor; the GPU through one table baked from it (cslf/display_lut.h), or,
// where such a table cannot follow it (False Color's bands), OCIO's own GLSL and LUTs. A view
// this OpenColorIO cannot build (Blender 5.0's ACES 2.0, format version 8) comes as the table
// the capture baked (cslf/baked_view.h), which is then the reference on the CPU too.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "cslf/colour_settings.h"
#include "cslf/image.h"

namespace cslf {

struct BakedView;

// One lookup table of OCIO's GPU shader, as its GpuShaderDesc hands it over.
struct OcioLut {
    std::string sampler;  // the GLSL sampler uniform's name
    int dimensions = 1;   // 1 (width values), 2 (a 1D table wrapped into width x height), 3
    int width = 0, height = 1, depth = 1;
    int channels = 3;    // 1 (red) or 3 (RGB) floats per texel
    bool linear = true;  // GL_LINEAR, else GL_NEAREST
    std::vector<float> values;
};

// GLSL (version 4.x) declaring the LUT samplers and `vec4 NAME(vec4)`, and the LUTs' data.
struct OcioShader {
    std::string glsl;
    std::vector<OcioLut> luts;
};

class DisplayTransform {
public:
    // Takes the first config of `configs` that loads with this OpenColorIO and has the
    // display, view and look; the configs it skipped and why are in notes(). With none:
    // throws Error listing them when `required`, else falls back to Standard (the sRGB curve
    // of OCIO's own transforms, no config) and says so in notes().
    static DisplayTransform load(const ColourSettings& wanted,
                                 const std::vector<std::filesystem::path>& configs, bool required);
    // The baked view at `exposure`: apply() is DisplayLut::lookup of its table. The other views
    // of its display come from the first of `configs` that loads (views(), with()).
    static DisplayTransform fromBaked(const BakedView& baked, float exposure,
                                      const std::vector<std::filesystem::path>& configs);

    const ColourSettings& settings() const;
    const std::filesystem::path& config() const;  // empty: the built-in Standard fallback
    const std::vector<std::string>& notes() const;
    // The views of the display this OpenColorIO can build, in config order, and the baked
    // one (in its place, or last).
    std::vector<std::string> views() const;
    const BakedView* baked() const;  // null unless made by fromBaked

    // The transform of one scene-linear colour (exposure included).
    glm::vec3 apply(glm::vec3 linear) const;
    // Every pixel's RGB through apply(); alpha kept (coverage, or -1 for uncovered rays).
    Image apply(const Image& linear) const;
    // OCIO's own GPU code for the transform without the exposure (a uniform scale 2^exposure
    // before it), for the transforms a baked table cannot follow (DisplayLut::faithful).
    // Throws Error for a baked view (its table is all there is).
    OcioShader ocioShader(const std::string& functionName) const;
    // Same settings and config as `other`, another view/look/exposure/gamma (the baked view,
    // where this is one, at another exposure).
    DisplayTransform with(const ColourSettings& settings) const;

    float exposureScale() const;  // 2^exposure
    // The smallest scene-linear grey the transform shows as display white (every channel at
    // least 0.999), exposure included, searched over [2^-8, 2^12]: what the log2 colour
    // encoding's range must reach (1 for Standard, about 16 for Filmic and AgX).
    float sceneWhite() const;

private:
    struct State;
    explicit DisplayTransform(std::shared_ptr<const State> state);
    std::shared_ptr<const State> state_;
};

}  // namespace cslf
