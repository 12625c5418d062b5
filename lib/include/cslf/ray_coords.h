// A ray's light-field coordinates (m, u, v, n, s, t), and back.
#pragma once

#include <optional>

#include "cslf/ray_box.h"

namespace cslf {

struct RayCoords {
    int m = -1;       // entry face
    glm::dvec2 uv{};  // on face m
    int n = -1;       // exit face
    glm::dvec2 st{};  // on face n
};

// The step shared by the CPU and the GPU (glsl::BoxMath::rayCoordsFromBoxPoint): from a point
// on the box along d, the faces the ray enters and leaves by and its coordinates on them;
// nothing if it misses or only grazes one face.
inline std::optional<RayCoords> rayCoordsFromBoxPoint(const glm::dvec3& onBox, const glm::dvec3& d,
                                                      const glm::dvec3& half) {
    const auto c = glsl::BoxMath().rayCoordsFromBoxPoint(onBox, d, half);
    if (!c.hit) return std::nullopt;
    return RayCoords{c.m, c.uv, c.n, c.st};
}

enum class RayClass { Miss, Hit, EyeInside };

struct ClassifiedRay {
    RayClass kind = RayClass::Miss;
    RayCoords coords{};
};

// A ray from an eye (box-local origin o): where it enters the box, whether the eye is inside
// (on the surface counts as inside), and its coordinates.
inline ClassifiedRay classifyRay(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& half) {
    const BoxHit fromEye = intersectBox(o, d, half);
    if (!fromEye.hit || fromEye.tExit <= 0.0) return {};
    if (fromEye.tEnter <= 0.0) return {RayClass::EyeInside, {}};
    const auto c = rayCoordsFromBoxPoint(fromEye.entry, d, half);
    if (!c) return {};
    return {RayClass::Hit, *c};
}

// Whether a box-local point is inside the closed box (the light field cannot serve that eye).
inline bool insideClosedBox(const glm::dvec3& o, const glm::dvec3& half) {
    return glm::all(glm::lessThanEqual(glm::abs(o), half));
}

// The ray of light-field coordinates c: from its point on face m toward its point on face n.
struct BoxSegment {
    glm::dvec3 from;  // box-local, on face m
    glm::dvec3 to;    // box-local, on face n
};
inline BoxSegment segmentOf(const RayCoords& c, const glm::dvec3& half) {
    return {facePoint(c.m, c.uv, half), facePoint(c.n, c.st, half)};
}

}  // namespace cslf
