// EBLI (lib/include/cslf/edge_aware.h) on the analytic scenes against their exact renders: the
// whole picture against DBLI, and the hard cases: the silhouettes of objects against an open
// background (phantoms: pixels that show something where the ray meets nothing), and a
// light field whose depth is BC4-coded.
#include "cslf/edge_aware.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/light_field_file.h"
#include "cslf/metrics.h"
#include "cslf/reference_renderer.h"

namespace cslf {
namespace {

const glm::vec3 kBackground(0.1f, 0.2f, 0.3f);

std::vector<Camera> novelViews(const Box& box, int size) {
    std::vector<Camera> views;
    for (glm::dvec3 dir : {glm::dvec3(3.1, -2.4, 1.3), glm::dvec3(-2.2, -2.9, 0.7),
                           glm::dvec3(0.4, 3.3, 2.1), glm::dvec3(2.9, 0.3, -0.4)}) {
        Camera c;
        c.eye = box.center + dir;
        c.target = box.center;
        c.fovDeg = 45.0;
        c.width = c.height = size;
        views.push_back(c);
    }
    return views;
}

struct Score {
    double db = 0.0;
    int phantoms = 0;    // truth sees nothing (alpha 0), the light field differs by > 0.05
    int background = 0;  // pixels where the truth sees nothing
    int holes = 0;       // truth sees an object, the light field nothing (alpha < 0.5)
    int objects = 0;     // pixels where the truth sees an object
};

Score score(const LightField& lf, const AnalyticScene& scene, Interp mode) {
    Score s;
    const auto views = novelViews(scene.box(), 96);
    for (const Camera& c : views) {
        const Image truth = renderAnalytic(scene, c, kBackground);
        const Image image = renderReference(lf, c, mode, kBackground).image;
        s.db += psnr(image, truth) / double(views.size());
        for (std::size_t p = 0; p < truth.pixels.size(); ++p) {
            if (truth.pixels[p].a != 0.0f) {
                ++s.objects;
                s.holes += image.pixels[p].a < 0.5f;
                continue;
            }
            ++s.background;
            const glm::vec4 d = glm::abs(image.pixels[p] - truth.pixels[p]);
            s.phantoms += std::max(std::max(d.r, d.g), d.b) > 0.05f;
        }
    }
    return s;
}

// Objects against an open background (the matte and glossy scenes' views past their floor
// see nothing): EBLI makes no more phantoms than DBLI and loses nothing overall.
TEST(EdgeAware, NoPhantomsAgainstAnOpenBackgroundAndNoLossToDbli) {
    for (const char* name : {"matte", "glossy"}) {
        const auto scene = makeAnalyticScene(name);
        const LightField lf = captureAnalytic(*scene, scene->box(), {8, 32});
        const Score d = score(lf, *scene, Interp::DBLI), e = score(lf, *scene, Interp::EBLI);
        std::printf(
            "%-6s DBLI %.2f dB, %d phantom px of %d background; EBLI %.2f dB, %d phantom px\n",
            name, d.db, d.phantoms, d.background, e.db, e.phantoms);
        EXPECT_GT(d.background, 1000);
        EXPECT_LE(e.phantoms, d.phantoms) << name;
        EXPECT_GT(e.db, d.db - 0.3) << name;
    }
}

// The same with the depth BC4-coded at W and at W/2 (what the player reads from a file).
TEST(EdgeAware, Bc4DepthKeepsTheSilhouettes) {
    const auto scene = makeAnalyticScene("matte");
    const LightField exact = captureAnalytic(*scene, scene->box(), {8, 32});
    const Score reference = score(exact, *scene, Interp::EBLI);
    const LightField bc4 =
        decodeLightField(encodeLightField(exact, Codec::Rgba16f, 0, DepthCodec::Bc4));
    const Score s = score(bc4, *scene, Interp::EBLI);
    std::printf("matte EBLI: float depth %.2f dB, %d phantoms; bc4 depth %.2f dB, %d phantoms\n",
                reference.db, reference.phantoms, s.db, s.phantoms);
    EXPECT_GT(s.db, reference.db - 0.5);
    EXPECT_LE(s.phantoms, reference.phantoms + reference.background / 1000);
}

// Sample points half as far apart as the sphere is wide (N = 4): at its outline against
// nothing the taps' paper rays meet the floor or nothing, DBLI's point and each tap's own
// candidate lie off the sphere, and the ray's surface is where the taps see past them.
// Measured: DBLI 26.71 dB, 1480 holes (object pixels left transparent) of 7314; EBLI 27.65,
// 961; before EBLI tried the surface seen past DBLI's point, 27.04 dB and 1051 holes.
TEST(EdgeAware, FewerHolesWhereTheTapsSeePastEveryCandidate) {
    const auto scene = makeAnalyticScene("matte");
    const LightField lf =
        decodeLightField(packAnalytic(*scene, {4, 64}, Codec::Rgba16f, 2, DepthCodec::Bc4));
    const Score d = score(lf, *scene, Interp::DBLI), e = score(lf, *scene, Interp::EBLI);
    std::printf(
        "matte N=4: DBLI %.2f dB, %d holes; EBLI %.2f dB, %d holes of %d object px, "
        "%d phantoms of %d\n",
        d.db, d.holes, e.db, e.holes, e.objects, e.phantoms, e.background);
    EXPECT_GT(e.objects, 5000);
    EXPECT_GT(e.db, d.db + 0.6);
    EXPECT_LT(e.holes, 0.7 * d.holes);
    EXPECT_LE(e.phantoms, d.phantoms);
}

// Depth at W (cslf-pack --depth bc4) places the outlines better than at W / 2 (the packer's
// default) and must not tear holes for it: the tolerance stays that of W / 2
// (depthCorrectionTolerance). Measured: at W / 2 27.65 dB, 961 holes, 71 phantoms; at W
// 27.59, 1058, 47; at W with the tolerance of a depth texel at W (half), 27.01, 1206, 36.
TEST(EdgeAware, DepthAtWKeepsTheToleranceOfHalfW) {
    const auto scene = makeAnalyticScene("matte");
    const Resolution res{4, 64};
    const Score half =
        score(decodeLightField(packAnalytic(*scene, res, Codec::Rgba16f, 2, DepthCodec::Bc4)),
              *scene, Interp::EBLI);
    const Score full =
        score(decodeLightField(packAnalytic(*scene, res, Codec::Rgba16f, 1, DepthCodec::Bc4)),
              *scene, Interp::EBLI);
    std::printf(
        "matte N=4 EBLI: depth at W/2 %.2f dB, %d holes, %d phantoms; at W %.2f dB, "
        "%d holes, %d phantoms\n",
        half.db, half.holes, half.phantoms, full.db, full.holes, full.phantoms);
    EXPECT_LT(full.phantoms, half.phantoms);
    EXPECT_LT(full.holes, 1.2 * half.holes);
    EXPECT_GT(full.db, half.db - 0.2);
}

}  // namespace
}  // namespace cslf
