// Antialiasing: the passes' pixel offsets follow Cycles' Blackman-Harris filter, a pass's
// camera looks where the offset says, and the mean of K passes is the filtered image.
#include "cslf/pixel_filter.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/error.h"
#include "cslf/metrics.h"

namespace cslf {
namespace {

Camera camera(int width, int height) {
    Camera c;
    c.eye = {1.7, -2.9, 1.1};
    c.target = {0.1, 0.0, 0.05};
    c.fovDeg = 38.0;
    c.width = width;
    c.height = height;
    return c;
}

TEST(PixelFilter, TheWindowIsCyclesBlackmanHarrisAndItsDistributionIntegratesIt) {
    // Cycles' window for its default width 1.5: support [-1.5, 1.5], peak 1 at the centre
    EXPECT_NEAR(blackmanHarris(0.0), 1.0, 1e-12);
    EXPECT_NEAR(blackmanHarris(1.5 - 1e-9), 6e-5, 1e-5);
    EXPECT_EQ(blackmanHarris(1.5), 0.0);
    EXPECT_EQ(blackmanHarris(-2.0), 0.0);
    EXPECT_EQ(blackmanHarrisCdf(-1.5), 0.0);
    EXPECT_NEAR(blackmanHarrisCdf(0.0), 0.5, 1e-12);
    EXPECT_EQ(blackmanHarrisCdf(1.5), 1.0);
    double area = 0.0, total = 0.0;  // the midpoint rule over 30000 steps
    const double step = 3.0 / 30000;
    for (int k = 0; k < 30000; ++k) total += blackmanHarris(-1.5 + (k + 0.5) * step) * step;
    for (int k = 0; k < 30000; ++k) {
        const double x = -1.5 + (k + 0.5) * step;
        area += blackmanHarris(x) * step;
        if (k % 5000 == 4999) {
            EXPECT_NEAR(blackmanHarrisCdf(x + 0.5 * step), area / total, 1e-7);
        }
    }
}

TEST(PixelFilter, PassZeroIsThePixelCentreAndTheOffsetsFollowTheWindow) {
    EXPECT_EQ(pixelFilterOffset(0), glm::dvec2(0.0));
    const Camera c = camera(64, 48);
    EXPECT_EQ(passCamera(c, {0.0, 1.0}, true, 0), c);
    EXPECT_THROW(pixelFilterOffset(-1), Error);
    // Low discrepancy: the first 256 offsets' share left of x is the window's within 0.015 in
    // either axis (256 pseudo-random points would miss by about 0.03).
    constexpr int kCount = 256;
    for (double x : {-1.0, -0.5, -0.25, -0.1, 0.1, 0.25, 0.5, 1.0}) {
        int left[2] = {0, 0};
        for (int k = 0; k < kCount; ++k) {
            const glm::dvec2 o = pixelFilterOffset(k);
            EXPECT_LT(std::abs(o.x), 1.5);
            EXPECT_LT(std::abs(o.y), 1.5);
            left[0] += o.x < x;
            left[1] += o.y < x;
        }
        EXPECT_NEAR(double(left[0]) / kCount, blackmanHarrisCdf(x), 0.015) << x;
        EXPECT_NEAR(double(left[1]) / kCount, blackmanHarrisCdf(x), 0.015) << x;
    }
}

TEST(PixelFilter, AnOffsetCameraLooksWherePixelPlusOffsetLooks) {
    const Camera c = camera(64, 48);
    for (const glm::dvec2 offset : {glm::dvec2(0.3, -0.7), glm::dvec2(-1.2, 0.4)}) {
        const Camera moved = pixelOffsetCamera(c, offset);
        EXPECT_EQ(moved.eye, c.eye);
        for (const glm::dvec2 p : {glm::dvec2(0, 0), glm::dvec2(31, 20), glm::dvec2(63, 47)}) {
            const glm::dvec3 a = glm::normalize(moved.rayDirection(p.x, p.y));
            const glm::dvec3 b = glm::normalize(c.rayDirection(p.x + offset.x, p.y + offset.y));
            EXPECT_LT(glm::length(a - b), 1e-12);
        }
    }
    // with a lens: lens point k's camera, offset by pixel offset k
    const ThinLens lens{0.05, 3.0};
    const Camera lensPoint = lensSampleCamera(c, lens, 5);
    EXPECT_EQ(passCamera(c, lens, true, 5), pixelOffsetCamera(lensPoint, pixelFilterOffset(5)));
    EXPECT_EQ(passCamera(c, lens, false, 5), lensPoint);
}

// The analytic scene's outlines, ray traced: the mean of 64 passes against the filter itself
// (the window's weights over an 8 x 8 supersampled image, pixels 2 px inside the border).
TEST(PixelFilter, TheMeanOfThePassesIsTheFilteredImage) {
    const auto scene = makeAnalyticScene("glossy");
    const glm::vec3 world(0.1f, 0.2f, 0.3f);
    const int size = 40, s = 8;
    const Camera c = camera(size, size);
    Camera fine = c;
    fine.width = fine.height = size * s;
    const Image sharp = renderAnalytic(*scene, fine, world);
    Image filtered(size, size);
    for (int y = 2; y < size - 2; ++y) {
        for (int x = 2; x < size - 2; ++x) {
            glm::dvec4 sum(0.0);
            double weights = 0.0;
            for (int fy = (y - 2) * s; fy < (y + 3) * s; ++fy) {
                for (int fx = (x - 2) * s; fx < (x + 3) * s; ++fx) {
                    const double w = blackmanHarris((fx + 0.5) / s - (x + 0.5)) *
                                     blackmanHarris((fy + 0.5) / s - (y + 0.5));
                    sum += w * glm::dvec4(sharp.pixels[std::size_t(fy) * fine.width + fx]);
                    weights += w;
                }
            }
            filtered.pixels[std::size_t(y) * size + x] = glm::vec4(sum / weights);
        }
    }
    const auto meanOf = [&](double scale) {  // the passes, their offsets scaled
        Image mean(size, size);
        constexpr int kPasses = 64;
        for (int k = 0; k < kPasses; ++k) {
            const Image pass =
                renderAnalytic(*scene, pixelOffsetCamera(c, scale * pixelFilterOffset(k)), world);
            for (std::size_t p = 0; p < mean.pixels.size(); ++p)
                mean.pixels[p] += pass.pixels[p] / float(kPasses);
        }
        return mean;
    };
    std::vector<bool> inside(std::size_t(size) * size, false);
    for (int y = 2; y < size - 2; ++y)
        for (int x = 2; x < size - 2; ++x) inside[std::size_t(y) * size + x] = true;
    const double passes = psnr(meanOf(1.0), filtered, inside);
    const double narrow = psnr(meanOf(0.5), filtered, inside);  // Cycles' width not doubled
    const double centres = psnr(renderAnalytic(*scene, c, world), filtered, inside);
    std::printf("against the filtered image: 64 passes %.2f dB, half as wide %.2f, one ray %.2f\n",
                passes, narrow, centres);
    EXPECT_GT(passes, 45.0);  // measured 49.9
    EXPECT_GT(passes, narrow + 8.0);
    EXPECT_GT(passes, centres + 12.0);
}

}  // namespace
}  // namespace cslf
