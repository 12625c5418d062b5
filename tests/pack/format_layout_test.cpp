// The .cslf atlas layout: the formula, and every view in its slot's tile.
#include "cslf/light_field_file.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "cslf/error.h"
#include "format_test_util.h"

namespace cslf::format_test {
namespace {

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
    EXPECT_THROW(chooseAtlasLayout({64, 4096}, viewCount({64, 4096})),
                 Error);  // 122880 views, 4 per layer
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
                const std::byte* p =
                    f.payload.data() + ((std::size_t(tileRow) * 8 + std::size_t(y)) * side +
                                        std::size_t(tileCol) * 8 + std::size_t(x)) *
                                           4;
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

}  // namespace
}  // namespace cslf::format_test
