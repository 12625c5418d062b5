// The GLSL side of the common subset of C++ and GLSL that shared/ is written in
// (shared/README.md; lib/include/cslf/glsl_subset.h is the C++ side).
#define real float
// Stands in for infinity (the CPU's kBig): slab parameters and "no surface" depths beyond it
// compare the same way.
const float kBig = 3.0e38;
// A std140 uniform block; in C++ a struct (player/light_field_uniforms.h).
#define CSLF_UNIFORM_BLOCK(NAME, BINDING) layout(std140, binding = BINDING) uniform NAME
