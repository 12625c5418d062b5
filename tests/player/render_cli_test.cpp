// cslf-render end to end: stereo frames whose halves are the mono renders from the two eye
// positions, in every layout, on the GPU and the CPU; and turntable videos that FFmpeg reads
// back with the frame count and size asked for.
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../pack/test_util.h"
#include "cslf/analytic_scene.h"
#include "cslf/camera_path.h"
#include "cslf/light_field_file.h"
#include "cslf/reference_renderer.h"
#include "cslf/stereo.h"

namespace cslf {
namespace {

namespace fs = std::filesystem;

std::string q(const fs::path& p) {  // built by append: GCC 12 warns falsely on "'" + string
    std::string s(1, '\'');
    s.append(p.string());
    s.push_back('\'');
    return s;
}

test::CommandResult render(const std::string& args) {
    return test::runCommand(CSLF_RENDER_EXE, args);
}

Camera viewCamera() {
    Camera c;
    c.eye = {2.2, -2.9, 1.1};
    c.target = {0.0, 0.0, 0.1};
    c.fovDeg = 45.0;
    c.width = 64;
    c.height = 48;
    return c;
}

// The largest difference of a frame's region (x0, y0, w x h) from an image.
double maxDifference(const Image& frame, int x0, int y0, const Image& part) {
    double m = 0.0;
    for (int y = 0; y < part.height; ++y) {
        for (int x = 0; x < part.width; ++x) {
            const glm::vec4 d = glm::abs(frame.at(x0 + x, y0 + y) - part.at(x, y));
            m = std::max<double>(m, std::max(std::max(d.r, d.g), std::max(d.b, d.a)));
        }
    }
    return m;
}

// A setting that changes nothing: its image is the plain render's, bit for bit. Returns it.
Image expectNoChange(const fs::path& dir, const std::string& base, const std::string& setting) {
    EXPECT_EQ(render(base + " -o " + q(dir / "plain")).status, 0);
    const test::CommandResult r = render(base + " " + setting + " -o " + q(dir / "same"));
    EXPECT_EQ(r.status, 0) << r.output;
    const Image plain = readImage(dir / "plain" / "view_000_BLI.exr");
    EXPECT_EQ(maxDifference(readImage(dir / "same" / "view_000_BLI.exr"), 0, 0, plain), 0.0)
        << setting;
    return plain;
}

TEST(RenderCli, StereoHalvesAreTheMonoRendersFromTheTwoEyes) {
    const fs::path dir = test::scratchDir();
    saveCameras(dir / "view.json", {viewCamera()});
    StereoSettings s;
    s.interocularDistance = 0.3;  // wide, so that the eyes' images differ clearly
    s.convergenceDistance = 3.0;
    const auto [left, right] = stereoEyes(viewCamera(), s);
    saveCameras(dir / "eyes.json", {left, right});
    const std::string scene = " --analytic glossy --angular 5 --spatial 16 --interp BLI,DBLI";
    for (const char* backend : {"gpu", "cpu"}) {
        const std::string b = std::string(" --backend ") + backend;
        test::CommandResult r =
            render("--views " + q(dir / "eyes.json") + scene + b + " -o " + q(dir / "mono"));
        ASSERT_EQ(r.status, 0) << r.output;
        for (const char* mode : {"BLI", "DBLI"}) {
            const Image l = readImage(dir / "mono" / ("view_000_" + std::string(mode) + ".exr"));
            const Image rr = readImage(dir / "mono" / ("view_001_" + std::string(mode) + ".exr"));
            EXPECT_GT(maxDifference(l, 0, 0, rr), 0.05) << "the eyes see the same image";
            for (const char* layout : {"sbs", "ou", "anaglyph"}) {
                const fs::path out = dir / (std::string(backend) + layout);
                r = render("--views " + q(dir / "view.json") + scene + b + " --stereo " + layout +
                           " --interocular 0.3 --convergence-distance 3 -o " + q(out));
                ASSERT_EQ(r.status, 0) << r.output;
                const Image frame = readImage(out / ("view_000_" + std::string(mode) + ".exr"));
                const std::string what = std::string(backend) + " " + layout + " " + mode;
                if (std::string(layout) == "sbs") {
                    ASSERT_EQ(frame.width, 128) << what;
                    EXPECT_EQ(maxDifference(frame, 0, 0, l), 0.0) << what;
                    EXPECT_EQ(maxDifference(frame, 64, 0, rr), 0.0) << what;
                    EXPECT_NE(r.output.find("128x48 sbs " + std::string(backend)),
                              std::string::npos)
                        << r.output;
                } else if (std::string(layout) == "ou") {
                    ASSERT_EQ(frame.height, 96) << what;
                    EXPECT_EQ(maxDifference(frame, 0, 0, l), 0.0) << what;
                    EXPECT_EQ(maxDifference(frame, 0, 48, rr), 0.0) << what;
                } else {
                    ASSERT_EQ(frame.width, 64) << what;
                    for (std::size_t p = 0; p < frame.pixels.size(); ++p) {
                        ASSERT_EQ(frame.pixels[p].r, l.pixels[p].r) << what << p;
                        ASSERT_EQ(frame.pixels[p].g, rr.pixels[p].g) << what << p;
                        ASSERT_EQ(frame.pixels[p].b, rr.pixels[p].b) << what << p;
                    }
                }
            }
        }
    }
    const test::CommandResult bad = render("--views " + q(dir / "view.json") + scene +
                                           " --stereo sbs --truth analytic -o " + q(dir / "x"));
    EXPECT_EQ(bad.status, 1);
    EXPECT_NE(bad.output.find("--truth compares mono views: leave out --stereo"), std::string::npos)
        << bad.output;
}

double meanDifference(const Image& a, const Image& b) {
    double sum = 0.0;
    for (std::size_t p = 0; p < a.pixels.size(); ++p) {
        const glm::vec4 d = glm::abs(a.pixels[p] - b.pixels[p]);
        sum += d.r + d.g + d.b;
    }
    return sum / double(3 * a.pixels.size());
}

TEST(RenderCli, DepthOfFieldPinholeIsTodaysImageAndTheFocusPlaneIsSharpest) {
    const fs::path dir = test::scratchDir();
    Camera c = viewCamera();
    c.width = 128;
    c.height = 96;
    saveCameras(dir / "view.json", {c});
    const double toObject = glm::length(c.target - c.eye);  // the glossy scene's sphere
    const std::string base = "--views " + q(dir / "view.json") +
                             " --analytic glossy --angular 6 --spatial 32 --interp BLI";
    const Image pinhole = expectNoChange(dir, base, "--aperture 0 --focus-distance 2");
    const auto focused = [&](double distance, const std::string& name) {
        const test::CommandResult f =
            render(base + " --aperture 0.15 --lens-samples 24 --focus-distance " +
                   std::to_string(distance) + " -o " + q(dir / name));
        EXPECT_EQ(f.status, 0) << f.output;
        return readImage(dir / name / "view_000_BLI.exr");
    };
    const Image onObject = focused(toObject, "object"), near = focused(0.3 * toObject, "near");
    // The object on the focus plane keeps the pinhole's detail: it differs from the pinhole
    // image far less than the same view focused in front of it, which blurs everything.
    const double dObject = meanDifference(onObject, pinhole), dNear = meanDifference(near, pinhole);
    std::printf(
        "mean difference from the pinhole: focused on the object %.5f, focused at 0.3 x %.5f\n",
        dObject, dNear);
    EXPECT_LT(dObject, 0.25 * dNear);
    const test::CommandResult r = render(base + " --fstop 2.8 -o " + q(dir / "x"));
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("depth of field needs --focus-distance"), std::string::npos)
        << r.output;
}

// --aa K: one pass is today's image; K passes on the GPU are the CPU reference's K passes
// (that they are Cycles' filter: tests/core/pixel_filter_test.cpp).
TEST(RenderCli, AntialiasingPassesAgreeOnGpuAndCpu) {
    const fs::path dir = test::scratchDir();
    Camera c = viewCamera();
    saveCameras(dir / "view.json", {c});
    const std::string base = "--views " + q(dir / "view.json") +
                             " --analytic matte --angular 8 --spatial 64 --interp BLI";
    const Image one = expectNoChange(dir, base, "--aa 1");
    for (const char* backend : {"gpu", "cpu"}) {
        const test::CommandResult r =
            render(base + " --aa 16 --backend " + backend + " -o " + q(dir / backend));
        ASSERT_EQ(r.status, 0) << r.output;
    }
    const Image gpu = readImage(dir / "gpu" / "view_000_BLI.exr");
    const Image cpu = readImage(dir / "cpu" / "view_000_BLI.exr");
    // the GPU-against-CPU tolerance of one pass (gpu_vs_cpu_test.cpp: 4e-3), kept by the mean
    EXPECT_LT(maxDifference(gpu, 0, 0, cpu), 4e-3);
    EXPECT_GT(meanDifference(gpu, one), 1e-3);  // the passes moved the outlines
    const test::CommandResult r = render(base + " --aa 0 -o " + q(dir / "x"));
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("--aa: Value 0 not in range 1 to 4096"), std::string::npos) << r.output;
}

