// Which config cslf-render and the player show a file's view transform with (colour_choice.h):
// the one whose SHA-256 the file records (format version 7) first among those found, and a
// warning, not a failure, when the one shown is another.
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace cslf
