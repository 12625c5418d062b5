// Version 6: the colour encoding of rgba8 / bc1 (log2 keeps highlights above 1) and the scene's
// colour management in the header extension (docs/format.md), and the reader's checks.
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cslf/colour_encoding.h"
#include "cslf/colour_origin.h"
#include "cslf/error.h"
#include "cslf/light_field_file.h"
#include "test_util.h"

namespace cslf {
namespace {

using test::fixExtensionCrc;
using test::fixHeaderCrc;
using test::parseError;
using test::put32;

// A light field of one grey ramp per view, from 0 up to `top` scene-linear, every view stored.
LightFieldFile rampFile(Codec codec, ColourEncoding encoding, Log2Range range, float top) {
    const Resolution res{1, 8};
    EncodeOptions o;
    o.codec = codec;
    o.threads = 1;
    o.colourEncoding = encoding;
    o.log2Range = range;
    const Box box{{0, 0, 0}, {1, 1, 1}};
    return encodeViews(box, res, o, [&](int, std::span<glm::vec4> rgba, std::span<float>) {
        for (std::size_t p = 0; p < rgba.size(); ++p) {
            const float v = top * float(p) / float(rgba.size() - 1);
            rgba[p] = glm::vec4(v, 0.5f * v, 0.25f * v, 1.0f);
        }
    });
}

TEST(ColourEncoding, Log2CurveCodesAndItsDecode) {
    const Log2Range r = log2RangeForWhite(16.0f);
    const TexelCurve t = TexelCurve::log2(r);
    EXPECT_EQ(t.decode8(0), 0.0f);             // 0 exactly: transparent black stays empty
    EXPECT_NEAR(t.decode8(255), 16.0f, 1e-4);  // white
    EXPECT_EQ(t.encode8(0.0f), 0);
    EXPECT_EQ(t.encode8(-1.0f), 0);
    EXPECT_EQ(t.encode8(std::nanf("")), 0);
    EXPECT_EQ(t.encode8(1e6f), 255);
    // every code round-trips, and a value's code decodes within half a step of the curve:
    // 12 stops over 255 steps, 1.6 % of the value
    for (int k = 0; k < 256; ++k) EXPECT_EQ(t.encode8(t.decode8(std::uint8_t(k))), k) << k;
    for (float v : {0.01f, 0.18f, 1.0f, 1.2f, 8.0f, 15.0f}) {
        EXPECT_NEAR(t.decode8(t.encode8(v)), v, 0.017 * v + 1e-5) << v;
    }
}

TEST(ColourEncoding, Log2KeepsHighlightsThatSrgbClips) {
    const Log2Range r = log2RangeForWhite(16.0f);
    for (Codec codec : {Codec::Rgba8, Codec::Bc1}) {
        const LightField srgb = decodeLightField(rampFile(codec, ColourEncoding::Srgb, {}, 12.0f));
        const LightField log = decodeLightField(rampFile(codec, ColourEncoding::Log2, r, 12.0f));
        const auto a = srgb.view({0, 0, 0, 1}), b = log.view({0, 0, 0, 1});
        float srgbMax = 0.0f, logMax = 0.0f;
        for (std::size_t p = 0; p < a.size(); ++p) {
            srgbMax = std::max(srgbMax, a[p].r);
            logMax = std::max(logMax, b[p].r);
        }
        EXPECT_EQ(srgbMax, 1.0f) << codecName(codec);
        // BC1's 5-bit endpoints: about a quarter stop per step in red
        EXPECT_NEAR(logMax, 12.0f, codec == Codec::Bc1 ? 0.2 * 12.0 : 0.017 * 12.0)
            << codecName(codec);
    }
}

TEST(ColourEncoding, FieldsRoundTrip) {
    LightFieldFile f = rampFile(Codec::Bc1, ColourEncoding::Log2, {-8.0f, 4.25f}, 12.0f);
    f.colour = ColourSettings{"sRGB", "AgX", "AgX - Punchy", 0.75f, 1.25f};
    const std::vector<std::byte> bytes = serializeLightFieldFile(f);
    EXPECT_EQ(test::get32(bytes, 8), 8u);
    EXPECT_EQ(test::get32(bytes, 368), 1u);                           // colour_encoding
    EXPECT_EQ(std::bit_cast<float>(test::get32(bytes, 376)), 4.25f);  // log2 high
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(bytes.data() + 412)), "AgX");  // view
    const LightFieldFile back = parseLightFieldFile(bytes, "agx.cslf");
    EXPECT_EQ(back.colourEncoding, ColourEncoding::Log2);
    EXPECT_EQ(back.log2Range, (Log2Range{-8.0f, 4.25f}));
    ASSERT_TRUE(back.colour.has_value());
    EXPECT_EQ(*back.colour, *f.colour);

