// The box math of lib/include/cslf/box.h and ray_box.h, line for line (tests hold them to
// each other). Box-local coordinates throughout.

// Face frames: outward normal, u axis, v axis as signed unit vectors (box.h's kFaceFrames),
// by selects rather than indexed constant arrays (which llvmpipe runs lane by lane).
vec3 faceNormal(int f) {
    return vec3(equal(ivec3(f >> 1), ivec3(0, 1, 2))) * ((f & 1) == 0 ? 1.0 : -1.0);
}
vec3 faceU(int f) {
    return f < 2 ? vec3(0.0, f == 0 ? 1.0 : -1.0, 0.0) : vec3(f == 2 ? -1.0 : 1.0, 0.0, 0.0);
}
vec3 faceV(int f) {
    return f < 4 ? vec3(0.0, 0.0, 1.0) : vec3(0.0, f == 4 ? 1.0 : -1.0, 0.0);
}

int facePairIndex(int m, int n) { return 5 * m + (n < m ? n : n - 1); }

vec2 faceUV(int f, vec3 q, vec3 halfExtents) {
    vec3 u = faceU(f), v = faceV(f);
    return vec2(0.5 + dot(q, u) / (2.0 * dot(abs(u), halfExtents)),
                0.5 + dot(q, v) / (2.0 * dot(abs(v), halfExtents)));
}

// Box-local point of face f at (u, v): the inverse of faceUV.
vec3 facePoint(int f, vec2 uv, vec3 halfExtents) {
    vec3 u = faceU(f), v = faceV(f);
    return faceNormal(f) * halfExtents + u * ((uv.x - 0.5) * 2.0 * dot(abs(u), halfExtents)) +
           v * ((uv.y - 0.5) * 2.0 * dot(abs(v), halfExtents));
}

vec3 snapToFace(int f, vec3 p, vec3 halfExtents) {
    vec3 n = faceNormal(f);
    return mix(clamp(p, -halfExtents, halfExtents), n * halfExtents, abs(n));
}

// Stands in for infinity: slab parameters beyond it compare the same way.
const float kBig = 3.0e38;

struct RayCoords {
    bool hit;
    int m;
    vec2 uv;
    int n;
    vec2 st;
};

// intersectBox followed by the coordinates, as rayCoordsFromBoxPoint in C++, written on
// vectors (per-component indexing is slow on some GPUs and on llvmpipe). Same rules: a zero
// direction component gives an unbounded slab or a miss, ties go to the lowest axis.
RayCoords rayCoordsFromBoxPoint(vec3 o, vec3 d, vec3 halfExtents) {
    RayCoords r;
    r.hit = false;
    r.m = -1;
    r.n = -1;
    r.uv = vec2(0.0);
    r.st = vec2(0.0);
    bvec3 flat_ = equal(d, vec3(0.0));
    if (any(bvec3(flat_.x && abs(o.x) > halfExtents.x, flat_.y && abs(o.y) > halfExtents.y,
                  flat_.z && abs(o.z) > halfExtents.z))) {
        return r;
    }
    vec3 safeD = mix(d, vec3(1.0), flat_);
    vec3 t0 = (-halfExtents - o) / safeD;
    vec3 t1 = (halfExtents - o) / safeD;
    vec3 tNear = mix(min(t0, t1), vec3(-kBig), flat_);
    vec3 tFar = mix(max(t0, t1), vec3(kBig), flat_);
    int enterAxis = (tNear.x >= tNear.y && tNear.x >= tNear.z) ? 0 : (tNear.y >= tNear.z ? 1 : 2);
    int exitAxis = (tFar.x <= tFar.y && tFar.x <= tFar.z) ? 0 : (tFar.y <= tFar.z ? 1 : 2);
    float tEnter = max(tNear.x, max(tNear.y, tNear.z));
    float tExit = min(tFar.x, min(tFar.y, tFar.z));
    if (!(tEnter < tExit)) return r;
    float dEnter = enterAxis == 0 ? d.x : (enterAxis == 1 ? d.y : d.z);
    float dExit = exitAxis == 0 ? d.x : (exitAxis == 1 ? d.y : d.z);
    r.m = 2 * enterAxis + (dEnter > 0.0 ? 1 : 0);
    r.n = 2 * exitAxis + (dExit > 0.0 ? 0 : 1);
    if (r.m == r.n) return r;
    r.hit = true;
    r.uv = faceUV(r.m, snapToFace(r.m, o + tEnter * d, halfExtents), halfExtents);
    r.st = faceUV(r.n, snapToFace(r.n, o + tExit * d, halfExtents), halfExtents);
    return r;
}
