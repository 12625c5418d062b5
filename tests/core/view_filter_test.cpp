// The cross-view filter (cslf/view_filter.h) on analytic light fields with exact depth at W:
// it takes noise away where neighbouring sample points see the same diffuse surface, leaves a
// noiseless light field as it is (a matte scene's neighbours agree; a mirror's do not, and keep
// their own), and never touches outline texels or texels that see nothing.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "cslf/analytic_hard_cases.h"
#include "cslf/analytic_scene.h"
#include "cslf/error.h"
#include "cslf/view_filter.h"

namespace cslf {
namespace {

LightField analytic(const AnalyticScene& scene, Resolution res) {
    return captureAnalytic(scene, scene.box(), res);
}

// The colour difference of a and b over the texels `chosen` picks: RMS and largest.
struct Difference {
    double rms = 0.0, largest = 0.0;
    std::int64_t texels = 0;
};
template <class Chosen>
Difference difference(const LightField& a, const LightField& b, Chosen chosen) {
    Difference d;
    double sum = 0.0;
    for (int g = 0; g < viewCount(a.resolution()); ++g) {
        const ViewId v = viewOfGlobalIndex(g, a.resolution());
        const auto x = a.view(v), y = b.view(v);
        for (std::size_t k = 0; k < x.size(); ++k) {
            if (!chosen(x[k])) continue;
            const glm::vec3 e = glm::vec3(x[k]) - glm::vec3(y[k]);
            sum += glm::dot(e, e) / 3.0;
            const glm::vec3 m = glm::abs(e);
            d.largest = std::max<double>(d.largest, std::max(m.x, std::max(m.y, m.z)));
            ++d.texels;
        }
    }
    d.rms = d.texels ? std::sqrt(sum / double(d.texels)) : 0.0;
    return d;
}

bool opaque(const glm::vec4& c) { return c.a >= 1.0f; }

TEST(ViewFilter, TakesCaptureNoiseAwayOnADiffuseScene) {
    const auto scene = makeAnalyticScene("matte");
    const LightField clean = analytic(*scene, {6, 32});
    LightField noisy = clean;
    std::mt19937 random(7);
    std::normal_distribution<float> noise(0.0f, 0.03f);
    for (int g = 0; g < viewCount(noisy.resolution()); ++g) {
        for (glm::vec4& c : noisy.view(viewOfGlobalIndex(g, noisy.resolution()))) {
            if (opaque(c))
                c = glm::vec4(glm::vec3(c) + glm::vec3(noise(random), noise(random), noise(random)),
                              1.0f);
        }
    }
    ViewFilterStats stats;
    const LightField filtered = filterViews(noisy, {}, &stats);
    const Difference before = difference(noisy, clean, opaque);
    const Difference after = difference(filtered, clean, opaque);
    std::printf("noise RMS %.4f before, %.4f after; %lld texels, %.2f neighbours each\n",
                before.rms, after.rms, static_cast<long long>(stats.texels),
                double(stats.neighbours) / double(stats.texels));
    // measured: 0.0300 before, 0.0166 after, 4.9 neighbours' samples a texel
    EXPECT_NEAR(before.rms, 0.03, 0.002);
    EXPECT_LT(after.rms, 0.65 * before.rms);
    EXPECT_GT(stats.neighbours, 3 * stats.texels);
}

TEST(ViewFilter, LeavesANoiselessLightFieldAsItIs) {
    for (const char* name : {"matte", "mirror"}) {
        const auto scene =
            std::string(name) == "mirror" ? makeHardCaseScene(name) : makeAnalyticScene(name);
        const LightField clean = analytic(*scene, {6, 32});
        const LightField filtered = filterViews(clean);
        const Difference change = difference(filtered, clean, opaque);
        std::printf("%s: RMS change %.4f, largest %.4f over %lld opaque texels\n", name, change.rms,
                    change.largest, static_cast<long long>(change.texels));
        EXPECT_GT(change.texels, 10000);
        // measured: matte 0.0016 (BC-free, exact: what bilinear reprojection moves), mirror
        // 0.0079 (neighbours whose reflection differs by over 10 % keep their own)
        EXPECT_LT(change.rms, 0.012) << name;
        // outlines (alpha < 1) and nothing hit (alpha 0) are never filtered
        const Difference rest =
            difference(filtered, clean, [](const glm::vec4& c) { return !opaque(c); });
        EXPECT_EQ(rest.largest, 0.0) << name;
    }
}

TEST(ViewFilter, NeedsDepthAtW) {
    const auto scene = makeAnalyticScene("matte");
    LightField lf(scene->box(), {2, 8});
    try {
        filterViews(lf);
        FAIL() << "no depth accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("needs each view's depth at W"), std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace cslf