    // Nothing recorded: all colour bytes zero, read as none (shown as Standard).
    const std::vector<std::byte> plain =
        serializeLightFieldFile(rampFile(Codec::Rgba8, ColourEncoding::Srgb, {}, 1.0f));
    for (std::size_t at = 352; at < 508; ++at) ASSERT_EQ(plain[at], std::byte{0}) << at;
    EXPECT_FALSE(parseLightFieldFile(plain, "plain.cslf").colour.has_value());

    // Version 5 has no colour fields: sRGB codes, none recorded, and its bytes 352.. zero.
    auto v5 = plain;
    test::asVersion(v5, 5);
    const LightFieldFile old = parseLightFieldFile(v5, "v5.cslf");
    EXPECT_EQ(old.formatVersion, 5u);
    EXPECT_EQ(old.colourEncoding, ColourEncoding::Srgb);
    EXPECT_FALSE(old.colour.has_value());
    auto v5bad = bytes;
    put32(v5bad, 8, 5);
    put32(v5bad, 12, 512);
    fixHeaderCrc(v5bad);
    EXPECT_NE(parseError(v5bad).find("scene.cslf: header extension bytes 112..251 are not zero"),
              std::string::npos)
        << parseError(v5bad);

    // The writer refuses names the reader could not read back, and log2 for rgba16f.
    f.colour->look = std::string(56, 'x');
    try {
        serializeLightFieldFile(f);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()), "light field file: look '" + std::string(56, 'x') +
                                             "' is longer than 55 bytes of UTF-8");
    }
    EXPECT_THROW(rampFile(Codec::Rgba16f, ColourEncoding::Log2, {-8.0f, 4.0f}, 1.0f), Error);
}

TEST(ColourEncoding, ReaderRefusesBadColourFields) {
    LightFieldFile f = rampFile(Codec::Bc1, ColourEncoding::Log2, {-8.0f, 4.0f}, 4.0f);
    f.colour = ColourSettings{"sRGB", "Filmic", "None", 0.0f, 1.0f};
    const std::vector<std::byte> good = serializeLightFieldFile(f);
    ASSERT_EQ(parseError(good), "");
    const auto edited = [&](std::size_t at, std::uint32_t v) {
        auto e = good;
        put32(e, at, v);
        fixExtensionCrc(e);
        return parseError(e);
    };
    const auto f32 = [](float v) { return std::bit_cast<std::uint32_t>(v); };
    EXPECT_EQ(edited(368, 7), "scene.cslf: unknown colour encoding 7");
    EXPECT_EQ(edited(352, 1),
              "scene.cslf: scene camera fields given without a camera");  // the shift
    EXPECT_NE(
        edited(372, f32(5.0f)).find("log2 colour range [5.000000, 4.000000] is not low < high"),
        std::string::npos)
        << edited(372, f32(5.0f));
    EXPECT_NE(edited(376, f32(std::nanf(""))).find("is not low < high within [-24, 24]"),
              std::string::npos);
    EXPECT_NE(edited(380, f32(40.0f)).find("exposure 40.000000 or gamma 1.000000 out of range"),
              std::string::npos)
        << edited(380, f32(40.0f));
    EXPECT_NE(edited(384, f32(0.0f)).find("out of range"), std::string::npos);
    const auto named = [&](const std::string& view) {  // the 40 bytes of the view's name
        auto e = good;
        std::fill(e.begin() + 412, e.begin() + 452, std::byte{0});
        std::memcpy(e.data() + 412, view.data(), view.size());
        fixExtensionCrc(e);
        return parseError(e);
    };
    EXPECT_EQ(named(std::string(40, 'A')), "scene.cslf: view transform is not NUL-terminated");
    EXPECT_EQ(named(std::string("AgX\0X", 5)),
              "scene.cslf: view transform has bytes after its terminating NUL");
    EXPECT_EQ(named("F\xff"), "scene.cslf: view transform is not UTF-8");
    EXPECT_EQ(named("\xc0\xaf"), "scene.cslf: view transform is not UTF-8");  // overlong '/'
    EXPECT_EQ(named("F\xc3\xa9"), "");                                        // "Fé"
    // a range without log2, and colour fields without a view transform
    auto srgb = serializeLightFieldFile(rampFile(Codec::Bc1, ColourEncoding::Srgb, {}, 1.0f));
    put32(srgb, 376, f32(4.0f));
    fixExtensionCrc(srgb);
    EXPECT_EQ(parseError(srgb), "scene.cslf: log2 colour range given without the log2 encoding");
    put32(srgb, 376, 0);
    put32(srgb, 388, 0x42475273u);  // "sRGB" without a view
    fixExtensionCrc(srgb);
    EXPECT_EQ(parseError(srgb),
              "scene.cslf: colour management fields given without a view transform");
    // log2 in an rgba16f file
    auto half = serializeLightFieldFile(rampFile(Codec::Rgba16f, ColourEncoding::Srgb, {}, 1.0f));
    put32(half, 368, 1);
    put32(half, 372, f32(-8.0f));
    put32(half, 376, f32(4.0f));
    fixExtensionCrc(half);
    EXPECT_EQ(parseError(half),
              "scene.cslf: the log2 colour encoding is for rgba8 and bc1, not rgba16f (linear)");
}

