// The view transform baked into one 3D table (cslf/display_lut.h) against OpenColorIO's CPU
// processor, the exact reference, in 8-bit display code values: greys from black to far above
// white, saturated and mixed colours over 24 stops, for Standard (built in), Filmic with a
// look and a gamma (Blender 3.4's config) and AgX (4.5's); False Color, which no such table
// follows, is said to be so. A config that is not on this machine is skipped, saying so.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cslf/colour_origin.h"
#include "cslf/display_lut.h"
#include "cslf/display_transform.h"
#include "cslf/ocio_config.h"
#include "blender_configs.h"

namespace cslf {
namespace {

using test::kDebianConfig;
using test::officialConfig;

// The table's tolerance against the exact transform, in codes of an 8-bit display (255 per
// unit): the largest error anywhere (at kinks of the transform between lattice points: a
// channel clipped to 0 or 1 by the display's gamut), the 99.9th percentile and the mean.
constexpr double kMaxCodes = 10.0;
constexpr double kMeanCodes = 0.25;

// Scene-linear colours a render holds: greys, primaries and secondaries at every brightness,
// and random colours spread evenly in stops from 2^-12 to 16 times white.
std::vector<glm::vec3> testColours(float white) {
    std::vector<glm::vec3> out = {glm::vec3(0.0f)};
    const float top = std::log2(white) + 4.0f;
    for (float stops = -12.0f; stops <= top; stops += 0.125f) {
        const float v = std::exp2(stops);
        out.emplace_back(v);
        for (int c = 1; c < 7; ++c) {
            out.emplace_back(c & 1 ? v : 0.02f * v, c & 2 ? v : 0.02f * v, c & 4 ? v : 0.02f * v);
        }
    }
    std::mt19937 random(14);
    std::uniform_real_distribution<float> stops(-12.0f, top);
    for (int k = 0; k < 20000; ++k) {
        out.emplace_back(std::exp2(stops(random)), std::exp2(stops(random)),
                         std::exp2(stops(random)));
    }
    return out;
}

void expectWithinTolerance(const DisplayTransform& t) {
    const DisplayLut lut = bakeDisplayLut(t);
    EXPECT_TRUE(lut.faithful()) << lut.probeErrorCodes;
    const std::vector<glm::vec3> colours = testColours(t.sceneWhite());
    std::vector<double> errors;
    double worst = 0.0, sum = 0.0;
    glm::vec3 worstAt(0.0f);
    for (const glm::vec3& c : colours) {
        const glm::vec3 exact = glm::clamp(t.apply(c), 0.0f, 1.0f);
        const glm::vec3 baked = glm::clamp(lut.lookup(c * t.exposureScale()), 0.0f, 1.0f);
        const double e =
            255.0 *
            double(glm::max(glm::abs(exact - baked).x,
                            glm::max(glm::abs(exact - baked).y, glm::abs(exact - baked).z)));
        sum += e;
        errors.push_back(e);
        if (e > worst) {
            worst = e;
            worstAt = c;
        }
    }
    const double mean = sum / double(colours.size());
    std::sort(errors.begin(), errors.end());
    const double p999 = errors[errors.size() * 999 / 1000];
    std::printf(
        "%-12s look %-14s %zu colours: max %.2f codes (at %.3g %.3g %.3g), 99.9 %% "
        "%.2f, mean %.3f\n",
        t.settings().view.c_str(), t.settings().look.c_str(), colours.size(), worst, worstAt.r,
        worstAt.g, worstAt.b, p999, mean);
    EXPECT_LE(worst, kMaxCodes) << t.settings().view;
    EXPECT_LE(p999, DisplayLut::kFaithfulCodes) << t.settings().view;
    EXPECT_LE(mean, kMeanCodes) << t.settings().view;
}

TEST(DisplayLut, StandardBuiltInIsWithinTolerance) {
    expectWithinTolerance(DisplayTransform::load({"sRGB", "Standard", "None", 0, 1}, {}, false));
}

TEST(DisplayLut, ExposureIsNotBakedIn) {
    const DisplayTransform plain =
        DisplayTransform::load({"sRGB", "Standard", "None", 0, 1}, {}, false);
    const DisplayTransform bright =
        DisplayTransform::load({"sRGB", "Standard", "None", 2.5f, 1}, {}, false);
    const DisplayLut a = bakeDisplayLut(plain), b = bakeDisplayLut(bright);
    ASSERT_EQ(a.values.size(), b.values.size());
    for (std::size_t k = 0; k < a.values.size(); k += 997) {
        EXPECT_NEAR(a.values[k].g, b.values[k].g, 1e-6) << k;
    }
    EXPECT_EQ(a.lookup(glm::vec3(0.0f)), glm::vec3(0.0f));  // black stays black exactly
}

TEST(DisplayLut, FilmicOfBlender34WithALookAndGamma) {
    if (!std::filesystem::exists(kDebianConfig)) GTEST_SKIP() << "no " << kDebianConfig;
    expectWithinTolerance(DisplayTransform::load(
        {"sRGB", "Filmic", "Medium High Contrast", 0, 1.2f}, {kDebianConfig}, true));
}

TEST(DisplayLut, AgXAndFalseColorOfBlender45) {
    const std::filesystem::path config = officialConfig("4.5");
    if (config.empty()) GTEST_SKIP() << "Blender 4.5's bpy module is not in .venv";
    expectWithinTolerance(DisplayTransform::load({"sRGB", "AgX", "None", 0, 1}, {config}, true));
    expectWithinTolerance(
        DisplayTransform::load({"sRGB", "AgX", "AgX - Punchy", 1.5f, 1}, {config}, true));
}

// False Color's bands are steps in a function of luminance: no lattice in R, G, B follows
// them, and the table says so (the GPU then runs OpenColorIO's own code, DisplayPass).
TEST(DisplayLut, FalseColorIsNotFaithful) {
    const std::filesystem::path config = officialConfig("4.5");
    if (config.empty()) GTEST_SKIP() << "Blender 4.5's bpy module is not in .venv";
    const DisplayLut lut = bakeDisplayLut(
        DisplayTransform::load({"sRGB", "False Color", "None", 0, 1}, {config}, true));
    EXPECT_FALSE(lut.faithful());
    EXPECT_GT(lut.probeErrorCodes, 50.0f);
}

// The capture bakes a view with PyOpenColorIO (blender_capture/cslf_capture/baked_view.py) on
// lib's lattice, so that the player's lookup reads it as it reads its own tables: AgX of
// Blender 5.0's config, which 2.1 builds too, baked by PyOpenColorIO 2.4.2 on 9 points
// (tests/capture/baked_view_fixture.py), has lib's shaper exactly and lib's values within
// 1e-4 (measured 2e-5 on 65 points: two OpenColorIO versions' float rounding).
TEST(DisplayLut, BakedViewOfTheCaptureIsLibsLattice) {
    const std::filesystem::path config = officialConfig("5.0");
    if (config.empty()) GTEST_SKIP() << "Blender 5.0's bpy module is not installed";
    std::ifstream in(std::filesystem::path(CSLF_CORE_FIXTURES) / "baked_view_agx_5.0.json");
    const nlohmann::json python = nlohmann::json::parse(in);
    ASSERT_EQ(python["config_sha256"], sha256OfFile(config)) << "another Blender 5.0 config";
    const DisplayLut lut =
        bakeDisplayLut(DisplayTransform::load({"sRGB", "AgX", "None", 0, 1}, {config}, true),
                       python["edge"].get<int>());
    EXPECT_EQ(lut.lowStops, python["low_stops"].get<float>());
    EXPECT_EQ(lut.highStops, python["high_stops"].get<float>());
    ASSERT_EQ(lut.values.size(), python["values"].size());
    double worst = 0.0;
    for (std::size_t k = 0; k < lut.values.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
            worst = std::max(worst, std::abs(double(lut.values[k][c]) -
                                             python["values"][k][std::size_t(c)].get<double>()));
        }
    }
    EXPECT_LT(worst, 1e-4);
    std::printf("AgX of Blender 5.0: max |lib's bake - PyOpenColorIO's| %.2g\n", worst);
}

}  // namespace
}  // namespace cslf
