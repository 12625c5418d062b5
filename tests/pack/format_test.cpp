// The .cslf format: atlas layout, round trips per codec, and the reader's rejections.
#include "cslf/light_field_file.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "cslf/error.h"
#include "test_util.h"

namespace cslf {
namespace {

using test::asImage;
using test::fixHeaderCrc;
using test::get64;
using test::parseError;
using test::put32;
using test::put64;
using test::analyticLightField;
using test::readBytes;
using test::scratchDir;
using test::writeBytes;

// Header field offsets (docs/format.md).
constexpr std::size_t kVersion = 8, kAngular = 64, kSpatial = 68, kCodec = 72, kTiles = 80,
                      kLayers = 84, kLayerBytes = 88, kPayloadOffset = 96, kPayloadSize = 104,
                      kDepthOffset = 112, kDepthSize = 120, kDepthRes = 128, kFileSize = 144;


TEST(AtlasLayout, FollowsTheFormula) {
    AtlasLayout a = chooseAtlasLayout({8, 64}, viewCount({8, 64}));  // 1920 views: ceil(sqrt) = 44
    EXPECT_EQ(a.tilesPerSide, 44);
    EXPECT_EQ(a.layers, 1);
    a = chooseAtlasLayout({16, 512}, viewCount({16, 512}));  // 7680 views, 16 tiles per 8192 side
    EXPECT_EQ(a.tilesPerSide, 16);
    EXPECT_EQ(a.layers, 30);
    a = chooseAtlasLayout({1, 8192}, viewCount({1, 8192}));
    EXPECT_EQ(a.tilesPerSide, 1);
    EXPECT_EQ(a.layers, 30);
    a = chooseAtlasLayout({2, 4}, viewCount({2, 4}));  // 120 views: 11 x 11
    EXPECT_EQ(a.tilesPerSide, 11);
    EXPECT_EQ(a.layers, 1);
    EXPECT_THROW(chooseAtlasLayout({8, 8193}, viewCount({8, 8193})), Error);
    EXPECT_THROW(chooseAtlasLayout({64, 4096}, viewCount({64, 4096})), Error);  // 122880 views, 4 per layer
    EXPECT_THROW(chooseAtlasLayout({0, 4}, viewCount({0, 4})), Error);
    EXPECT_THROW(chooseAtlasLayout({1025, 4}, viewCount({1025, 4})), Error);
}

TEST(AtlasLayout, ViewsSitInTheirSlotsTiles) {
    const LightField& lf = analyticLightField({3, 8});
    const LightFieldFile f = encodeLightField(lf, Codec::Rgba8, 2);
    const int stored = f.storedViews(), t = f.tilesPerSide;
    ASSERT_EQ(t, chooseAtlasLayout({3, 8}, stored).tilesPerSide);  // for S tiles, not 270
    ASSERT_LT(stored, t * t);
    const std::size_t side = std::size_t(f.layerSize());
    int checked = 0;
    for (int g = 0; g < f.views(); ++g) {
        const int slot = int(f.viewSlots[std::size_t(g)]);
        if (f.viewState(g) != ViewState::Stored ||
            (slot != 0 && slot != 1 && slot != t - 1 && slot != t && slot != stored - 1)) {
            continue;
        }
        ++checked;
        const ViewId id = viewOfGlobalIndex(g, test::uniformGrid(3));
        EXPECT_EQ(globalIndex(id, test::uniformGrid(3)), g);
        const int tileCol = slot % t, tileRow = slot / t;
        for (int y : {0, 3, 7}) {
            for (int x : {0, 5, 7}) {
                const glm::vec4 v = lf.view(id)[std::size_t(y) * 8 + std::size_t(x)];
                const std::byte* p = f.payload.data() +
                                     ((std::size_t(tileRow) * 8 + std::size_t(y)) * side +
                                      std::size_t(tileCol) * 8 + std::size_t(x)) * 4;
                EXPECT_EQ(std::uint8_t(p[0]), srgbEncode8(v.r)) << g;
                EXPECT_EQ(std::uint8_t(p[3]), unorm8(v.a)) << g;
            }
        }
    }
    EXPECT_EQ(checked, 5);
    // Unused tiles are zero.
    const std::byte* last = f.payload.data() + ((side - 1) * side + side - 1) * 4;
    EXPECT_EQ(std::uint8_t(last[0]) + std::uint8_t(last[3]), 0);
}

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
    const std::uint64_t t = std::uint64_t(chooseAtlasLayout(lf.resolution(), enc.storedViews()).tilesPerSide);
    const std::uint64_t payloadEnd = 4096u + (t * 32 / 4) * (t * 32 / 4) * 8;
    const std::uint64_t tableEnd = (payloadEnd + 4095) / 4096 * 4096 + 480 * 4;
    EXPECT_EQ(rt.bytes, (tableEnd + 4095) / 4096 * 4096 + std::uint64_t(enc.storedViews()) * 32 * 32 * 2);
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
    // Measured (cslf_pack_bench, glossy scene, squish cluster fit): 41.5 dB at N=4 W=32, 45.4
    // dB at N=8 W=64, where stb_dxt gives 44.9 and rgba8 62.6. 38 dB is ~3.5 dB under the
    // measurement: it tolerates encoder differences but not a real defect (a wrong block
    // order, swapped endpoints or a linear/sRGB mix-up each cost far more than 3.5 dB).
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
    const LightFieldFile f = encodeViews(lf.box(), lf.resolution(), o,
        [&](int g, std::span<glm::vec4> rgba, std::span<float>) {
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
        const LightFieldFile f = encodeViews(lf.box(), lf.resolution(), o,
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
                            m = std::min(m, depth[std::size_t(g) * 64 + std::size_t((y * div + yy) * 8 + x * div + xx)]);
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
        const LightFieldFile f = encodeViews(lf.box(), lf.resolution(), o,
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
        EXPECT_EQ(back.depthBlocks.size(), std::size_t(back.storedViews()) * std::size_t(dr * dr / 2));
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
                                m = std::min(m, depth[std::size_t(g) * 64 + std::size_t((y * div + yy) * 8 + x * div + xx)]);
                        const float got = d[std::size_t(g * dr * dr + y * dr + x)];
                        EXPECT_EQ(decoded.viewDepth(v)[std::size_t(y * dr + x)], got);
                        if (std::isinf(m)) {
                            EXPECT_TRUE(std::isinf(got)) << g;
                            q[p] = -1.0;
                            hole = true;
                            continue;
                        }
                        EXPECT_TRUE(std::isfinite(got)) << g;
                        const double length = depthTexelRayLength(lf.box(), lf.resolution(), v, x, y, dr);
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
                        const double length = depthTexelRayLength(lf.box(), lf.resolution(), v, x, y, dr);
                        const double error = std::abs(d[std::size_t(g * dr * dr + y * dr + x)] / length - q[p]) / code;
                        const double allowed = 0.5 * (hi - lo) / code / (hole ? 5.0 : 7.0) + 1.0;
                        EXPECT_LE(error, allowed) << g << " " << x << " " << y;
                    }
                }
            }
        }
        EXPECT_GT(finite, 0);
        std::printf("bc4 depth at W/%d: worst error %.2f codes of the ray (%.2e of its length)\n", div, worst,
                    worst * code);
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
        const LightFieldFile f = encodeViews(Box{}, {1, 4}, o, [&](int, std::span<glm::vec4> p, std::span<float>) {
            for (std::size_t k = 0; k < p.size(); ++k) {
                p[k] = k % 3 == 0 ? glm::vec4(nan, -1.0f, 1e9f, 1.0f) : glm::vec4(0.5f, 2.0f, -0.0f, 1.0f);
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

class Corrupt : public ::testing::Test {
protected:
    void SetUp() override {
        const LightField& lf = analyticLightField({2, 8});
        EncodeOptions o;
        o.codec = Codec::Bc1;
        o.depthDivisor = 2;
        const std::vector<float> depth = test::syntheticDepth(lf);
        good = serializeLightFieldFile(encodeViews(lf.box(), lf.resolution(), o,
            [&](int g, std::span<glm::vec4> rgba, std::span<float> d) {
                const auto v = lf.view(viewOfGlobalIndex(g, test::uniformGrid(2)));
                std::copy(v.begin(), v.end(), rgba.begin());
                std::copy_n(depth.begin() + std::ptrdiff_t(g) * 64, 64, d.begin());
            }));
        ASSERT_EQ(parseError(good), "");
    }
    std::vector<std::byte> good;
};

// BC4 depth's header fields (version 4): range, size, resolution, and no BC4 before version 4.
TEST(CorruptBc4, DepthFieldsAreChecked) {
    const LightField& lf = analyticLightField({2, 8});
    const std::vector<std::byte> good = serializeLightFieldFile(encodeLightField(lf, Codec::Bc1, 2, DepthCodec::Bc4));
    ASSERT_EQ(parseError(good), "");
    constexpr std::size_t kDepthEncoding = 132, kRangeLow = 244, kRangeHigh = 248;
    const auto withFloat = [&](std::size_t at, float v) {
        auto b = good;
        put32(b, at, std::bit_cast<std::uint32_t>(v));
        fixHeaderCrc(b);
        return b;
    };
    EXPECT_NE(parseError(withFloat(kRangeLow, -0.5f)).find("bad depth range"), std::string::npos);
    EXPECT_NE(parseError(withFloat(kRangeHigh, 1.5f)).find("bad depth range"), std::string::npos);
    EXPECT_NE(parseError(withFloat(kRangeHigh, std::nanf(""))).find("bad depth range"), std::string::npos);
    EXPECT_NE(parseError(withFloat(kRangeLow, 0.99f)).find("bad depth range"), std::string::npos);  // low > high
    auto b = good;
    put64(b, kDepthSize, get64(good, kDepthSize) * 4);  // what binary16 would take
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("(bc4)"), std::string::npos) << parseError(b);
    b = good;
    test::asVersion(b, 3);
    EXPECT_NE(parseError(b).find("unknown depth encoding 2"), std::string::npos) << parseError(b);
    b = good;
    put32(b, kDepthEncoding, 1);  // binary16 with a range
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("depth"), std::string::npos) << parseError(b);
    b = good;
    b[get64(good, kDepthOffset) + 5] ^= std::byte{0x04};
    EXPECT_NE(parseError(b).find("depth checksum"), std::string::npos);
    // The encoder refuses BC4 depth that is not whole blocks.
    EncodeOptions o;
    o.depthDivisor = 4;  // 8 / 4 = 2 texels per side
    o.depthCodec = DepthCodec::Bc4;
    EXPECT_THROW(encodeViews(lf.box(), lf.resolution(), o, [](int, std::span<glm::vec4>, std::span<float>) {}), Error);
    // Binary16 files keep zeros in the range's bytes.
    const std::vector<std::byte> half = serializeLightFieldFile(encodeLightField(lf, Codec::Bc1, 2));
    EXPECT_EQ(test::get32(half, kRangeLow), 0u);
    auto h = half;
    put32(h, kRangeLow, std::bit_cast<std::uint32_t>(0.25f));
    fixHeaderCrc(h);
    EXPECT_NE(parseError(h).find("depth range given without bc4 depth"), std::string::npos) << parseError(h);
}

TEST_F(Corrupt, TruncatedAnywhere) {
    for (std::size_t n : {std::size_t(0), std::size_t(5), std::size_t(8), std::size_t(100),
                          std::size_t(255), std::size_t(256), std::size_t(4096),
                          good.size() / 2, good.size() - 1}) {
        const std::vector<std::byte> b(good.begin(), good.begin() + std::ptrdiff_t(n));
        const std::string e = parseError(b);
        EXPECT_NE(e.find("scene.cslf: "), std::string::npos) << n << ": " << e;
        EXPECT_TRUE(e.find("truncated") != std::string::npos ||
                    (n == 0 && e.find("bad magic") != std::string::npos)) << n << ": " << e;
    }
    std::vector<std::byte> longer = good;
    longer.push_back(std::byte{0});
    EXPECT_NE(parseError(longer).find("trailing"), std::string::npos);
}

TEST_F(Corrupt, BadMagicVersionAndChecksums) {
    auto b = good;
    b[1] = std::byte{'X'};
    EXPECT_NE(parseError(b).find("bad magic"), std::string::npos);
    b = good;
    put32(b, kVersion, 8);
    EXPECT_NE(parseError(b).find("unsupported .cslf version 8 (this program reads 1 to 7)"),
              std::string::npos);
    b = good;
    b[kAngular] ^= std::byte{1};  // header changed without its CRC
    EXPECT_NE(parseError(b).find("header checksum"), std::string::npos);
    b = good;
    b[4096 + 100] ^= std::byte{0x10};
    EXPECT_NE(parseError(b).find("payload checksum"), std::string::npos);
    b = good;
    b[get64(good, kDepthOffset) + 3] ^= std::byte{0x01};
    EXPECT_NE(parseError(b).find("depth checksum"), std::string::npos);
    b = good;
    put32(b, kCodec, 9);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("unknown codec 9"), std::string::npos);
}

TEST_F(Corrupt, OverflowingAndInconsistentSizesAreRejectedBeforeAllocating) {
    struct Case {
        std::size_t at;
        std::uint64_t value;
        bool wide;
        const char* expect;
    };
    const Case cases[] = {
        {kPayloadSize, ~0ull, true, "payload size"},
        {kPayloadSize, 1ull << 62, true, "payload size"},
        {kLayerBytes, ~0ull - 4095, true, "layer size"},
        {kPayloadOffset, ~0ull - 4095, true, "payload"},
        {kPayloadOffset, 4097, true, "payload offset"},
        {kDepthOffset, ~0ull - 4095, true, "depth section"},
        {kDepthSize, ~0ull, true, "depth size"},
        {kFileSize, ~0ull, true, "truncated"},
        {kAngular, 0xffffffffu, false, "angular resolution"},
        {kAngular, 0, false, "angular resolution"},
        {kSpatial, 0xffffffffu, false, "spatial resolution"},
        {kSpatial, 10, false, "multiple of 4"},
        {kTiles, 0xffffffffu, false, "tiles per side"},
        {kTiles, 0, false, "tiles per side"},
        {kLayers, 0xffffffffu, false, "layer count"},
        {kLayers, 2, false, "layer count"},
        {kDepthRes, 3, false, "depth resolution"},
        {kDepthRes, 0, false, "depth"},
    };
    for (const Case& c : cases) {
        auto b = good;
        if (c.wide) {
            put64(b, c.at, c.value);
        } else {
            put32(b, c.at, std::uint32_t(c.value));
        }
        fixHeaderCrc(b);
        const std::string e = parseError(b);
        EXPECT_NE(e.find(c.expect), std::string::npos) << c.at << ": " << e;
        EXPECT_EQ(e.rfind("scene.cslf: ", 0), 0u) << e;
    }
    // A non-finite or empty box.
    auto b = good;
    put64(b, 40, std::bit_cast<std::uint64_t>(-1.0));
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("bad box"), std::string::npos);
    b = good;
    put64(b, 16, std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN()));
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("bad box"), std::string::npos);
}