// Version 7: the colour origin block (bytes 512..767): the config's SHA-256, name and
// description and the Blender build round-trip; version 6 files (512-byte header) still read,
// as recording none; the reader's checks name the problem.
TEST(ColourOrigin, RoundTripsAndVersion6StillReads) {
    LightFieldFile f = rampFile(Codec::Bc1, ColourEncoding::Log2, {-8.0f, 4.0f}, 4.0f);
    f.colour = ColourSettings{"sRGB", "AgX", "None", 0.0f, 1.0f};
    const std::string sha = "6a3ebdc460f052419c87c3ecba049c2ee578e19494995ac20fd4c99286c63998";
    // a description longer than its 63 bytes is cut before a whole character ("é": 2 bytes)
    f.colourOrigin = ColourOrigin{sha, "", std::string(62, 'd') + "\xc3\xa9" + "tail",
                                  "5.0.1 (build a3db93c5b259)"};
    const std::vector<std::byte> bytes = serializeLightFieldFile(f);
    EXPECT_EQ(test::get32(bytes, 12), 768u);
    EXPECT_EQ(bytes[512], std::byte{0x6a});
    EXPECT_EQ(bytes[543], std::byte{0x98});
    const LightFieldFile back = parseLightFieldFile(bytes, "origin.cslf");
    ASSERT_TRUE(back.colourOrigin.has_value());
    EXPECT_EQ(back.colourOrigin->configSha256, sha);
    EXPECT_EQ(back.colourOrigin->configDescription, std::string(62, 'd'));
    EXPECT_EQ(back.colourOrigin->blenderBuild, "5.0.1 (build a3db93c5b259)");
    EXPECT_EQ(back.payload, f.payload);

    auto v6 = bytes;  // as a version-6 writer leaves it: the block zero, not read
    test::asVersion(v6, 6);
    const LightFieldFile old = parseLightFieldFile(v6, "v6.cslf");
    EXPECT_EQ(old.formatVersion, 6u);
    EXPECT_FALSE(old.colourOrigin.has_value());
    EXPECT_EQ(*old.colour, *f.colour);

    auto corrupt = bytes;
    corrupt[600] ^= std::byte{1};
    EXPECT_EQ(parseError(corrupt), "scene.cslf: colour origin checksum mismatch (corrupt file)");
    auto named = bytes;  // a build name without its NUL
    std::fill(named.begin() + 672, named.begin() + 736, std::byte{'x'});
    test::fixColourOriginCrc(named);
    EXPECT_EQ(parseError(named), "scene.cslf: Blender build is not NUL-terminated");
    auto reserved = bytes;
    reserved[760] = std::byte{1};  // 756..763: reserved (736..755 place the baked view)
    test::fixColourOriginCrc(reserved);
    EXPECT_EQ(parseError(reserved), "scene.cslf: colour origin: reserved bytes are not zero");
    auto noHash = bytes;
    std::fill(noHash.begin() + 512, noHash.begin() + 544, std::byte{0});
    test::fixColourOriginCrc(noHash);
    EXPECT_EQ(parseError(noHash), "scene.cslf: colour origin: names without the config's SHA-256");

    f.colourOrigin->configSha256 = "not a hash";
    try {
        serializeLightFieldFile(f);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()),
                  "light field file: the OpenColorIO config's SHA-256 "
                  "'not a hash' is not 64 lowercase hex digits");
    }
}

TEST(ColourOrigin, Sha256OfAFileIsTheStandardOne) {
    const std::filesystem::path p = std::filesystem::temp_directory_path() / "cslf_sha256.txt";
    { std::ofstream(p, std::ios::binary) << "abc"; }
    EXPECT_EQ(sha256OfFile(p), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    {
        std::ofstream(p, std::ios::binary) << std::string(1000, 'a');  // several blocks
    }
    EXPECT_EQ(sha256OfFile(p), "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
    std::filesystem::remove(p);
    EXPECT_THROW(sha256OfFile(p), Error);
}

}  // namespace
}  // namespace cslf
