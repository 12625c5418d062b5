// The .cslf reader's rejections: truncation, magic, version, checksums, sizes, BC4 depth
// fields; from bytes and from a file alike.
#include "cslf/light_field_file.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "cslf/error.h"
#include "format_test_util.h"

namespace cslf::format_test {
namespace {

class Corrupt : public ::testing::Test {
protected:
    void SetUp() override {
        const LightField& lf = analyticLightField({2, 8});
        EncodeOptions o;
        o.codec = Codec::Bc1;
        o.depthDivisor = 2;
        const std::vector<float> depth = test::syntheticDepth(lf);
        good = serializeLightFieldFile(
            encodeViews(lf.box(), lf.resolution(), o,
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
    const std::vector<std::byte> good =
        serializeLightFieldFile(encodeLightField(lf, Codec::Bc1, 2, DepthCodec::Bc4));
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
    EXPECT_NE(parseError(withFloat(kRangeHigh, std::nanf(""))).find("bad depth range"),
              std::string::npos);
    EXPECT_NE(parseError(withFloat(kRangeLow, 0.99f)).find("bad depth range"),
              std::string::npos);  // low > high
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
    EXPECT_THROW(encodeViews(lf.box(), lf.resolution(), o,
                             [](int, std::span<glm::vec4>, std::span<float>) {}),
                 Error);
    // Binary16 files keep zeros in the range's bytes.
    const std::vector<std::byte> half =
        serializeLightFieldFile(encodeLightField(lf, Codec::Bc1, 2));
    EXPECT_EQ(test::get32(half, kRangeLow), 0u);
    auto h = half;
    put32(h, kRangeLow, std::bit_cast<std::uint32_t>(0.25f));
    fixHeaderCrc(h);
    EXPECT_NE(parseError(h).find("depth range given without bc4 depth"), std::string::npos)
        << parseError(h);
}

TEST_F(Corrupt, TruncatedAnywhere) {
    for (std::size_t n :
         {std::size_t(0), std::size_t(5), std::size_t(8), std::size_t(100), std::size_t(255),
          std::size_t(256), std::size_t(4096), good.size() / 2, good.size() - 1}) {
        const std::vector<std::byte> b(good.begin(), good.begin() + std::ptrdiff_t(n));
        const std::string e = parseError(b);
        EXPECT_NE(e.find("scene.cslf: "), std::string::npos) << n << ": " << e;
        EXPECT_TRUE(e.find("truncated") != std::string::npos ||
                    (n == 0 && e.find("bad magic") != std::string::npos))
            << n << ": " << e;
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
    put32(b, kVersion, 9);
    EXPECT_NE(parseError(b).find("unsupported .cslf version 9 (this program reads 1 to 8)"),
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
                  std::string::npos)
            << e.what();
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

}  // namespace
}  // namespace cslf::format_test
