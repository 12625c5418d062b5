// cslf-pack end to end: synthetic capture -> pack -> info -> unpack, and every bad input exits
// 1 with a message naming the file and the problem, leaving no output file behind.
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "cslf/baked_view.h"
#include "cslf/block_codec.h"
#include "cslf/capture_reader.h"
#include "cslf/error.h"
#include "test_util.h"

namespace cslf {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using test::analyticLightField;
using test::scratchDir;

constexpr Resolution kRes{2, 8};

using Result = test::CommandResult;

Result runPack(const std::string& args) { return test::runCommand(CSLF_PACK_EXE, args); }

std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string());
    s.push_back('\'');
    return s;
}

fs::path makeCapture(const fs::path& dir) {
    const LightField& lf = analyticLightField(kRes);
    writeCapture(dir, lf, test::syntheticDepth(lf), true);
    return dir;
}

std::size_t entries(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
    return n;
}

std::string infoField(const std::string& info, const std::string& key) {
    const std::regex re("(^|\n)" + key + ": ([^\n]*)");
    std::smatch m;
    return std::regex_search(info, m, re) ? m[2].str() : "<missing " + key + ">";
}

TEST(Cli, PackInfoUnpackRoundTripPerCodec) {
    const fs::path dir = scratchDir();
    const fs::path cap = makeCapture(dir / "capture");
    const LightField& lf = analyticLightField(kRes);
    for (const char* codec : {"bc1", "rgba8", "rgba16f"}) {
        const fs::path out = dir / (std::string(codec) + ".cslf");
        Result r =
            runPack(q(cap) + " -o " + q(out) + " --codec " + codec + " --threads 2 --depth full");
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_NE(r.output.find("Mpixel/s"), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("packed 120 views of 8x8"), std::string::npos) << r.output;
        EXPECT_NE(
            r.output.find("views: 96 stored, 24 empty (not stored), 0 missing (not captured)\n"),
            std::string::npos)
            << r.output;
        EXPECT_NE(r.output.find("\nsaved "), std::string::npos) << r.output;

        r = runPack("info " + q(out));
        ASSERT_EQ(r.status, 0) << r.output;
        EXPECT_EQ(infoField(r.output, "angular resolution \\(N\\)"), "2");
        EXPECT_EQ(infoField(r.output, "spatial resolution \\(W\\)"), "8");
        EXPECT_EQ(infoField(r.output, "views"), "120");
        EXPECT_EQ(infoField(r.output, "codec").rfind(codec, 0), 0u) << r.output;
        // The glossy scene at N = 2 has 24 empty views: 96 stored in 10 x 10 tiles.
        EXPECT_EQ(infoField(r.output, "format")
                      .rfind("cslf version 8, " + std::to_string(fs::file_size(out)) + " bytes", 0),
                  0u)
            << r.output;
        EXPECT_EQ(infoField(r.output, "stored views \\(S\\)"), "96");
        EXPECT_EQ(infoField(r.output, "empty views"), "24");
        EXPECT_EQ(infoField(r.output, "missing views"), "0");
        EXPECT_EQ(infoField(r.output, "background"), "0 0 0");
        EXPECT_EQ(infoField(r.output, "tiles per side \\(T\\)"), "10");
        EXPECT_EQ(infoField(r.output, "layers \\(L\\)"), "1 of 80x80 texels");
        EXPECT_EQ(infoField(r.output, "depth"), "8x8 per view, half float, 12288 bytes");
        EXPECT_EQ(infoField(r.output, "environment"), "none (the background colour)");
        EXPECT_EQ(infoField(r.output, "box center"), "0 0 0");
        EXPECT_EQ(infoField(r.output, "box half_extents"), "1 1 1");
        EXPECT_EQ(infoField(r.output, "checksums"), "ok");

        const fs::path un = dir / (std::string("unpacked_") + codec);
        r = runPack("unpack " + q(out) + " -o " + q(un) + " --png");
        ASSERT_EQ(r.status, 0) << r.output;
        const LightFieldFile file = readLightFieldFile(out);
        const LightField decoded = decodeLightField(file);
        const LightField unpacked = readCapture(un);  // also proves it is a valid capture
        EXPECT_TRUE(fs::exists(un / "views" / "m0_i0_j0_n1.png"));
        const Capture c = openCapture(un);
        EXPECT_TRUE(c.hasDepth);
        std::vector<glm::vec4> rgba(64);
        std::vector<float> depth(64);
        CaptureStats stats;
        const std::vector<float> truthDepth = test::syntheticDepth(lf);
        for (int g = 0; g < 120; ++g) {
            const ViewId id = viewOfGlobalIndex(g, test::uniformGrid(2));
            const auto a = decoded.view(id), b = unpacked.view(id);
            for (std::size_t p = 0; p < 64; ++p) ASSERT_EQ(a[p], b[p]) << codec << g << " " << p;
            readCaptureView(c, g, rgba, depth, {}, stats);
            for (std::size_t p = 0; p < 64; ++p) {
                const float t = truthDepth[std::size_t(g) * 64 + p];
                if (std::isinf(t)) {
                    ASSERT_TRUE(std::isinf(depth[p]));
                } else {
                    ASSERT_NEAR(depth[p], t, t * 1e-3f);
                }
            }
        }
        const double db = psnr(test::asImage(lf), test::asImage(unpacked));
        EXPECT_GT(db, std::string(codec) == "bc1" ? 30.0 : 50.0) << codec;
    }
    // The default command and codec: `cslf-pack DIR -o F` is bc1.
    const fs::path def = dir / "default.cslf";
    ASSERT_EQ(runPack(q(cap) + " -o " + q(def)).status, 0);
    EXPECT_EQ(readLightFieldFile(def).codec, Codec::Bc1);
    ASSERT_EQ(runPack("pack " + q(cap) + " -o " + q(dir / "nodepth.cslf") + " --depth none").status,
              0);
    EXPECT_EQ(readLightFieldFile(dir / "nodepth.cslf").depthResolution, 0);
    ASSERT_EQ(
        runPack(q(cap) + " -o " + q(dir / "quarter.cslf") + " --depth quarter --bc1-encoder stb")
            .status,
        0);
    EXPECT_EQ(readLightFieldFile(dir / "quarter.cslf").depthResolution, 2);
    ASSERT_EQ(runPack(q(cap) + " -o " + q(dir / "default.cslf")).status, 0);
    EXPECT_EQ(readLightFieldFile(dir / "default.cslf").depthResolution, 4);  // auto: W/2
    // --filter-views: the same views and depth, the colour filtered (view_filter_test.cpp
    // measures what it does), which it says
    const Result filtered =
        runPack(q(cap) + " -o " + q(dir / "filtered.cslf") + " --codec rgba16f --filter-views");
    ASSERT_EQ(filtered.status, 0) << filtered.output;
    EXPECT_NE(filtered.output.find("cross-view filter: "), std::string::npos) << filtered.output;
    ASSERT_EQ(runPack(q(cap) + " -o " + q(dir / "plain.cslf") + " --codec rgba16f").status, 0);
    const LightFieldFile a = readLightFieldFile(dir / "filtered.cslf");
    const LightFieldFile b = readLightFieldFile(dir / "plain.cslf");
    EXPECT_EQ(a.views(), b.views());
    EXPECT_EQ(a.depthBlocks, b.depthBlocks);
    EXPECT_NE(a.payload, b.payload);
}

