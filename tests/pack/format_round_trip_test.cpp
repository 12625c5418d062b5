// .cslf round trips per codec and depth encoding, what the encoder clamps and refuses, and
// the atomic writer.
#include "cslf/light_field_file.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "cslf/error.h"
#include "format_test_util.h"

namespace cslf::format_test {
namespace {

struct RoundTrip {
    LightField decoded;
    std::uintmax_t bytes;
};

RoundTrip roundTrip(const LightField& lf, Codec codec, const std::filesystem::path& dir) {
    const LightFieldFile enc = encodeLightField(lf, codec, 2);
    const auto file = dir / (std::string(codecName(codec)) + ".cslf");
    writeLightFieldFile(file, enc);
    const LightFieldFile back = readLightFieldFile(file);
    EXPECT_EQ(back.codec, codec);
    EXPECT_EQ(back.res.angular, lf.angular());
    EXPECT_EQ(back.res.spatial, lf.spatial());
    EXPECT_EQ(back.box.center, lf.box().center);
    EXPECT_EQ(back.box.halfExtents, lf.box().halfExtents);
    EXPECT_EQ(back.payload, enc.payload);
    EXPECT_EQ(serializeLightFieldFile(enc), readBytes(file));
    return {decodeLightField(back, 2), std::filesystem::file_size(file)};
}

TEST(RoundTrip, Rgba16fKeepsValuesToHalfPrecision) {
    const LightField& lf = analyticLightField({4, 16});
    const RoundTrip rt = roundTrip(lf, Codec::Rgba16f, scratchDir());
    double maxRel = 0.0;
    for (int g = 0; g < viewCount(lf.resolution()); ++g) {
        const ViewId id = viewOfGlobalIndex(g, test::uniformGrid(4));
        const auto a = lf.view(id), b = rt.decoded.view(id);
        for (std::size_t p = 0; p < a.size(); ++p) {
            for (int c = 0; c < 4; ++c) {
                const double err = std::abs(double(a[p][c]) - double(b[p][c]));
                EXPECT_LE(err, 1e-3 * std::abs(a[p][c]) + 1e-7) << g << " " << p;
                if (a[p][c] > 1e-3f) maxRel = std::max(maxRel, err / std::abs(a[p][c]));
            }
        }
    }
    std::printf("rgba16f max relative error %.3g\n", maxRel);
}

TEST(RoundTrip, Rgba8WithinSrgbQuantisation) {
    const LightField& lf = analyticLightField({4, 16});
    const RoundTrip rt = roundTrip(lf, Codec::Rgba8, scratchDir());
    for (int g = 0; g < viewCount(lf.resolution()); ++g) {
        const ViewId id = viewOfGlobalIndex(g, test::uniformGrid(4));
        const auto a = lf.view(id), b = rt.decoded.view(id);
        for (std::size_t p = 0; p < a.size(); ++p) {
            for (int c = 0; c < 3; ++c) {
                // half a code in the encoded domain, plus float slack at code boundaries
                EXPECT_LE(std::abs(srgbEncode(a[p][c]) - srgbEncode(b[p][c])), 0.5f / 255 + 1e-5f)
                    << g << " " << p;
            }
            EXPECT_LE(std::abs(std::clamp(a[p].a, 0.0f, 1.0f) - b[p].a), 0.5f / 255 + 1e-6f);
        }
    }
    const double db = psnr(asImage(lf), asImage(rt.decoded));
    std::printf("rgba8 PSNR %.2f dB\n", db);
    EXPECT_GT(db, 50.0);
}

TEST(RoundTrip, Bc1AbovePsnrThresholdAndKeepsOneBitAlpha) {
    const LightField& lf = analyticLightField({4, 32});
    const RoundTrip rt = roundTrip(lf, Codec::Bc1, scratchDir());
    // S stored views in T x T tiles of 32 texels, 8 bytes per 4x4 block, after the 4096-byte
    // header; then the view table (480 x 4 bytes) at the next multiple of 4096; then, at the
    // next, the stored views' depth from the analytic scene: 32 x 32 halves each.
    const LightFieldFile enc = encodeLightField(lf, Codec::Bc1, 2);
    const std::uint64_t t =
        std::uint64_t(chooseAtlasLayout(lf.resolution(), enc.storedViews()).tilesPerSide);
    const std::uint64_t payloadEnd = 4096u + (t * 32 / 4) * (t * 32 / 4) * 8;
    const std::uint64_t tableEnd = (payloadEnd + 4095) / 4096 * 4096 + 480 * 4;
    EXPECT_EQ(rt.bytes,
              (tableEnd + 4095) / 4096 * 4096 + std::uint64_t(enc.storedViews()) * 32 * 32 * 2);
    for (int g = 0; g < viewCount(lf.resolution()); ++g) {
        const ViewId id = viewOfGlobalIndex(g, test::uniformGrid(4));
        const auto a = lf.view(id), b = rt.decoded.view(id);
        for (std::size_t p = 0; p < a.size(); ++p) {
            const float expected = a[p].a >= 127.5f / 255.0f ? 1.0f : 0.0f;
            ASSERT_EQ(b[p].a, expected) << g << " " << p << " " << a[p].a;
            if (expected == 0.0f) {
                ASSERT_EQ(b[p], glm::vec4(0.0f));
            }
        }
    }
    // 38 dB sits a few dB under what cslf_pack_bench measures here: it tolerates encoder
    // differences but not a real defect (a wrong block order, swapped endpoints or a
    // linear/sRGB mix-up each cost far more).
    const double db = psnr(asImage(lf), asImage(rt.decoded));
    std::printf("bc1 PSNR %.2f dB, %ju bytes\n", db, rt.bytes);
    EXPECT_GT(db, 38.0);
}

TEST(RoundTrip, Bc1StbEncoderAlsoAboveThreshold) {
    const LightField& lf = analyticLightField({4, 32});
    EncodeOptions o;
    o.codec = Codec::Bc1;
    o.bc1 = Bc1Encoder::Stb;
    o.threads = 2;
    const LightFieldFile f = encodeViews(
        lf.box(), lf.resolution(), o, [&](int g, std::span<glm::vec4> rgba, std::span<float>) {
            const auto v = lf.view(viewOfGlobalIndex(g, test::uniformGrid(4)));
            std::copy(v.begin(), v.end(), rgba.begin());
        });
    const LightField d = decodeLightField(parseLightFieldFile(serializeLightFieldFile(f), "mem"));
    for (int g = 0; g < f.views(); ++g) {
        const ViewId id = viewOfGlobalIndex(g, test::uniformGrid(4));
        const auto a = lf.view(id), b = d.view(id);
        for (std::size_t p = 0; p < a.size(); ++p) {
            ASSERT_EQ(b[p].a, a[p].a >= 127.5f / 255.0f ? 1.0f : 0.0f) << g << " " << p;
        }
    }
    const double db = psnr(asImage(lf), asImage(d));
    std::printf("bc1 (stb) PSNR %.2f dB\n", db);
    EXPECT_GT(db, 38.0);
}

TEST(RoundTrip, DepthSectionAtEachResolution) {
    const LightField& lf = analyticLightField({2, 8});
    const std::vector<float> depth = test::syntheticDepth(lf);
    for (int div : {1, 2, 4}) {
        EncodeOptions o;
        o.codec = Codec::Rgba8;
        o.depthDivisor = div;
        const LightFieldFile f =
            encodeViews(lf.box(), lf.resolution(), o,
                        [&](int g, std::span<glm::vec4> rgba, std::span<float> d) {
                            const auto v = lf.view(viewOfGlobalIndex(g, test::uniformGrid(2)));
                            std::copy(v.begin(), v.end(), rgba.begin());
                            std::copy_n(depth.begin() + std::ptrdiff_t(g) * 64, 64, d.begin());
                        });
        const LightFieldFile back = parseLightFieldFile(serializeLightFieldFile(f), "mem");
        ASSERT_EQ(back.depthResolution, 8 / div);
        const std::vector<float> d = decodeDepth(back);
        const int dr = 8 / div;
        for (int g = 0; g < back.views(); ++g) {
            for (int y = 0; y < dr; ++y) {
                for (int x = 0; x < dr; ++x) {
                    float m = std::numeric_limits<float>::infinity();
                    for (int yy = 0; yy < div; ++yy)
                        for (int xx = 0; xx < div; ++xx)
                            m = std::min(m, depth[std::size_t(g) * 64 +
                                                  std::size_t((y * div + yy) * 8 + x * div + xx)]);
                    const float got = d[std::size_t(g * dr * dr + y * dr + x)];
                    if (std::isinf(m)) {
                        EXPECT_TRUE(std::isinf(got));
                    } else {
                        EXPECT_NEAR(got, m, m * 1e-3f);
                    }
                }
            }
        }
    }
}

// BC4 depth (version 4): the nearest distance of each texel's pixels as a fraction of the
// texel's ray, 8 bits over the file's range plus BC4's palette steps; nothing hit stays
// exactly nothing hit, and everything hit stays hit.
TEST(RoundTrip, Bc4DepthSectionAtFullAndHalfResolution) {
    const LightField& lf = analyticLightField({2, 8});
    const std::vector<float> depth = test::syntheticDepth(lf);
    for (int div : {1, 2}) {
        EncodeOptions o;
        o.codec = Codec::Bc1;
        o.depthDivisor = div;
        o.depthCodec = DepthCodec::Bc4;
        const LightFieldFile f =
            encodeViews(lf.box(), lf.resolution(), o,
                        [&](int g, std::span<glm::vec4> rgba, std::span<float> d) {
                            const auto v = lf.view(viewOfGlobalIndex(g, test::uniformGrid(2)));
                            std::copy(v.begin(), v.end(), rgba.begin());
                            std::copy_n(depth.begin() + std::ptrdiff_t(g) * 64, 64, d.begin());
                        });
        const std::vector<std::byte> bytes = serializeLightFieldFile(f);
        const LightFieldFile back = parseLightFieldFile(bytes, "mem");
        EXPECT_EQ(back.formatVersion, kLightFieldFileVersion);
        ASSERT_EQ(back.depthCodec, DepthCodec::Bc4);
        ASSERT_EQ(back.depthResolution, 8 / div);
        EXPECT_EQ(back.depthBlocks, f.depthBlocks);
        EXPECT_EQ(back.depthRange, f.depthRange);
        EXPECT_TRUE(back.depth.empty());
        const int dr = 8 / div;
        EXPECT_EQ(back.depthBlocks.size(),
                  std::size_t(back.storedViews()) * std::size_t(dr * dr / 2));
        EXPECT_GE(back.depthRange[0], 0.0f);
        EXPECT_LT(back.depthRange[0], back.depthRange[1]);
        EXPECT_LE(back.depthRange[1], 1.0f);
        const std::vector<float> d = decodeDepth(back);
        const LightField decoded = decodeLightField(back);
        const double code = (double(back.depthRange[1]) - back.depthRange[0]) / 254.0;
        double worst = 0.0;  // in codes, beyond what the block's BC4 palette allows
        int finite = 0;
        for (int g = 0; g < back.views(); ++g) {
            const ViewId v = viewOfGlobalIndex(g, test::uniformGrid(2));
            for (int by = 0; by < dr / 4; ++by) {
                for (int bx = 0; bx < dr / 4; ++bx) {
                    // The block's fractions (nearest of each texel's pixels, clamped to the ray).
                    double q[16], lo = 2.0, hi = -1.0;
                    bool hole = false;
                    for (int p = 0; p < 16; ++p) {
                        const int x = 4 * bx + p % 4, y = 4 * by + p / 4;
                        float m = std::numeric_limits<float>::infinity();
                        for (int yy = 0; yy < div; ++yy)
                            for (int xx = 0; xx < div; ++xx)
                                m = std::min(m,
                                             depth[std::size_t(g) * 64 +
                                                   std::size_t((y * div + yy) * 8 + x * div + xx)]);
                        const float got = d[std::size_t(g * dr * dr + y * dr + x)];
                        EXPECT_EQ(decoded.viewDepth(v)[std::size_t(y * dr + x)], got);
                        if (std::isinf(m)) {
                            EXPECT_TRUE(std::isinf(got)) << g;
                            q[p] = -1.0;
                            hole = true;
                            continue;
                        }
                        EXPECT_TRUE(std::isfinite(got)) << g;
                        const double length =
                            depthTexelRayLength(lf.box(), lf.resolution(), v, x, y, dr);
                        q[p] = std::min(double(m) / length, 1.0);
                        lo = std::min(lo, q[p]);
                        hi = std::max(hi, q[p]);
                        ++finite;
                        worst = std::max(worst, std::abs(got / length - q[p]) / code);
                    }
                    // Within half a palette step of the block's range (7 steps, 5 with a hole)
                    // and a code of rounding.
                    for (int p = 0; p < 16; ++p) {
                        if (q[p] < 0.0) continue;
                        const int x = 4 * bx + p % 4, y = 4 * by + p / 4;
                        const double length =
                            depthTexelRayLength(lf.box(), lf.resolution(), v, x, y, dr);
                        const double error =
                            std::abs(d[std::size_t(g * dr * dr + y * dr + x)] / length - q[p]) /
                            code;
                        const double allowed = 0.5 * (hi - lo) / code / (hole ? 5.0 : 7.0) + 1.0;
                        EXPECT_LE(error, allowed) << g << " " << x << " " << y;
                    }
                }
            }
        }
        EXPECT_GT(finite, 0);
        std::printf("bc4 depth at W/%d: worst error %.2f codes of the ray (%.2e of its length)\n",
                    div, worst, worst * code);
    }
}

// A light field with depth keeps it through encodeLightField and decodeLightField, the path
// the player and the depth-corrected modes read it by.
TEST(RoundTrip, InMemoryDepthSurvivesEncodeAndDecode) {
    const LightField& lf = analyticLightField({2, 8});
    ASSERT_TRUE(lf.hasDepth());
    const LightField back = decodeLightField(encodeLightField(lf, Codec::Bc1));
    ASSERT_EQ(back.depthResolution(), 8);
    int finite = 0;
    for (int g = 0; g < viewCount(lf.resolution()); ++g) {
        const ViewId v = viewOfGlobalIndex(g, test::uniformGrid(2));
        const auto a = lf.viewDepth(v), b = back.viewDepth(v);
        for (std::size_t k = 0; k < a.size(); ++k) {
            if (std::isinf(a[k])) {
                EXPECT_TRUE(std::isinf(b[k])) << g << " " << k;
            } else {
                EXPECT_NEAR(b[k], a[k], a[k] * 1e-3f) << g << " " << k;
                ++finite;
            }
        }
    }
    EXPECT_GT(finite, viewCount(lf.resolution()) * 64 / 4);
}

TEST(Encode, RejectsWhatTheFormatCannotHold) {
    const auto none = [](int, std::span<glm::vec4>, std::span<float>) {};
    EncodeOptions o;
    o.codec = Codec::Bc1;
    EXPECT_THROW(encodeViews(Box{}, {1, 6}, o, none), Error);  // W not a multiple of 4
    o.codec = Codec::Rgba8;
    EXPECT_NO_THROW(encodeViews(Box{}, {1, 6}, o, none));
    o.depthDivisor = 4;
    EXPECT_THROW(encodeViews(Box{}, {1, 6}, o, none), Error);
    o.depthDivisor = 3;
    EXPECT_THROW(encodeViews(Box{}, {1, 6}, o, none), Error);
}

TEST(Encode, NanNegativeAndHdrValuesAreClampedNeverStored) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (Codec c : {Codec::Rgba8, Codec::Bc1, Codec::Rgba16f}) {
        EncodeOptions o;
        o.codec = c;
        const LightFieldFile f =
            encodeViews(Box{}, {1, 4}, o, [&](int, std::span<glm::vec4> p, std::span<float>) {
                for (std::size_t k = 0; k < p.size(); ++k) {
                    p[k] = k % 3 == 0 ? glm::vec4(nan, -1.0f, 1e9f, 1.0f)
                                      : glm::vec4(0.5f, 2.0f, -0.0f, 1.0f);
                }
            });
        const LightField lf = decodeLightField(f);
        for (int g = 0; g < f.views(); ++g) {
            for (const glm::vec4& v : lf.view(viewOfGlobalIndex(g, test::uniformGrid(1)))) {
                for (int k = 0; k < 4; ++k) {
                    EXPECT_TRUE(std::isfinite(v[k])) << codecName(c);
                    EXPECT_GE(v[k], 0.0f) << codecName(c);
                }
            }
        }
    }
}

TEST(Write, IsAtomicAndNamesTheFile) {
    const auto dir = scratchDir();
    const LightFieldFile f = encodeLightField(analyticLightField({2, 8}), Codec::Rgba8);
    try {
        writeLightFieldFile(dir / "no" / "such" / "dir.cslf", f);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("dir.cslf"), std::string::npos) << e.what();
    }
    writeLightFieldFile(dir / "a.cslf", f);
    std::size_t entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 1u);  // no temporary left behind
}

}  // namespace
}  // namespace cslf::format_test