TEST_F(Corrupt, FileReaderGivesTheSameErrorsAndNamesTheFile) {
    const auto dir = scratchDir();
    writeBytes(dir / "ok.cslf", good);
    EXPECT_NO_THROW(readLightFieldFile(dir / "ok.cslf"));
    auto b = good;
    b.resize(b.size() - 10);
    writeBytes(dir / "cut.cslf", b);
    try {
        readLightFieldFile(dir / "cut.cslf");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find((dir / "cut.cslf").string() + ": truncated"),
                  std::string::npos) << e.what();
    }
    b = good;
    put64(b, kPayloadSize, 1ull << 40);
    put64(b, kFileSize, 1ull << 41);
    fixHeaderCrc(b);
    writeBytes(dir / "huge.cslf", b);
    EXPECT_THROW(readLightFieldFile(dir / "huge.cslf"), Error);
    EXPECT_THROW(readLightFieldFile(dir / "missing.cslf"), Error);
    EXPECT_THROW(readLightFieldFile(dir), Error);  // a directory
}

// Environment map section (version 3).
constexpr std::size_t kEnvOffset = 188, kEnvSize = 196, kEnvWidth = 204, kEnvHeight = 208,
                      kEnvEncoding = 212;

LightFieldFile withSky(int width) {
    LightFieldFile f = encodeLightField(analyticLightField({2, 8}), Codec::Rgba8, 2);
    EnvironmentMap sky = analyticSky(width);
    sky.texels[0] = glm::vec3(-1.0f, std::nanf(""), 1e6f);  // clamped as the views are
    setEnvironment(f, sky);
    return f;
}

