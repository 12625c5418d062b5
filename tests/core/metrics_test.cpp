// PSNR and SSIM against values known in closed form.
#include "cslf/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace cslf {
namespace {

// Linear value whose sRGB encoding is `e`.
float encodedAs(float e) { return srgbDecode(e); }

TEST(Metrics, SrgbEncodeMatchesTheStandard) {
    EXPECT_FLOAT_EQ(srgbEncode(0.0f), 0.0f);
    EXPECT_FLOAT_EQ(srgbEncode(1.0f), 1.0f);
    EXPECT_NEAR(srgbEncode(0.18f), 0.4613561f, 1e-6);
    EXPECT_FLOAT_EQ(srgbEncode(2.0f), 1.0f);  // clamped, no tone mapping
    EXPECT_NEAR(srgbDecode(srgbEncode(0.5f)), 0.5f, 1e-6);
}

TEST(Metrics, PsnrOfAConstantOffsetIsTwentyLogOfItsInverse) {
    Image a(16, 16, glm::vec4(glm::vec3(encodedAs(0.5f)), 1.0f));
    Image b(16, 16, glm::vec4(glm::vec3(encodedAs(0.6f)), 1.0f));
    EXPECT_NEAR(psnr(a, b), 20.0, 1e-4);  // offset 0.1 of the encoded range
    EXPECT_TRUE(std::isinf(psnr(a, a)));
}

TEST(Metrics, SsimOfFlatImagesIsTheLuminanceTerm) {
    // Flat images: zero variance, so SSIM = (2 mx my + C1) / (mx^2 + my^2 + C1).
    Image a(20, 20, glm::vec4(glm::vec3(encodedAs(0.4f)), 1.0f));
    Image b(20, 20, glm::vec4(glm::vec3(encodedAs(0.6f)), 1.0f));
    const double c1 = 1e-4, expected = (2 * 0.4 * 0.6 + c1) / (0.16 + 0.36 + c1);
    EXPECT_NEAR(ssim(a, b), expected, 1e-5);
    EXPECT_NEAR(ssim(a, a), 1.0, 1e-12);
}

TEST(Metrics, SsimOfAnInvertedPatternIsStronglyNegative) {
    // A checkerboard against its inverse about 0.5: correlation -1 in every window, so SSIM is
    // close to (-2 var + C2) / (2 var + C2) = -0.986 (var = 1/16), less the luminance term's
    // small loss where an 11x11 window holds one more light than dark square.
    Image a(24, 24), b(24, 24);
    for (int y = 0; y < 24; ++y) {
        for (int x = 0; x < 24; ++x) {
            const float e = ((x + y) % 2 == 0) ? 0.75f : 0.25f;
            a.at(x, y) = glm::vec4(glm::vec3(encodedAs(e)), 1.0f);
            b.at(x, y) = glm::vec4(glm::vec3(encodedAs(1.0f - e)), 1.0f);
        }
    }
    const double s = ssim(a, b);
    EXPECT_LT(s, -0.95);
    EXPECT_GT(s, -0.9862);
}

TEST(Metrics, DisplaySsimTakesTheValuesAsTheyAreClamped) {
    // Display-referred 0.4 and 0.6 (a view transform's output): the flat-image luminance term
    // of those values themselves, not of their sRGB encodings; above 1 counts as 1.
    Image a(20, 20, glm::vec4(glm::vec3(0.4f), 1.0f));
    Image b(20, 20, glm::vec4(glm::vec3(0.6f), 1.0f));
    const double c1 = 1e-4, expected = (2 * 0.4 * 0.6 + c1) / (0.16 + 0.36 + c1);
    EXPECT_NEAR(displaySsim(a, b), expected, 1e-5);
    Image white(20, 20, glm::vec4(1.0f)), brighter(20, 20, glm::vec4(glm::vec3(1.7f), 1.0f));
    EXPECT_NEAR(displaySsim(white, brighter), 1.0, 1e-12);
    // and the same structure term as ssim on the linear values those codes encode
    Image c(24, 24), d(24, 24), cl(24, 24), dl(24, 24);
    for (int y = 0; y < 24; ++y) {
        for (int x = 0; x < 24; ++x) {
            const float e = 0.2f + 0.02f * float((3 * x + 5 * y) % 17), f = 0.9f - 0.5f * e;
            c.at(x, y) = glm::vec4(glm::vec3(e), 1.0f);
            d.at(x, y) = glm::vec4(glm::vec3(f), 1.0f);
            cl.at(x, y) = glm::vec4(glm::vec3(encodedAs(e)), 1.0f);
            dl.at(x, y) = glm::vec4(glm::vec3(encodedAs(f)), 1.0f);
        }
    }
    EXPECT_NEAR(displaySsim(c, d), ssim(cl, dl), 1e-5);
    EXPECT_LT(displaySsim(c, d), 0.0);
}

// Where only some pixels count (the covered ones of a partial light field).
TEST(Metrics, MaskedPsnrCountsOnlyTheIncludedPixels) {
    Image a(4, 4, glm::vec4(glm::vec3(encodedAs(0.5f)), 1.0f)), b = a;
    std::vector<bool> include(16, true);
    for (int k = 0; k < 8; ++k) {
        b.pixels[std::size_t(k)] = glm::vec4(glm::vec3(encodedAs(0.6f)), 1.0f);  // off by 0.1
    }
    b.pixels[15] = glm::vec4(1.0f);  // off by 0.5, but excluded
    include[15] = false;
    // 8 of the 15 included pixels off by 0.1 in each channel: MSE = 0.01 * 8 / 15.
    EXPECT_NEAR(psnr(a, b, include), -10.0 * std::log10(0.01 * 8.0 / 15.0),
                1e-4);  // float sRGB round trip
    EXPECT_LT(psnr(a, b), psnr(a, b, include));
    EXPECT_TRUE(std::isinf(psnr(a, b, std::vector<bool>(16, false))));
    EXPECT_THROW(psnr(a, b, std::vector<bool>(15, true)), std::runtime_error);
}

// Issue 12: the error over the objects, at their edges, and the phantoms, on hand-made images.

// A w x h depth map: z for x < split, no hit (+inf) from split on.
std::vector<float> halfPlane(int w, int h, int split, float z) {
    std::vector<float> d(std::size_t(w) * h, std::numeric_limits<float>::infinity());
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < split; ++x) d[std::size_t(y) * w + x] = z;
    }
    return d;
}

