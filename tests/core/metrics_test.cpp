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

TEST(Metrics, MismatchedSizesAreAnError) {
    EXPECT_THROW(psnr(Image(4, 4), Image(4, 5)), std::runtime_error);
}

}  // namespace
}  // namespace cslf