TEST(RoundTrip, EnvironmentMapKeptToHalfPrecision) {
    const auto dir = scratchDir();
    const LightFieldFile f = withSky(64);
    writeLightFieldFile(dir / "sky.cslf", f);
    const LightFieldFile back = readLightFieldFile(dir / "sky.cslf");
    EXPECT_EQ(back.formatVersion, kLightFieldFileVersion);
    EXPECT_EQ(back.environmentWidth, 64);
    EXPECT_EQ(back.environmentHeight(), 32);
    EXPECT_EQ(back.environment, f.environment);
    EXPECT_EQ(serializeLightFieldFile(f), readBytes(dir / "sky.cslf"));
    const EnvironmentMap sky = analyticSky(64), decoded = decodeEnvironment(back);
    ASSERT_EQ(decoded.texels.size(), sky.texels.size());
    EXPECT_EQ(decoded.texels[0], glm::vec3(0.0f, 0.0f, 65504.0f));
    for (std::size_t k = 1; k < sky.texels.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(decoded.texels[k][c], sky.texels[k][c], 1e-3f * sky.texels[k][c]) << k;
        }
    }
    // The light field itself is untouched by the map, which sits in its own section.
    const LightFieldFile plain = encodeLightField(analyticLightField({2, 8}), Codec::Rgba8, 2);
    EXPECT_EQ(back.payload, plain.payload);
    const std::vector<std::byte> bytes = readBytes(dir / "sky.cslf");
    EXPECT_EQ(get64(bytes, kEnvOffset) % 4096, 0u);
    EXPECT_EQ(bytes.size(), get64(bytes, kEnvOffset) + 64 * 32 * 6);  // the last section
}

