// The view transforms through OpenColorIO on the CPU: Blender's own configs (Debian's 3.4 and
// the official 4.5 in .venv; a test whose config is not on this machine is skipped, saying so),
// the built-in Standard fallback, exposure and gamma, and the errors.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cslf/display_transform.h"
#include "cslf/error.h"
#include "cslf/image.h"
#include "cslf/ocio_config.h"
#include "blender_configs.h"

namespace cslf {
namespace {

using test::kDebianConfig;
using test::officialConfig;

ColourSettings view(const std::string& name, const std::string& look = "None",
                    float exposure = 0.0f, float gamma = 1.0f) {
    return {"sRGB", name, look, exposure, gamma};
}

TEST(DisplayTransform, StandardWithoutConfigIsTheSrgbCurveClipped) {
    const DisplayTransform t = DisplayTransform::load(view("Standard"), {}, false);
    EXPECT_TRUE(t.config().empty());
    EXPECT_TRUE(t.notes().empty());
    // OCIO's moncurve has the sRGB formula with its own linear slope (12.923 for 12.92)
    for (float x : {0.0f, 0.001f, 0.0031308f, 0.05f, 0.18f, 0.5f, 1.0f, 1.2f, 30.0f}) {
        EXPECT_NEAR(t.apply(glm::vec3(x)).r, srgbEncode(x), 1e-5) << x;
    }
}

TEST(DisplayTransform, ExposureScalesBeforeAndGammaIsAPowerAfter) {
    const DisplayTransform plain = DisplayTransform::load(view("Standard"), {}, false);
    const DisplayTransform bright =
        DisplayTransform::load(view("Standard", "None", 1.5f), {}, false);
    const DisplayTransform gamma =
        DisplayTransform::load(view("Standard", "None", 0.0f, 2.0f), {}, false);
    for (float x : {0.01f, 0.1f, 0.3f}) {
        EXPECT_NEAR(bright.apply(glm::vec3(x)).g, plain.apply(glm::vec3(x * std::exp2(1.5f))).g,
                    1e-6);
        EXPECT_NEAR(gamma.apply(glm::vec3(x)).b, std::sqrt(srgbEncode(x)), 1e-5);
    }
}

TEST(DisplayTransform, AViewNoConfigHasFallsBackToStandardSayingSoOrIsAnError) {
    const DisplayTransform t = DisplayTransform::load(view("AgX"), {}, false);
    EXPECT_EQ(t.settings().view, "Standard");
    ASSERT_EQ(t.notes().size(), 1u);
    EXPECT_EQ(t.notes()[0],
              "no config shows view transform 'AgX', look 'None': showing Standard (sRGB)");
    try {
        DisplayTransform::load(view("AgX"), {}, true);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(),
                     "view transform 'AgX' on display 'sRGB': no OpenColorIO config can "
                     "show it (no Blender config.ocio found on this machine)");
    }
}

TEST(DisplayTransform, FilmicOfBlender34) {
    if (!std::filesystem::exists(kDebianConfig)) GTEST_SKIP() << "no " << kDebianConfig;
    const DisplayTransform t = DisplayTransform::load(view("Filmic"), {kDebianConfig}, true);
    EXPECT_EQ(t.config(), kDebianConfig);
    // Filmic puts middle grey at half the display range and keeps 1.2 (the white
    // checker squares) and 8 below white, where Standard clips them; white is reached near 16
    EXPECT_NEAR(t.apply(glm::vec3(0.18f)).r, 0.5, 0.005);
    const float white = t.apply(glm::vec3(1.2f)).r, highlight = t.apply(glm::vec3(8.0f)).r;
    EXPECT_NEAR(white, 0.83, 0.01);
    EXPECT_GT(highlight, white + 0.1);
    EXPECT_LT(highlight, 0.99);
    EXPECT_GT(t.apply(glm::vec3(16.0f)).r, 0.999);
    EXPECT_EQ(t.views(),
              (std::vector<std::string>{"Standard", "Filmic", "Filmic Log", "Raw", "False Color"}));
    // a look changes the picture
    const DisplayTransform contrast =
        DisplayTransform::load(view("Filmic", "Medium High Contrast"), {kDebianConfig}, true);
    EXPECT_GT(std::abs(contrast.apply(glm::vec3(0.05f)).r - t.apply(glm::vec3(0.05f)).r), 0.01);
}

TEST(DisplayTransform, AgXOfBlender45AndItsErrors) {
    const std::filesystem::path config = officialConfig("4.5");
    if (config.empty()) GTEST_SKIP() << "Blender 4.5's bpy module is not in .venv";
    const DisplayTransform t = DisplayTransform::load(view("AgX"), {kDebianConfig, config}, true);
    EXPECT_EQ(t.config(), config);  // 3.4's config has no AgX: skipped, and said why
    ASSERT_EQ(t.notes().size(), 1u);
    EXPECT_EQ(t.notes()[0], kDebianConfig.string() +
                                ": no view transform 'AgX' (it has Standard, "
                                "Filmic, Filmic Log, Raw, False Color)");
    // AgX keeps middle grey where sRGB has it and rolls highlights off up to white near 16
    EXPECT_NEAR(t.apply(glm::vec3(0.18f)).r, srgbEncode(0.18f), 0.005);
    EXPECT_NEAR(t.apply(glm::vec3(1.2f)).r, 0.794, 0.01);
    EXPECT_LT(t.apply(glm::vec3(8.0f)).r, 0.97);
    EXPECT_GT(t.apply(glm::vec3(16.0f)).r, 0.995);
    try {
        DisplayTransform::load(view("AgX", "Nope"), {config}, true);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "view transform 'AgX' on display 'sRGB': no OpenColorIO "
                  "config can show it\n  " +
                      config.string() + ": no look 'Nope'");
    }
}

