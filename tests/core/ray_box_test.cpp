// The slab test on the hard cases of docs/conventions.md: zero and negative-zero direction
// components, edges and corners, touching and grazing rays, far and near eyes, off-origin boxes.
#include "cslf/ray_box.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "cslf/ray_coords.h"

namespace cslf {
namespace {

const glm::dvec3 kUnit(1.0);

TEST(RayBox, AxisAlignedRayEntersAndLeavesFaceCentres) {
    for (double zero : {0.0, -0.0}) {
        const auto h = intersectBox({-5, 0, 0}, {1, zero, zero}, kUnit);
        ASSERT_TRUE(h.hit);
        EXPECT_EQ(h.entryFace, NegX);
        EXPECT_EQ(h.exitFace, PosX);
        EXPECT_EQ(h.tEnter, 4.0);
        EXPECT_EQ(h.tExit, 6.0);
        EXPECT_EQ(h.entry, glm::dvec3(-1, 0, 0));
        EXPECT_EQ(h.exit, glm::dvec3(1, 0, 0));
    }
}

TEST(RayBox, ZeroComponentOnTheSlabBoundaryGrazesTheFace) {
    // Travels exactly in the plane y = 1 of face +Y: inside the closed slab, so it hits.
    const auto h = intersectBox({-5, 1, 0}, {1, 0, -0.0}, kUnit);
    ASSERT_TRUE(h.hit);
    EXPECT_EQ(h.entryFace, NegX);
    EXPECT_EQ(h.exitFace, PosX);
    EXPECT_EQ(faceUV(h.entryFace, h.entry, kUnit).x, 0.0);  // -X's u runs along -Y
    EXPECT_EQ(faceUV(h.exitFace, h.exit, kUnit).x, 1.0);
    // One ulp outside the slab: no hit, and no NaN from 0 * inf on the way.
    EXPECT_FALSE(intersectBox({-5, std::nextafter(1.0, 2.0), 0}, {1, 0, 0}, kUnit).hit);
}

TEST(RayBox, EdgeAndCornerTiesGoToTheLowestAxis) {
    const auto edge = intersectBox({5, 5, 0.25}, {-1, -1, 0}, kUnit);
    ASSERT_TRUE(edge.hit);
    EXPECT_EQ(edge.entryFace, PosX);  // tie between +X and +Y
    EXPECT_EQ(edge.exitFace, NegX);   // tie between -X and -Y
    EXPECT_EQ(edge.entry, glm::dvec3(1, 1, 0.25));
    EXPECT_EQ(edge.exit, glm::dvec3(-1, -1, 0.25));
    const auto corner = intersectBox({-3, 3, -3}, {1, -1, 1}, kUnit);
    ASSERT_TRUE(corner.hit);
    EXPECT_EQ(corner.entryFace, NegX);
    EXPECT_EQ(corner.exitFace, PosX);
    EXPECT_EQ(corner.entry, glm::dvec3(-1, 1, -1));
    EXPECT_EQ(corner.exit, glm::dvec3(1, -1, 1));
}

TEST(RayBox, RayTouchingOnlyAnEdgeMisses) {
    // x = 2 - t, y = t meets the box only at its edge (1, 1, z).
    EXPECT_FALSE(intersectBox({2, 0, 0.5}, {-1, 1, 0}, kUnit).hit);
}

TEST(RayBox, GrazingRayNearlyParallelToAFace) {
    const double tiny = 1e-12;
    const auto h = intersectBox({-5, 1 - 1e-9, 0}, {1, tiny, 0}, kUnit);
    ASSERT_TRUE(h.hit);
    EXPECT_EQ(h.entryFace, NegX);
    EXPECT_EQ(h.exitFace, PosX);
    EXPECT_NEAR(h.exit.y, 1 - 1e-9 + 6 * tiny, 1e-15);
    // Steeper: leaves through +Y, and the exit point lies exactly on it.
    const auto up = intersectBox({-5, 1 - 1e-9, 0}, {1, 2e-10, 0}, kUnit);
    ASSERT_TRUE(up.hit);
    EXPECT_EQ(up.exitFace, PosY);
    EXPECT_EQ(up.exit.y, 1.0);
}

TEST(RayBox, NonFiniteOrZeroDirectionMisses) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(intersectBox({-5, 0, 0}, {nan, 0, 0}, kUnit).hit);
    EXPECT_FALSE(intersectBox({-5, 0, 0}, {inf, 0, 0}, kUnit).hit);
    EXPECT_FALSE(intersectBox({nan, 0, 0}, {1, 0, 0}, kUnit).hit);
    EXPECT_FALSE(intersectBox({0.5, 0, 0}, {0, 0, 0}, kUnit).hit);
}

TEST(RayBox, FarEyeKeepsTheEntryPointExact) {
    // 1e6 box sizes away; the entry point must be the aimed-at point to within 1e-8 of a box.
    const glm::dvec3 half(1.0, 0.5, 2.0);
    const glm::dvec3 aim(1.0, 0.3, -0.7);  // on +X
    const glm::dvec3 eye = aim + 2e6 * glm::normalize(glm::dvec3(1.0, 0.23, -0.41));
    const auto r = classifyRay(eye, aim - eye, half);
    ASSERT_EQ(r.kind, RayClass::Hit);
    EXPECT_EQ(r.coords.m, PosX);
    const glm::dvec2 expected = faceUV(PosX, aim, half);
    EXPECT_NEAR(r.coords.uv.x, expected.x, 1e-8);
    EXPECT_NEAR(r.coords.uv.y, expected.y, 1e-8);
}

TEST(RayBox, NearEyeJustOutsideTheBox) {
    const glm::dvec3 eye(1.0 + 1e-6, 0.2, 0.3);
    const auto r = classifyRay(eye, glm::dvec3(-1, -0.1, 0.2), kUnit);
    ASSERT_EQ(r.kind, RayClass::Hit);
    EXPECT_EQ(r.coords.m, PosX);
    EXPECT_NEAR(r.coords.uv.x, 0.5 + (0.2 - 1e-7) / 2, 1e-12);
    EXPECT_NEAR(r.coords.uv.y, 0.5 + (0.3 + 2e-7) / 2, 1e-12);
}

TEST(RayBox, EyeInsideOrOnTheBoxIsReported) {
    EXPECT_EQ(classifyRay({0.2, 0.1, 0}, {1, 0, 0}, kUnit).kind, RayClass::EyeInside);
    EXPECT_EQ(classifyRay({1, 0.1, 0}, {-1, 0, 0}, kUnit).kind, RayClass::EyeInside);
    EXPECT_TRUE(insideClosedBox({1, -1, 1}, kUnit));
    EXPECT_FALSE(insideClosedBox({1 + 1e-12, 0, 0}, kUnit));
    // Pointing away from the box: a miss, not an answer.
    EXPECT_EQ(classifyRay({3, 0, 0}, {1, 0, 0}, kUnit).kind, RayClass::Miss);
}

TEST(RayBox, FloatRoundedInputsOfTheStableStepAgreeWithDouble) {
    // The GPU's inputs: the entry point on the box and the direction from a far eye, rounded
    // to float (the float arithmetic itself is the shader's: GpuVsCpu.FarEye).
    const glm::dvec3 half(1.0, 1.0, 1.0);
    int compared = 0;
    for (int k = 0; k < 2000; ++k) {
        const double a = 0.618 * k, b = 0.414 * k;
        const glm::dvec3 eye =
            1e5 * glm::dvec3(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b));
        const glm::dvec3 aim(0.9 * std::sin(1.3 * k), 0.9 * std::cos(0.7 * k), 0.9 * std::sin(k));
        const auto d = classifyRay(eye, aim - eye, half);
        if (d.kind != RayClass::Hit) continue;
        const BoxHit fromEye = intersectBox(eye, aim - eye, half);
        const auto f =
            rayCoordsFromBoxPoint(glm::vec3(fromEye.entry), glm::vec3(aim - eye), glm::vec3(half));
        ASSERT_TRUE(f.has_value());
        EXPECT_EQ(f->m, d.coords.m);
        EXPECT_EQ(f->n, d.coords.n);
        EXPECT_NEAR(f->uv.x, d.coords.uv.x, 1e-6);
        EXPECT_NEAR(f->uv.y, d.coords.uv.y, 1e-6);
        EXPECT_NEAR(f->st.x, d.coords.st.x, 1e-5);
        EXPECT_NEAR(f->st.y, d.coords.st.y, 1e-5);
        ++compared;
    }
    EXPECT_GT(compared, 1000);
}

}  // namespace
}  // namespace cslf
