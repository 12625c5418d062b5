// Ray against the light-field box by the slab method, exact on the hard cases.
// Shared formula: shaders/common_box.glsl implements intersectBox line for line.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "cslf/box.h"

namespace cslf {

template <typename T>
struct BoxHit {
    bool hit = false;
    T tEnter = T(0);
    T tExit = T(0);
    int entryFace = -1;
    int exitFace = -1;
    Vec3<T> entry{T(0)};  // box-local; exactly on the entry face
    Vec3<T> exit{T(0)};   // box-local; exactly on the exit face
};

// Snap a point computed as o + t d onto face f: the face's own coordinate is set exactly to
// +-h and the others are clamped into the face, so rounding never leaves the box.
template <typename T>
Vec3<T> snapToFace(int f, Vec3<T> p, const Vec3<T>& half) {
    p = glm::clamp(p, -half, half);
    const SignedAxis n = kFaceFrames[f].normal;
    p[n.axis] = T(n.sign) * half[n.axis];
    return p;
}

// Intersect the line o + t d (box-local origin) with the box [-half, half].
// A zero direction component (+0 or -0) gives an unbounded slab when the origin lies inside it
// and a miss otherwise, so 0 * inf never appears. Ties between axes (edges, corners) go to the
// lowest axis. A ray that only touches the box (tEnter == tExit) misses.
template <typename T>
BoxHit<T> intersectBox(const Vec3<T>& o, const Vec3<T>& d, const Vec3<T>& half) {
    constexpr T kInf = std::numeric_limits<T>::infinity();
    BoxHit<T> r;
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(o[k]) || !std::isfinite(d[k])) return r;  // NaN or inf input misses
    }
    T tEnter = -kInf, tExit = kInf;
    int enterAxis = -1, exitAxis = -1;
    for (int k = 0; k < 3; ++k) {
        T tNear, tFar;
        if (d[k] == T(0)) {
            if (std::abs(o[k]) > half[k]) return r;
            tNear = -kInf;
            tFar = kInf;
        } else {
            const T t0 = (-half[k] - o[k]) / d[k];
            const T t1 = (half[k] - o[k]) / d[k];
            tNear = std::min(t0, t1);
            tFar = std::max(t0, t1);
        }
        if (tNear > tEnter) {
            tEnter = tNear;
            enterAxis = k;
        }
        if (tFar < tExit) {
            tExit = tFar;
            exitAxis = k;
        }
    }
    if (!(tEnter < tExit) || enterAxis < 0 || exitAxis < 0) return r;
    r.hit = true;
    r.tEnter = tEnter;
    r.tExit = tExit;
    r.entryFace = entryFaceOf(enterAxis, d[enterAxis] > T(0));
    r.exitFace = exitFaceOf(exitAxis, d[exitAxis] > T(0));
    r.entry = snapToFace(r.entryFace, o + tEnter * d, half);
    r.exit = snapToFace(r.exitFace, o + tExit * d, half);
    return r;
}

}  // namespace cslf