TEST(DisplayTransform, AnImageKeepsItsAlpha) {
    const DisplayTransform t = DisplayTransform::load(view("Standard"), {}, false);
    Image linear(2, 1);
    linear.at(0, 0) = {0.18f, 2.0f, 0.0f, 0.25f};
    linear.at(1, 0) = {0.5f, 0.5f, 0.5f, -1.0f};  // an uncovered ray
    const Image shown = t.apply(linear);
    EXPECT_NEAR(shown.at(0, 0).r, srgbEncode(0.18f), 2e-6);
    EXPECT_NEAR(shown.at(0, 0).g, 1.0f, 2e-6);
    EXPECT_EQ(shown.at(0, 0).a, 0.25f);
    EXPECT_EQ(shown.at(1, 0).a, -1.0f);
}

// Blender 5.0's config is profile 2.4, which OpenColorIO 2.1 refuses; read down-converted
// (lib/src/ocio_newer_config.h), its views give what Blender 5.0.1 itself saves a render as
// (tests/capture/blender_display_check.py: 16-bit PNGs, so within 1e-4 with rounding), and
// the ACES 2.0 views, which need 2.4's built-ins, are refused naming the built-in.
TEST(DisplayTransform, Blender50ConfigDownConvertedShowsWhatBlender50Saves) {
    const std::filesystem::path config = officialConfig("5.0");
    if (config.empty()) GTEST_SKIP() << "Blender 5.0's bpy module is not installed";
    std::ifstream in(std::filesystem::path(CSLF_CORE_FIXTURES) / "blender_5.0_display.json");
    const nlohmann::json blender = nlohmann::json::parse(in);
    const DisplayTransform probe = DisplayTransform::load(view("AgX"), {config}, true);
    ASSERT_FALSE(probe.notes().empty());
    EXPECT_NE(probe.notes().front().find("ocio_profile_version: 2.4 read as 2.1"),
              std::string::npos)
        << probe.notes().front();
    for (const auto& c : blender["cases"]) {
        const DisplayTransform t = DisplayTransform::load(
            view(c["view"], c["look"], c["exposure"], c["gamma"]), {config}, true);
        double worst = 0.0;
        for (std::size_t k = 0; k < blender["colours"].size(); ++k) {
            const auto& lin = blender["colours"][k];
            const glm::vec3 ours = glm::clamp(
                t.apply(glm::vec3(float(lin[0]), float(lin[1]), float(lin[2]))), 0.0f, 1.0f);
            for (int ch = 0; ch < 3; ++ch) {
                worst = std::max(worst, std::abs(double(ours[ch]) - double(c["shown"][k][ch])));
            }
        }
        EXPECT_LT(worst, 1e-4) << c["view"] << " " << c["look"];
        std::printf("%s, %s: max |cslf - Blender 5.0| %.2g\n", std::string(c["view"]).c_str(),
                    std::string(c["look"]).c_str(), worst);
    }
    try {
        DisplayTransform::load(view("ACES 2.0"), {config}, true);
        ADD_FAILURE() << "ACES 2.0 needs OpenColorIO 2.4's built-in transforms";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("lacks the built-in transform 'ACES-OUTPUT"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace cslf
