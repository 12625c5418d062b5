// What versions 2 to 5 added to the .cslf file: the environment map (3), files of version 2,
// the scene camera in the header extension (5) and per-face sample grids (3).
#include "cslf/light_field_file.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "cslf/error.h"
#include "format_test_util.h"

namespace cslf::format_test {
namespace {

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
    EXPECT_NE(parseError(b).find("environment map 16x16 is not W x W/2"), std::string::npos)
        << parseError(b);
    b = good;
    put32(b, kEnvHeight, 0x80000008u);  // twice it wraps to 16 in 32 bits: still refused
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("is not W x W/2"), std::string::npos) << parseError(b);
    b = good;
    put32(b, kEnvWidth, 2);
    put32(b, kEnvHeight, 1);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("environment map 2x1 is not W x W/2 with W even, 4..8192"),
              std::string::npos)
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
    EXPECT_NE(parseError(b).find("truncated: the environment map"), std::string::npos)
        << parseError(b);
    b = good;
    put64(b, kEnvOffset, 4096);  // over the payload
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find(
                  "environment offset 4096 is not aligned to 4096 after the other sections"),
              std::string::npos)
        << parseError(b);
    b = good;
    put32(b, kEnvWidth, 0);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("environment section given without an environment width"),
              std::string::npos);
}

// The scene camera (version 5): the header extension, bytes 256..511 with their own CRC.
TEST(RoundTrip, SceneCameraInTheHeaderExtension) {
    LightFieldFile f = encodeLightField(analyticLightField({2, 8}), Codec::Bc1, 2);
    const std::vector<std::byte> none = serializeLightFieldFile(f);
    EXPECT_FALSE(parseLightFieldFile(none, "none.cslf").sceneCamera.has_value());
    EXPECT_EQ(test::get32(none, 12), 768u);  // header_size (versions 7 and 8)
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
    EXPECT_NE(parseError(b).find("scene.cslf: header extension checksum mismatch"),
              std::string::npos)
        << parseError(b);
    EXPECT_NE(edited(256, 7).find("unknown scene camera kind 7"), std::string::npos);
    // byte 400 is inside version 6's display name (388..411), after its NUL
    EXPECT_NE(edited(400, 1).find("display has bytes after its terminating NUL"), std::string::npos)
        << edited(400, 1);
    EXPECT_NE(edited(352 + 4, 0x7FF80000).find("scene camera: shift must be finite"),
              std::string::npos)
        << edited(352 + 4, 0x7FF80000);  // a NaN shift
    EXPECT_NE(edited(260, 0).find("scene camera: width and height must be in 1..16384"),
              std::string::npos);
    EXPECT_NE(edited(344 + 4, 0).find("scene camera: fov_deg must be in (0, 180)"),
              std::string::npos)
        << edited(344 + 4, 0);  // the high word of 37.25: 0 makes a tiny fov
    b = good;
    std::copy(b.begin() + 296, b.begin() + 320, b.begin() + 272);  // eye := target
    test::fixExtensionCrc(b);
    EXPECT_NE(parseError(b).find("scene camera: eye and target coincide"), std::string::npos)
        << parseError(b);
    auto noCamera = none;
    put32(noCamera, 264, 5);  // a height without a camera
    test::fixExtensionCrc(noCamera);
    EXPECT_NE(parseError(noCamera).find("scene camera fields given without a camera"),
              std::string::npos);
    // Version 8 with version 4's header size, and a file that ends inside the extension.
    b = good;
    put32(b, 12, 256);
    fixHeaderCrc(b);
    EXPECT_NE(parseError(b).find("bad header size 256 (version 8 has 768)"), std::string::npos)
        << parseError(b);
    const std::vector<std::byte> cut(good.begin(), good.begin() + 300);
    EXPECT_NE(parseError(cut).find("truncated"), std::string::npos) << parseError(cut);
    // The writer refuses a camera that the reader would refuse.
    f.sceneCamera->fovDeg = 180.0;
    try {
        serializeLightFieldFile(f);
        ADD_FAILURE() << "a 180-degree camera was written";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("scene camera: fov_deg must be in (0, 180)"),
                  std::string::npos)
            << e.what();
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
    for (int face = 0; face < kFaceCount; ++face)
        EXPECT_EQ(back.res.samples(face), res.samples(face));
    const LightField decoded = decodeLightField(back, 2);
    for (int g = 0; g < viewCount(res); g += 7) {
        const ViewId v = viewOfGlobalIndex(g, res);
        const auto a = lf.view(v), d = decoded.view(v);
        for (std::size_t p = 0; p < a.size(); ++p) {
            for (int c = 0; c < 4; ++c) ASSERT_NEAR(d[p][c], a[p][c], 1e-3f * a[p][c] + 1e-7f) << g;
        }
    }
    // A uniform file leaves the bytes zero, as versions 1 and 2 had them.
    const auto uniform =
        serializeLightFieldFile(encodeLightField(analyticLightField({2, 8}), Codec::Rgba8, 2));
    for (std::size_t k = kFaceSamples; k < kFaceSamples + 24; ++k)
        EXPECT_EQ(uniform[k], std::byte{0});

    // Grids the header cannot mean.
    auto bad = bytes;
    put32(bad, kFaceSamples, 7u | (2u << 16));  // Nu = 7 > N = 6
    fixHeaderCrc(bad);
    EXPECT_NE(
        parseError(bad).find("face +X's sample grid 7x2 is not within 1..6 (N) on both sides"),
        std::string::npos)
        << parseError(bad);
    bad = bytes;
    put32(bad, kFaceSamples + 4, 0u | (2u << 16));
    fixHeaderCrc(bad);
    EXPECT_NE(parseError(bad).find("face -X's sample grid 0x2"), std::string::npos)
        << parseError(bad);
    bad = bytes;
    put32(bad, 64, 7);  // N = 7, but no face has 7
    fixHeaderCrc(bad);
    EXPECT_NE(parseError(bad).find("the largest face sample count is 6, N is 7"), std::string::npos)
        << parseError(bad);
}

}  // namespace
}  // namespace cslf::format_test
