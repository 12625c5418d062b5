// The light-field box: face frames, face points and coordinates, the slab test and a ray's
// light-field coordinates (m, u, v, n, s, t). docs/conventions.md is the prose of this file.
// Box-local coordinates throughout: the box is [-halfExtents, halfExtents].
// Common subset of C++ and GLSL (shaders/shared/README.md); needs nothing from its host.

// Face f's frame as signed unit vectors: its outward normal, and its u and v axes, which
// point right and up seen from outside (u x v = normal). Faces are +X, -X, +Y, -Y, +Z, -Z.
// Written as selects, not as constant arrays, which llvmpipe indexes lane by lane.
vec3 faceNormal(int f) {
    return vec3(equal(ivec3(f >> 1), ivec3(0, 1, 2))) * ((f & 1) == 0 ? 1.0 : -1.0);
}
vec3 faceU(int f) {
    return f < 2 ? vec3(0.0, f == 0 ? 1.0 : -1.0, 0.0) : vec3(f == 2 ? -1.0 : 1.0, 0.0, 0.0);
}
vec3 faceV(int f) { return f < 4 ? vec3(0.0, 0.0, 1.0) : vec3(0.0, f == 4 ? 1.0 : -1.0, 0.0); }

// The ordered face pairs (m, n), m != n, numbered 0..29.
int facePairIndex(int m, int n) { return 5 * m + (n < m ? n : n - 1); }

// (u, v) of a point on face f: 0..1 across the face.
vec2 faceUV(int f, vec3 q, vec3 halfExtents) {
    vec3 u = faceU(f), v = faceV(f);
    return vec2(0.5 + dot(q, u) / (2.0 * dot(abs(u), halfExtents)),
                0.5 + dot(q, v) / (2.0 * dot(abs(v), halfExtents)));
}

// The point of face f at (u, v): the inverse of faceUV.
vec3 facePoint(int f, vec2 uv, vec3 halfExtents) {
    vec3 u = faceU(f), v = faceV(f);
    return faceNormal(f) * halfExtents + u * ((uv.x - 0.5) * 2.0 * dot(abs(u), halfExtents)) +
           v * ((uv.y - 0.5) * 2.0 * dot(abs(v), halfExtents));
}

// A point computed as o + t d, put exactly onto face f: its normal coordinate set to the
// face's, the others clamped into the face, so rounding never leaves the box.
vec3 snapToFace(int f, vec3 p, vec3 halfExtents) {
    vec3 n = faceNormal(f);
    return mix(clamp(p, -halfExtents, halfExtents), n * halfExtents, notEqual(n, vec3(0.0)));
}

struct BoxHit {
    bool hit;
    real tEnter;
    real tExit;
    int entryFace;
    int exitFace;
    vec3 entry;  // exactly on the entry face
    vec3 exit;   // exactly on the exit face
};

// The line o + t d against the box by the slab method, on vectors (per-component indexing is
// slow on GPUs and llvmpipe). A zero direction component (+0 or -0) gives an unbounded slab
// when the origin lies inside it and a miss otherwise, so 0 * inf never appears; NaN or
// infinite input misses. Ties between axes (edges, corners) go to the lowest axis. A ray
// that only touches the box (tEnter == tExit) misses.
BoxHit intersectBox(vec3 o, vec3 d, vec3 halfExtents) {
    BoxHit r;
    r.hit = false;
    r.tEnter = 0.0;
    r.tExit = 0.0;
    r.entryFace = -1;
    r.exitFace = -1;
    r.entry = vec3(0.0);
    r.exit = vec3(0.0);
    bvec3 flat_ = equal(d, vec3(0.0));
    bool outsideAFlatSlab =
        any(bvec3(flat_.x && abs(o.x) > halfExtents.x, flat_.y && abs(o.y) > halfExtents.y,
                  flat_.z && abs(o.z) > halfExtents.z));
    bool unusable = any(isnan(o)) || any(isinf(o)) || any(isnan(d)) || any(isinf(d));
    if (outsideAFlatSlab || unusable || all(flat_)) return r;
    vec3 safeD = mix(d, vec3(1.0), flat_);
    vec3 t0 = (-halfExtents - o) / safeD;
    vec3 t1 = (halfExtents - o) / safeD;
    vec3 tNear = mix(min(t0, t1), vec3(-kBig), flat_);
    vec3 tFar = mix(max(t0, t1), vec3(kBig), flat_);
    int enterAxis = (tNear.x >= tNear.y && tNear.x >= tNear.z) ? 0 : (tNear.y >= tNear.z ? 1 : 2);
    int exitAxis = (tFar.x <= tFar.y && tFar.x <= tFar.z) ? 0 : (tFar.y <= tFar.z ? 1 : 2);
    real tEnter = max(tNear.x, max(tNear.y, tNear.z));
    real tExit = min(tFar.x, min(tFar.y, tFar.z));
    if (!(tEnter < tExit)) return r;
    real dEnter = enterAxis == 0 ? d.x : (enterAxis == 1 ? d.y : d.z);
    real dExit = exitAxis == 0 ? d.x : (exitAxis == 1 ? d.y : d.z);
    r.hit = true;
    r.tEnter = tEnter;
    r.tExit = tExit;
    r.entryFace = 2 * enterAxis + (dEnter > 0.0 ? 1 : 0);  // moving along +axis: enters at -axis
    r.exitFace = 2 * exitAxis + (dExit > 0.0 ? 0 : 1);
    r.entry = snapToFace(r.entryFace, o + tEnter * d, halfExtents);
    r.exit = snapToFace(r.exitFace, o + tExit * d, halfExtents);
    return r;
}

struct RayCoords {
    bool hit;
    int m;    // entry face
    vec2 uv;  // on face m
    int n;    // exit face
    vec2 st;  // on face n
};

// From a point on the box (the entry point: found in double precision on the CPU, by
// rasterising the box on the GPU) along d, the slab test again gives the entry and exit
// faces and their coordinates. Starting on the box rather than at a far eye keeps full
// precision whatever the eye's distance.
RayCoords rayCoordsFromBoxPoint(vec3 onBox, vec3 d, vec3 halfExtents) {
    BoxHit h = intersectBox(onBox, d, halfExtents);
    RayCoords r;
    r.hit = h.hit && h.entryFace != h.exitFace;
    r.m = h.entryFace;
    r.n = h.exitFace;
    r.uv = r.hit ? faceUV(r.m, h.entry, halfExtents) : vec2(0.0);
    r.st = r.hit ? faceUV(r.n, h.exit, halfExtents) : vec2(0.0);
    return r;
}
