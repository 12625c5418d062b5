// Version 8: the baked view section (docs/format.md, "Baked view section"), where the capture
// stored the recorded view transform as a table because the players' OpenColorIO cannot build
// it; its place in the colour origin block, its own version, CRC and checks, and the capture
// directory's table file (docs/capture.md, "Baked view").
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cslf/baked_view.h"
#include "cslf/block_codec.h"
#include "cslf/capture_reader.h"
#include "cslf/error.h"
#include "cslf/light_field_file.h"
#include "test_util.h"

namespace cslf {
namespace {

using test::parseError;
using test::put32;

// File offsets of the section's place (the colour origin block, 512 + 224..243).
constexpr std::size_t kPlaceOffset = 736, kPlaceSize = 744, kPlaceCrc = 752;

const ColourSettings kAces{"sRGB", "ACES 2.0", "None", 0.0f, 1.0f};

// A small table that is no transform at all, so that every value is told apart.
BakedView smallBakedView() {
    BakedView b;
    b.settings = kAces;
    b.bakedWith = "PyOpenColorIO 2.4.2";
    b.table.edge = 3;
    b.table.lowStops = -12.5f;
    b.table.highStops = 10.25f;
    b.table.probeErrorCodes = 0.75f;
    for (int k = 0; k < 27; ++k) b.table.values.emplace_back(0.01f * k, 0.5f, 1.0f - 0.02f * k);
    return b;
}

LightFieldFile bakedFile() {
    LightFieldFile f = encodeLightField(test::analyticLightField({1, 4}), Codec::Rgba16f, 1);
    f.colour = ColourSettings{"sRGB", "ACES 2.0", "None", 1.5f, 1.0f};
    f.bakedView = smallBakedView();
    return f;
}

std::uint64_t sectionOffset(const std::vector<std::byte>& b) {
    return test::get64(b, kPlaceOffset);
}

// After editing the section's bytes: its CRC in the colour origin block, and that block's.
void fixSectionCrc(std::vector<std::byte>& b) {
    const std::uint64_t at = sectionOffset(b), size = test::get64(b, kPlaceSize);
    put32(b, kPlaceCrc, crc32(std::span<const std::byte>(b).subspan(at, size)));
    test::fixColourOriginCrc(b);
}

TEST(BakedView, RoundTripsInVersion8) {
    const LightFieldFile f = bakedFile();
    const std::vector<std::byte> bytes = serializeLightFieldFile(f);
    EXPECT_EQ(test::get32(bytes, 8), 8u);
    const std::uint64_t at = sectionOffset(bytes);
    EXPECT_EQ(at % 4096, 0u);
    EXPECT_EQ(test::get64(bytes, kPlaceSize), 288u + 27u * 12u);
    EXPECT_EQ(at + 288 + 27 * 12, bytes.size());  // the last section
    EXPECT_EQ(test::get32(bytes, at), 1u);        // the section's own version
    EXPECT_EQ(test::get32(bytes, at + 4), 3u);    // edge
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data() + at + 88)), "ACES 2.0");
    const LightFieldFile back = parseLightFieldFile(bytes, "aces.cslf");
    ASSERT_TRUE(back.bakedView.has_value());
    EXPECT_EQ(*back.bakedView, *f.bakedView);
    EXPECT_EQ(back.payload, f.payload);

    const std::filesystem::path file = test::scratchDir() / "aces.cslf";  // and through a file
    writeLightFieldFile(file, f);
    EXPECT_EQ(*readLightFieldFile(file).bakedView, *f.bakedView);

    LightFieldFile plain = f;  // none: the place is zero
    plain.bakedView.reset();
    const std::vector<std::byte> none = serializeLightFieldFile(plain);
    for (std::size_t k = kPlaceOffset; k < kPlaceCrc + 4; ++k) ASSERT_EQ(none[k], std::byte{0});
    EXPECT_FALSE(parseLightFieldFile(none, "plain.cslf").bakedView.has_value());
}

TEST(BakedView, Version7StillReadsAndKeepsThePlaceZero) {
    LightFieldFile f = bakedFile();
    f.bakedView.reset();
    std::vector<std::byte> v7 = serializeLightFieldFile(f);
    test::asVersion(v7, 7);
    const LightFieldFile old = parseLightFieldFile(v7, "v7.cslf");
    EXPECT_EQ(old.formatVersion, 7u);
    EXPECT_FALSE(old.bakedView.has_value());
    EXPECT_EQ(*old.colour, *f.colour);
    put32(v7, kPlaceSize, 300);  // version 7 has no section there: reserved bytes
    test::fixColourOriginCrc(v7);
    EXPECT_EQ(parseError(v7), "scene.cslf: colour origin: reserved bytes are not zero");
}