TEST(RoundTrip, VersionTwoFilesStillRead) {
    // Version 3 without an environment map is version 2's layout with zeros at 188..219.
    const LightFieldFile f = encodeLightField(analyticLightField({2, 8}), Codec::Bc1, 2);
    std::vector<std::byte> b = serializeLightFieldFile(f);
    test::asVersion(b, 2);
    const LightFieldFile back = parseLightFieldFile(b, "v2.cslf");
    EXPECT_EQ(back.formatVersion, 2u);
    EXPECT_EQ(back.environmentWidth, 0);
    EXPECT_EQ(back.payload, f.payload);
    // A version-2 reader's reserved bytes are not read as an environment map.
    put32(b, kEnvWidth, 64);
    fixHeaderCrc(b);
    EXPECT_EQ(parseLightFieldFile(b, "v2.cslf").environmentWidth, 0);
}

TEST(Environment, SetRejectsMapsTheFormatCannotHold) {
    LightFieldFile f = encodeLightField(analyticLightField({2, 8}), Codec::Rgba8, 2);
    EnvironmentMap odd = analyticSky(64);
    odd.width = 63;
    EXPECT_THROW(setEnvironment(f, odd), Error);
    EnvironmentMap square = analyticSky(64);
    square.height = 64;
    EXPECT_THROW(setEnvironment(f, square), Error);
    EXPECT_THROW(setEnvironment(f, analyticSky(2 * kMaxEnvironmentWidth)), Error);
    EXPECT_EQ(f.environmentWidth, 0);
}

