// The paper's kernels (eqs. 7-12) and the light field's lookup, at and between samples and at
// the borders of the grids.
#include "cslf/interpolation.h"

#include <random>

#include <gtest/gtest.h>

#include "cslf/light_field.h"

namespace cslf {
namespace {

TEST(Kernels, WeightsSumToOneAnywhereInside) {
    for (Kernel1D k : {Kernel1D::Nearest, Kernel1D::Linear, Kernel1D::Keys, Kernel1D::BSpline}) {
        for (double a = 2.0; a < 7.0; a += 0.037) {
            const auto t = taps1D(k, a, 10);
            double sum = 0.0;
            for (int q = 0; q < t.count; ++q) sum += t.weight[q];
            EXPECT_NEAR(sum, 1.0, 1e-12) << static_cast<int>(k) << " at " << a;
        }
    }
}

TEST(Kernels, KeysInterpolatesAndTheBSplineSmooths) {
    EXPECT_EQ(keysWeight(0.0), 1.0);
    EXPECT_EQ(keysWeight(1.0), 0.0);
    EXPECT_EQ(keysWeight(2.0), 0.0);
    EXPECT_DOUBLE_EQ(keysWeight(0.5), 0.5625);   // Catmull-Rom at a half: 9/16
    EXPECT_DOUBLE_EQ(keysWeight(1.5), -0.0625);  // and its negative lobe: -1/16
    EXPECT_DOUBLE_EQ(bsplineWeight(0.0), 2.0 / 3.0);
    EXPECT_DOUBLE_EQ(bsplineWeight(1.0), 1.0 / 6.0);
    EXPECT_EQ(bsplineWeight(2.0), 0.0);
    EXPECT_DOUBLE_EQ(bsplineWeight(0.5), 23.0 / 48.0);
}

TEST(Kernels, NearestRoundsHalvesUpAndEverythingClampsToTheEdge) {
    EXPECT_EQ(taps1D(Kernel1D::Nearest, 0.5, 4).index[0], 1);
    EXPECT_EQ(taps1D(Kernel1D::Nearest, 0.4999, 4).index[0], 0);
    EXPECT_EQ(taps1D(Kernel1D::Nearest, -0.5, 4).index[0], 0);  // u = 0
    EXPECT_EQ(taps1D(Kernel1D::Nearest, 3.5, 4).index[0], 3);   // u = 1
    const auto lin = taps1D(Kernel1D::Linear, -0.25, 4);        // before sample 0
    EXPECT_EQ(lin.index[0], 0);
    EXPECT_EQ(lin.index[1], 0);
    const auto cubic = taps1D(Kernel1D::BSpline, 3.25, 4);  // past the last sample
    EXPECT_EQ(cubic.index[0], 2);
    EXPECT_EQ(cubic.index[1], 3);
    EXPECT_EQ(cubic.index[2], 3);
    EXPECT_EQ(cubic.index[3], 3);
}

TEST(Interp, NamesParseBothWays) {
    for (Interp mode : kAllInterps) EXPECT_EQ(parseInterp(interpName(mode)), mode);
    EXPECT_EQ(parseInterp("cbsi"), Interp::CBSI);
    EXPECT_FALSE(parseInterp("trilinear").has_value());
}

// A light field of random colours with a rectangular box.
LightField randomLightField(Resolution res) {
    LightField lf(Box{{0.5, -0.25, 2.0}, {1.0, 0.8, 1.2}}, res);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> c(0.0f, 1.0f);
    for (int p = 0; p < kFacePairCount; ++p) {
        const FacePair fp = facePairOf(p);
        for (int j = 0; j < res.angular; ++j) {
            for (int i = 0; i < res.angular; ++i) {
                for (glm::vec4& t : lf.view({fp.m, i, j, fp.n}))
                    t = {c(rng), c(rng), c(rng), c(rng)};
            }
        }
    }
    return lf;
}

// The coordinates of the captured ray (m, i, j, n, x, y), found by casting it as a novel ray.
RayCoords castSampleRay(const LightField& lf, int pair, int i, int j, int x, int y) {
    const FacePair fp = facePairOf(pair);
    const int n = lf.angular(), w = lf.spatial();
    const RayCoords c{
        fp.m, {cellCentre(i, n), cellCentre(j, n)}, fp.n, {cellCentre(x, w), cellCentre(y, w)}};
    const auto seg = segmentOf(c, lf.box().halfExtents);
    const auto r =
        classifyRay(seg.from - (seg.to - seg.from), seg.to - seg.from, lf.box().halfExtents);
    EXPECT_EQ(r.kind, RayClass::Hit);
    return r.coords;
}

TEST(LightFieldSample, SampledRaysReproduceTheirColourUnderEveryInterpolatingMode) {
    const LightField lf = randomLightField({5, 7});
    for (int p = 0; p < kFacePairCount; ++p) {
        for (int k = 0; k < 12; ++k) {
            const int i = (k * 3 + p) % 5, j = (k + 2 * p) % 5, x = (k * 5) % 7, y = (k + p) % 7;
            const RayCoords c = castSampleRay(lf, p, i, j, x, y);
            const glm::vec4 stored = lf.texel(p, i, j, x, y);
            for (Interp mode : {Interp::NNI, Interp::LI, Interp::BLI, Interp::BCI}) {
                const glm::vec4 got = lf.sample(c, mode);
                for (int ch = 0; ch < 4; ++ch) {
                    EXPECT_NEAR(got[ch], stored[ch], 1e-6)
                        << interpName(mode) << " pair " << p << " sample " << i << "," << j;
                }
            }
        }
    }
}

TEST(LightFieldSample, CbsiAtASampleIsTheOneFourOneBlendOfItsNeighbours) {
    const LightField lf = randomLightField({5, 7});
    const int pair = facePairIndex(NegY, PosZ);
    for (auto [i, j] : {std::pair{2, 3}, std::pair{0, 4}, std::pair{4, 0}}) {
        const RayCoords c = castSampleRay(lf, pair, i, j, 3, 5);
        const double w[3] = {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0};
        glm::dvec4 expected(0.0);
        for (int b = -1; b <= 1; ++b) {
            for (int a = -1; a <= 1; ++a) {
                const int ii = std::clamp(i + a, 0, 4), jj = std::clamp(j + b, 0, 4);
                expected += w[a + 1] * w[b + 1] * glm::dvec4(lf.texel(pair, ii, jj, 3, 5));
            }
        }
        const glm::vec4 got = lf.sample(c, Interp::CBSI);
        for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(got[ch], expected[ch], 1e-6);
    }
}

TEST(LightFieldSample, BilinearHalfwayIsTheMeanAndBordersClamp) {
    const LightField lf = randomLightField({4, 4});
    const int pair = facePairIndex(PosZ, NegX);
    // Halfway between samples 1 and 2 in u, on sample row 0 in v, at pixel (2, 1).
    RayCoords c{PosZ, {0.5, cellCentre(0, 4)}, NegX, {cellCentre(2, 4), cellCentre(1, 4)}};
    const glm::vec4 mid = 0.5f * (lf.texel(pair, 1, 0, 2, 1) + lf.texel(pair, 2, 0, 2, 1));
    const glm::vec4 got = lf.sample(c, Interp::BLI);
    for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(got[ch], mid[ch], 1e-6);
    // At the face's very edge (u = 0, t = 1) the non-negative kernels read only the border
    // samples (Keys' negative lobe still reaches one sample in).
    c.uv = {0.0, cellCentre(0, 4)};
    c.st = {cellCentre(2, 4), 1.0};
    const glm::vec4 border = lf.texel(pair, 0, 0, 2, 3);
    for (Interp mode : {Interp::NNI, Interp::LI, Interp::BLI}) {
        const glm::vec4 e = lf.sample(c, mode);
        for (int ch = 0; ch < 4; ++ch) EXPECT_NEAR(e[ch], border[ch], 1e-6) << interpName(mode);
    }
}

}  // namespace
}  // namespace cslf
