// The environment map: Blender's equirectangular mapping, GL-style bilinear sampling with the
// seam and the poles, and the background of the reference renderer.
#include "cslf/environment_map.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/reference_renderer.h"

namespace cslf {
namespace {

void expectUv(glm::dvec3 d, double u, double v) {
    const glm::dvec2 uv = equirectUv(d);
    EXPECT_NEAR(uv.x, u, 1e-15) << d.x << " " << d.y << " " << d.z;
    EXPECT_NEAR(uv.y, v, 1e-15) << d.x << " " << d.y << " " << d.z;
}

TEST(EquirectUv, AxesFollowBlendersEnvironmentTexture) {
    expectUv({1, 0, 0}, 0.5, 0.5);   // the map's centre looks along +X
    expectUv({0, 1, 0}, 0.25, 0.5);  // +Y a quarter to the left
    expectUv({0, -1, 0}, 0.75, 0.5);
    expectUv({-1, 0, 0}, 0.0, 0.5);  // the seam: atan2(0, -1) = pi
    expectUv({0, 0, 1}, 0.5, 1.0);   // the poles: u is 0.5 where atan2 is undefined
    expectUv({0, 0, -1}, 0.5, 0.0);
    expectUv({0, 0, 1e-300}, 0.5, 1.0);
    expectUv({3, 3, 0}, 0.375, 0.5);  // length does not matter
    expectUv({1, 0, 1}, 0.5, 0.75);
}

TEST(EquirectUv, DirectionIsItsInverse) {
    std::mt19937 rng(7);
    std::normal_distribution<double> n;
    for (int k = 0; k < 1000; ++k) {
        const glm::dvec3 d = glm::normalize(glm::dvec3(n(rng), n(rng), n(rng)));
        const glm::dvec3 back = equirectDirection(equirectUv(d));
        EXPECT_LT(glm::length(back - d), 1e-14) << k;
    }
}

EnvironmentMap ramp() {  // 8 x 4, texel (x, y) = (x, y, 1)
    EnvironmentMap m;
    m.width = 8;
    m.height = 4;
    for (int y = 0; y < 4; ++y) {
        for (int x = 0; x < 8; ++x) m.texels.push_back({float(x), float(y), 1.0f});
    }
    return m;
}

TEST(EnvironmentMap, BilinearLikeGlRepeatingInUClampedInV) {
    const EnvironmentMap m = ramp();
    // Texel centre (x, y) = (4, 1): u = 4.5 / 8, v = 1.5 / 4.
    EXPECT_EQ(m.radiance(equirectDirection({4.5 / 8, 1.5 / 4})), glm::vec3(4, 1, 1));
    // Halfway between columns 4 and 5 and rows 1 and 2.
    const glm::vec3 mid = m.radiance(equirectDirection({5.0 / 8, 2.0 / 4}));
    EXPECT_NEAR(mid.x, 4.5f, 1e-5f);
    EXPECT_NEAR(mid.y, 1.5f, 1e-5f);
    // The seam (-X, u = 0): halfway between the last column and the first.
    const glm::vec3 seam = m.radiance({-1, 0, 0});
    EXPECT_NEAR(seam.x, 3.5f, 1e-5f);
    // A quarter texel left of column 0's centre: 3/4 column 0 and 1/4 column 7.
    EXPECT_NEAR(m.radiance(equirectDirection({0.25 / 8, 1.5 / 4})).x, 0.25f * 7.0f, 1e-5f);
    // Straight up: the top row only (clamped), at u = 0.5 between columns 3 and 4.
    const glm::vec3 up = m.radiance({0, 0, 1});
    EXPECT_NEAR(up.x, 3.5f, 1e-5f);
    EXPECT_EQ(up.y, 3.0f);
    EXPECT_EQ(m.radiance({0, 0, -1}).y, 0.0f);
}

TEST(EnvironmentMap, FiniteOnHardDirections) {
    const EnvironmentMap m = analyticSky(64);
    for (const glm::dvec3 d :
         {glm::dvec3(0, 0, 1), glm::dvec3(0, 0, -1), glm::dvec3(-1, 0, 0),
          glm::dvec3(-1, -1e-17, 0), glm::dvec3(-1, 1e-17, 0), glm::dvec3(1e-300, 0, 0),
          glm::dvec3(0, 1e-300, -1e-300), glm::dvec3(1e300, 1e300, 1e300)}) {
        const glm::vec3 c = m.radiance(d);
        for (int k = 0; k < 3; ++k)
            EXPECT_TRUE(std::isfinite(c[k]) && c[k] >= 0.0f) << d.x << d.y << d.z;
    }
    EXPECT_EQ(m.radiance(glm::dvec3(std::nan(""), 0.0, 1.0)), glm::vec3(0.0f));
    // Both sides of the seam read the same texels.
    const glm::vec3 a = m.radiance({-1, -1e-9, 0.2}), b = m.radiance({-1, 1e-9, 0.2});
    EXPECT_LT(glm::length(a - b), 1e-5f);
}

TEST(EnvironmentMap, SampledSkyFollowsTheAnalyticSky) {
    // Bilinear reconstruction of a smooth function: the error falls with the resolution.
    std::mt19937 rng(3);
    std::normal_distribution<double> n;
    double err256 = 0.0, err1024 = 0.0;
    const EnvironmentMap coarse = analyticSky(256), fine = analyticSky(1024);
    for (int k = 0; k < 2000; ++k) {
        const glm::dvec3 d(n(rng), n(rng), n(rng));
        const glm::vec3 truth = analyticSkyRadiance(d);
        err256 = std::max(err256, double(glm::length(coarse.radiance(d) - truth)));
        err1024 = std::max(err1024, double(glm::length(fine.radiance(d) - truth)));
    }
    EXPECT_LT(err1024, 0.1);
    EXPECT_LT(err1024, 0.3 * err256);
}

TEST(ReferenceRenderer, RaysThatMissShowTheEnvironment) {
    const auto scene = makeAnalyticScene("glossy");
    const LightField lf = captureAnalytic(*scene, scene->box(), {4, 16});
    const EnvironmentMap sky = analyticSky(128);
    Camera cam;
    cam.eye = scene->box().center + glm::dvec3(0.3, -4.0, 0.8);
    cam.target = scene->box().center;
    cam.width = cam.height = 48;
    cam.fovDeg = 70.0;  // the box fills the middle, the sky the rest
    const Rendering withSky = renderReference(lf, cam, Interp::BLI, Background(sky));
    const Rendering black = renderReference(lf, cam, Interp::BLI, glm::vec3(0.0f));
    int skyOnly = 0, composited = 0;
    for (int y = 0; y < cam.height; ++y) {
        for (int x = 0; x < cam.width; ++x) {
            const glm::vec4 a = withSky.image.at(x, y), b = black.image.at(x, y);
            const glm::vec3 env = sky.radiance(cam.rayDirection(x, y));
            // Premultiplied: the same colour over black, plus (1 - alpha) of the sky.
            const glm::vec3 expected = glm::vec3(b) + (1.0f - b.a) * env;
            EXPECT_LT(glm::length(glm::vec3(a) - expected), 1e-5f) << x << " " << y;
            EXPECT_EQ(a.a, b.a);
            skyOnly += b.a == 0.0f;
            composited += b.a > 0.0f && b.a < 1.0f;
        }
    }
    EXPECT_GT(skyOnly, cam.width * cam.height / 10);
    EXPECT_GT(composited, 0);  // partly covered edge pixels take part of the sky
    // The eye inside the box: all sky.
    cam.eye = scene->box().center;
    cam.target = cam.eye + glm::dvec3(0.0, 1.0, 0.0);
    const Rendering inside = renderReference(lf, cam, Interp::BLI, Background(sky));
    EXPECT_TRUE(inside.eyeInside);
    EXPECT_EQ(glm::vec3(inside.image.at(5, 7)), sky.radiance(cam.rayDirection(5, 7)));
}

}  // namespace
}  // namespace cslf