// A light field missing some views: a pixel that any pass leaves uncovered stays uncovered in
// the mean (its colour holds some of the background), not a covered pixel of mixed colour.
TEST(RenderCli, PassesKeepUncoveredPixelsUncovered) {
    const fs::path dir = test::scratchDir();
    const auto scene = makeAnalyticScene("matte");
    const Resolution res{5, 20};
    const LightField lf = captureAnalytic(*scene, scene->box(), res);
    const int missingPair = facePairIndex(3, 2);  // (-Y, +Y), samples i < 2
    EncodeOptions options;
    options.codec = Codec::Rgba8;
    options.captured = [&](int g) { return !(g / 25 == missingPair && g % 5 < 2); };
    writeLightFieldFile(dir / "part.cslf",
                        encodeViews(lf.box(), res, options,
                                    [&](int g, std::span<glm::vec4> rgba, std::span<float>) {
                                        const auto v = lf.view(viewOfGlobalIndex(g, res));
                                        std::copy(v.begin(), v.end(), rgba.begin());
                                    }));
    Camera c = viewCamera();
    c.eye = {0.4, -3.6, 0.5};
    c.target = {0.0, 0.0, 0.0};
    saveCameras(dir / "view.json", {c});
    const std::string base =
        q(dir / "part.cslf") + " --views " + q(dir / "view.json") + " --interp BLI --backend cpu";
    for (const char* aa : {"1", "8"}) {
        const test::CommandResult r = render(base + " --aa " + aa + " -o " + q(dir / aa));
        ASSERT_EQ(r.status, 0) << r.output;
    }
    const Image one = readImage(dir / "1" / "view_000_BLI.exr");
    const Image eight = readImage(dir / "8" / "view_000_BLI.exr");
    int inOne = 0, inEight = 0, lost = 0;
    for (std::size_t p = 0; p < one.pixels.size(); ++p) {
        inOne += isUncovered(one.pixels[p]);
        inEight += isUncovered(eight.pixels[p]);
        lost += isUncovered(one.pixels[p]) && !isUncovered(eight.pixels[p]);
        EXPECT_TRUE(!isUncovered(eight.pixels[p]) || eight.pixels[p].a == -1.0f);
    }
    std::printf("uncovered pixels: one pass %d, the mean of 8 %d\n", inOne, inEight);
    EXPECT_GT(inOne, 20);
    EXPECT_EQ(lost, 0);
    EXPECT_GT(inEight, inOne);  // the filter reaches a pixel's neighbours
}

