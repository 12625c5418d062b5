// The CPU reference renderer on analytic scenes: errors fall as the light field's resolution
// rises, smoother modes beat NNI, and novel views have no holes where the scene is.
#include "cslf/reference_renderer.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/depth_correction.h"
#include "cslf/metrics.h"

namespace cslf {
namespace {

const glm::vec3 kBackground(0.1f, 0.2f, 0.3f);

// Novel views outside the unit box, none of them at a sample point.
std::vector<Camera> novelViews(const Box& box, int size) {
    std::vector<Camera> views;
    for (glm::dvec3 dir :
         {glm::dvec3(3.1, -2.4, 1.3), glm::dvec3(-2.2, -2.9, 0.7), glm::dvec3(0.4, 3.3, 2.1)}) {
        Camera c;
        c.eye = box.center + dir;
        c.target = box.center;
        c.fovDeg = 45.0;
        c.width = c.height = size;
        views.push_back(c);
    }
    return views;
}

double meanPsnr(const AnalyticScene& scene, Resolution res, Interp mode, int size) {
    const LightField lf = captureAnalytic(scene, scene.box(), res);
    double sum = 0.0;
    const auto views = novelViews(scene.box(), size);
    for (const Camera& c : views) {
        sum += psnr(renderReference(lf, c, mode, kBackground).image,
                    renderAnalytic(scene, c, kBackground));
    }
    return sum / double(views.size());
}

TEST(ReferenceRenderer, ErrorFallsAsResolutionRisesAndSmootherModesBeatNni) {
    const auto scene = makeAnalyticScene("matte");
    std::map<int, std::map<Interp, double>> db;  // angular N -> mode -> PSNR
    for (Resolution res : {Resolution{4, 16}, Resolution{8, 32}, Resolution{12, 48}}) {
        const LightField lf = captureAnalytic(*scene, scene->box(), res);
        for (Interp mode : kAllInterps) {
            double sum = 0.0;
            const auto views = novelViews(scene->box(), 96);
            for (const Camera& c : views) {
                sum += psnr(renderReference(lf, c, mode, kBackground).image,
                            renderAnalytic(*scene, c, kBackground));
            }
            db[res.angular][mode] = sum / double(views.size());
            std::printf("N=%2d W=%2d %-4s %.2f dB\n", res.angular, res.spatial,
                        std::string(interpName(mode)).c_str(), db[res.angular][mode]);
        }
    }
    for (Interp mode : kAllInterps) {
        EXPECT_GT(db[8][mode], db[4][mode] + 1.0) << interpName(mode);
        EXPECT_GT(db[12][mode], db[8][mode] + 0.5) << interpName(mode);
    }
    for (int n : {4, 8, 12}) {
        EXPECT_GT(db[n][Interp::BLI], db[n][Interp::NNI] + 1.0) << n;
        EXPECT_GT(db[n][Interp::BCI], db[n][Interp::NNI] + 1.0) << n;
        EXPECT_GT(db[n][Interp::CBSI], db[n][Interp::NNI]) << n;
    }
}

// Depth correction removes the angular ghosting the paper's modes show at novel views; the
// same taps, the same weights, so every mode gains.
TEST(ReferenceRenderer, DepthCorrectedModesBeatThePapersOnMatteAndGlossy) {
    for (const char* name : {"matte", "glossy"}) {
        const auto scene = makeAnalyticScene(name);
        for (Resolution res : {Resolution{4, 32}, Resolution{8, 32}}) {
            const LightField lf = captureAnalytic(*scene, scene->box(), res);
            const auto views = novelViews(scene->box(), 96);
            for (Interp mode : kAllInterps) {
                double paper = 0.0, corrected = 0.0;
                for (const Camera& c : views) {
                    const Image truth = renderAnalytic(*scene, c, kBackground);
                    paper += psnr(renderReference(lf, c, mode, kBackground).image, truth);
                    corrected += psnr(
                        renderReference(lf, c, depthCorrected(mode), kBackground).image, truth);
                }
                paper /= double(views.size());
                corrected /= double(views.size());
                std::printf("%-6s N=%d W=%d %-4s %.2f dB, depth-corrected %.2f dB\n", name,
                            res.angular, res.spatial, std::string(interpName(mode)).c_str(), paper,
                            corrected);
                // Measured: +0.8 (NNI, LI at N = 4) to +3.7 dB (CBSI at N = 8).
                const double gain =
                    paperMode(mode) == Interp::NNI || paperMode(mode) == Interp::LI ? 0.5 : 2.0;
                EXPECT_GT(corrected, paper + gain)
                    << name << " N=" << res.angular << " " << interpName(mode);
            }
        }
    }
}

TEST(ReferenceRenderer, AngularAndSpatialResolutionEachReduceTheError) {
    const auto scene = makeAnalyticScene("glossy");
    const double coarseAngular = meanPsnr(*scene, {4, 48}, Interp::BLI, 64);
    const double fineAngular = meanPsnr(*scene, {12, 48}, Interp::BLI, 64);
    const double coarseSpatial = meanPsnr(*scene, {12, 12}, Interp::BLI, 64);
    std::printf("glossy BLI: N4W48 %.2f N12W48 %.2f N12W12 %.2f dB\n", coarseAngular, fineAngular,
                coarseSpatial);
    EXPECT_GT(fineAngular, coarseAngular + 1.0);
    EXPECT_GT(fineAngular, coarseSpatial + 1.0);
}

// For the depth-corrected modes too: occlusion edges (the sphere over the floor) do not tear.
// One pixel of 5777 is half covered under DBLI (0.51) and DBCI (0.47): where the sphere's
// lower edge, the floor's far edge 5 cm behind it and the void past that meet, finer than
// the angular sampling (the views 0.25 m apart disagree three ways); the test allows DBCI that
// one.
TEST(ReferenceRenderer, CameraPathHasNoHolesWhereTheSceneIs) {
    const auto scene = makeAnalyticScene("matte-offset");
    const LightField lf = captureAnalytic(*scene, scene->box(), {8, 32});
    for (auto [mode, allowedHoles] :
         {std::pair{Interp::BLI, 0}, std::pair{Interp::DBLI, 0}, std::pair{Interp::DBCI, 1}}) {
        int checked = 0, partial = 0, holes = 0;
        for (int k = 0; k < 8; ++k) {
            const double a = 2.0 * M_PI * k / 8.0;
            Camera c;
            c.eye = scene->box().center +
                    glm::dvec3(3.0 * std::cos(a), 3.0 * std::sin(a), 1.0 + 0.2 * k);
            c.target = scene->box().center;
            c.width = c.height = 64;
            const Image truth = renderAnalytic(*scene, c, kBackground);
            const Rendering r = renderReference(lf, c, mode, kBackground);
            ASSERT_FALSE(r.eyeInside);
            // Pixels whose whole 9x9 neighbourhood sees the scene are covered, with finite colour.
            // Angular blending softens silhouettes over a few pixels (neighbouring samples are
            // 0.25 m apart at N = 8), so coverage there is partial; a hole is coverage below 0.5.
            constexpr int kMargin = 4;
            for (int y = kMargin; y < c.height - kMargin; ++y) {
                for (int x = kMargin; x < c.width - kMargin; ++x) {
                    bool interior = true;
                    for (int dy = -kMargin; dy <= kMargin; ++dy)
                        for (int dx = -kMargin; dx <= kMargin; ++dx)
                            interior &= truth.at(x + dx, y + dy).a == 1.0f;
                    if (!interior) continue;
                    const glm::vec4 p = r.image.at(x, y);
                    ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b));
                    holes += p.a <= 0.5f;
                    partial += p.a < 0.999f;
                    ++checked;
                }
            }
        }
        EXPECT_GT(checked, 8 * 300);
        std::printf("%s: %d of %d interior pixels partially covered, %d of them half or less\n",
                    std::string(interpName(mode)).c_str(), partial, checked, holes);
        EXPECT_LT(partial, checked / 20) << interpName(mode);
        EXPECT_LE(holes, allowedHoles) << interpName(mode);
    }
}

