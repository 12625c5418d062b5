// The light-field box: its faces, their (u, v) axes and the numbering of ordered face pairs.
// docs/conventions.md is the prose of this file; shaders/common_box.glsl mirrors it.
#pragma once

#include <array>
#include <string_view>

#include <glm/glm.hpp>

namespace cslf {

inline constexpr int kFaceCount = 6;
inline constexpr int kFacePairCount = 30;  // ordered pairs (m, n), m != n

// Face order used everywhere: +X, -X, +Y, -Y, +Z, -Z.
enum Face : int { PosX = 0, NegX = 1, PosY = 2, NegY = 3, PosZ = 4, NegZ = 5 };

// A signed world axis: axis 0..2 (X, Y, Z), sign +1 or -1.
struct SignedAxis {
    int axis;
    int sign;
};

struct FaceFrame {
    SignedAxis normal;  // outward
    SignedAxis u;       // u runs 0 -> 1 along this axis
    SignedAxis v;       // v runs 0 -> 1 along this axis
};

// Seen from outside, u points right and v up on every face (u x v = outward normal).
inline constexpr std::array<FaceFrame, kFaceCount> kFaceFrames = {{
    {{0, +1}, {1, +1}, {2, +1}},  // +X
    {{0, -1}, {1, -1}, {2, +1}},  // -X
    {{1, +1}, {0, -1}, {2, +1}},  // +Y
    {{1, -1}, {0, +1}, {2, +1}},  // -Y
    {{2, +1}, {0, +1}, {1, +1}},  // +Z
    {{2, -1}, {0, +1}, {1, -1}},  // -Z
}};

inline constexpr std::array<std::string_view, kFaceCount> kFaceNames = {"+X", "-X", "+Y",
                                                                        "-Y", "+Z", "-Z"};

// The face through which a ray moving along `axis` with direction sign `sign` leaves the box;
// it enters through the opposite one.
constexpr int exitFaceOf(int axis, bool positiveDirection) {
    return 2 * axis + (positiveDirection ? 0 : 1);
}
constexpr int entryFaceOf(int axis, bool positiveDirection) {
    return 2 * axis + (positiveDirection ? 1 : 0);
}

// Pair index of the ordered pair (m, n): 5 m + (n < m ? n : n - 1).
constexpr int facePairIndex(int m, int n) { return 5 * m + (n < m ? n : n - 1); }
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

template <typename T>
using Vec2 = glm::vec<2, T>;
template <typename T>
using Vec3 = glm::vec<3, T>;

template <typename T>
constexpr Vec3<T> unitVector(SignedAxis a) {
    Vec3<T> e(T(0));
    e[a.axis] = T(a.sign);
    return e;
}

// (u, v) of a box-local point on face f; 0..1 across the face.
template <typename T>
Vec2<T> faceUV(int f, const Vec3<T>& local, const Vec3<T>& half) {
    const FaceFrame& fr = kFaceFrames[f];
    return {T(0.5) + T(fr.u.sign) * local[fr.u.axis] / (T(2) * half[fr.u.axis]),
            T(0.5) + T(fr.v.sign) * local[fr.v.axis] / (T(2) * half[fr.v.axis])};
}

// Box-local point of face f at (u, v): the inverse of faceUV.
template <typename T>
Vec3<T> facePoint(int f, const Vec2<T>& uv, const Vec3<T>& half) {
    const FaceFrame& fr = kFaceFrames[f];
    Vec3<T> p(T(0));
    p[fr.normal.axis] = T(fr.normal.sign) * half[fr.normal.axis];
    p[fr.u.axis] = T(fr.u.sign) * (uv.x - T(0.5)) * T(2) * half[fr.u.axis];
    p[fr.v.axis] = T(fr.v.sign) * (uv.y - T(0.5)) * T(2) * half[fr.v.axis];
    return p;
}

}  // namespace cslf
