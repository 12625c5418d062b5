// The capture reader: a synthetic capture (analytic light field written as EXRs + manifest)
// reads back exactly, and every kind of bad capture is an Error naming the file and the
// problem.
#include "cslf/capture_reader.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <OpenImageIO/imageio.h>

#include "cslf/block_codec.h"
#include "cslf/error.h"
#include "test_util.h"

namespace cslf {
namespace {

using nlohmann::json;
using test::analyticLightField;
using test::scratchDir;
namespace fs = std::filesystem;

constexpr Resolution kRes{2, 8};

fs::path makeCapture(const fs::path& dir, bool depth = true) {
    const LightField& lf = analyticLightField(kRes);
    const std::vector<float> d = depth ? test::syntheticDepth(lf) : std::vector<float>{};
    writeCapture(dir, lf, d, true, {{"render", {{"engine", "synthetic"}}}});
    return dir;
}

json loadManifest(const fs::path& dir) {
    std::ifstream in(dir / "manifest.json");
    return json::parse(in);
}
void saveManifest(const fs::path& dir, const json& j) {
    std::ofstream(dir / "manifest.json") << j.dump(1);
}

std::string openError(const fs::path& dir) {
    try {
        openCapture(dir);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

std::string readError(const fs::path& dir, bool sanitize = false,
                      CaptureStats* statsOut = nullptr) {
    try {
        CaptureReadOptions o;
        o.sanitize = sanitize;
        const Capture cap = openCapture(dir);
        std::vector<glm::vec4> rgba(64);
        std::vector<float> depth(cap.hasDepth ? 64 : 0);
        CaptureStats local;
        for (int g = 0; g < int(cap.views.size()); ++g) {
            readCaptureView(cap, g, rgba, depth, o, statsOut ? *statsOut : local);
        }
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// Expect `error` to start with `file` and contain `problem`.
#define EXPECT_ERROR(error, file, problem)                        \
    do {                                                          \
        const std::string e_ = (error);                           \
        EXPECT_EQ(e_.rfind((file).string() + ": ", 0), 0u) << e_; \
        EXPECT_NE(e_.find(problem), std::string::npos) << e_;     \
    } while (0)

TEST(CaptureReader, CapturedPairsAndWorldColourAreChecked) {
    const fs::path dir = makeCapture(scratchDir());
    json good = loadManifest(dir);
    json j = good;
    j["captured_pairs"] = json::array({0, 0});
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "\"captured_pairs[1]\": pair 0 is listed twice");
    j["captured_pairs"] = json::array();
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "\"captured_pairs\" must be an array of 1 to 30");
    j["captured_pairs"] = json::array({30});
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "\"captured_pairs[0]\" is 30, outside 0..29");
    j["captured_pairs"] = json::array({1, 2});  // the manifest still lists pair 0's views
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "view m0_i0_j0_n1 is of pair 0, which \"captured_pairs\" leaves out");
    j = good;
    j["captured_pairs"] = json::array({0});  // pair 0 captured, but only 3 of its views listed
    json views = json::array();
    for (const json& v : good["views"]) {
        if (v["pair"] == 0 && !(v["i"] == 1 && v["j"] == 1)) views.push_back(v);
    }
    j["views"] = views;
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "lists 3 of the 4 views of the captured pairs; missing 1, e.g. m0_i1_j1_n1");
    j = good;
    j["world_colour"] = json::array({0.1, -1.0, 0.2});
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "\"world_colour\" must be null or an array of 3 finite numbers >= 0");
    j["world_colour"] = nullptr;
    saveManifest(dir, j);
    EXPECT_EQ(openCapture(dir).background, glm::vec3(0.0f));
}

// Writes an EXR of RGB floats, top row first, as Blender does.
void writeRgbExr(const fs::path& file, int w, int h, const std::vector<float>& rgb) {
    EnvironmentMap m;
    m.width = w;
    m.height = h;
    for (int y = 0; y < h; ++y) {  // writeEnvironmentExr flips row 0 (v = 0) to the bottom
        for (int x = 0; x < w; ++x) {
            const std::size_t top = (std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)) * 3;
            m.texels.push_back({rgb[top], rgb[top + 1], rgb[top + 2]});
        }
    }
    writeEnvironmentExr(file, m);
}

