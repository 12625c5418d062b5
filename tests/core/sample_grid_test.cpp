// Sample grids per face: the proportional rule, the global view numbering, and light fields
// on per-face grids (sample points where the formula puts them, captured rays exact).
#include "cslf/sample_grid.h"

#include <set>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/error.h"
#include "cslf/light_field.h"
#include "cslf/ray_coords.h"

namespace cslf {
namespace {

TEST(SampleGrids, ProportionalToTheBoxsSides) {
    // The rule's example in docs/conventions.md (and tests/capture/test_geometry.py).
    const auto s = proportionalFaceSamples({{0, 0, 0}, {2.0, 1.0, 0.5}}, 8);
    EXPECT_EQ(s[PosX], glm::ivec2(4, 2));  // u along Y (2 m), v along Z (1 m), of 4 m
    EXPECT_EQ(s[NegX], glm::ivec2(4, 2));
    EXPECT_EQ(s[PosY], glm::ivec2(8, 2));
    EXPECT_EQ(s[NegY], glm::ivec2(8, 2));
    EXPECT_EQ(s[PosZ], glm::ivec2(8, 4));
    EXPECT_EQ(s[NegZ], glm::ivec2(8, 4));
    for (const glm::ivec2& c : proportionalFaceSamples({{5, 5, 5}, {3, 3, 3}}, 7))
        EXPECT_EQ(c, glm::ivec2(7));
    // floor(x + 0.5) rounds halves up (2.5 -> 3), and no face gets fewer than one.
    EXPECT_EQ(proportionalFaceSamples({{0, 0, 0}, {1.0, 0.625, 0.001}}, 4)[PosX], glm::ivec2(3, 1));
    const Resolution res =
        withFaceSamples(proportionalFaceSamples({{0, 0, 0}, {2.0, 1.0, 0.5}}, 8), 16);
    EXPECT_EQ(res.angular, 8);
    EXPECT_FALSE(res.uniform());
    EXPECT_TRUE((Resolution{8, 16}).uniform());
    EXPECT_THROW(withFaceSamples({glm::ivec2(0, 1)}, 16), Error);
    // A light field takes only grids a file can hold: counts within 1..N, the largest N.
    Resolution over = res;
    over.faceSamples[0] = {9, 2};
    EXPECT_THROW(LightField(Box{}, over), Error);
    Resolution under = res;
    under.angular = 9;
    EXPECT_THROW(LightField(Box{}, under), Error);
}

TEST(SampleGrids, GlobalIndicesNumberEveryViewOnce) {
    const Resolution res =
        withFaceSamples(proportionalFaceSamples({{0, 0, 0}, {2.0, 1.0, 0.5}}, 8), 4);
    // 2 faces x 5 pairs x (8 + 16 + 32) views.
    ASSERT_EQ(viewCount(res), 10 * (8 + 16 + 32));
    std::set<int> seen;
    for (int pair = 0; pair < kFacePairCount; ++pair) {
        const FacePair fp = facePairOf(pair);
        for (int j = 0; j < res.samples(fp.m).y; ++j) {
            for (int i = 0; i < res.samples(fp.m).x; ++i) {
                const int g = globalViewIndex(res, pair, i, j);
                seen.insert(g);
                const ViewId v = viewOfGlobalIndex(g, res);
                EXPECT_EQ(v.m, fp.m);
                EXPECT_EQ(v.n, fp.n);
                EXPECT_EQ(v.i, i);
                EXPECT_EQ(v.j, j);
            }
        }
    }
    EXPECT_EQ(int(seen.size()), viewCount(res));
    EXPECT_EQ(*seen.rbegin(), viewCount(res) - 1);
    // Uniform grids keep the paper's numbering: pair N^2 + j N + i.
    EXPECT_EQ(globalViewIndex(Resolution{5, 4}, 7, 3, 2), 7 * 25 + 2 * 5 + 3);
}

TEST(SampleGrids, CapturedRaysComeBackExactlyOnPerFaceGrids) {
    // A ray from sample (i, j) of face m through the centre of pixel (x, y) of its view to
    // face n is the view's texel, under every mode that interpolates (all but the B-spline,
    // which smooths).
    const auto scene = makeAnalyticScene("glossy-wide");
    const Resolution res = withFaceSamples(proportionalFaceSamples(scene->box(), 6), 8);
    const LightField lf = captureAnalytic(*scene, scene->box(), res);
    int checked = 0;
    for (const ViewId v :
         {ViewId{0, 1, 0, 3}, ViewId{2, 5, 1, 4}, ViewId{5, 2, 1, 1}, ViewId{4, 3, 1, 0}}) {
        const glm::ivec2 n = res.samples(v.m);
        ASSERT_LT(v.i, n.x);
        ASSERT_LT(v.j, n.y);
        for (const glm::ivec2 xy : {glm::ivec2(1, 2), glm::ivec2(6, 5), glm::ivec2(3, 3)}) {
            RayCoords c{v.m,
                        {cellCentre(v.i, n.x), cellCentre(v.j, n.y)},
                        v.n,
                        {cellCentre(xy.x, 8), cellCentre(xy.y, 8)}};
            const glm::vec4 texel = lf.view(v)[std::size_t(xy.y * 8 + xy.x)];
            for (Interp mode : {Interp::NNI, Interp::LI, Interp::BLI, Interp::BCI, Interp::DNNI,
                                Interp::DLI, Interp::DBLI, Interp::DBCI}) {
                const glm::vec4 got = lf.sample(c, mode);
                EXPECT_LT(glm::length(got - texel), 1e-5f)
                    << interpName(mode) << " m" << v.m << " n" << v.n;
            }
            ++checked;
        }
    }
    EXPECT_EQ(checked, 12);
}

}  // namespace
}  // namespace cslf