std::size_t count(const std::vector<bool>& m) {
    return std::size_t(std::count(m.begin(), m.end(), true));
}

TEST(Metrics, ObjectMaskIsTruthAlphaAboveZero) {
    Image t(3, 1, glm::vec4(0.0f));
    t.pixels[1].a = 0.01f;
    t.pixels[2].a = 1.0f;
    EXPECT_EQ(objectMask(t), (std::vector<bool>{false, true, true}));
}

TEST(Metrics, EdgeBandOfAnObjectAgainstTheBackground) {
    // 10 x 6, object in columns 0..4: the discontinuity lies between columns 4 and 5, so columns
    // 4 and 5 are edge pixels, and with radius 2 the band is columns 2..7: 6 x 6 pixels.
    const std::vector<float> d = halfPlane(10, 6, 5, 2.0f);
    const std::vector<bool> band = edgeBand(d, 10, 6, 0.05, 2);
    EXPECT_EQ(count(band), 36u);
    for (int x = 0; x < 10; ++x) EXPECT_EQ(band[std::size_t(3 * 10 + x)], x >= 2 && x <= 7) << x;
    EXPECT_EQ(count(edgeBand(d, 10, 6, 0.05, 0)), 12u);  // columns 4 and 5 only
    // Nothing but background, or one flat surface: no edge.
    EXPECT_EQ(count(edgeBand(halfPlane(10, 6, 0, 1.0f), 10, 6)), 0u);
    EXPECT_EQ(count(edgeBand(halfPlane(10, 6, 10, 1.0f), 10, 6)), 0u);
    EXPECT_THROW(edgeBand(d, 10, 5), std::runtime_error);
}

