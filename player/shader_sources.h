// Complete GLSL programs assembled from the embedded files of shaders/ (shader_files.h):
// a #version line, the variant's defines, and every #include resolved.
#pragma once

#include <compare>
#include <string>
#include <vector>

#include "cslf/interpolation.h"

namespace cslf {

// What the light-field fragment shader is specialised for: each choice is a compile-time
// constant there (light_field.frag), so each program runs only its own code.
struct LightFieldVariant {
    Interp mode = Interp::BLI;
    bool volumeLayout = false;  // the volume layout, else the atlas
    bool sparse = false;        // views go through the view table, else slot g is view g
    bool environment = false;   // the world is an environment map, else one colour
    bool uniformGrid = false;   // every face has N x N samples
    bool bc4Depth = false;      // the depth texture holds BC4 blocks (docs/format.md)
    bool log2Codes = false;     // the atlas holds rgba8 / bc1 log2 codes (docs/format.md)
    bool display = false;       // through the view transform's table (throughDisplayLut)
    auto operator<=>(const LightFieldVariant&) const = default;
};
// Every variant the renderer can build.
std::vector<LightFieldVariant> allLightFieldVariants();

std::string lightFieldVertexSource();
std::string lightFieldFragmentSource(const LightFieldVariant& variant);
// The background pass: the environment map behind the box (shaders/background.frag).
std::string backgroundVertexSource();
std::string backgroundFragmentSource(bool display = false);
// Depth of field in the player: a full-screen copy (shaders/lens_average.frag), drawn with
// backgroundVertexSource().
std::string lensAverageFragmentSource();
// The view transform pass (shaders/display_transform.frag) through the baked table of
// shaders/display_lut.glsl (player/gpu_display_lut.h).
std::string displayFragmentSource();
// A program whose main() writes scene-linear fragColour, made to write the display-referred
// colour through the table in the same pass: its main renamed, display_lut.glsl's after it.
// Throws Error unless it starts with #version.
std::string throughDisplayLut(const std::string& sceneLinearSource);
// The same pass over OpenColorIO's GLSL, which defines `vec4 cslfOcio(vec4)` and its samplers.
std::string displayOcioFragmentSource(const std::string& ocioFunctions);

// A file of shaders/ with its #include "NAME" lines (NAME under shaders/) replaced by those
// files, each once. Throws Error naming an unknown file.
std::string resolveShaderIncludes(std::string_view name);

}  // namespace cslf
