// The view transform on the GPU (its baked table, inside the light field's shader and as the
// full-screen pass) against OpenColorIO's CPU processor on the same scene-linear frame:
// Standard (built in), Filmic (Blender 3.4's config), AgX and False Color (4.5's), and a view
// baked at capture (format version 8), with exposures that take the frame's values past 1 and
// far below it.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/baked_view.h"
#include "cslf/display_lut.h"
#include "cslf/error.h"
#include "cslf/display_transform.h"
#include "cslf/ocio_config.h"
#include "display_pass.h"
#include "egl_context.h"
#include "light_field_renderer.h"
#include "blender_configs.h"

namespace cslf {
namespace {

using test::kDebianConfig;
using test::officialConfig;

// The table inside the light field's shader, against the exact transform: the table's own
// tolerance (tests/core/display_lut_test.cpp: 10 codes of an 8-bit display at most, at kinks)
// and the texture filter's; against the table evaluated on the CPU (DisplayLut::lookup): the
// filter's alone (half floats, llvmpipe's float weights). OpenColorIO's own GLSL, the pass of
// a transform the table cannot follow (False Color), samples its 1D tables linearly and its
// cube tetrahedrally in float, as the CPU processor does in its own order: measured at most
// 4e-4 (a tenth of a code) on llvmpipe; the bound leaves room for a GPU's coarser filtering.
constexpr double kExactCodes = 10.5;
constexpr double kTableCodes = 0.5;
constexpr double kOcioCodes = 0.5;

class GpuVsCpuViewTransform : public ::testing::Test {
protected:
    static void SetUpTestSuite() { context_ = std::make_unique<EglContext>(); }
    static void TearDownTestSuite() { context_.reset(); }
    static std::unique_ptr<EglContext> context_;
};
std::unique_ptr<EglContext> GpuVsCpuViewTransform::context_;

// A view whose every ray meets the box: no outline pixels, whose coverage is the rasteriser's.
Camera insideFrame() {
    Camera c;
    c.eye = {3.1, -2.4, 1.3};
    c.target = {0, 0, 0};
    c.fovDeg = 12;
    c.width = c.height = 64;
    return c;
}

double maxCodes(const Image& a, const Image& b) {
    double worst = 0.0;
    for (std::size_t k = 0; k < a.pixels.size(); ++k) {
        for (int ch = 0; ch < 3; ++ch) {
            const float x = std::clamp(a.pixels[k][ch], 0.0f, 1.0f);
            const float y = std::clamp(b.pixels[k][ch], 0.0f, 1.0f);
            worst = std::max(worst, 255.0 * std::abs(double(x) - double(y)));
        }
    }
    return worst;
}

void expectAgreement(const DisplayTransform& transform) {
    const auto scene = makeAnalyticScene("glossy");
    const LightField lf = captureAnalytic(*scene, scene->box(), {6, 24});
    const GpuLightField gpuLf(lf, GpuLayout::Atlas);
    LightFieldRenderer renderer;
    DisplayPass pass(transform);
    const Camera c = insideFrame();
    const GpuBackground world(glm::vec3(0.05f, 0.1f, 0.2f));
    for (float exposure : {-4.0f, 0.0f, 3.0f, 6.0f}) {
        pass.setExposure(exposure);
        OffscreenTarget linearTarget(c.width, c.height), inShader(c.width, c.height),
            resolved(c.width, c.height);
        linearTarget.bind();
        ASSERT_TRUE(renderer.draw(gpuLf, c, Interp::BLI, world));
        const Image linear = linearTarget.read();
        inShader.bind();
        ASSERT_TRUE(renderer.draw(gpuLf, c, Interp::BLI, world, glm::ivec2(0), &pass.lut()));
        const Image gpu = inShader.read();
        pass.bindScene(c.width, c.height);
        ASSERT_TRUE(renderer.draw(gpuLf, c, Interp::BLI, world));
        pass.resolve(resolved.framebuffer());
        const Image gpuPass = resolved.read();
        ColourSettings s = transform.settings();
        s.exposure = exposure;
        const Image cpu = transform.with(s).apply(linear);
        Image table = linear;
        double brightest = 0.0;
        for (std::size_t k = 0; k < linear.pixels.size(); ++k) {
            const glm::vec3 v = glm::vec3(linear.pixels[k]) * std::exp2(exposure);
            table.pixels[k] = glm::vec4(pass.lut().table().lookup(v), linear.pixels[k].a);
            brightest = std::max(brightest, double(std::max(v.r, std::max(v.g, v.b))));
            EXPECT_EQ(gpu.pixels[k].a, linear.pixels[k].a);
        }
        if (!pass.lut().inShader()) {  // every frame through the pass, OCIO's own code
            std::printf(
                "%-12s %+.0f EV: brightest %.3g, OpenColorIO's GLSL pass: max |GPU - "
                "CPU| %.3f codes\n",
                s.view.c_str(), exposure, brightest, maxCodes(gpuPass, cpu));
            EXPECT_LT(maxCodes(gpuPass, cpu), kOcioCodes) << s.view << " " << exposure;
            continue;
        }
        const double exact = maxCodes(gpu, cpu), baked = maxCodes(gpu, table);
        std::printf(
            "%-12s %+.0f EV: brightest %.3g, max |GPU - CPU| %.2f codes (exact), %.2f "
            "(the table on the CPU), pass against in-shader %.2g\n",
            s.view.c_str(), exposure, brightest, exact, baked, maxCodes(gpu, gpuPass));
        EXPECT_LT(exact, kExactCodes) << s.view << " " << exposure;
        EXPECT_LT(baked, kTableCodes) << s.view << " " << exposure;
        // the same function of the same values: the pass and the shader agree to rounding
        EXPECT_LT(maxCodes(gpu, gpuPass), 1e-3) << s.view << " " << exposure;
        if (exposure == 6.0f) {
            EXPECT_GT(brightest, 16.0) << "the frame should reach Filmic's white";
        }
    }
}

void expectAgreement(const ColourSettings& wanted,
                     const std::vector<std::filesystem::path>& configs) {
    expectAgreement(DisplayTransform::load(wanted, configs, !configs.empty()));
}

TEST_F(GpuVsCpuViewTransform, StandardBuiltIn) {
    expectAgreement({"sRGB", "Standard", "None", 0, 1}, {});
}

TEST_F(GpuVsCpuViewTransform, FilmicOfBlender34WithALookAndGamma) {
    if (!std::filesystem::exists(kDebianConfig)) GTEST_SKIP() << "no " << kDebianConfig;
    expectAgreement({"sRGB", "Filmic", "Medium High Contrast", 0, 1.2f}, {kDebianConfig});
}

TEST_F(GpuVsCpuViewTransform, AgXAndFalseColorOfBlender45) {
    const std::filesystem::path config = officialConfig("4.5");
    if (config.empty()) GTEST_SKIP() << "Blender 4.5's bpy module is not in .venv";
    expectAgreement({"sRGB", "AgX", "AgX - Punchy", 0, 1}, {config});
    expectAgreement({"sRGB", "False Color", "None", 0, 1}, {config});
}

// A view baked at capture: the GPU takes the stored table as it is (not baked again), and the
// CPU reference is DisplayLut::lookup of it, so the two agree to the filter's tolerance. The
// table is lib's bake of Filmic with a look (where Debian's Blender is), else of Standard: what
// matters is that it is the stored one; tests/capture/blender_baked_view_check.py runs a real
// ACES 2.0 table of Blender 5.0 through cslf-render.
TEST_F(GpuVsCpuViewTransform, ViewBakedAtCaptureIsTheStoredTable) {
    const bool filmic = std::filesystem::exists(kDebianConfig);
    const ColourSettings source =
        filmic ? ColourSettings{"sRGB", "Filmic", "Medium High Contrast", 0, 1} : ColourSettings{};
    BakedView baked;
    baked.settings = {"sRGB", "ACES 2.0 stand-in", "None", 0.0f, 1.0f};
    baked.bakedWith = "cslf's own bake of " + source.view + " (a stand-in)";
    baked.table = bakeDisplayLut(
        DisplayTransform::load(source,
                               filmic ? std::vector{std::filesystem::path(kDebianConfig)}
                                      : std::vector<std::filesystem::path>{},
                               filmic));
    const DisplayTransform transform = DisplayTransform::fromBaked(baked, 0.0f, {});
    ASSERT_NE(transform.baked(), nullptr);
    EXPECT_EQ(transform.settings().view, "ACES 2.0 stand-in");
    EXPECT_THROW(transform.ocioShader("f"), Error);
    const GpuDisplayLut lut(transform);
    EXPECT_TRUE(lut.inShader());
    EXPECT_EQ(lut.table(), baked.table);
    expectAgreement(transform);
}

}  // namespace
}  // namespace cslf
