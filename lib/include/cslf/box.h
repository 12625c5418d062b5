// The light-field box: its faces, their (u, v) axes and the numbering of ordered face pairs.
// The math is shaders/shared/box.glsl, compiled here in double precision (glsl::BoxMath) and
// into the shaders in float; docs/conventions.md is its prose.
#pragma once

#include <array>
#include <string_view>

#include <glm/glm.hpp>

#include "cslf/glsl_subset.h"

namespace cslf {

namespace glsl {
struct BoxMath {
#include "shared/box.glsl"
};
}  // namespace glsl

inline constexpr int kFaceCount = 6;
inline constexpr int kFacePairCount = 30;  // ordered pairs (m, n), m != n

// Face order used everywhere: +X, -X, +Y, -Y, +Z, -Z.
enum Face : int { PosX = 0, NegX = 1, PosY = 2, NegY = 3, PosZ = 4, NegZ = 5 };

inline constexpr std::array<std::string_view, kFaceCount> kFaceNames = {"+X", "-X", "+Y",
                                                                        "-Y", "+Z", "-Z"};

// Face f's outward normal and its u and v axes (right and up seen from outside), as unit
// vectors of the world axes.
inline glm::dvec3 faceNormal(int f) { return glsl::BoxMath().faceNormal(f); }
inline glm::dvec3 faceU(int f) { return glsl::BoxMath().faceU(f); }
inline glm::dvec3 faceV(int f) { return glsl::BoxMath().faceV(f); }
// The world axis (0, 1, 2) a face's u or v axis or normal runs along.
inline int axisOf(const glm::dvec3& unit) { return unit.x != 0.0 ? 0 : (unit.y != 0.0 ? 1 : 2); }

// Pair index 0..29 of the ordered pair (m, n), and back.
inline int facePairIndex(int m, int n) { return glsl::BoxMath().facePairIndex(m, n); }
struct FacePair {
    int m;
    int n;
};
constexpr FacePair facePairOf(int pair) {
    const int m = pair / 5;
    const int r = pair % 5;
    return {m, r < m ? r : r + 1};
}

// An axis-aligned box in world space (Blender's frame: right-handed, Z up, metres).
struct Box {
    glm::dvec3 center{0.0};
    glm::dvec3 halfExtents{1.0};
};

// (u, v) of a box-local point on face f; 0..1 across the face.
inline glm::dvec2 faceUV(int f, const glm::dvec3& local, const glm::dvec3& half) {
    return glsl::BoxMath().faceUV(f, local, half);
}

// Box-local point of face f at (u, v): the inverse of faceUV.
inline glm::dvec3 facePoint(int f, const glm::dvec2& uv, const glm::dvec3& half) {
    return glsl::BoxMath().facePoint(f, uv, half);
}

}  // namespace cslf