// Runs cslf-pack expecting failure: exit 1, `file` and `problem` in the message, and no
// output file (nor temporary) in the output directory.
void expectPackFails(const std::string& args, const fs::path& outDir, const std::string& file,
                     const std::string& problem) {
    const std::size_t before = fs::exists(outDir) ? entries(outDir) : 0;
    const Result r = runPack(args);
    EXPECT_EQ(r.status, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("cslf-pack: error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(file), std::string::npos) << "want file " << file << ":\n" << r.output;
    EXPECT_NE(r.output.find(problem), std::string::npos) << "want " << problem << ":\n" << r.output;
    if (fs::exists(outDir)) {
        EXPECT_EQ(entries(outDir), before) << args;
    }
}

TEST(Cli, EnvironmentMapIsPackedShownAndUnpacked) {
    const fs::path dir = scratchDir();
    const fs::path cap = makeCapture(dir / "capture");
    writeEnvironmentExr(cap / "environment.exr", analyticSky(32));
    std::ifstream in(cap / "manifest.json");
    json man = json::parse(in);
    in.close();
    man["environment"] = {{"file", "environment.exr"}, {"width", 32}, {"height", 16}};
    std::ofstream(cap / "manifest.json") << man.dump(1);

    Result r = runPack(q(cap) + " -o " + q(dir / "sky.cslf") + " --codec rgba8");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("environment map 32x16, RGB half float, 3.0 KiB"), std::string::npos)
        << r.output;
    r = runPack("info " + q(dir / "sky.cslf"));
    EXPECT_EQ(infoField(r.output, "environment"),
              "32x16 equirectangular, RGB half float, 3072 bytes")
        << r.output;
    const LightFieldFile f = readLightFieldFile(dir / "sky.cslf");
    const EnvironmentMap packed = decodeEnvironment(f), sky = analyticSky(32);
    for (std::size_t k = 0; k < sky.texels.size(); ++k) {
        for (int c = 0; c < 3; ++c)
            ASSERT_NEAR(packed.texels[k][c], sky.texels[k][c], 1e-3f * sky.texels[k][c]);
    }
    // Unpacked, it is a capture again, and packs into the same file.
    ASSERT_EQ(runPack("unpack " + q(dir / "sky.cslf") + " -o " + q(dir / "un")).status, 0);
    ASSERT_TRUE(fs::exists(dir / "un" / "environment.exr"));
    ASSERT_EQ(runPack(q(dir / "un") + " -o " + q(dir / "again.cslf") + " --codec rgba8").status, 0);
    EXPECT_EQ(readLightFieldFile(dir / "again.cslf").environment, f.environment);
}

// The scene camera: from the manifest's "scene.camera" into the file (version 5), shown by
// info, written back by unpack; a bad one fails with the manifest named.
TEST(Cli, SceneCameraIsPackedShownAndUnpacked) {
    const fs::path dir = scratchDir();
    const fs::path cap = makeCapture(dir / "capture");
    ASSERT_EQ(runPack(q(cap) + " -o " + q(dir / "none.cslf")).status, 0);
    EXPECT_EQ(infoField(runPack("info " + q(dir / "none.cslf")).output, "scene camera"), "none");
    json man;
    std::ifstream(cap / "manifest.json") >> man;
    const json camera = {{"eye", {0.5, -4.0, 0.25}},
                         {"target", {0.0, 0.0, 0.125}},
                         {"up", {0.0, 0.0, 1.0}},
                         {"fov_deg", 37.5},
                         {"width", 320},
                         {"height", 240}};
    man["scene"] = {{"name", "Scene"}, {"camera", camera}};
    std::ofstream(cap / "manifest.json") << man.dump(1);
    const fs::path out = dir / "camera.cslf";
    Result r = runPack(q(cap) + " -o " + q(out));
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string shown = "eye 0.5 -4 0.25, target 0 0 0.125, up 0 0 1, fov 37.5 deg, 320x240";
    EXPECT_EQ(infoField(r.output, "scene camera"), shown) << r.output;
    EXPECT_EQ(infoField(runPack("info " + q(out)).output, "scene camera"), shown);
    ASSERT_EQ(runPack("unpack " + q(out) + " -o " + q(dir / "unpacked")).status, 0);
    json back;
    std::ifstream(dir / "unpacked" / "manifest.json") >> back;
    EXPECT_EQ(back["scene"]["camera"], camera) << back.dump(1);
    ASSERT_EQ(runPack(q(dir / "unpacked") + " -o " + q(dir / "again.cslf")).status, 0);
    EXPECT_EQ(infoField(runPack("info " + q(dir / "again.cslf")).output, "scene camera"), shown);

    man["scene"]["camera"]["fov_deg"] = 0;
    std::ofstream(cap / "manifest.json") << man.dump(1);
    expectPackFails(q(cap) + " -o " + q(dir / "bad" / "bad.cslf"), dir / "bad",
                    (cap / "manifest.json").string(),
                    "\"scene.camera\": fov_deg must be in (0, 180)");
}

// The colour management: from the manifest's "render.colour_management" into the file
// (version 6) with log2 codes for a view transform other than Standard, shown by info, written
// back by unpack; --colour-encoding srgb keeps the old codes; a bad field names the manifest.
TEST(Cli, ColourManagementIsPackedShownAndUnpacked) {
    const fs::path dir = scratchDir();
    const fs::path cap = makeCapture(dir / "capture");
    Result r = runPack(q(cap) + " -o " + q(dir / "none.cslf"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(infoField(r.output, "colour"),
              "sRGB codes of [0, 1], no view transform recorded (shown as Standard)");
    json man;
    std::ifstream(cap / "manifest.json") >> man;
    man["render"] = {{"colour_management",
                      {{"display_device", "sRGB"},
                       {"view_transform", "Filmic"},
                       {"look", "Medium High Contrast"},
                       {"exposure", 0.5},
                       {"gamma", 1.0},
                       {"ocio_config", "/nowhere/config.ocio"}}}};
    std::ofstream(cap / "manifest.json") << man.dump(1);
    const fs::path out = dir / "filmic.cslf";
    r = runPack(q(cap) + " -o " + q(out) + " --log2-white 16");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string shown =
        "log2 codes over [-8, 4.00035238] stops (white 16), view transform "
        "Filmic, look Medium High Contrast, exposure +0.5 EV, gamma 1, "
        "display sRGB; its OpenColorIO config not recorded";
    EXPECT_EQ(infoField(r.output, "colour"), shown) << r.output;
    EXPECT_EQ(infoField(runPack("info " + q(out)).output, "colour"), shown);
    ASSERT_EQ(runPack("unpack " + q(out) + " -o " + q(dir / "unpacked")).status, 0);
    json back;
    std::ifstream(dir / "unpacked" / "manifest.json") >> back;
    EXPECT_EQ(back["render"]["colour_management"]["view_transform"], "Filmic") << back.dump(1);
    r = runPack(q(dir / "unpacked") + " -o " + q(dir / "again.cslf") + " --log2-white 16");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(infoField(r.output, "colour"), shown);
    r = runPack(q(cap) + " -o " + q(dir / "srgb.cslf") + " --colour-encoding srgb");
    EXPECT_EQ(infoField(r.output, "colour").rfind("sRGB codes of [0, 1], view transform Filmic", 0),
              0u)
        << r.output;
    r = runPack(q(cap) + " -o " + q(dir / "half.cslf") + " --codec rgba16f --colour-encoding log2");
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("--colour-encoding log2 is for rgba8 and bc1; rgba16f stays linear"),
              std::string::npos)
        << r.output;

    // the config's identity (format version 7): packed, shown, unpacked, packed again
    const std::string sha = std::string(32, 'a') + std::string(32, '0');
    auto& cm = man["render"]["colour_management"];
    cm["ocio_config_sha256"] = sha;
    cm["ocio_config_name"] = "";
    cm["ocio_config_description"] = "RRT version ut33";
    cm["blender_build"] = "3.4.1 (build 55485cb379f7)";
    std::ofstream(cap / "manifest.json") << man.dump(1);
    const std::string identified = shown.substr(0, shown.find(';')) +
                                   "; OpenColorIO config 'RRT version ut33' sha256 " + sha +
                                   " of Blender 3.4.1 (build 55485cb379f7)";
    r = runPack(q(cap) + " -o " + q(dir / "known.cslf") + " --log2-white 16");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(infoField(r.output, "colour"), identified) << r.output;
    ASSERT_EQ(runPack("unpack " + q(dir / "known.cslf") + " -o " + q(dir / "known")).status, 0);
    r = runPack(q(dir / "known") + " -o " + q(dir / "known2.cslf") + " --log2-white 16");
    EXPECT_EQ(infoField(r.output, "colour"), identified) << r.output;
    cm["ocio_config_sha256"] = "ABC";
    std::ofstream(cap / "manifest.json") << man.dump(1);
    expectPackFails(q(cap) + " -o " + q(dir / "badsha" / "bad.cslf"), dir / "badsha",
                    (cap / "manifest.json").string(),
                    "\"render.colour_management.ocio_config_sha256\" must be 64 lowercase hex "
                    "digits, got 'ABC'");
    cm.erase("ocio_config_sha256");

    man["render"]["colour_management"]["exposure"] = "bright";
    std::ofstream(cap / "manifest.json") << man.dump(1);
    expectPackFails(q(cap) + " -o " + q(dir / "bad" / "bad.cslf"), dir / "bad",
                    (cap / "manifest.json").string(),
                    "\"render.colour_management.exposure\" must be a finite number, got "
                    "string \"bright\"");
}

// A view transform baked at capture (format version 8): packed from the capture's
// baked_view.f32, shown by info, written back by unpack and packed again alike; a table that
// is not the manifest's names the file.
TEST(Cli, BakedViewIsPackedShownUnpackedAndChecked) {
    const fs::path dir = scratchDir();
    const fs::path cap = makeCapture(dir / "capture");
    BakedView baked;
    baked.settings = {"sRGB", "ACES 2.0", "None", 0.0f, 1.0f};
    baked.bakedWith = "PyOpenColorIO 2.4.2";
    baked.table.edge = 3;
    baked.table.lowStops = -12.5f;
    baked.table.highStops = 10.5f;
    baked.table.probeErrorCodes = 3.75f;
    for (int k = 0; k < 27; ++k) baked.table.values.emplace_back(k / 26.0f);
    json man;
    std::ifstream(cap / "manifest.json") >> man;
    man["render"] = {{"colour_management",
                      {{"display_device", "sRGB"},
                       {"view_transform", "ACES 2.0"},
                       {"look", "None"},
                       {"exposure", 0.0},
                       {"gamma", 1.0},
                       {"baked_view", writeCaptureBakedView(cap, baked)}}}};
    std::ofstream(cap / "manifest.json") << man.dump(1);
    const std::string shown =
        "ACES 2.0 (display sRGB, look None, gamma 1), 3^3 table on log2 stops [-12.5, 10.5], "
        "baked by PyOpenColorIO 2.4.2, 3.75 codes from it (99.9th percentile), 324 bytes";
    Result r = runPack(q(cap) + " -o " + q(dir / "aces.cslf") + " --codec rgba16f");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(infoField(r.output, "baked view"), shown) << r.output;
    EXPECT_EQ(infoField(runPack("info " + q(dir / "aces.cslf")).output, "baked view"), shown);
    ASSERT_EQ(runPack("unpack " + q(dir / "aces.cslf") + " -o " + q(dir / "unpacked")).status, 0);
    r = runPack(q(dir / "unpacked") + " -o " + q(dir / "again.cslf") + " --codec rgba16f");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(infoField(r.output, "baked view"), shown) << r.output;
    EXPECT_EQ(*readLightFieldFile(dir / "again.cslf").bakedView, baked);

    {  // another table than the one the manifest hashed
        std::fstream f(cap / "baked_view.f32", std::ios::in | std::ios::out | std::ios::binary);
        f.put('\x01');
    }
    expectPackFails(q(cap) + " -o " + q(dir / "bad" / "bad.cslf"), dir / "bad",
                    (cap / "baked_view.f32").string(),
                    "the baked view table's SHA-256 is not the manifest's (corrupt or replaced)");
}

// Progress: --verbose prints a line per view read; on a pipe (as here) without it, no
// progress at all, only the summary (a terminal gets one line that updates in place).
TEST(Cli, ProgressIsALinePerViewWithVerboseAndSilentOnAPipe) {
    const fs::path dir = scratchDir();
    const fs::path cap = makeCapture(dir / "capture");
    Result r = runPack(q(cap) + " -o " + q(dir / "a.cslf") + " --verbose");
    ASSERT_EQ(r.status, 0) << r.output;
    std::size_t lines = 0;
    for (std::size_t at = r.output.find("packing m"); at != std::string::npos;
         at = r.output.find("\npacking m", at + 1))
        ++lines;
    EXPECT_EQ(lines, 120u) << r.output;
    EXPECT_NE(r.output.find("packing m0_i0_j0_n1 ("), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(" of 120 views, "), std::string::npos) << r.output;
    r = runPack(q(cap) + " -o " + q(dir / "b.cslf"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(r.output.find("packing"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find('\r'), std::string::npos) << r.output;
}

TEST(Cli, PerFaceSampleGridsArePackedAndShown) {
    const fs::path dir = scratchDir();
    const auto scene = makeAnalyticScene("glossy-wide");
    const Resolution res = withFaceSamples(proportionalFaceSamples(scene->box(), 4), 8);
    writeCapture(dir / "capture", captureAnalytic(*scene, scene->box(), res));
    Result r = runPack(q(dir / "capture") + " -o " + q(dir / "wide.cslf") + " --codec rgba8");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("packed 200 views of 8x8 (N=4"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("sample grids: +X 2x2, -X 2x2, +Y 4x2, -Y 4x2, +Z 4x2, -Z 4x2\n"),
              std::string::npos)
        << r.output;
    r = runPack("info " + q(dir / "wide.cslf"));
    EXPECT_EQ(infoField(r.output, "sample grids"),
              "+X 2x2, -X 2x2, +Y 4x2, -Y 4x2, +Z 4x2, -Z 4x2");
    EXPECT_EQ(infoField(r.output, "views"), "200");  // 5 x (2 x 4 + 4 x 8)
    ASSERT_EQ(runPack("unpack " + q(dir / "wide.cslf") + " -o " + q(dir / "un")).status, 0);
    EXPECT_EQ(openCapture(dir / "un").res.samples(2), glm::ivec2(4, 2));
    ASSERT_EQ(runPack(q(dir / "un") + " -o " + q(dir / "again.cslf") + " --codec rgba8").status, 0);
    EXPECT_EQ(readLightFieldFile(dir / "again.cslf").payload,
              readLightFieldFile(dir / "wide.cslf").payload);
    // A uniform file says so.
    ASSERT_EQ(runPack(q(makeCapture(dir / "uniform")) + " -o " + q(dir / "u.cslf")).status, 0);
    EXPECT_EQ(infoField(runPack("info " + q(dir / "u.cslf")).output, "sample grids"),
              "2x2 on every face");
}

TEST(Cli, BadCapturesFailCleanly) {
    const fs::path dir = scratchDir();
    const fs::path out = dir / "out";
    fs::create_directories(out);
    const fs::path cap = makeCapture(dir / "capture");
    const std::string pack = q(cap) + " -o " + q(out / "scene.cslf");
    std::ifstream in(cap / "manifest.json");
    const json good = json::parse(in);
    const auto save = [&](const json& j) { std::ofstream(cap / "manifest.json") << j.dump(); };

    expectPackFails(q(dir / "nothing") + " -o " + q(out / "scene.cslf"), out,
                    (dir / "nothing").string(), "no such capture directory");
    json j = good;
    j["complete"] = false;
    save(j);
    expectPackFails(pack, out, "manifest.json", "unfinished");
    j = good;
    j["views"][4]["done"] = false;
    save(j);
    expectPackFails(pack, out, "manifest.json", "is not done");
    j = good;
    j["angular_resolution"] = 1e9;
    save(j);
    expectPackFails(pack, out, "manifest.json", "must be an integer");
    j = good;
    j["spatial_resolution"] = 1000000000;
    save(j);
    expectPackFails(pack, out, "manifest.json", "outside 1..8192");
    save(good);

    const fs::path v = cap / "views" / "m4_i1_j1_n0.exr";
    const auto original = test::readBytes(v);
    fs::remove(v);
    expectPackFails(pack, out, v.string(), "view image is missing");
    writeCaptureView(v, 4, std::vector<glm::vec4>(16), std::vector<float>(16, 1.0f), true);
    expectPackFails(pack, out, v.string(), "view is 4x4, the manifest says 8x8");
    writeCaptureView(v, 8, std::vector<glm::vec4>(64), {}, true);
    expectPackFails(pack, out, v.string(), "no Z");
    test::writeBytes(
        v, std::vector<std::byte>(original.begin(),
                                  original.begin() + std::ptrdiff_t(original.size() * 2 / 3)));
    expectPackFails(pack, out, v.string(), "truncated");
    std::vector<glm::vec4> px(64, glm::vec4(0.5f));
    px[17].r = std::numeric_limits<float>::quiet_NaN();
    writeCaptureView(v, 8, px, std::vector<float>(64, 1.0f), true);
    expectPackFails(pack, out, v.string(), "1 NaN/Inf colour values (first at pixel x=1 y=2)");
    // --sanitize packs it with a counted warning, and no NaN reaches the file.
    Result r = runPack(pack + " --sanitize --codec rgba16f");
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("warning: --sanitize replaced 1 NaN/Inf colour values by 0"),
              std::string::npos)
        << r.output;
    const LightField lf = decodeLightField(readLightFieldFile(out / "scene.cslf"));
    EXPECT_EQ(lf.view({4, 1, 1, 0})[17].r, 0.0f);
    fs::remove(out / "scene.cslf");
    px[17].r = -1.0f;
    writeCaptureView(v, 8, px, std::vector<float>(64, 1.0f), true);
    r = runPack(pack);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("warning: clamped 1 negative colour/alpha values to 0"),
              std::string::npos)
        << r.output;
    fs::remove(out / "scene.cslf");
    test::writeBytes(v, original);

    // W not a multiple of 4 for bc1: a capture of 6x6 views.
    const LightField six = captureAnalytic(*makeAnalyticScene("matte"), Box{}, {1, 6});
    writeCapture(dir / "six", six);
    expectPackFails(q(dir / "six") + " -o " + q(out / "six.cslf"), out, "", "not a multiple of 4");
    EXPECT_EQ(runPack(q(dir / "six") + " -o " + q(out / "six.cslf") + " --codec rgba8").status, 0);
    fs::remove(out / "six.cslf");
    // Depth wanted, none there.
    expectPackFails(q(dir / "six") + " -o " + q(out / "six.cslf") + " --codec rgba8 --depth full",
                    out, "m0_i0_j0_n1.exr", "no Z channel");
    // The cross-view filter needs the views' depth too.
    expectPackFails(q(dir / "six") + " -o " + q(out / "six.cslf") + " --codec rgba8 --filter-views",
                    out, (dir / "six").string(), "--filter-views needs the views' Z channel");
    // Output directory missing.
    expectPackFails(pack + "x/y.cslf", out, "y.cslf", "cannot open for writing");
    // Bad command lines exit non-zero too.
    EXPECT_NE(runPack(pack + " --codec bc9").status, 0);
    EXPECT_NE(runPack("").status, 0);
}

TEST(Cli, DamagedViewIsRefusedWithTheRepairCommand) {
    const fs::path dir = scratchDir();
    const fs::path out = dir / "out";
    fs::create_directories(out);
    const fs::path cap = makeCapture(dir / "capture");
    json j;
    {
        std::ifstream in(cap / "manifest.json");
        j = json::parse(in);
    }
    for (json& v : j["views"]) {
        const auto b = test::readBytes(cap / v["file"].get<std::string>());
        v["bytes"] = b.size();
        v["crc32"] = crc32(b);
    }
    j["command"] = {
        {"scene", "/s/scene.blend"}, {"blender", nullptr}, {"options", {"--angular", "2"}}};
    std::ofstream(cap / "manifest.json") << j.dump();
    const std::string pack = q(cap) + " -o " + q(out / "scene.cslf");
    const fs::path v = cap / "views" / "m2_i0_j1_n3.exr";
    const auto original = test::readBytes(v);
    const std::string repair =
        "to repair: ./cslf capture /s/scene.blend -o " + cap.string() + " --angular 2 --verify";
    test::writeBytes(v, std::vector<std::byte>(7));
    expectPackFails(pack, out, v.string(),
                    "damaged view: the file is 7 bytes, the manifest records");
    expectPackFails(pack, out, v.string(), repair);
    auto bad = original;
    bad[bad.size() - 20] ^= std::byte(0x10);
    test::writeBytes(v, bad);
    expectPackFails(pack, out, v.string(), "damaged view: its CRC-32 is");
    expectPackFails(pack, out, v.string(), repair);
    test::writeBytes(v, original);
    const Result r = runPack(pack);
    EXPECT_EQ(r.status, 0) << r.output;
}

// The packer's output on a file system that fills up: a clear error naming the folder and its
// free space, no half-written file; packing again once there is space works. Needs root (it
// mounts a small tmpfs).
TEST(Cli, FullDiskLeavesNoHalfWrittenOutput) {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to mount a small tmpfs";
    const fs::path dir = scratchDir();
    const fs::path cap = makeCapture(dir / "capture");
    const fs::path mnt = dir / "small";
    fs::create_directories(mnt);
    if (std::system(("mount -t tmpfs -o size=16k tmpfs " + q(mnt) + " 2>/dev/null").c_str()) != 0) {
        GTEST_SKIP() << "cannot mount a tmpfs here";
    }
    const std::string pack =
        q(cap) + " -o " + q(mnt / "scene.cslf") + " --codec rgba16f --depth full";
    const Result r = runPack(pack);
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find("cslf-pack: error: " + (mnt / "scene.cslf").string() +
                            ": cannot write: no space left on the device: the file system of " +
                            mnt.string() + " has "),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find(" bytes free, the file needs "), std::string::npos) << r.output;
    EXPECT_EQ(entries(mnt), 0u) << "a half-written output was left";
    EXPECT_EQ(std::system(("mount -o remount,size=4m " + q(mnt)).c_str()), 0);
    const Result again = runPack(pack);
    EXPECT_EQ(again.status, 0) << again.output;
    EXPECT_EQ(entries(mnt), 1u);
    EXPECT_EQ(std::system(("umount " + q(mnt)).c_str()), 0);
}

TEST(Cli, BadPackedFilesFailCleanly) {
    const fs::path dir = scratchDir();
    const fs::path cap = makeCapture(dir / "capture");
    const fs::path f = dir / "scene.cslf";
    ASSERT_EQ(runPack(q(cap) + " -o " + q(f)).status, 0);
    const auto good = test::readBytes(f);
    const fs::path out = dir / "out";
    fs::create_directories(out);

    test::writeBytes(f, std::vector<std::byte>(good.begin(), good.begin() + 1000));
    expectPackFails("info " + q(f), out, f.string(), "truncated");
    expectPackFails("unpack " + q(f) + " -o " + q(out / "views"), out, f.string(), "truncated");
    auto b = good;
    b[0] = std::byte{'X'};
    test::writeBytes(f, b);
    expectPackFails("info " + q(f), out, f.string(), "bad magic");
    b = good;
    b[5000] ^= std::byte{4};
    test::writeBytes(f, b);
    expectPackFails("info " + q(f), out, f.string(), "payload checksum mismatch");
    expectPackFails("unpack " + q(f) + " -o " + q(out / "views"), out, f.string(),
                    "payload checksum mismatch");
    expectPackFails("info " + q(dir / "none.cslf"), out, "none.cslf", "no such file");
}

}  // namespace
}  // namespace cslf

