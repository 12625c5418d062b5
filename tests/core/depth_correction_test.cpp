// The depth-corrected modes: where nothing is hit they are the paper's modes, captured rays
// come back exactly, and without depth they refuse with a clear error.
#include "cslf/depth_correction.h"

#include <random>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/error.h"
#include "cslf/light_field.h"
#include "cslf/light_field_file.h"

namespace cslf {
namespace {

// Random colours on a rectangular box, every depth +inf (nothing hit).
LightField randomLightFieldSeeingNothing(Resolution res) {
    LightField lf(Box{{0.5, -0.25, 2.0}, {1.0, 0.8, 1.2}}, res);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> c(0.0f, 1.0f);
    for (int g = 0; g < viewCount(res); ++g) {
        for (glm::vec4& t : lf.view(viewOfGlobalIndex(g, res)))
            t = {c(rng), c(rng), c(rng), c(rng)};
    }
    lf.allocateDepth(res.spatial);
    return lf;
}

TEST(DepthCorrection, WhereNothingIsHitItIsThePapersInterpolation) {
    const LightField lf = randomLightFieldSeeingNothing({5, 8});
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 300; ++k) {
        const FacePair fp = facePairOf(k % kFacePairCount);
        const RayCoords c{fp.m, {u(rng), u(rng)}, fp.n, {u(rng), u(rng)}};
        for (Interp mode : kAllInterps) {
            const glm::vec4 paper = lf.sample(c, mode),
                            corrected = lf.sample(c, depthCorrected(mode));
            for (int ch = 0; ch < 4; ++ch) {
                EXPECT_NEAR(corrected[ch], paper[ch], 1e-6) << interpName(mode) << " ray " << k;
            }
        }
    }
}

TEST(DepthCorrection, CapturedRaysReproduceTheirColourUnderTheInterpolatingModes) {
    const auto scene = makeAnalyticScene("matte");
    const LightField lf = captureAnalytic(*scene, scene->box(), {5, 16});
    const int n = 5, w = 16;
    for (int p = 0; p < kFacePairCount; ++p) {
        const FacePair fp = facePairOf(p);
        for (int k = 0; k < 10; ++k) {
            const int i = (k * 3 + p) % n, j = (k + 2 * p) % n, x = (k * 5 + p) % w,
                      y = (k * 7 + 3 * p) % w;
            const RayCoords c{fp.m,
                              {cellCentre(i, n), cellCentre(j, n)},
                              fp.n,
                              {cellCentre(x, w), cellCentre(y, w)}};
            const glm::vec4 stored = lf.texel(p, i, j, x, y);
            for (Interp mode : {Interp::DNNI, Interp::DLI, Interp::DBLI, Interp::DBCI}) {
                const glm::vec4 got = lf.sample(c, mode);
                for (int ch = 0; ch < 4; ++ch) {
                    EXPECT_NEAR(got[ch], stored[ch], 1e-5)
                        << interpName(mode) << " pair " << p << " sample " << i << "," << j
                        << " pixel " << x << "," << y;
                }
            }
        }
    }
}

TEST(DepthCorrection, WithoutDepthItSaysWhatIsMissing) {
    const LightField lf(Box{}, {2, 4});
    const RayCoords c{PosX, {0.5, 0.5}, NegX, {0.5, 0.5}};
    try {
        lf.sample(c, Interp::DBLI);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "DBLI needs the light field's depth, and it has none");
    }
    EXPECT_NO_THROW(lf.sample(c, Interp::BLI));
}

TEST(DepthCorrection, NamesParseAndMapToThePapersModes) {
    for (Interp mode : kAllInterps) {
        const Interp d = depthCorrected(mode);
        EXPECT_TRUE(isDepthCorrected(d));
        EXPECT_FALSE(isDepthCorrected(mode));
        EXPECT_EQ(paperMode(d), mode);
        EXPECT_EQ(parseInterp(interpName(d)), d);
        EXPECT_EQ(interpName(d).front(), 'D');
        EXPECT_EQ(interpName(d).substr(1), interpName(mode));
        EXPECT_EQ(angularKernel(d), angularKernel(mode));
        EXPECT_EQ(spatialKernel(d), spatialKernel(mode));
    }
}

}  // namespace
}  // namespace cslf
