// The test image comparison: its counts and tolerances, and the files a failure leaves.
#include "image_compare.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

namespace cslf::test {
namespace {

namespace fs = std::filesystem;

Image ramp() {
    Image img(8, 4);
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < img.width; ++x)
            img.at(x, y) = glm::vec4(x / 8.0f, y / 4.0f, 0.5f, 1.0f);
    }
    return img;
}

TEST(ImageCompare, CountsPixelsOverEachThresholdAndLeavesOutIgnoredOnes) {
    const Image expected = ramp();
    Image actual = expected;
    actual.at(1, 1).r += 0.01f;  // over failThreshold only
    actual.at(2, 2).a -= 0.5f;   // over both
    actual.at(3, 3).g = std::nanf("");
    actual.at(0, 0).b += 1.0f;  // ignored below
    ImageTolerance t;
    t.failThreshold = 0.005;
    t.hardFail = 0.1;
    const ImageComparison r =
        compareImages(expected, actual, t, [](int x, int y) { return x == 0 && y == 0; });
    EXPECT_EQ(r.compared, 8 * 4 - 2);
    EXPECT_EQ(r.failed, 2);
    EXPECT_EQ(r.hardFailed, 1);
    EXPECT_EQ(r.nonFinite, 1);
    EXPECT_NEAR(r.maxError, 0.5, 1e-6);
    EXPECT_FALSE(r.passes(t));
    t.allowNonFinite = true;
    t.failShare = 2.0 / 30.0;
    t.hardFailShare = 1.0 / 30.0;
    EXPECT_TRUE(r.passes(t));
    t.failShare = 1.0 / 30.0;  // one of the two may fail, not both
    EXPECT_FALSE(r.passes(t));
}

TEST(ImageCompare, MatchingImagesPassAndWriteNothing) {
    const fs::path dir =
        fs::temp_directory_path() / ("cslf_image_compare_pass_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    ::setenv("CSLF_TEST_ARTIFACTS", dir.c_str(), 1);
    Image actual = ramp();
    actual.at(4, 2).r += 0.001f;
    ImageTolerance t;
    t.failThreshold = 0.002;
    EXPECT_TRUE(imagesMatch("ramp", ramp(), actual, t));
    EXPECT_FALSE(fs::exists(dir));
    ::unsetenv("CSLF_TEST_ARTIFACTS");
    fs::remove_all(dir);
}

TEST(ImageCompare, AFailureWritesExpectedActualAndDifferenceAndNamesThem) {
    const fs::path dir =
        fs::temp_directory_path() / ("cslf_image_compare_fail_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    ::setenv("CSLF_TEST_ARTIFACTS", dir.c_str(), 1);
    Image actual = ramp();
    actual.at(5, 1) = glm::vec4(1.0f, 0.0f, 0.0f, 1.0f);
    ImageTolerance t;
    t.failThreshold = 0.01;
    ImageComparison r;
    const ::testing::AssertionResult match = imagesMatch("ramp 5,1", ramp(), actual, t, {}, &r);
    ASSERT_FALSE(match);
    EXPECT_EQ(r.failed, 1);
    const std::string base =
        (dir / "ImageCompare.AFailureWritesExpectedActualAndDifferenceAndNamesThem_ramp_5_1")
            .string();
    const std::string message = match.message();
    for (const std::string suffix : {"_expected.exr", "_actual.exr", "_diff.png"}) {
        EXPECT_TRUE(fs::exists(base + suffix)) << base + suffix;
        EXPECT_NE(message.find(base + suffix), std::string::npos) << message;
    }
    EXPECT_NE(message.find("1 over 1.000e-02 (0 allowed)"), std::string::npos) << message;
    const Image back = readImage(base + "_actual.exr");
    EXPECT_EQ(back.at(5, 1), actual.at(5, 1));
    const Image diff = readImage(base + "_diff.png");
    EXPECT_FLOAT_EQ(diff.at(5, 1).b, 1.0f);  // the largest difference (blue, 0.5) at full scale
    EXPECT_NEAR(diff.at(5, 1).r, 0.75f, 1.0f / 255.0f);  // red's 0.375 at the same scale
    EXPECT_FLOAT_EQ(diff.at(0, 0).r, 0.0f);
    ::unsetenv("CSLF_TEST_ARTIFACTS");
    fs::remove_all(dir);
}

}  // namespace
}  // namespace cslf::test