TEST(ReferenceRenderer, EyeInsideTheBoxGivesBackgroundAndAFlag) {
    const auto scene = makeAnalyticScene("matte");
    const LightField lf = captureAnalytic(*scene, scene->box(), {2, 4});
    Camera c;
    c.eye = glm::dvec3(0.2, 0.1, 0.3);
    c.target = glm::dvec3(1, 1, 1);
    c.width = c.height = 8;
    const Rendering r = renderReference(lf, c, Interp::BLI, kBackground);
    EXPECT_TRUE(r.eyeInside);
    for (const glm::vec4& p : r.image.pixels) EXPECT_EQ(p, glm::vec4(kBackground, 0.0f));
}

TEST(ReferenceRenderer, PixelsOutsideTheBoxShowTheBackground) {
    const auto scene = makeAnalyticScene("matte");
    const LightField lf = captureAnalytic(*scene, scene->box(), {8, 16});
    Camera c;
    c.eye = glm::dvec3(0, -20, 0);
    c.target = glm::dvec3(0, 0, 0);
    c.fovDeg = 30;  // the box fills the middle ~20% of the view
    c.width = c.height = 32;
    const Rendering r = renderReference(lf, c, Interp::NNI, kBackground);
    EXPECT_EQ(r.image.at(0, 0), glm::vec4(kBackground, 0.0f));
    EXPECT_EQ(r.image.at(31, 31), glm::vec4(kBackground, 0.0f));
    EXPECT_EQ(r.image.at(16, 16).a, 1.0f);  // the sphere, straight ahead
}

}  // namespace
}  // namespace cslf

