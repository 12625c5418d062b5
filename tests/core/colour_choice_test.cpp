// Which config cslf-render and the player show a file's view transform with (colour_choice.h):
// the one whose SHA-256 the file records (format version 7) first among those found, and a
// warning, not a failure, when the one shown is another; and the table the capture baked
// (format version 8) for a recorded view this OpenColorIO cannot build.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "cslf/baked_view.h"
#include "cslf/colour_choice.h"
#include "cslf/colour_origin.h"
#include "cslf/ocio_config.h"
#include "blender_configs.h"

namespace cslf {
namespace {

using test::officialConfig;

LightFieldFile agxFile(const std::string& sha) {
    LightFieldFile f;
    f.colour = ColourSettings{"sRGB", "AgX", "None", 0.0f, 1.0f};
    f.colourOrigin = ColourOrigin{sha, "", "RRT version ut33", "4.5.17 LTS (build x)"};
    return f;
}

TEST(ColourChoice, TheRecordedConfigGoesFirstAndAnotherIsWarnedAbout) {
    const std::filesystem::path c45 = officialConfig("4.5"), c50 = officialConfig("5.0");
    if (c45.empty() || c50.empty()) GTEST_SKIP() << "Blender 4.5's and 5.0's bpy modules needed";
    std::FILE* summary = std::tmpfile();
    // 5.0's config comes first among those found (newest); the file names 4.5's
    const LightFieldFile recorded = agxFile(sha256OfFile(c45));
    testing::internal::CaptureStderr();
    const auto t = chooseDisplayTransform({}, &recorded, "test", summary);
    std::string err = testing::internal::GetCapturedStderr();
    ASSERT_TRUE(t.has_value());
    EXPECT_EQ(t->config(), c45);
    EXPECT_EQ(err.find("warning"), std::string::npos) << err;

    // a config this machine does not have: shown with another, and said so
    const LightFieldFile unknown = agxFile(std::string(64, 'a'));
    testing::internal::CaptureStderr();
    const auto other = chooseDisplayTransform({}, &unknown, "test", summary);
    err = testing::internal::GetCapturedStderr();
    ASSERT_TRUE(other.has_value());
    EXPECT_EQ(other->settings().view, "AgX");
    EXPECT_NE(err.find("test: warning: the light field was captured with the OpenColorIO config "
                       "of Blender 4.5.17 LTS (build x) (sha256 aaaaaaaaaaaa); " +
                       other->config().string() + " is not that config: its 'AgX' may differ"),
              std::string::npos)
        << err;
    std::fclose(summary);
}

// Blender 5.0's ACES 2.0 needs OpenColorIO 2.4: the file's baked table stands for it (apply()
// is its lookup, at the exposure asked for), the other views come from the config, and a view
// this OpenColorIO can build is not taken from a table even where the file has one.
TEST(ColourChoice, ABakedViewStandsForOneThisOpenColorIOCannotBuild) {
    const std::filesystem::path c50 = officialConfig("5.0");
    if (c50.empty()) GTEST_SKIP() << "Blender 5.0's bpy module is not installed";
    LightFieldFile f;
    f.colour = ColourSettings{"sRGB", "ACES 2.0", "None", 1.0f, 1.0f};
    f.colourOrigin = ColourOrigin{sha256OfFile(c50), "", "", "5.0.1 (build x)"};
    BakedView baked;
    baked.settings = {"sRGB", "ACES 2.0", "None", 0.0f, 1.0f};
    baked.bakedWith = "PyOpenColorIO 2.4.2";
    baked.table.edge = 2;
    baked.table.lowStops = -12.5f;
    baked.table.highStops = 10.0f;
    for (int k = 0; k < 8; ++k) baked.table.values.emplace_back(k & 1, (k >> 1) & 1, k >> 2);
    f.bakedView = baked;
    std::FILE* summary = std::tmpfile();
    ColourFlags flags;
    flags.ocioConfig = c50;
    testing::internal::CaptureStderr();
    const auto t = chooseDisplayTransform(flags, &f, "test", summary);
    const std::string err = testing::internal::GetCapturedStderr();
    ASSERT_TRUE(t.has_value());
    ASSERT_NE(t->baked(), nullptr) << err;
    EXPECT_EQ(t->settings().exposure, 1.0f);
    EXPECT_NE(err.find("lacks the built-in transform 'ACES-OUTPUT"), std::string::npos) << err;
    EXPECT_NE(err.find("test: note: showing 'ACES 2.0' through the 2^3 table PyOpenColorIO "
                       "2.4.2 baked at capture"),
              std::string::npos)
        << err;
    EXPECT_EQ(err.find("warning"), std::string::npos) << err;
    const glm::vec3 c(0.01f, 0.2f, 3.0f);
    EXPECT_EQ(t->apply(c), baked.table.lookup(2.0f * c));
    const std::vector<std::string> views = t->views();
    // the config's views of sRGB, the baked one in its place; without the table, 2.1 offers
    // all but ACES 2.0
    const std::vector<std::string> all = {
        "Standard",   "ACES 1.3",    "ACES 2.0", "Khronos PBR Neutral", "AgX", "Filmic",
        "Filmic Log", "False Color", "Raw"};
    EXPECT_EQ(views, all);
    std::vector<std::string> built = all;
    std::erase(built, "ACES 2.0");
    EXPECT_EQ(DisplayTransform::load({"sRGB", "AgX", "None", 0, 1}, {c50}, true).views(), built);
    ColourSettings s = t->settings();
    s.exposure = -2.0f;
    EXPECT_EQ(t->with(s).apply(c), baked.table.lookup(0.25f * c));
    s.view = "AgX";  // from the config, exactly
    EXPECT_EQ(t->with(s).baked(), nullptr);
    EXPECT_EQ(t->with(s).config(), c50);

    f.colour->view = f.bakedView->settings.view = "AgX";  // a view 2.1 builds: no table
    testing::internal::CaptureStderr();
    const auto agx = chooseDisplayTransform(flags, &f, "test", summary);
    testing::internal::GetCapturedStderr();
    EXPECT_EQ(agx->baked(), nullptr);
    std::fclose(summary);
}

}  // namespace
}  // namespace cslf