TEST(CaptureReader, EnvironmentMapReadsWithRowZeroAtTheBottom) {
    const fs::path dir = makeCapture(scratchDir());
    json j = loadManifest(dir);
    j["environment"] = {{"file", "environment.exr"}, {"width", 8}, {"height", 4}};
    saveManifest(dir, j);
    std::vector<float> rgb;  // the EXR's rows from the top: red = column, green = row from the top
    for (int r = 0; r < 4; ++r) {
        for (int x = 0; x < 8; ++x) rgb.insert(rgb.end(), {float(x), float(r), 0.5f});
    }
    writeRgbExr(dir / "environment.exr", 8, 4, rgb);
    const Capture cap = openCapture(dir);
    EXPECT_EQ(cap.environmentWidth, 8);
    CaptureStats stats;
    const EnvironmentMap m = readCaptureEnvironment(cap, {}, stats);
    ASSERT_EQ(m.width, 8);
    ASSERT_EQ(m.height, 4);
    EXPECT_EQ(m.texels[0], glm::vec3(0.0f, 3.0f, 0.5f));          // row 0: the EXR's bottom row
    EXPECT_EQ(m.texels[3 * 8 + 5], glm::vec3(5.0f, 0.0f, 0.5f));  // row 3: its top row
    // Straight up reads the EXR's top row.
    EXPECT_EQ(m.radiance({0, 0, 1}).y, 0.0f);

    // Problems, each named with its file.
    rgb[3 * (8 + 2)] = std::nanf("");
    rgb[3 * 9 + 1] = -2.0f;
    writeRgbExr(dir / "environment.exr", 8, 4, rgb);
    try {
        readCaptureEnvironment(openCapture(dir), {}, stats);
        ADD_FAILURE() << "NaN accepted";
    } catch (const Error& e) {
        EXPECT_ERROR(std::string(e.what()), dir / "environment.exr",
                     "non-finite value at pixel (2, 1)");
    }
    CaptureReadOptions sanitize;
    sanitize.sanitize = true;
    CaptureStats counted;
    const EnvironmentMap clean = readCaptureEnvironment(openCapture(dir), sanitize, counted);
    EXPECT_EQ(counted.nonFinite.load(), 1u);
    EXPECT_EQ(counted.negative.load(), 1u);
    EXPECT_EQ(clean.texels[2 * 8 + 2].r, 0.0f);
    writeRgbExr(dir / "environment.exr", 16, 8, std::vector<float>(16 * 8 * 3, 1.0f));
    try {
        readCaptureEnvironment(openCapture(dir), {}, stats);
        ADD_FAILURE() << "wrong size accepted";
    } catch (const Error& e) {
        EXPECT_ERROR(std::string(e.what()), dir / "environment.exr",
                     "environment map is 16x8, the manifest says 8x4");
    }
    {  // a cropped EXR: 8 x 4 of data inside a 16 x 4 display window
        OIIO::ImageSpec spec(8, 4, 3, OIIO::TypeDesc::FLOAT);
        spec.full_width = 16;
        spec.x = 4;
        const std::vector<float> ones(8 * 4 * 3, 1.0f);
        auto out = OIIO::ImageOutput::create("openexr");
        ASSERT_TRUE(out && out->open((dir / "environment.exr").string(), spec) &&
                    out->write_image(OIIO::TypeDesc::FLOAT, ones.data()) && out->close());
    }
    try {
        readCaptureEnvironment(openCapture(dir), {}, stats);
        ADD_FAILURE() << "cropped map accepted";
    } catch (const Error& e) {
        EXPECT_ERROR(std::string(e.what()), dir / "environment.exr",
                     "data window differs from the display window");
    }
    fs::remove(dir / "environment.exr");
    EXPECT_ERROR(openError(dir), dir / "environment.exr", "environment map is missing");
    j["environment"] = {{"file", "environment.exr"}, {"width", 8}, {"height", 8}};
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json", "\"environment\" is 8x8, not W x W/2");
    j["environment"] = "environment.exr";
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "\"environment\" must be null or an object");
    j["environment"] = nullptr;
    saveManifest(dir, j);
    EXPECT_TRUE(openCapture(dir).environmentFile.empty());
}