namespace cslf {
namespace {

// Missing views: exactly the rays whose nearest angular sample's view is missing are
// uncovered (background, alpha -1, counted); every other pixel is what it was.
TEST(ReferenceRenderer, RaysOfMissingViewsAreUncoveredAndCounted) {
    const auto scene = makeAnalyticScene("matte");
    const LightField full = captureAnalytic(*scene, scene->box(), {4, 8});
    LightField sparse = full;
    for (int j = 0; j < 4; ++j) sparse.setViewState({3, 1, j, 2}, ViewState::Missing);
    Camera c;
    c.eye = {0.2, -3.5, 0.3};
    c.target = {0, 0, 0};
    c.width = c.height = 48;
    const Rendering a = renderReference(full, c, Interp::NNI, kBackground);
    const Rendering b = renderReference(sparse, c, Interp::NNI, kBackground);
    EXPECT_EQ(a.uncoveredPixels, 0);
    int uncovered = 0;
    for (int y = 0; y < c.height; ++y) {
        for (int x = 0; x < c.width; ++x) {
            const ClassifiedRay ray = classifyRay(c.eye - full.box().center, c.rayDirection(x, y),
                                                  full.box().halfExtents);
            const bool expectUncovered = ray.kind == RayClass::Hit && !sparse.covers(ray.coords);
            const bool nearestMissing = ray.kind == RayClass::Hit && ray.coords.m == 3 &&
                                        ray.coords.n == 2 &&
                                        std::floor(ray.coords.uv.x * 4) == 1.0;  // nearest i = 1
            EXPECT_EQ(expectUncovered, nearestMissing) << x << " " << y;
            if (expectUncovered) {
                ++uncovered;
                EXPECT_EQ(b.image.at(x, y), glm::vec4(kBackground, kUncoveredAlpha));
                EXPECT_TRUE(isUncovered(b.image.at(x, y)));
            } else {
                EXPECT_EQ(b.image.at(x, y), a.image.at(x, y))
                    << x << " " << y;  // NNI reads one view
            }
        }
    }
    EXPECT_EQ(b.uncoveredPixels, uncovered);
    EXPECT_GT(uncovered, 48 * 48 / 20);
}

}  // namespace
}  // namespace cslf
