// The GLSL sources of shaders/, embedded into the binary at build time (embed_shaders.cmake),
// assembled into complete programs.
#pragma once

#include <string>

namespace cslf {

std::string lightFieldVertexSource();
// The fragment shader specialised for an interpolation mode (0..10, Interp's order), a layout,
// whether views go through the view table (sparse) or slot g is view g (dense), whether the
// world is an environment map or one colour, and whether every face has N x N samples.
// bc4Depth: the depth texture holds BC4 blocks (docs/format.md, decoded in the shader);
// log2Codes: the atlas holds rgba8 / bc1 log2 codes, decoded in the shader.
std::string lightFieldFragmentSource(int mode, bool volumeLayout, bool sparse, bool environment,
                                     bool uniformGrid, bool bc4Depth, bool log2Codes);
// The background pass: the environment map behind the box (shaders/background.frag).
std::string backgroundVertexSource();
std::string backgroundFragmentSource();
// Depth of field in the player: a full-screen copy (shaders/lens_average.frag), drawn with
// backgroundVertexSource().
std::string lensAverageFragmentSource();
// The view transform pass (shaders/display_transform.frag) through the baked table of
// shaders/display_lut.glsl; that file alone is what a program appends to apply it inside
// (player/gpu_display_lut.h).
std::string displayFragmentSource();
std::string displayLutSource();
// The same pass over OpenColorIO's GLSL, which defines `vec4 cslfOcio(vec4)` and its samplers.
std::string displayOcioFragmentSource(const std::string& ocioFunctions);

}  // namespace cslf