TEST(CaptureReader, PerFaceSampleGridsRoundTripAndAreChecked) {
    const auto scene = makeAnalyticScene("glossy-wide");
    const Resolution res = withFaceSamples(proportionalFaceSamples(scene->box(), 4), 8);
    const LightField lf = captureAnalytic(*scene, scene->box(), res);
    const fs::path dir = scratchDir();
    writeCapture(dir, lf);
    json good = loadManifest(dir);
    EXPECT_EQ(good["face_samples"], json::parse("[[2,2],[2,2],[4,2],[4,2],[4,2],[4,2]]"));
    EXPECT_EQ(good["views"].size(), std::size_t(viewCount(res)));
    const LightField back = readCapture(dir);
    for (int face = 0; face < kFaceCount; ++face) EXPECT_EQ(back.samples(face), res.samples(face));
    const ViewId v{0, 1, 1, 3};  // the last sample of face +X's 2 x 2 grid
    for (std::size_t p = 0; p < 64; ++p) EXPECT_NEAR(back.view(v)[p].r, lf.view(v)[p].r, 1e-3f);

    json j = good;
    j["face_samples"][2] = json::array({5, 2});
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "\"face_samples[2][0]\" is 5, outside 1..4");
    j["face_samples"] = json::array({json::array({2, 2})});
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "\"face_samples\" must be an array of 6 [Nu, Nv] pairs");
    j = good;
    j["face_samples"][0] = json::array({1, 2});  // the manifest still lists m0_i1_j*
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json",
                 "lists 200 views, more than the 190 of an N = 4 capture on these face_samples");
    j = good;
    j.erase("face_samples");  // read as 4 x 4 everywhere: the manifest lists too few views
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json", "missing");
}

TEST(CaptureReader, SyntheticCaptureReadsBack) {
    const fs::path dir = makeCapture(scratchDir());
    const Capture cap = openCapture(dir);
    EXPECT_EQ(cap.res.angular, 2);
    EXPECT_EQ(cap.res.spatial, 8);
    EXPECT_TRUE(cap.hasDepth);
    EXPECT_EQ(cap.views.size(), 120u);
    const LightField& lf = analyticLightField(kRes);
    EXPECT_EQ(cap.box.center, lf.box().center);
    EXPECT_EQ(cap.box.halfExtents, lf.box().halfExtents);
    const LightField back = readCapture(dir);
    for (int g = 0; g < 120; ++g) {
        const ViewId id = viewOfGlobalIndex(g, test::uniformGrid(2));
        EXPECT_EQ(cap.views[std::size_t(g)].file, dir / "views" / (viewName(id) + ".exr"));
        const auto a = lf.view(id), b = back.view(id);
        for (std::size_t p = 0; p < a.size(); ++p) {
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[p][c], b[p][c], 1e-3f * a[p][c] + 1e-6f);
        }
    }
    EXPECT_FALSE(openCapture(makeCapture(scratchDir() / "nodepth", false)).hasDepth);
}

TEST(CaptureReader, MissingOrUnreadableManifest) {
    const fs::path dir = scratchDir();
    EXPECT_ERROR(openError(dir / "nope"), dir / "nope", "no such capture directory");
    EXPECT_ERROR(openError(dir), dir / "manifest.json", "missing");
    std::ofstream(dir / "manifest_shard1of2.json") << "{}";
    EXPECT_ERROR(openError(dir), dir / "manifest.json", "merge the shards");
    std::ofstream(dir / "manifest.json") << "{\"format\": \"cslf-capture\", ";
    EXPECT_ERROR(openError(dir), dir / "manifest.json", "not valid JSON");
    std::ofstream(dir / "manifest.json") << "[1, 2]";
    EXPECT_ERROR(openError(dir), dir / "manifest.json", "must be a JSON object");
}

