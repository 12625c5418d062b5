// Format version 2's view table: empty views are not stored, missing views are marked, the
// reader rejects bad tables, and version-1 files (tests/pack/fixtures) still read.
#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "cslf/analytic_scene.h"
#include "cslf/error.h"
#include "test_util.h"

namespace cslf {
namespace {

using test::fixHeaderCrc;
using test::get32;
using test::get64;
using test::parseError;
using test::put32;
using test::readBytes;

// Header fields of version 2 (docs/format.md).
constexpr std::size_t kTableOffset = 152, kTableSize = 160, kTableCrc = 168, kStoredViews = 172,
                      kBackground = 176;

void fixTableCrc(std::vector<std::byte>& b) {
    put32(b, kTableCrc, crc32(std::span(b).subspan(get64(b, kTableOffset), get64(b, kTableSize))));
    fixHeaderCrc(b);
}

const LightField& matte() {
    static const LightField lf = [] {
        const auto scene = makeAnalyticScene("matte");
        return captureAnalytic(*scene, scene->box(), {2, 4});
    }();
    return lf;
}

bool allZero(std::span<const glm::vec4> v) {
    return std::all_of(v.begin(), v.end(), [](const glm::vec4& p) { return p == glm::vec4(0.0f); });
}

// What tests/pack/fixtures/README.md says the bc1 fixture holds.
LightFieldFile matteBc1WithDepth() {
    const LightField& lf = matte();
    const std::vector<float> depth = test::syntheticDepth(lf);
    EncodeOptions o;
    o.codec = Codec::Bc1;
    o.depthDivisor = 1;
    return encodeViews(lf.box(), lf.resolution(), o,
                       [&](int g, std::span<glm::vec4> rgba, std::span<float> d) {
                           const auto v = lf.view(viewOfGlobalIndex(g, test::uniformGrid(2)));
                           std::copy(v.begin(), v.end(), rgba.begin());
                           std::copy_n(depth.begin() + std::ptrdiff_t(g) * 16, 16, d.begin());
                       });
}

void expectSamePixels(const LightField& a, const LightField& b) {
    for (int g = 0; g < viewCount(a.resolution()); ++g) {
        const ViewId id = viewOfGlobalIndex(g, a.resolution());
        const auto va = a.view(id), vb = b.view(id);
        for (std::size_t p = 0; p < va.size(); ++p) ASSERT_EQ(va[p], vb[p]) << g << " " << p;
    }
}

TEST(VersionOne, FixturesDecodeLikeTheSameLightFieldInTheCurrentVersion) {
    const std::filesystem::path dir = CSLF_FIXTURES_DIR;
    const LightFieldFile rgba8 = readLightFieldFile(dir / "matte_n2_w4_rgba8_v1.cslf");
    const LightFieldFile bc1 = readLightFieldFile(dir / "matte_n2_w4_bc1_depth_v1.cslf");
    for (const LightFieldFile* f : {&rgba8, &bc1}) {
        EXPECT_EQ(f->formatVersion, 1u);
        EXPECT_EQ(f->storedViews(), 120);  // version 1 stores every view, slot g = g
        for (int g = 0; g < 120; ++g) EXPECT_EQ(f->viewSlots[std::size_t(g)], std::uint32_t(g));
        EXPECT_EQ(f->background, glm::vec3(0.0f));
    }
    const LightFieldFile rgba8Now =
        parseLightFieldFile(serializeLightFieldFile(encodeLightField(matte(), Codec::Rgba8)), "v3");
    const LightFieldFile bc1Now =
        parseLightFieldFile(serializeLightFieldFile(matteBc1WithDepth()), "v3");
    EXPECT_EQ(rgba8Now.formatVersion, kLightFieldFileVersion);
    EXPECT_EQ(rgba8Now.storedViews(), 88);  // the matte scene at N = 2 has 32 empty views
    EXPECT_EQ(bc1Now.storedViews(), 88);
    expectSamePixels(decodeLightField(rgba8), decodeLightField(rgba8Now));
    expectSamePixels(decodeLightField(bc1), decodeLightField(bc1Now));
    const std::vector<float> d1 = decodeDepth(bc1), d2 = decodeDepth(bc1Now);
    ASSERT_EQ(d1.size(), d2.size());
    for (std::size_t k = 0; k < d1.size(); ++k) ASSERT_EQ(d1[k], d2[k]) << k;
    // Written again, a version-1 file becomes version 2 with the same pixels.
    expectSamePixels(decodeLightField(parseLightFieldFile(serializeLightFieldFile(bc1), "again")),
                     decodeLightField(bc1));
}

TEST(EmptyViews, AreNotStoredAndReadAsTransparentBlack) {
    const LightField& lf = matte();
    const LightFieldFile f = encodeLightField(lf, Codec::Rgba8);
    std::uint32_t next = 0;
    int empty = 0;
    for (int g = 0; g < f.views(); ++g) {
        const bool isEmpty = allZero(lf.view(viewOfGlobalIndex(g, test::uniformGrid(2))));
        empty += isEmpty;
        EXPECT_EQ(f.viewSlots[std::size_t(g)], isEmpty ? kEmptyView : next++) << g;
    }
    EXPECT_EQ(empty, 32);
    EXPECT_EQ(f.storedViews(), 88);
    const AtlasLayout a = chooseAtlasLayout({2, 4}, 88);
    EXPECT_EQ(f.tilesPerSide, a.tilesPerSide);  // 10 x 10 tiles for 88 views, not 11 x 11
    EXPECT_EQ(f.tilesPerSide, 10);
    // Slot k is tile k: the last stored view's texel (x, y) sits at tile 87 = row 8, column 7.
    int last = f.views() - 1;
    while (f.viewState(last) != ViewState::Stored) --last;
    ASSERT_EQ(f.viewSlots[std::size_t(last)], 87u);
    const glm::vec4 v = lf.view(viewOfGlobalIndex(last, test::uniformGrid(2)))[1 * 4 + 2];
    const std::byte* t =
        f.payload.data() + ((8 * 4 + 1) * std::size_t(f.layerSize()) + 7 * 4 + 2) * 4;
    EXPECT_EQ(std::uint8_t(t[0]), srgbEncode8(v.r));
    EXPECT_EQ(std::uint8_t(t[3]), unorm8(v.a));
    const std::vector<std::byte> bytes = serializeLightFieldFile(f);
    EXPECT_EQ(f.payload.size(), 40u * 40 * 4);  // 11 x 11 tiles of 4 x 4 texels if dense
    // The 4096-byte section alignment swallows the 1344 colour bytes saved at this size; the
    // depth section, last, is 32 empty views x 4 x 4 halves shorter.
    ASSERT_EQ(f.depthResolution, 4);  // the analytic scene's depth
    EXPECT_EQ(bytes.size(), denseFileSize(f.res, f.codec, 4) - 32 * 4 * 4 * 2);
    EXPECT_EQ(serializeLightFieldFile(encodeLightField(decodeLightField(f), Codec::Rgba8)), bytes);
    const LightField back = decodeLightField(parseLightFieldFile(bytes, "mem"));
    for (int g = 0; g < f.views(); ++g) {
        const ViewId id = viewOfGlobalIndex(g, test::uniformGrid(2));
        EXPECT_EQ(back.viewState(id), f.viewState(g)) << g;
        if (f.viewState(g) == ViewState::Empty) {
            EXPECT_TRUE(allZero(back.view(id))) << g;
        }
    }
}

TEST(EmptyViews, MeansZeroAfterTheClampAndNoFiniteDepth) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    EncodeOptions o;
    o.codec = Codec::Rgba16f;
    o.depthDivisor = 1;
    // g 0: NaN and negative only (stored as 0: empty); 1: one tiny alpha (stored); 2: zero
    // colour but one finite depth (stored); 3: zero colour, NaN and negative depth (empty).
    const LightFieldFile f =
        encodeViews(Box{}, {1, 4}, o, [&](int g, std::span<glm::vec4> p, std::span<float> d) {
            for (std::size_t k = 0; k < p.size(); ++k) {
                p[k] = g == 0 ? glm::vec4(nan, -1.0f, -0.0f, -2.0f) : glm::vec4(0.0f);
                d[k] = g == 3 ? (k % 2 ? nan : -1.0f) : std::numeric_limits<float>::infinity();
            }
            if (g == 1) p[5].a = 1e-30f;
            if (g == 2) d[7] = 3.0f;
            if (g >= 4) p[0] = glm::vec4(0.5f);
        });
    EXPECT_EQ(f.viewState(0), ViewState::Empty);
    EXPECT_EQ(f.viewState(1), ViewState::Stored);
    EXPECT_EQ(f.viewState(2), ViewState::Stored);
    EXPECT_EQ(f.viewState(3), ViewState::Empty);
    EXPECT_EQ(f.storedViews(), 28);
    EXPECT_EQ(f.depth.size(), 28u * 16);
    EXPECT_EQ(f.viewDepth(0).size(), 0u);
    EXPECT_EQ(halfToFloat(f.viewDepth(2)[7]), 3.0f);
    EXPECT_EQ(decodeDepth(f)[2 * 16 + 7], 3.0f);
    EXPECT_TRUE(std::isinf(decodeDepth(f)[0 * 16 + 7]));
}

TEST(MissingViews, AreMarkedAndNeverAskedFor) {
    const LightField& lf = matte();
    EncodeOptions o;
    o.codec = Codec::Bc1;
    const int missingPair = facePairIndex(3, 2);  // -Y -> +Y
    o.captured = [&](int g) { return g / 4 != missingPair; };
    std::atomic<int> asked{0}, askedMissing{0};
    const LightFieldFile f = encodeViews(
        lf.box(), lf.resolution(), o, [&](int g, std::span<glm::vec4> rgba, std::span<float>) {
            ++asked;
            askedMissing += g / 4 == missingPair;
            const auto v = lf.view(viewOfGlobalIndex(g, test::uniformGrid(2)));
            std::copy(v.begin(), v.end(), rgba.begin());
        });
    EXPECT_EQ(asked.load(), 116);
    EXPECT_EQ(askedMissing.load(), 0);
    for (int g = 0; g < f.views(); ++g) {
        EXPECT_EQ(f.viewSlots[std::size_t(g)] == kMissingView, g / 4 == missingPair) << g;
    }
    const LightFieldFile back = parseLightFieldFile(serializeLightFieldFile(f), "mem");
    EXPECT_EQ(back.viewSlots, f.viewSlots);
    const LightField d = decodeLightField(back);
    EXPECT_EQ(d.viewState({3, 1, 0, 2}), ViewState::Missing);
    EXPECT_TRUE(allZero(d.view({3, 1, 0, 2})));
    // The ray's nearest angular sample decides coverage: (u, v) = (0.3, 0.8) is sample (0, 1).
    RayCoords c;
    c.m = 3;
    c.n = 2;
    c.uv = {0.3, 0.8};
    c.st = {0.5, 0.5};
    EXPECT_FALSE(d.covers(c));
    c.n = 0;
    EXPECT_TRUE(d.covers(c));
    // Encoding the decoded light field keeps the views missing.
    EXPECT_EQ(encodeLightField(d, Codec::Rgba8).viewSlots, f.viewSlots);
}

TEST(EmptyViews, NoStoredViewAtAllIsOneZeroTile) {
    EncodeOptions o;
    o.codec = Codec::Bc1;
    o.depthDivisor = 2;
    o.captured = [](int g) { return g % 2 == 0; };
    const LightFieldFile f =
        encodeViews(Box{}, {1, 4}, o, [](int, std::span<glm::vec4>, std::span<float>) {});
    EXPECT_EQ(f.storedViews(), 0);
    EXPECT_EQ(f.tilesPerSide, 1);
    EXPECT_EQ(f.layers, 1);
    EXPECT_EQ(f.payload, std::vector<std::byte>(8));
    EXPECT_TRUE(f.depth.empty());
    const LightFieldFile back = parseLightFieldFile(serializeLightFieldFile(f), "mem");
    EXPECT_EQ(back.viewSlots, f.viewSlots);
    EXPECT_EQ(back.depthResolution, 2);
    EXPECT_EQ(back.viewState(0), ViewState::Empty);
    EXPECT_EQ(back.viewState(1), ViewState::Missing);
}

class BadTable : public ::testing::Test {
protected:
    void SetUp() override {
        good = serializeLightFieldFile(matteBc1WithDepth());
        ASSERT_EQ(parseError(good), "");
        table = get64(good, kTableOffset);
    }
    std::vector<std::byte> good;
    std::uint64_t table = 0;
};

TEST_F(BadTable, ChecksumSlotsAndCountsAreChecked) {
    // Views 0 and 1 of pair 0 are stored in slots 0 and 1 (the matte +X -> -X views see the
    // sphere).
    ASSERT_EQ(get32(good, table), 0u);
    ASSERT_EQ(get32(good, table + 4), 1u);
    auto b = good;
    b[table + 4] ^= std::byte{1};
    EXPECT_EQ(parseError(b), "scene.cslf: view table checksum mismatch (corrupt file)");
    b = good;
    put32(b, table, 1);
    put32(b, table + 4, 0);
    fixTableCrc(b);
    EXPECT_EQ(parseError(b),
              "scene.cslf: view table entry 0 is slot 1, expected slot 0 (slots "
              "must be 0, 1, ... in view order, below 88)");
    b = good;
    put32(b, table + 4, 0xFFFFFFFDu);  // neither a slot in range nor empty / missing
    fixTableCrc(b);
    EXPECT_NE(parseError(b).find("view table entry 1 is slot 4294967293, expected slot 1"),
              std::string::npos);
    b = good;
    put32(b, table + 4, kMissingView);  // 87 slots left, but they are numbered 0, 2, 3, ...
    fixTableCrc(b);
    EXPECT_NE(parseError(b).find("view table entry 2 is slot 2, expected slot 1"),
              std::string::npos);
    b = good;
    put32(b, kStoredViews, 87);  // the layout and depth sizes still follow 88
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("depth size"), std::string::npos) << parseError(b);
    b = good;
    put32(b, kStoredViews, 121);
    fixHeaderCrc(b);
    EXPECT_EQ(parseError(b),
              "scene.cslf: stored view count 121 is more than the 120 views of the light field");
}

