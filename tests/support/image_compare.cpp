#include "image_compare.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace cslf::test {

namespace fs = std::filesystem;

bool ImageComparison::passes(const ImageTolerance& t) const {
    return (t.allowNonFinite || nonFinite == 0) && failed <= t.failShare * compared &&
           hardFailed <= t.hardFailShare * compared;
}

std::string ImageComparison::summary(const ImageTolerance& t) const {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "%d pixels compared, max difference %.3e; %d over %.3e (%d allowed), %d at or "
                  "over %.3e (%d allowed), %d non-finite%s",
                  compared, maxError, failed, t.failThreshold, int(t.failShare * compared),
                  hardFailed, t.hardFail, int(t.hardFailShare * compared), nonFinite,
                  t.allowNonFinite ? " (allowed)" : "");
    return buf;
}

ImageComparison compareImages(const Image& expected, const Image& actual, const ImageTolerance& t,
                              const PixelFilter& ignore) {
    if (expected.width != actual.width || expected.height != actual.height) {
        throw std::invalid_argument("compareImages: " + std::to_string(expected.width) + "x" +
                                    std::to_string(expected.height) + " against " +
                                    std::to_string(actual.width) + "x" +
                                    std::to_string(actual.height));
    }
    ImageComparison r;
    for (int y = 0; y < actual.height; ++y) {
        for (int x = 0; x < actual.width; ++x) {
            if (ignore && ignore(x, y)) continue;
            const glm::vec4 a = actual.at(x, y);
            if (!(std::isfinite(a.r) && std::isfinite(a.g) && std::isfinite(a.b) &&
                  std::isfinite(a.a))) {
                ++r.nonFinite;
                continue;
            }
            const glm::vec4 d = glm::abs(a - expected.at(x, y));
            const double err = std::max(std::max(d.r, d.g), std::max(d.b, d.a));
            r.maxError = std::max(r.maxError, err);
            r.failed += err > t.failThreshold;
            r.hardFailed += err >= t.hardFail;
            ++r.compared;
        }
    }
    return r;
}

fs::path testArtifactsDir() {
    const char* env = std::getenv("CSLF_TEST_ARTIFACTS");
    const fs::path dir = env && *env ? fs::path(env) : fs::path(CSLF_TEST_ARTIFACTS_DIR);
    fs::create_directories(dir);
    return dir;
}

namespace {

// The running test and `name`, as a file name.
std::string artifactName(const std::string& name) {
    std::string s = name;
    if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
        s = std::string(info->test_suite_name())
                .append(".")
                .append(info->name())
                .append("_")
                .append(name);
    }
    for (char& c : s) {
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_'))
            c = '_';
    }
    return s;
}

Image differenceImage(const Image& expected, const Image& actual, double maxError) {
    const float scale = maxError > 0.0 ? float(1.0 / maxError) : 1.0f;
    Image diff(actual.width, actual.height, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    for (std::size_t k = 0; k < diff.pixels.size(); ++k) {
        const glm::vec4 d = glm::abs(actual.pixels[k] - expected.pixels[k]) * scale;
        for (int c = 0; c < 3; ++c)
            diff.pixels[k][c] = std::isnan(d[c]) ? 1.0f : std::min(d[c], 1.0f);
    }
    return diff;
}

}  // namespace

::testing::AssertionResult imagesMatch(const std::string& name, const Image& expected,
                                       const Image& actual, const ImageTolerance& t,
                                       const PixelFilter& ignore, ImageComparison* result) {
    const ImageComparison r = compareImages(expected, actual, t, ignore);
    if (result) *result = r;
    if (r.passes(t)) return ::testing::AssertionSuccess();
    const fs::path base = testArtifactsDir() / artifactName(name);
    const fs::path e = base.string() + "_expected.exr", a = base.string() + "_actual.exr",
                   d = base.string() + "_diff.png";
    writeExr(e, expected);
    writeExr(a, actual);
    writeDisplayPng(d, differenceImage(expected, actual, r.maxError));
    return ::testing::AssertionFailure()
           << name << ": images differ: " << r.summary(t) << "\n  " << e.string() << "\n  "
           << a.string() << "\n  " << d.string();
}

}  // namespace cslf::test