namespace cslf {
namespace {

// A capture of only some face pairs ("captured_pairs", as `capture --pairs` writes it) packs
// with the other pairs missing; the world colour becomes the file's background; unpack gives
// the same pairs back.
TEST(Cli, CaptureOfSomePairsPacksTheOthersMissing) {
    const fs::path dir = scratchDir();
    LightField lf = analyticLightField(kRes);
    for (int g = 0; g < viewCount(kRes); ++g) {
        const int pair = g / 4;
        if (pair != facePairIndex(3, 2) && pair != facePairIndex(0, 1) &&
            pair != facePairIndex(4, 5)) {
            lf.setViewState(viewOfGlobalIndex(g, test::uniformGrid(2)), ViewState::Missing);
        }
    }
    const fs::path cap = dir / "capture";
    writeCapture(cap, lf, {}, true, {{"world_colour", {0.25, 0.5, 0.75}}});
    const json man = json::parse(std::ifstream(cap / "manifest.json"));
    EXPECT_EQ(man["captured_pairs"], json({0, 17, 24}));
    EXPECT_EQ(man["views"].size(), 12u);
    const fs::path out = dir / "some.cslf";
    Result r = runPack(q(cap) + " -o " + q(out) + " --codec rgba8");
    ASSERT_EQ(r.status, 0) << r.output;
    const LightFieldFile f = readLightFieldFile(out);
    int empty = 0;
    for (int g = 0; g < f.views(); ++g) {
        const bool captured =
            lf.viewState(viewOfGlobalIndex(g, test::uniformGrid(2))) != ViewState::Missing;
        EXPECT_EQ(f.viewState(g) == ViewState::Missing, !captured) << g;
        empty += f.viewState(g) == ViewState::Empty;
    }
    EXPECT_NE(
        r.output.find("views: " + std::to_string(12 - empty) + " stored, " + std::to_string(empty) +
                      " empty (not stored), 108 missing (not captured)\n"),
        std::string::npos)
        << r.output;
    EXPECT_EQ(f.background, glm::vec3(0.25f, 0.5f, 0.75f));
    r = runPack("info " + q(out));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(infoField(r.output, "missing views"), "108");
    EXPECT_EQ(infoField(r.output, "background"), "0.25 0.5 0.75");
    const fs::path un = dir / "unpacked";
    r = runPack("unpack " + q(out) + " -o " + q(un) + " --png");
    ASSERT_EQ(r.status, 0) << r.output;
    const Capture back = openCapture(un);
    EXPECT_EQ(back.background, glm::vec3(0.25f, 0.5f, 0.75f));
    for (int g = 0; g < viewCount(kRes); ++g)
        EXPECT_EQ(back.captured(g), f.viewState(g) != ViewState::Missing) << g;
    EXPECT_FALSE(fs::exists(un / "views" / "m1_i0_j0_n0.exr"));
    EXPECT_FALSE(fs::exists(un / "views" / "m1_i0_j0_n0.png"));
    const LightField unpacked = readCapture(un);
    EXPECT_EQ(unpacked.viewState({1, 0, 0, 0}), ViewState::Missing);
    EXPECT_EQ(unpacked.viewState({3, 1, 1, 2}), ViewState::Stored);
}

}  // namespace
}  // namespace cslf
