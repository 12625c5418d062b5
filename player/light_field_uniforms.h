// The C++ side of the light-field programs' uniform block: shaders/shared/light_field_uniforms.glsl
// compiled as a struct of GL's float types, with its std140 layout asserted member by member
// (as Filament mirrors its uniform blocks), so the renderer uploads it as one buffer.
#pragma once

#include <cstddef>

#include <glm/glm.hpp>

#include "cslf/shader_interface.h"

namespace cslf {

namespace std140 {
using mat4 = glm::mat4;
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using ivec2 = glm::ivec2;
using ivec4 = glm::ivec4;
#define CSLF_UNIFORM_BLOCK(NAME, BINDING) struct NAME
#include "shared/light_field_uniforms.glsl"
#undef CSLF_UNIFORM_BLOCK
}  // namespace std140

using LightFieldUniforms = std140::LightFieldUniforms;

// std140's offsets: vec3 and vec4 at multiples of 16, vec2 of 8, arrays of ivec4 strided by 16.
static_assert(offsetof(LightFieldUniforms, uViewProjection) == 0);
static_assert(offsetof(LightFieldUniforms, uHalfExtents) == 64);
static_assert(offsetof(LightFieldUniforms, uDepthTolerance) == 76);
static_assert(offsetof(LightFieldUniforms, uForward) == 80);
static_assert(offsetof(LightFieldUniforms, uAngular) == 92);
static_assert(offsetof(LightFieldUniforms, uRight) == 96);
static_assert(offsetof(LightFieldUniforms, uSpatial) == 108);
static_assert(offsetof(LightFieldUniforms, uUp) == 112);
static_assert(offsetof(LightFieldUniforms, uDepthResolution) == 124);
static_assert(offsetof(LightFieldUniforms, uBackground) == 128);
static_assert(offsetof(LightFieldUniforms, uDepthTiles) == 140);
static_assert(offsetof(LightFieldUniforms, uLog2Range) == 144);
static_assert(offsetof(LightFieldUniforms, uDepthRange) == 152);
static_assert(offsetof(LightFieldUniforms, uTiles) == 160);
static_assert(offsetof(LightFieldUniforms, uFaceSamples) == 176);
static_assert(offsetof(LightFieldUniforms, uPairs) == 176 + 6 * 16);
static_assert(sizeof(LightFieldUniforms) == 176 + 36 * 16);

}  // namespace cslf