TEST(BakedView, ReaderNamesTheFileAndTheProblem) {
    const std::vector<std::byte> good = serializeLightFieldFile(bakedFile());
    const std::uint64_t at = sectionOffset(good);

    auto corrupt = good;
    corrupt[at + 300] ^= std::byte{1};
    EXPECT_EQ(parseError(corrupt), "scene.cslf: baked view checksum mismatch (corrupt file)");

    auto version = good;
    put32(version, at, 2);
    fixSectionCrc(version);
    EXPECT_EQ(parseError(version),
              "scene.cslf: unknown baked view section version 2 (this program reads 1)");

    auto edge = good;
    put32(edge, at + 4, 4);
    fixSectionCrc(edge);
    EXPECT_EQ(parseError(edge),
              "scene.cslf: baked view section is 612 bytes, a lattice of edge 4 needs 1056");
    put32(edge, at + 4, 1);
    fixSectionCrc(edge);
    EXPECT_EQ(parseError(edge), "scene.cslf: baked view: lattice edge 1 is not 2..129");

    auto nan = good;
    put32(nan, at + 288 + 12 * 5 + 4, 0x7fc00000u);
    fixSectionCrc(nan);
    EXPECT_EQ(parseError(nan), "scene.cslf: baked view: value 5 is not finite");

    auto stops = good;
    put32(stops, at + 12, std::bit_cast<std::uint32_t>(-20.0f));  // high below low
    fixSectionCrc(stops);
    EXPECT_NE(parseError(stops).find("scene.cslf: baked view: shaper stops -12.5"),
              std::string::npos)
        << parseError(stops);

    auto name = good;  // the view's name without its NUL
    std::fill(name.begin() + std::ptrdiff_t(at + 88), name.begin() + std::ptrdiff_t(at + 152),
              std::byte{'x'});
    fixSectionCrc(name);
    EXPECT_EQ(parseError(name), "scene.cslf: baked view name is not NUL-terminated");

    auto reserved = good;
    reserved[at + 283] = std::byte{1};
    fixSectionCrc(reserved);
    EXPECT_EQ(parseError(reserved), "scene.cslf: baked view: reserved bytes are not zero");

    auto place = good;  // not on a 4096 boundary
    test::put64(place, kPlaceOffset, at - 8);
    test::fixColourOriginCrc(place);
    EXPECT_EQ(parseError(place), "scene.cslf: baked view offset " + std::to_string(at - 8) +
                                     " is not aligned to 4096 after the other sections");
    auto sizeless = good;
    test::put64(sizeless, kPlaceSize, 0);
    test::fixColourOriginCrc(sizeless);
    EXPECT_EQ(parseError(sizeless), "scene.cslf: baked view section given without a size");
    auto huge = good;
    test::put64(huge, kPlaceSize, 1ull << 40);
    test::fixColourOriginCrc(huge);
    EXPECT_NE(parseError(huge).find("scene.cslf: baked view section size 1099511627776 is not"),
              std::string::npos)
        << parseError(huge);
}

TEST(BakedView, WriterRefusesATableOfAnotherView) {
    LightFieldFile f = bakedFile();
    f.colour->view = "AgX";
    try {
        serializeLightFieldFile(f);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "light field file: the baked view 'ACES 2.0' is not the recorded view transform");
    }
    f = bakedFile();
    f.bakedView->table.values.pop_back();
    EXPECT_THROW(serializeLightFieldFile(f), Error);
}

// The capture directory's table: its entry in the manifest, checked for size and SHA-256.
TEST(BakedView, CaptureTableIsCheckedAgainstTheManifest) {
    const std::filesystem::path dir = test::scratchDir() / "capture";
    const LightField lf = test::analyticLightField({1, 4});
    std::filesystem::create_directories(dir);
    nlohmann::json cm = {{"display_device", "sRGB"},
                         {"view_transform", "ACES 2.0"},
                         {"look", "None"},
                         {"exposure", 0.0},
                         {"gamma", 1.0},
                         {"ocio_profile_version", "2.4"}};
    cm["baked_view"] = writeCaptureBakedView(dir, smallBakedView());
    writeCapture(dir, lf, {}, true, {{"render", {{"colour_management", cm}}}});
    const Capture cap = openCapture(dir);
    ASSERT_TRUE(cap.bakedView.has_value());
    EXPECT_EQ(*cap.bakedView, smallBakedView());

    const std::filesystem::path table = dir / "baked_view.f32";
    const auto openError = [&] {
        try {
            openCapture(dir);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    std::filesystem::resize_file(table, 27 * 12 - 4);
    EXPECT_EQ(openError(), table.string() +
                               ": the baked view table is 320 bytes; a lattice of edge 3 has 324 "
                               "(edge^3 RGB float32)");
    writeCaptureBakedView(dir, smallBakedView());
    {
        std::fstream f(table, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(7);
        f.put('\x55');
    }
    EXPECT_EQ(openError(), table.string() +
                               ": the baked view table's SHA-256 is not the manifest's (corrupt "
                               "or replaced)");
    std::filesystem::remove(table);
    EXPECT_EQ(openError(), table.string() + ": the baked view table is missing");
}

}  // namespace
}  // namespace cslf