TEST(Metrics, EdgeBandStepIsRelativeToDepth) {
    // A step of 4 % of the nearer depth is a slope, one of 6 % an edge, at any distance.
    for (float z : {0.5f, 2.0f, 40.0f}) {
        std::vector<float> d(16, z);
        for (int y = 0; y < 4; ++y) d[std::size_t(y) * 4 + 3] = 1.04f * z;
        EXPECT_EQ(count(edgeBand(d, 4, 4, 0.05, 0)), 0u) << z;
        for (int y = 0; y < 4; ++y) d[std::size_t(y) * 4 + 3] = 1.06f * z;
        EXPECT_EQ(count(edgeBand(d, 4, 4, 0.05, 0)), 8u) << z;   // columns 2 and 3
        EXPECT_EQ(count(edgeBand(d, 4, 4, 0.05, 1)), 12u) << z;  // and column 1
    }
}

TEST(Metrics, PhantomsAreBackgroundPixelsTheRenderDrawsOn) {
    // Truth: 8 background pixels (alpha 0, black) and 8 object pixels. On the background the
    // render has: coverage 0.1 but black (a phantom), a colour 0.04 off (not), 0.06 off in one
    // channel (a phantom), an uncovered pixel (alpha -1) showing black (not). 2 of 8.
    Image truth(4, 4, glm::vec4(0.0f)), render(4, 4, glm::vec4(0.0f));
    for (int k = 8; k < 16; ++k) {
        truth.pixels[std::size_t(k)] = glm::vec4(0.3f, 0.3f, 0.3f, 1.0f);
        render.pixels[std::size_t(k)] =
            glm::vec4(0.9f, 0.9f, 0.9f, 1.0f);  // wrong, but not a phantom
    }
    render.pixels[0].a = 0.1f;
    render.pixels[1] = glm::vec4(glm::vec3(encodedAs(0.04f)), 0.0f);
    render.pixels[2] = glm::vec4(0.0f, encodedAs(0.06f), 0.0f, 0.0f);
    render.pixels[3] = glm::vec4(0.0f, 0.0f, 0.0f, -1.0f);
    render.pixels[4].a = 0.05f;  // at the threshold: not over it
    EXPECT_DOUBLE_EQ(phantomShare(render, truth), 2.0 / 8.0);
    EXPECT_DOUBLE_EQ(phantomShare(truth, truth), 0.0);
    EXPECT_TRUE(std::isnan(phantomShare(render, Image(4, 4, glm::vec4(1.0f)))));  // no background
}

TEST(Metrics, HolesAreFullyCoveredPixelsTheRenderLeavesOpen) {
    // Truth: 6 pixels fully covered (one at 0.99), one antialiased rim pixel (0.6, not counted),
    // one background. The render leaves open: coverage 0.4 (a hole), 0.5 (not), uncovered
    // (-1: a hole), and 0.3 on the rim pixel (not counted). 2 of 6.
    Image truth(8, 1, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f)), render(8, 1, glm::vec4(1.0f));
    truth.pixels[5].a = 0.99f;
    truth.pixels[6].a = 0.6f;
    truth.pixels[7] = glm::vec4(0.0f);
    render.pixels[0].a = 0.4f;
    render.pixels[1].a = 0.5f;
    render.pixels[2].a = -1.0f;
    render.pixels[6].a = 0.3f;
    EXPECT_DOUBLE_EQ(holeShare(render, truth), 2.0 / 6.0);
    EXPECT_DOUBLE_EQ(holeShare(truth, truth), 0.0);
    EXPECT_TRUE(std::isnan(holeShare(render, Image(8, 1, glm::vec4(0.0f)))));  // nothing covered
}