TEST(Environment, CorruptSectionsAreRejectedWithTheirProblem) {
    const std::vector<std::byte> good = serializeLightFieldFile(withSky(16));
    ASSERT_EQ(parseError(good), "");
    auto b = good;
    b[b.size() - 3] ^= std::byte{0x40};
    EXPECT_NE(parseError(b).find("environment checksum mismatch"), std::string::npos);
    b = good;
    put32(b, kEnvHeight, 16);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("environment map 16x16 is not W x W/2"), std::string::npos) << parseError(b);
    b = good;
    put32(b, kEnvHeight, 0x80000008u);  // twice it wraps to 16 in 32 bits: still refused
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("is not W x W/2"), std::string::npos) << parseError(b);
    b = good;
    put32(b, kEnvWidth, 2);
    put32(b, kEnvHeight, 1);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("environment map 2x1 is not W x W/2 with W even, 4..8192"), std::string::npos)
        << parseError(b);
    b = good;
    put32(b, kEnvEncoding, 7);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("unknown environment encoding 7"), std::string::npos);
    b = good;
    put64(b, kEnvSize, get64(b, kEnvSize) + 6);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("environment size"), std::string::npos);
    b = good;
    put64(b, kEnvOffset, get64(b, kEnvOffset) + (1u << 20));
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("truncated: the environment map"), std::string::npos) << parseError(b);
    b = good;
    put64(b, kEnvOffset, 4096);  // over the payload
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("environment offset 4096 is not aligned to 4096 after the other sections"),
              std::string::npos) << parseError(b);
    b = good;
    put32(b, kEnvWidth, 0);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("environment section given without an environment width"), std::string::npos);
}