TEST_F(BadTable, SectionSizesOffsetsAndBackgroundAreChecked) {
    auto b = good;
    put32(b, kTableSize, 476);
    fixHeaderCrc(b);
    EXPECT_EQ(parseError(b), "scene.cslf: view table size 476 is not 4 bytes x 120 views");
    b = good;
    put32(b, kTableOffset, std::uint32_t(table + 4));
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("view table offset"), std::string::npos);
    b = good;
    put32(b, kTableOffset, 4096);  // over the payload
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("is not aligned to 4096 after the payload"), std::string::npos);
    b = good;
    put32(b, kBackground + 4,
          std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN()));
    fixHeaderCrc(b);
    EXPECT_EQ(parseError(b), "scene.cslf: bad background colour (must be finite and >= 0)");
}

TEST(Background, RoundTripsThroughTheHeader) {
    LightFieldFile f = encodeLightField(matte(), Codec::Rgba8);
    f.background = {0.25f, 0.5f, 1.5f};
    const std::vector<std::byte> b = serializeLightFieldFile(f);
    EXPECT_EQ(get32(b, kBackground), std::bit_cast<std::uint32_t>(0.25f));
    EXPECT_EQ(get32(b, kBackground + 8), std::bit_cast<std::uint32_t>(1.5f));
    EXPECT_EQ(parseLightFieldFile(b, "mem").background, f.background);
}

}  // namespace
}  // namespace cslf
