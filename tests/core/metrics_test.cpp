// PSNR and SSIM against values known in closed form.
#include "cslf/metrics.h"

#include <cmath>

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
    EXPECT_NEAR(psnr(a, b, include), -10.0 * std::log10(0.01 * 8.0 / 15.0), 1e-4);  // float sRGB round trip
    EXPECT_LT(psnr(a, b), psnr(a, b, include));
    EXPECT_TRUE(std::isinf(psnr(a, b, std::vector<bool>(16, false))));
    EXPECT_THROW(psnr(a, b, std::vector<bool>(15, true)), std::runtime_error);
}

TEST(Metrics, MismatchedSizesAreAnError) {
    EXPECT_THROW(psnr(Image(4, 4), Image(4, 5)), std::runtime_error);
}

}  // namespace
}  // namespace cslf