TEST(Metrics, MeasureErrorsSplitsTheFrame) {
    // 20 x 12; the object covers columns 0..9. The render is off by 0.1 (encoded) on the object's
    // pixels of columns 0..7 only: object MSE 0.01 * 8/10, whole 0.01 * 8/20; the edge band
    // (radius 2 around columns 9 and 10: columns 7..12, 6 of them) holds one wrong column of six.
    const int w = 20, h = 12;
    Image truth(w, h, glm::vec4(0.0f)), render(w, h, glm::vec4(0.0f));
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < 10; ++x) {
            truth.at(x, y) = glm::vec4(glm::vec3(encodedAs(0.5f)), 1.0f);
            render.at(x, y) = glm::vec4(glm::vec3(encodedAs(x < 8 ? 0.6f : 0.5f)), 1.0f);
        }
    }
    const ImageErrors e = measureErrors(render, truth, halfPlane(w, h, 10, 3.0f));
    EXPECT_EQ(e.objectPixels, 120u);
    EXPECT_EQ(e.backgroundPixels, 120u);
    EXPECT_EQ(e.edgePixels, 72u);
    EXPECT_NEAR(e.objectPsnr, -10.0 * std::log10(0.01 * 8.0 / 10.0), 1e-3);
    EXPECT_NEAR(e.psnr, -10.0 * std::log10(0.01 * 8.0 / 20.0), 1e-3);
    EXPECT_NEAR(e.edgePsnr, -10.0 * std::log10(0.01 * 1.0 / 6.0), 1e-3);
    EXPECT_DOUBLE_EQ(e.phantomShare, 0.0);
    EXPECT_DOUBLE_EQ(e.holeShare, 0.0);
    EXPECT_NEAR(e.ssim, ssim(render, truth), 1e-12);
    // A render that is right on the objects and draws a faint ghost over the whole background.
    Image ghost = truth;
    for (int y = 0; y < h; ++y) {
        for (int x = 10; x < w; ++x) ghost.at(x, y) = glm::vec4(glm::vec3(encodedAs(0.2f)), 0.2f);
    }
    const ImageErrors g = measureErrors(ghost, truth, halfPlane(w, h, 10, 3.0f));
    EXPECT_TRUE(std::isinf(g.objectPsnr));
    EXPECT_DOUBLE_EQ(g.phantomShare, 1.0);
    EXPECT_NEAR(g.edgePsnr, -10.0 * std::log10(0.04 * 3.0 / 6.0), 1e-3);  // columns 10..12 of 7..12
}

TEST(Metrics, ErrorPictureIsTruthRenderAndAmplifiedDifference) {
    Image truth(12, 11, glm::vec4(glm::vec3(encodedAs(0.5f)), 1.0f));
    Image render(12, 11, glm::vec4(glm::vec3(encodedAs(0.6f)), 1.0f));
    render.at(3, 4) = glm::vec4(1.0f);  // off by 0.5: 4 x 0.5 clamps to 1
    const Image p = errorPicture(render, truth);
    ASSERT_EQ(p.width, 36);
    ASSERT_EQ(p.height, 11);
    EXPECT_NEAR(srgbEncode(p.at(0, 0).r), 0.5f, 1e-5);
    EXPECT_NEAR(srgbEncode(p.at(12, 0).g), 0.6f, 1e-5);
    EXPECT_NEAR(srgbEncode(p.at(24, 0).b), 0.4f, 1e-4);  // 4 x 0.1
    EXPECT_NEAR(srgbEncode(p.at(24 + 3, 4).r), 1.0f, 1e-6);
    EXPECT_NEAR(srgbEncode(errorPicture(render, truth, 1.0f).at(24, 0).r), 0.1f, 1e-4);
}

TEST(Metrics, MismatchedSizesAreAnError) {
    EXPECT_THROW(psnr(Image(4, 4), Image(4, 5)), std::runtime_error);
}

}  // namespace
}  // namespace cslf