// The scene camera (version 5): the header extension, bytes 256..511 with their own CRC.
TEST(RoundTrip, SceneCameraInTheHeaderExtension) {
    LightFieldFile f = encodeLightField(analyticLightField({2, 8}), Codec::Bc1, 2);
    const std::vector<std::byte> none = serializeLightFieldFile(f);
    EXPECT_FALSE(parseLightFieldFile(none, "none.cslf").sceneCamera.has_value());
    EXPECT_EQ(test::get32(none, 12), 768u);  // header_size (version 7)
    for (std::size_t at = 256; at < 508; ++at) ASSERT_EQ(none[at], std::byte{0}) << at;

    Camera c;
    c.eye = {1.5, -4.25, 0.7500000001};  // doubles kept exactly
    c.target = {0.1, 0.2, 0.3};
    c.up = {0.0, 0.1, 1.0};
    c.fovDeg = 37.25;
    c.shift = {0.125, -0.0625};
    c.width = 320;
    c.height = 240;
    f.sceneCamera = c;
    const std::vector<std::byte> good = serializeLightFieldFile(f);
    const LightFieldFile back = parseLightFieldFile(good, "camera.cslf");
    ASSERT_TRUE(back.sceneCamera.has_value());
    EXPECT_EQ(back.sceneCamera->eye, c.eye);
    EXPECT_EQ(back.sceneCamera->target, c.target);
    EXPECT_EQ(back.sceneCamera->up, c.up);
    EXPECT_EQ(back.sceneCamera->fovDeg, c.fovDeg);
    EXPECT_EQ(back.sceneCamera->shift, c.shift);
    EXPECT_EQ(back.sceneCamera->width, 320);
    EXPECT_EQ(back.sceneCamera->height, 240);
    EXPECT_EQ(back.payload, f.payload);

    // Older versions have no extension: read as no camera, whatever follows byte 256.
    auto b = good;
    test::asVersion(b, 4);
    EXPECT_EQ(parseLightFieldFile(b, "v4.cslf").formatVersion, 4u);
    EXPECT_FALSE(parseLightFieldFile(b, "v4.cslf").sceneCamera.has_value());

    const auto edited = [&](std::size_t at, std::uint32_t v) {
        auto e = good;
        put32(e, at, v);
        test::fixExtensionCrc(e);
        return parseError(e);
    };
    b = good;
    b[300] ^= std::byte{0x01};
    EXPECT_NE(parseError(b).find("scene.cslf: header extension checksum mismatch"), std::string::npos) << parseError(b);
    EXPECT_NE(edited(256, 7).find("unknown scene camera kind 7"), std::string::npos);
    // byte 400 is inside version 6's display name (388..411), after its NUL
    EXPECT_NE(edited(400, 1).find("display has bytes after its terminating NUL"), std::string::npos)
        << edited(400, 1);
    EXPECT_NE(edited(352 + 4, 0x7FF80000).find("scene camera: shift must be finite"), std::string::npos)
        << edited(352 + 4, 0x7FF80000);  // a NaN shift
    EXPECT_NE(edited(260, 0).find("scene camera: width and height must be in 1..16384"), std::string::npos);
    EXPECT_NE(edited(344 + 4, 0).find("scene camera: fov_deg must be in (0, 180)"), std::string::npos)
        << edited(344 + 4, 0);  // the high word of 37.25: 0 makes a tiny fov
    b = good;
    std::copy(b.begin() + 296, b.begin() + 320, b.begin() + 272);  // eye := target
    test::fixExtensionCrc(b);
    EXPECT_NE(parseError(b).find("scene camera: eye and target coincide"), std::string::npos) << parseError(b);
    auto noCamera = none;
    put32(noCamera, 264, 5);  // a height without a camera
    test::fixExtensionCrc(noCamera);
    EXPECT_NE(parseError(noCamera).find("scene camera fields given without a camera"), std::string::npos);
    // Version 7 with version 4's header size, and a file that ends inside the extension.
    b = good;
    put32(b, 12, 256);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("bad header size 256 (version 7 has 768)"), std::string::npos) << parseError(b);
    const std::vector<std::byte> cut(good.begin(), good.begin() + 300);
    EXPECT_NE(parseError(cut).find("truncated"), std::string::npos) << parseError(cut);
    // The writer refuses a camera that the reader would refuse.
    f.sceneCamera->fovDeg = 180.0;
    try {
        serializeLightFieldFile(f);
        ADD_FAILURE() << "a 180-degree camera was written";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("scene camera: fov_deg must be in (0, 180)"), std::string::npos) << e.what();
    }
}

