// Comparing two float RGBA images in tests, with stated tolerances as OpenImageIO's idiff
// states them (-failthresh, -failpercent, -hardfail). A failed comparison writes
// NAME_expected.exr, NAME_actual.exr and NAME_diff.png (|difference|, the largest white) into
// testArtifactsDir() and names them in its message.
#pragma once

#include <filesystem>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "cslf/image.h"

namespace cslf::test {

struct ImageTolerance {
    double failThreshold = 0.0;  // a pixel fails when a channel differs by more (-failthresh)
    double failShare = 0.0;      // of compared pixels that may fail (-failpercent / 100)
    // A pixel differing by this or more fails hard (-hardfail); hardFailShare of the compared
    // pixels may (idiff: none).
    double hardFail = std::numeric_limits<double>::infinity();
    double hardFailShare = 0.0;
    bool allowNonFinite = false;  // whether NaN or Inf in the actual image may pass
};

struct ImageComparison {
    int compared = 0;
    int failed = 0;      // over failThreshold
    int hardFailed = 0;  // at or over hardFail
    int nonFinite = 0;   // actual pixels with NaN or Inf: never compared
    double maxError = 0.0;
    bool passes(const ImageTolerance& t) const;
    std::string summary(const ImageTolerance& t) const;
};

// Pixels where `ignore` says so are left out (neither compared nor checked for finiteness).
using PixelFilter = std::function<bool(int x, int y)>;

// Differences per pixel: the largest over the four channels. Throws when the sizes differ.
ImageComparison compareImages(const Image& expected, const Image& actual, const ImageTolerance& t,
                              const PixelFilter& ignore = {});

// $CSLF_TEST_ARTIFACTS, or the build's test_artifacts/; created when missing.
std::filesystem::path testArtifactsDir();

// For EXPECT_TRUE / ASSERT_TRUE: compares, and on failure writes the artifacts, named after
// the running test and `name`, and says where they are. `result` (optional) gets the counts.
::testing::AssertionResult imagesMatch(const std::string& name, const Image& expected,
                                       const Image& actual, const ImageTolerance& t,
                                       const PixelFilter& ignore = {},
                                       ImageComparison* result = nullptr);

}  // namespace cslf::test
