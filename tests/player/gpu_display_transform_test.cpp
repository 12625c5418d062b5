// The view transform's GPU pass (OpenColorIO's GLSL and LUT textures) against its CPU processor
// on the same scene-linear frame: Standard (built in), Filmic (Blender 3.4's config), AgX and
// False Color (4.5's), with exposures that take the frame's values past 1 and far below it.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/display_transform.h"
#include "cslf/ocio_config.h"
#include "display_pass.h"
#include "egl_context.h"
#include "light_field_renderer.h"

namespace cslf {
namespace {

// OCIO's GPU path samples its 1D tables linearly and its 3D cube tetrahedrally in float, as the
// CPU processor does in its own order: measured at most 4e-4 on llvmpipe, a tenth of a code of
// an 8-bit display. The bound leaves room for a GPU's coarser texture filtering.
constexpr double kDisplayTolerance = 2e-3;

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

void expectAgreement(const ColourSettings& wanted,
                     const std::vector<std::filesystem::path>& configs) {
    const DisplayTransform transform = DisplayTransform::load(wanted, configs, !configs.empty());
    const auto scene = makeAnalyticScene("glossy");
    const LightField lf = captureAnalytic(*scene, scene->box(), {6, 24});
    const GpuLightField gpuLf(lf, GpuLayout::Atlas);
    LightFieldRenderer renderer;
    DisplayPass pass(transform);
    const Camera c = insideFrame();
    const GpuBackground world(glm::vec3(0.05f, 0.1f, 0.2f));
    for (float exposure : {-4.0f, 0.0f, 3.0f, 6.0f}) {
        pass.setExposure(exposure);
        OffscreenTarget linearTarget(c.width, c.height), shownTarget(c.width, c.height);
        linearTarget.bind();
        ASSERT_TRUE(renderer.draw(gpuLf, c, Interp::BLI, world));
        const Image linear = linearTarget.read();
        pass.bindScene(c.width, c.height);
        ASSERT_TRUE(renderer.draw(gpuLf, c, Interp::BLI, world));
        pass.resolve(shownTarget.framebuffer());
        const Image gpu = shownTarget.read();
        ColourSettings s = transform.settings();
        s.exposure = exposure;
        const Image cpu = transform.with(s).apply(linear);
        double maxError = 0.0, brightest = 0.0, sum = 0.0;
        for (std::size_t k = 0; k < gpu.pixels.size(); ++k) {
            for (int ch = 0; ch < 3; ++ch) {
                maxError =
                    std::max(maxError, double(std::abs(gpu.pixels[k][ch] - cpu.pixels[k][ch])));
                brightest = std::max(brightest, double(linear.pixels[k][ch]) * std::exp2(exposure));
                sum += cpu.pixels[k][ch];
            }
            EXPECT_EQ(gpu.pixels[k].a, linear.pixels[k].a);
        }
        std::printf("%-12s %+.0f EV: brightest %.3g, mean shown %.3f, max |GPU - CPU| %.2e\n",
                    s.view.c_str(), exposure, brightest, sum / (3.0 * double(gpu.pixels.size())),
                    maxError);
        EXPECT_LT(maxError, kDisplayTolerance) << s.view << " " << exposure;
        if (exposure == 6.0f) {
            EXPECT_GT(brightest, 16.0) << "the frame should reach Filmic's white";
        }
    }
}

std::filesystem::path officialConfig(const std::string& version) {
    for (const auto& p : blenderConfigCandidates({})) {
        if (p.string().find("/bpy/" + version + "/") != std::string::npos) return p;
    }
    return {};
}

const std::filesystem::path kDebianConfig =
    "/usr/share/blender/datafiles/colormanagement/config.ocio";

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

}  // namespace
}  // namespace cslf
