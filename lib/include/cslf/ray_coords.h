// A ray's light-field coordinates (m, u, v, n, s, t), and back.
#pragma once

#include <optional>

#include "cslf/ray_box.h"

namespace cslf {

template <typename T>
struct RayCoords {
    int m = -1;    // entry face
    Vec2<T> uv{};  // on face m
    int n = -1;    // exit face
    Vec2<T> st{};  // on face n
};

// The step shared by the CPU and the GPU: from a point on the box (the entry point, found in
// double precision on the CPU and by rasterising the box on the GPU) along d, the slab test
// again gives the entry and exit faces and their coordinates. Starting on the box rather than
// at a far eye keeps full precision whatever the eye's distance.
template <typename T>
std::optional<RayCoords<T>> rayCoordsFromBoxPoint(const Vec3<T>& onBox, const Vec3<T>& d,
                                                  const Vec3<T>& half) {
    const BoxHit<T> h = intersectBox(onBox, d, half);
    if (!h.hit || h.entryFace == h.exitFace) return std::nullopt;
    return RayCoords<T>{h.entryFace, faceUV(h.entryFace, h.entry, half), h.exitFace,
                        faceUV(h.exitFace, h.exit, half)};
}

enum class RayClass { Miss, Hit, EyeInside };

template <typename T>
struct ClassifiedRay {
    RayClass kind = RayClass::Miss;
    RayCoords<T> coords{};
};

// A ray from an eye (box-local origin o): where it enters the box, whether the eye is inside
// (on the surface counts as inside), and its coordinates.
template <typename T>
ClassifiedRay<T> classifyRay(const Vec3<T>& o, const Vec3<T>& d, const Vec3<T>& half) {
    const BoxHit<T> fromEye = intersectBox(o, d, half);
    if (!fromEye.hit || fromEye.tExit <= T(0)) return {};
    if (fromEye.tEnter <= T(0)) return {RayClass::EyeInside, {}};
    const auto c = rayCoordsFromBoxPoint(fromEye.entry, d, half);
    if (!c) return {};
    return {RayClass::Hit, *c};
}

// Whether a box-local point is inside the closed box (the light field cannot serve that eye).
template <typename T>
bool insideClosedBox(const Vec3<T>& o, const Vec3<T>& half) {
    return glm::all(glm::lessThanEqual(glm::abs(o), half));
}

// The ray of light-field coordinates c: from its point on face m toward its point on face n.
template <typename T>
struct BoxSegment {
    Vec3<T> from;  // box-local, on face m
    Vec3<T> to;    // box-local, on face n
};
template <typename T>
BoxSegment<T> segmentOf(const RayCoords<T>& c, const Vec3<T>& half) {
    return {facePoint(c.m, c.uv, half), facePoint(c.n, c.st, half)};
}

}  // namespace cslf