// Per-face sample grids (version 3): header bytes 220..243, six (Nu, Nv) u16 pairs.
constexpr std::size_t kFaceSamples = 220;

TEST(RoundTrip, PerFaceSampleGrids) {
    const auto scene = makeAnalyticScene("glossy-wide");
    const Resolution res = withFaceSamples(proportionalFaceSamples(scene->box(), 6), 8);
    const LightField lf = captureAnalytic(*scene, scene->box(), res);
    const LightFieldFile f = encodeLightField(lf, Codec::Rgba16f, 2);
    EXPECT_EQ(f.views(), viewCount(res));
    const std::vector<std::byte> bytes = serializeLightFieldFile(f);
    EXPECT_EQ(test::get32(bytes, kFaceSamples), 2u | (2u << 16));      // +X: 2 x 2
    EXPECT_EQ(test::get32(bytes, kFaceSamples + 8), 6u | (2u << 16));  // +Y: 6 x 2
    const LightFieldFile back = parseLightFieldFile(bytes, "grids.cslf");
    for (int face = 0; face < kFaceCount; ++face) EXPECT_EQ(back.res.samples(face), res.samples(face));
    const LightField decoded = decodeLightField(back, 2);
    for (int g = 0; g < viewCount(res); g += 7) {
        const ViewId v = viewOfGlobalIndex(g, res);
        const auto a = lf.view(v), d = decoded.view(v);
        for (std::size_t p = 0; p < a.size(); ++p) {
            for (int c = 0; c < 4; ++c) ASSERT_NEAR(d[p][c], a[p][c], 1e-3f * a[p][c] + 1e-7f) << g;
        }
    }
    // A uniform file leaves the bytes zero, as versions 1 and 2 had them.
    const auto uniform = serializeLightFieldFile(encodeLightField(analyticLightField({2, 8}), Codec::Rgba8, 2));
    for (std::size_t k = kFaceSamples; k < kFaceSamples + 24; ++k) EXPECT_EQ(uniform[k], std::byte{0});

    // Grids the header cannot mean.
    auto bad = bytes;
    put32(bad, kFaceSamples, 7u | (2u << 16));  // Nu = 7 > N = 6
    fixHeaderCrc(bad);
    EXPECT_NE(parseError(bad).find("face +X's sample grid 7x2 is not within 1..6 (N) on both sides"),
              std::string::npos) << parseError(bad);
    bad = bytes;
    put32(bad, kFaceSamples + 4, 0u | (2u << 16));
    fixHeaderCrc(bad);
    EXPECT_NE(parseError(bad).find("face -X's sample grid 0x2"), std::string::npos) << parseError(bad);
    bad = bytes;
    put32(bad, 64, 7);  // N = 7, but no face has 7
    fixHeaderCrc(bad);
    EXPECT_NE(parseError(bad).find("the largest face sample count is 6, N is 7"), std::string::npos)
        << parseError(bad);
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
}  // namespace cslf
