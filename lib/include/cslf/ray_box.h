// A ray against the light-field box by the slab method, exact on the hard cases: the slab
// test of shaders/shared/box.glsl (glsl::BoxMath::intersectBox), with its rules there.
#pragma once

#include "cslf/box.h"

namespace cslf {

using BoxHit = glsl::BoxMath::BoxHit;

// A point computed as o + t d, put exactly onto face f (its normal coordinate the face's, the
// others clamped into the face).
inline glm::dvec3 snapToFace(int f, const glm::dvec3& p, const glm::dvec3& half) {
    return glsl::BoxMath().snapToFace(f, p, half);
}

// The line o + t d (box-local origin) against the box [-half, half].
inline BoxHit intersectBox(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& half) {
    return glsl::BoxMath().intersectBox(o, d, half);
}

}  // namespace cslf
