// The box math of lib/include/cslf/box.h and ray_box.h, line for line (tests hold them to
// each other). Box-local coordinates throughout.

// Face frames: outward normal, u axis, v axis as signed axes (axis index, sign).
const ivec2 kFaceNormal[6] = ivec2[6](ivec2(0, 1), ivec2(0, -1), ivec2(1, 1), ivec2(1, -1), ivec2(2, 1), ivec2(2, -1));
const ivec2 kFaceU[6] = ivec2[6](ivec2(1, 1), ivec2(1, -1), ivec2(0, -1), ivec2(0, 1), ivec2(0, 1), ivec2(0, 1));
const ivec2 kFaceV[6] = ivec2[6](ivec2(2, 1), ivec2(2, 1), ivec2(2, 1), ivec2(2, 1), ivec2(1, 1), ivec2(1, -1));

int facePairIndex(int m, int n) { return 5 * m + (n < m ? n : n - 1); }

vec2 faceUV(int f, vec3 q, vec3 halfExtents) {
    ivec2 u = kFaceU[f], v = kFaceV[f];
    return vec2(0.5 + float(u.y) * q[u.x] / (2.0 * halfExtents[u.x]),
                0.5 + float(v.y) * q[v.x] / (2.0 * halfExtents[v.x]));
}

vec3 snapToFace(int f, vec3 p, vec3 halfExtents) {
    p = clamp(p, -halfExtents, halfExtents);
    ivec2 n = kFaceNormal[f];
    p[n.x] = float(n.y) * halfExtents[n.x];
    return p;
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

// intersectBox followed by the coordinates, as rayCoordsFromBoxPoint in C++.
RayCoords rayCoordsFromBoxPoint(vec3 o, vec3 d, vec3 halfExtents) {
    RayCoords r;
    r.hit = false;
    r.m = -1;
    r.n = -1;
    r.uv = vec2(0.0);
    r.st = vec2(0.0);
    float tEnter = -kBig, tExit = kBig;
    int enterAxis = -1, exitAxis = -1;
    for (int k = 0; k < 3; ++k) {
        float tNear, tFar;
        if (d[k] == 0.0) {
            if (abs(o[k]) > halfExtents[k]) return r;
            tNear = -kBig;
            tFar = kBig;
        } else {
            float t0 = (-halfExtents[k] - o[k]) / d[k];
            float t1 = (halfExtents[k] - o[k]) / d[k];
            tNear = min(t0, t1);
            tFar = max(t0, t1);
        }
        if (tNear > tEnter) { tEnter = tNear; enterAxis = k; }
        if (tFar < tExit) { tExit = tFar; exitAxis = k; }
    }
    if (!(tEnter < tExit) || enterAxis < 0 || exitAxis < 0) return r;
    r.m = 2 * enterAxis + (d[enterAxis] > 0.0 ? 1 : 0);
    r.n = 2 * exitAxis + (d[exitAxis] > 0.0 ? 0 : 1);
    if (r.m == r.n) return r;
    r.hit = true;
    r.uv = faceUV(r.m, snapToFace(r.m, o + tEnter * d, halfExtents), halfExtents);
    r.st = faceUV(r.n, snapToFace(r.n, o + tExit * d, halfExtents), halfExtents);
    return r;
}