TEST(CaptureReader, ManifestFieldsOfWrongTypeOrAbsurdSize) {
    const fs::path dir = makeCapture(scratchDir());
    const fs::path mf = dir / "manifest.json";
    const json good = loadManifest(dir);
    struct Case {
        std::string pointer;  // JSON pointer
        json value;
        std::string expect;
    };
    const std::vector<Case> cases = {
        {"/format", "something-else", "not a cslf capture manifest"},
        {"/version", 2, "unsupported manifest version"},
        {"/version", "1", "unsupported manifest version"},
        {"/angular_resolution", 1e9, "must be an integer"},
        {"/angular_resolution", 1000000000, "outside 1..1024"},
        {"/angular_resolution", -3, "outside 1..1024"},
        {"/angular_resolution", 18446744073709551615ull, "outside 1..1024"},
        {"/angular_resolution", "2", "must be an integer"},
        {"/angular_resolution", 3, "views; missing"},
        {"/angular_resolution", 1, "more than the 30"},
        {"/spatial_resolution", 100000, "outside 1..8192"},
        {"/spatial_resolution", 8.5, "must be an integer"},
        {"/box/center", json::array({1, 2}), "array of 3 numbers"},
        {"/box/center", json::array({1, "a", 2}), "3 finite numbers"},
        {"/box/half_extents", json::array({1, 0, 1}), "must be > 0"},
        {"/box", 5, "\"box\" must be an object"},
        {"/complete", "yes", "\"complete\" must be true or false"},
        {"/views", json::object(), "\"views\" must be an array"},
        {"/views/3/m", 7, "views[3].m"},
        {"/views/3/i", 2, "views[3].i"},
        {"/views/3/n", json::array(), "views[3].n"},
        {"/views/3/file", 3, "views[3].file"},
        {"/views/3/done", "true", "views[3].done"},
        {"/views/3/name", "m9_i0_j0_n1", "views[3].name"},
    };
    for (const Case& c : cases) {
        json j = good;
        j[json::json_pointer(c.pointer)] = c.value;
        saveManifest(dir, j);
        EXPECT_ERROR(openError(dir), mf, c.expect);
    }
    for (const char* key : {"format", "version", "complete", "box", "angular_resolution",
                            "spatial_resolution", "views"}) {
        json j = good;
        j.erase(key);
        saveManifest(dir, j);
        EXPECT_ERROR(openError(dir), mf, std::string("missing \"") + key + "\"");
    }
    json j = good;
    j["views"][5].erase("done");
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), mf, "missing \"views[5].done\"");
    // Extra fields anywhere are fine.
    j = good;
    j["something_new"] = {{"a", 1}};
    j["views"][0]["render_s"] = 1.5;
    saveManifest(dir, j);
    EXPECT_EQ(openError(dir), "");
}

TEST(CaptureReader, UnfinishedMissingOrDuplicatedViews) {
    const fs::path dir = makeCapture(scratchDir());
    const fs::path mf = dir / "manifest.json";
    const json good = loadManifest(dir);
    json j = good;
    j["complete"] = false;
    j["views"][0]["done"] = false;
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), mf, "unfinished (\"complete\" is false; 119 of 120");
    j = good;
    j["views"][7]["done"] = false;
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), mf, "view m0_i0_j1_n3 is not done");
    j = good;
    j["views"].erase(j["views"].begin() + 7);
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), mf, "lists 119 of the 120 views; missing 1, e.g. m0_i0_j1_n3");
    j = good;
    j["views"][8] = j["views"][7];
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), mf, "view m0_i0_j1_n3 is listed twice");
    saveManifest(dir, good);
    fs::remove(dir / "views" / "m2_i1_j0_n4.exr");
    fs::remove(dir / "views" / "m5_i1_j1_n4.exr");
    EXPECT_ERROR(openError(dir), dir / "views" / "m2_i1_j0_n4.exr",
                 "view image is missing (2 of 120 view images are missing)");
}

