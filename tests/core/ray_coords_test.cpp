// Rays and light-field coordinates, both ways; faces and pairs as docs/conventions.md numbers them.
#include "cslf/ray_coords.h"

#include <random>

#include <gtest/gtest.h>

namespace cslf {
namespace {

TEST(Faces, EveryFrameIsRightHandedSeenFromOutside) {
    for (int f = 0; f < kFaceCount; ++f) {
        EXPECT_EQ(glm::cross(faceU(f), faceV(f)), faceNormal(f)) << kFaceNames[f];
    }
}

TEST(Faces, FramesAreTheDocumentedOnes) {
    // docs/conventions.md, "Faces": normal, u, v.
    const glm::dvec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
    const glm::dvec3 frames[kFaceCount][3] = {{x, y, z},  {-x, -y, z}, {y, -x, z},
                                              {-y, x, z}, {z, x, y},   {-z, x, -y}};
    for (int f = 0; f < kFaceCount; ++f) {
        EXPECT_EQ(faceNormal(f), frames[f][0]) << kFaceNames[f];
        EXPECT_EQ(faceU(f), frames[f][1]) << kFaceNames[f];
        EXPECT_EQ(faceV(f), frames[f][2]) << kFaceNames[f];
    }
}

TEST(Faces, PairNumberingIsABijectionInTheDocumentedOrder) {
    EXPECT_EQ(facePairIndex(PosX, NegX), 0);
    EXPECT_EQ(facePairIndex(PosX, PosY), 1);
    EXPECT_EQ(facePairIndex(NegZ, PosZ), 29);
    for (int p = 0; p < kFacePairCount; ++p) {
        const FacePair fp = facePairOf(p);
        EXPECT_NE(fp.m, fp.n);
        EXPECT_EQ(facePairIndex(fp.m, fp.n), p);
    }
}

TEST(Faces, FaceUVAndFacePointAreInverse) {
    const glm::dvec3 half(2.0, 0.5, 1.25);
    for (int f = 0; f < kFaceCount; ++f) {
        const glm::dvec2 uv(0.3, 0.8);
        const glm::dvec3 p = facePoint(f, uv, half);
        const glm::dvec2 back = faceUV(f, p, half);
        EXPECT_NEAR(back.x, uv.x, 1e-15);
        EXPECT_NEAR(back.y, uv.y, 1e-15);
        const int axis = axisOf(faceNormal(f));
        EXPECT_EQ(p[axis], faceNormal(f)[axis] * half[axis]);
    }
    // +X's (u, v) = (0, 0) is its corner at -Y, -Z.
    EXPECT_EQ(facePoint(PosX, {0, 0}, half), glm::dvec3(2.0, -0.5, -1.25));
}

TEST(RayCoords, RoundTripThroughARayOnARectangularOffOriginBox) {
    const Box box{{1.0e4, -2.0e4, 3.0e3}, {1.5, 0.75, 1.0}};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(0.001, 0.999);
    for (int k = 0; k < 5000; ++k) {
        const FacePair fp = facePairOf(k % kFacePairCount);
        const RayCoords c{fp.m, {unit(rng), unit(rng)}, fp.n, {unit(rng), unit(rng)}};
        const BoxSegment seg = segmentOf(c, box.halfExtents);
        const glm::dvec3 d = seg.to - seg.from;
        // A world-space eye behind the entry point, then back into box-local coordinates.
        const glm::dvec3 eyeWorld = box.center + seg.from - 0.5 * d;
        const auto r = classifyRay(eyeWorld - box.center, d, box.halfExtents);
        ASSERT_EQ(r.kind, RayClass::Hit);
        EXPECT_EQ(r.coords.m, c.m);
        EXPECT_EQ(r.coords.n, c.n);
        EXPECT_NEAR(r.coords.uv.x, c.uv.x, 1e-9);
        EXPECT_NEAR(r.coords.uv.y, c.uv.y, 1e-9);
        EXPECT_NEAR(r.coords.st.x, c.st.x, 1e-9);
        EXPECT_NEAR(r.coords.st.y, c.st.y, 1e-9);
    }
}

}  // namespace
}  // namespace cslf
