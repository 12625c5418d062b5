// The GLSL side of the common subset of C++ and GLSL that shared/ is written in
// (shared/README.md; lib/include/cslf/glsl_subset.h is the C++ side).
#define real float
// Stands in for infinity (the CPU's kBig): slab parameters and "no surface" depths beyond it
// compare the same way.
const float kBig = 3.0e38;