// What ffprobe says of a video's first stream: "codec width height frames".
std::string probe(const fs::path& video) {
    return test::runCommand("ffprobe",
                            "-v error -count_frames -select_streams v:0 -show_entries "
                            "stream=codec_name,width,height,nb_read_frames -of csv=p=0 " +
                                q(video))
        .output;
}

TEST(RenderCli, OrbitVideosReadBackWithTheirFrameCountAndSize) {
    const fs::path dir = test::scratchDir();
    const std::string scene = " --analytic matte --angular 4 --spatial 16";
    test::CommandResult r =
        render(scene + " --orbit 12 --width 96 --height 64 --video " + q(dir / "orbit.mp4"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("wrote " + (dir / "orbit.mp4").string() +
                            ": 12 frames of 96x64 at 30 fps, H.264, BLI"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(probe(dir / "orbit.mp4"), "h264,96,64,12\n");
    // stereo, two modes (a file each), an odd size (padded to even for H.264's 4:2:0)
    r = render(scene +
               " --orbit 5 --width 47 --height 31 --stereo sbs --interp BLI,NNI --fps 24 --video " +
               q(dir / "pair.mp4"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_EQ(probe(dir / "pair_BLI.mp4"), "h264,94,32,5\n");
    EXPECT_EQ(probe(dir / "pair_NNI.mp4"), "h264,94,32,5\n");
    // a folder that does not exist: an error naming the file, nothing left behind
    r = render(scene + " --orbit 3 --width 32 --height 32 --video " + q(dir / "missing" / "o.mp4"));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find((dir / "missing" / "o.mp4").string() + ": ffmpeg"), std::string::npos)
        << r.output;
    std::size_t left = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++left;
    EXPECT_EQ(left, 3u);  // orbit.mp4, pair_BLI.mp4, pair_NNI.mp4: no temporaries
    r = render(scene + " -o " + q(dir / "x"));
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("give either --views or --orbit"), std::string::npos) << r.output;
}

// --depth stores an analytic scene's depth as cslf-pack would: the GPU's depth bytes are those
// of the codec at its resolution (BC4 at W/2: a sixteenth of binary16 at W), and the renders
// differ where depth matters (DBLI) but not where it does not (BLI).
TEST(RenderCli, AnalyticDepthIsStoredAsThePackerStoresIt) {
    const fs::path dir = test::scratchDir();
    const std::string scene =
        " --analytic matte --codec bc1 --angular 4 --spatial 32 --orbit 1 --width 48 --height 48"
        " --interp BLI,DBLI";
    std::map<std::string, nlohmann::json> reports;
    for (const char* depth : {"full", "bc4-half"}) {
        const fs::path out = dir / depth;
        const test::CommandResult r = render(scene + " --depth " + depth + " -o " + q(out) +
                                             " --json " + q(out / "report.json"));
        ASSERT_EQ(r.status, 0) << r.output;
        std::ifstream f(out / "report.json");
        reports[depth] = nlohmann::json::parse(f);
    }
    // the same views stored (empty ones are not), 32 x 32 x 2 bytes against 16 x 16 / 2 each
    EXPECT_GT(reports["bc4-half"]["gpu_depth_bytes"].get<long>(), 0);
    EXPECT_EQ(reports["full"]["gpu_depth_bytes"].get<long>(),
              16 * reports["bc4-half"]["gpu_depth_bytes"].get<long>());
    const auto difference = [&](const char* mode) {
        const std::string name = std::string("view_000_") + mode + ".exr";
        const Image a = readImage(dir / "full" / name), b = readImage(dir / "bc4-half" / name);
        return maxDifference(a, 0, 0, b);
    };
    EXPECT_EQ(difference("BLI"), 0.0);
    EXPECT_GT(difference("DBLI"), 0.01);
    const test::CommandResult bad = render(scene + " --depth eighth -o " + q(dir / "bad"));
    EXPECT_EQ(bad.status, 1);
    EXPECT_NE(bad.output.find("unknown --depth 'eighth' (full, half, quarter, bc4, bc4-half)"),
              std::string::npos)
        << bad.output;
}

}  // namespace
}  // namespace cslf
