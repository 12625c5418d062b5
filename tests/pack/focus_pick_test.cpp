// Click to focus: the distance the light field's depth gives for a pixel against the
// analytic scene's own surface along that pixel's ray.
#include "cslf/focus_pick.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace cslf {
namespace {

TEST(FocusPick, TheSurfaceUnderAPixelFromTheLightFieldsDepth) {
    const auto scene = makeAnalyticScene("glossy");
    const LightFieldFile file = encodeLightField(test::analyticLightField({8, 32}), Codec::Rgba16f);
    ASSERT_GT(file.depthResolution, 0);
    Camera c;
    c.eye = {2.2, -2.9, 1.1};
    c.target = {0.0, 0.0, 0.1};
    c.fovDeg = 45.0;
    c.width = c.height = 64;
    const glm::dvec3 forward = glm::normalize(c.target - c.eye);
    int hits = 0, picks = 0;
    for (int y = 4; y < 64; y += 8) {
        for (int x = 4; x < 64; x += 8) {
            const glm::dvec3 d = glm::normalize(c.rayDirection(x, y));
            const std::optional<SurfaceHit> truth = scene->trace(c.eye, d);
            const std::optional<double> picked = focusDistanceAt(file, c, x, y);
            if (!truth) continue;  // (the light field may still see an edge's neighbour)
            const double want = truth->distance * glm::dot(d, forward);
            // the nearest sample point's view sees the surface from elsewhere: within a few
            // percent of the box (its half extents are about 1)
            if (picked) {
                EXPECT_NEAR(*picked, want, 0.15) << x << " " << y;
                hits += std::abs(*picked - want) < 0.05;
                ++picks;
            }
        }
    }
    // measured: 12 of the 64 pixels see the scene, 9 of them within 0.05, all within 0.11
    EXPECT_GE(picks, 10);
    EXPECT_GE(3 * hits, 2 * picks);
    EXPECT_FALSE(focusDistanceAt(file, c, 0, 0).has_value());  // a corner: the sky
    Camera inside = c;
    inside.eye = {0.0, 0.0, 0.9};
    EXPECT_FALSE(focusDistanceAt(file, inside, 32, 32).has_value());
    LightFieldFile noDepth = encodeLightField(test::analyticLightField({2, 8}), Codec::Rgba8);
    noDepth.depthResolution = 0;
    EXPECT_FALSE(focusDistanceAt(noDepth, c, 32, 32).has_value());
}

}  // namespace
}  // namespace cslf