TEST(CaptureReader, BadViewImages) {
    const fs::path dir = makeCapture(scratchDir());
    const fs::path v = dir / "views" / "m3_i1_j0_n2.exr";
    const fs::path v0 = dir / "views" / "m0_i0_j0_n1.exr";
    const std::vector<glm::vec4> px64(64, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    const std::vector<float> z64(64, 2.0f);
    const auto original = test::readBytes(v);

    // wrong size
    writeCaptureView(v, 4, std::vector<glm::vec4>(16), std::vector<float>(16, 1.0f), true);
    EXPECT_ERROR(readError(dir), v, "view is 4x4, the manifest says 8x8");
    // no Z while the others have it
    writeCaptureView(v, 8, px64, {}, true);
    EXPECT_ERROR(readError(dir), v, "no Z (depth), but the other views have it");
    // RGB only
    {
        Image rgb(8, 8);
        writePng(dir / "rgb.png", rgb);  // a 3-channel image
        fs::copy_file(dir / "rgb.png", v, fs::copy_options::overwrite_existing);
        EXPECT_ERROR(readError(dir), v, "wrong channel set (R,G,B)");
    }
    // truncated EXR
    test::writeBytes(
        v, std::vector<std::byte>(original.begin(),
                                  original.begin() + std::ptrdiff_t(original.size() / 2)));
    EXPECT_ERROR(readError(dir), v, "truncated");
    // header only
    test::writeBytes(v, std::vector<std::byte>(original.begin(), original.begin() + 40));
    EXPECT_ERROR(readError(dir), v, "cannot read the view image");
    // garbage
    {
        std::vector<std::byte> junk(original.size());
        for (std::size_t k = 0; k < junk.size(); ++k) junk[k] = std::byte(k * 31 + 7);
        test::writeBytes(v, junk);
        EXPECT_ERROR(readError(dir), v, "cannot read the view image");
    }
    // corrupt compressed data in an intact file
    {
        auto bad = original;
        for (std::size_t k = bad.size() - 16; k < bad.size(); ++k) bad[k] = std::byte(0x5a);
        test::writeBytes(v, bad);
        EXPECT_ERROR(readError(dir), v, "cannot read the pixels (truncated or corrupt EXR)");
    }
    test::writeBytes(v, original);
    EXPECT_EQ(readError(dir), "");
    // view 0 decides the channel set: without Z there, no depth is read at all
    writeCaptureView(v0, 8, px64, {}, true);
    EXPECT_FALSE(openCapture(dir).hasDepth);
    EXPECT_EQ(readError(dir), "");
}

// The capture's record of every view file (docs/capture.md, "Damaged views"), as
// blender_capture/cslf_capture/integrity.py writes it: size and CRC-32 of the file's bytes.
void addRecords(const fs::path& dir, json command = nullptr) {
    json j = loadManifest(dir);
    for (json& v : j["views"]) {
        const auto b = test::readBytes(dir / v["file"].get<std::string>());
        v["bytes"] = b.size();
        v["crc32"] = crc32(b);
    }
    if (!command.is_null()) j["command"] = command;
    saveManifest(dir, j);
}

TEST(CaptureReader, Crc32IsZlibs) {
    const std::string s = "123456789";
    EXPECT_EQ(
        crc32(std::span<const std::byte>(reinterpret_cast<const std::byte*>(s.data()), s.size())),
        0xCBF43926u);
}

TEST(CaptureReader, DamagedViewsAreRefusedWithTheRepairCommand) {
    const fs::path dir = makeCapture(scratchDir());
    addRecords(dir, {{"scene", "/work/scenes/my scene.blend"},
                     {"blender", "4.5"},
                     {"options", {"--angular", "2", "--spatial", "8", "--pairs=-Y:+Y"}}});
    EXPECT_EQ(readError(dir), "");
    const std::string repair = "to repair: ./cslf capture '/work/scenes/my scene.blend' -o " +
                               dir.string() +
                               " --blender 4.5 --angular 2 --spatial 8 --pairs=-Y:+Y --verify";
    const fs::path v = dir / "views" / "m3_i1_j0_n2.exr";
    const auto original = test::readBytes(v);
    // overwritten with seven bytes (a failed copy): found from its size, before any pixel is read
    test::writeBytes(v, std::vector<std::byte>(7, std::byte(0x41)));
    EXPECT_ERROR(openError(dir), v,
                 "damaged view: the file is 7 bytes, the manifest records " +
                     std::to_string(original.size()));
    EXPECT_NE(openError(dir).find(repair), std::string::npos) << openError(dir);
    // truncated
    test::writeBytes(v, std::vector<std::byte>(original.begin(), original.begin() + 100));
    EXPECT_ERROR(openError(dir), v, "the file is 100 bytes");
    // the same size, other bytes: the CRC-32 when the view is read
    auto flipped = original;
    flipped[flipped.size() / 2] ^= std::byte(0x01);
    test::writeBytes(v, flipped);
    EXPECT_EQ(openError(dir), "");
    EXPECT_ERROR(readError(dir), v, "damaged view: its CRC-32 is ");
    EXPECT_NE(readError(dir).find(repair), std::string::npos) << readError(dir);
    // deleted
    fs::remove(v);
    EXPECT_ERROR(openError(dir), v, "view image is missing; " + repair);
    test::writeBytes(v, original);
    EXPECT_EQ(readError(dir), "");
    // several of another size: counted
    fs::resize_file(dir / "views" / "m0_i0_j0_n1.exr", 3);
    fs::resize_file(dir / "views" / "m5_i1_j1_n4.exr", 3);
    EXPECT_NE(
        openError(dir).find("(2 of 120 view files have another size than the manifest records)"),
        std::string::npos)
        << openError(dir);
    // a record of the wrong type is a manifest error
    json j = loadManifest(dir);
    j["views"][3]["crc32"] = "beef";
    saveManifest(dir, j);
    EXPECT_ERROR(openError(dir), dir / "manifest.json", "\"views[3].crc32\" must be an integer");
}

TEST(CaptureReader, WithoutARecordedCommandTheRepairIsTheGeneralForm) {
    const fs::path dir = makeCapture(scratchDir());
    addRecords(dir);
    const fs::path v = dir / "views" / "m0_i1_j1_n5.exr";
    test::writeBytes(v, std::vector<std::byte>(7));
    EXPECT_ERROR(openError(dir), v, "damaged view: the file is 7 bytes");
    EXPECT_NE(openError(dir).find(
                  "to repair: run the capture again with --verify: ./cslf capture SCENE -o " +
                  dir.string() + " --verify with the options it was made with"),
              std::string::npos)
        << openError(dir);
    // a capture without records (older, or unpacked): the image's own checks, with the hint
    makeCapture(dir);
    test::writeBytes(v, std::vector<std::byte>(7));
    EXPECT_ERROR(readError(dir), v, "cannot read the view image");
    EXPECT_NE(readError(dir).find("--verify"), std::string::npos) << readError(dir);
}

TEST(CaptureReader, NanInfAndNegativePixels) {
    const fs::path dir = makeCapture(scratchDir());
    const fs::path v = dir / "views" / "m1_i0_j1_n5.exr";
    std::vector<glm::vec4> px(64, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
    std::vector<float> z(64, 2.0f);
    px[9].g = std::numeric_limits<float>::quiet_NaN();
    px[10].r = std::numeric_limits<float>::infinity();
    writeCaptureView(v, 8, px, z, false);
    EXPECT_ERROR(readError(dir), v, "2 NaN/Inf colour values (first at pixel x=1 y=1)");
    CaptureStats stats;
    EXPECT_EQ(readError(dir, true, &stats), "");
    EXPECT_EQ(stats.nonFinite, 2u);

    px[9].g = px[10].r = 0.5f;
    px[3].b = -0.25f;
    px[4].a = 1.5f;
    z[5] = -1.0f;
    z[6] = std::numeric_limits<float>::quiet_NaN();
    z[7] = std::numeric_limits<float>::infinity();  // nothing hit: fine
    writeCaptureView(v, 8, px, z, false);
    EXPECT_ERROR(readError(dir), v, "2 NaN or negative depth values (first at pixel x=5 y=0)");
    CaptureStats s2;
    EXPECT_EQ(readError(dir, true, &s2), "");
    EXPECT_EQ(s2.badDepth, 2u);
    EXPECT_EQ(s2.negative, 1u);
    EXPECT_EQ(s2.alphaAbove1, 1u);

    // Negative colour alone is clamped (counted), never an error.
    z[5] = z[6] = 1.0f;
    writeCaptureView(v, 8, px, z, false);
    CaptureStats s3;
    EXPECT_EQ(readError(dir, false, &s3), "");
    EXPECT_EQ(s3.negative, 1u);
    const Capture cap = openCapture(dir);
    std::vector<glm::vec4> out(64);
    std::vector<float> d(64);
    readCaptureView(cap, globalIndex({1, 0, 1, 5}, test::uniformGrid(2)), out, d, {}, s3);
    EXPECT_EQ(out[3].b, 0.0f);
    EXPECT_EQ(out[4].a, 1.0f);
    EXPECT_TRUE(std::isinf(d[7]));
}

}  // namespace
}  // namespace cslf
