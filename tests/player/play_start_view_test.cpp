// The windowed player under Xvfb starts from the scene camera a file records (format version
// 5): its first frame, overlay hidden, is cslf-render's image of that camera (`--views
// scene`), and a file without one starts elsewhere. Both programs draw with the same
// renderer on the same Mesa driver, so they agree to within the sRGB rounding of the window.
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../pack/test_util.h"

namespace cslf {
namespace {

namespace fs = std::filesystem;

// A quoted shell argument (built by append: GCC 12 warns falsely on "'" + string).
std::string q(const fs::path& p) {
    std::string s(1, '\'');
    s.append(p.string());
    s.push_back('\'');
    return s;
}

double meanAbsoluteDifference(const Image& a, const Image& b) {
    double sum = 0.0;
    for (std::size_t k = 0; k < a.pixels.size(); ++k) {
        for (int c = 0; c < 3; ++c)
            sum += std::abs(double(a.pixels[k][c]) - double(b.pixels[k][c]));
    }
    return sum / double(3 * a.pixels.size());
}

// The window's frame after `frames` frames of a still camera.
Image play(const fs::path& file, const fs::path& shot, int frames, const std::string& extra) {
    const test::CommandResult r = test::runCommand(
        "xvfb-run", "-a -s '-screen 0 1024x768x24' " CSLF_PLAY_EXE " " + q(file) +
                        " --interp BLI --no-overlay --frames " + std::to_string(frames) +
                        " --width 320 --height 240 --screenshot " + q(shot) + extra);
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("start view: "), std::string::npos) << r.output;
    return readImage(shot);
}

Image playFirstFrame(const fs::path& file, const fs::path& shot, const std::string& extra = "") {
    return play(file, shot, 3, extra);
}

// The scene camera of these tests: off every axis, not the player's default view of the box,
// the size of the players' windows here.
Camera sceneCamera() {
    Camera c;
    c.eye = {1.9, -2.6, 1.3};
    c.target = {0.1, 0.0, -0.2};
    c.up = {0.0, 0.0, 1.0};
    c.fovDeg = 50.0;
    c.width = 320;
    c.height = 240;
    return c;
}

// An analytic light field (rgba8, N = 4) recording sceneCamera(), written to dir/camera.cslf.
LightFieldFile writeCameraFile(const fs::path& dir, int spatial) {
    LightFieldFile f = encodeLightField(test::analyticLightField({4, spatial}), Codec::Rgba8);
    f.sceneCamera = sceneCamera();
    writeLightFieldFile(dir / "camera.cslf", f);
    return f;
}

TEST(Player, StartsFromTheSceneCameraTheFileRecords) {
    const fs::path dir = test::scratchDir();
    LightFieldFile f = writeCameraFile(dir, 32);
    f.sceneCamera.reset();
    writeLightFieldFile(dir / "plain.cslf", f);

    const test::CommandResult r = test::runCommand(
        CSLF_RENDER_EXE,
        q(dir / "camera.cslf") + " --views scene --interp BLI -o " + q(dir / "render"));
    ASSERT_EQ(r.status, 0) << r.output;
    const Image expected = readImage(dir / "render" / "view_000_BLI.png");
    // one pass: the antialiasing passes, added while still, are the next test's
    const Image played = playFirstFrame(dir / "camera.cslf", dir / "camera.png", " --no-antialias");
    ASSERT_EQ(played.width, 320);
    ASSERT_EQ(played.height, 240);
    // Tolerance: sRGB rounding of the window against the PNG (measured 0.00006 on llvmpipe);
    // another view differs by far more (the box view: 0.07).
    EXPECT_LT(meanAbsoluteDifference(played, expected), 0.01);
    const Image elsewhere =
        playFirstFrame(dir / "plain.cslf", dir / "plain.png", " --no-antialias");
    EXPECT_GT(meanAbsoluteDifference(elsewhere, expected), 0.05);

    const test::CommandResult none = test::runCommand(
        CSLF_RENDER_EXE, q(dir / "plain.cslf") + " --views scene -o " + q(dir / "x"));
    EXPECT_EQ(none.status, 1);
    EXPECT_NE(
        none.output.find("plain.cslf: --views scene: the light field records no scene camera"),
        std::string::npos)
        << none.output;
}

// --record-path: the walk, 30 views a second from the first frame, each the camera of its
// moment (here the scene camera: nothing moves it), which cslf-render renders again bigger.
TEST(Player, RecordsTheWalkForCslfRenderToRenderAgain) {
    const fs::path dir = test::scratchDir();
    writeCameraFile(dir, 16);
    const Camera c = sceneCamera();
    const test::CommandResult r = test::runCommand(
        "xvfb-run", "-a -s '-screen 0 1024x768x24' " CSLF_PLAY_EXE " " + q(dir / "camera.cslf") +
                        " --frames 12 --width 320 --height 240 --record-path " +
                        q(dir / "walk.json"));
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("recorded the walk: "), std::string::npos) << r.output;
    nlohmann::json walk;
    std::ifstream(dir / "walk.json") >> walk;
    EXPECT_EQ(walk["views_per_second"], 30.0);
    const std::vector<Camera> views = loadCameras(dir / "walk.json");
    ASSERT_GE(views.size(), 1u);
    for (const Camera& v : views) {
        EXPECT_LT(glm::length(v.eye - c.eye), 1e-9);
        EXPECT_NEAR(v.fovDeg, 50.0, 1e-9);
        EXPECT_EQ(v.width, 320);
    }
    const test::CommandResult video = test::runCommand(
        CSLF_RENDER_EXE, q(dir / "camera.cslf") + " --views " + q(dir / "walk.json") +
                             " --width 640 --video " + q(dir / "walk.mp4"));
    ASSERT_EQ(video.status, 0) << video.output;
    EXPECT_NE(
        video.output.find(": " + std::to_string(views.size()) + " frames of 640x480 at 30 fps"),
        std::string::npos)
        << video.output;
}

// The player's stereo draws both eyes into the window as cslf-render composes them: side by
// side each eye is half the window (its own aspect), anaglyph both are the whole window. Its
// antialiasing passes are each eye's, as cslf-render's: after 3 frames (the first drawn
// directly, then passes 0 and 1) the window is --aa 2.
TEST(Player, StereoInTheWindowIsCslfRendersStereoFrame) {
    const fs::path dir = test::scratchDir();
    writeCameraFile(dir, 32);
    const Camera c = sceneCamera();
    for (const std::string layout : {"sbs", "anaglyph"}) {
        Camera eye = c;
        if (layout == "sbs") eye.width = 160;
        saveCameras(dir / "eye.json", {eye});
        const std::string stereo =
            " --stereo " + layout + " --interocular 0.3 --convergence-distance 3";
        const test::CommandResult r = test::runCommand(
            CSLF_RENDER_EXE, q(dir / "camera.cslf") + " --views " + q(dir / "eye.json") +
                                 " --interp BLI --aa 2" + stereo + " -o " + q(dir / layout));
        ASSERT_EQ(r.status, 0) << r.output;
        const Image expected = readImage(dir / layout / "view_000_BLI.png");
        const test::CommandResult one = test::runCommand(
            CSLF_RENDER_EXE, q(dir / "camera.cslf") + " --views " + q(dir / "eye.json") +
                                 " --interp BLI" + stereo + " -o " + q(dir / (layout + "1")));
        ASSERT_EQ(one.status, 0) << one.output;
        const Image played = playFirstFrame(dir / "camera.cslf", dir / (layout + ".png"), stereo);
        ASSERT_EQ(played.width, expected.width);
        const double same = meanAbsoluteDifference(played, expected);
        const double onePass =
            meanAbsoluteDifference(played, readImage(dir / (layout + "1") / "view_000_BLI.png"));
        const Image mono = playFirstFrame(dir / "camera.cslf", dir / (layout + "_mono.png"));
        const double other = meanAbsoluteDifference(mono, expected);  // stereo is not mono
        std::printf(
            "%s: the window against cslf-render --aa 2 %.5f, against one pass %.5f, the "
            "mono window %.5f\n",
            layout.c_str(), same, onePass, other);
        EXPECT_LT(same, 0.002) << layout;
        EXPECT_GT(onePass, 2.0 * same) << layout;
        EXPECT_GT(other, 4.0 * same + 0.004) << layout;
    }
}

// Depth of field in the window: still, the player adds one pass a frame, lens point and pixel
// offset, so its frame K is cslf-render's image with K lens samples and --aa K (the same
// progressive sequence).
TEST(Player, DepthOfFieldConvergesToCslfRendersKSampleImage) {
    const fs::path dir = test::scratchDir();
    writeCameraFile(dir, 32);
    const std::string lens = " --aperture 0.2 --focus-distance 1.5";
    const test::CommandResult r = test::runCommand(
        CSLF_RENDER_EXE, q(dir / "camera.cslf") +
                             " --views scene --interp BLI --lens-samples 8 --aa 8" + lens + " -o " +
                             q(dir / "render"));
    ASSERT_EQ(r.status, 0) << r.output;
    const Image expected = readImage(dir / "render" / "view_000_BLI.png");
    const Image afterThree =
        playFirstFrame(dir / "camera.cslf", dir / "dof3.png", lens);  // 3 frames
    // --frames 8: frames 0..7, passes 0..7
    const double same =
        meanAbsoluteDifference(play(dir / "camera.cslf", dir / "dof8.png", 8, lens), expected);
    const double three = meanAbsoluteDifference(afterThree, expected);
    const double pinhole =
        meanAbsoluteDifference(playFirstFrame(dir / "camera.cslf", dir / "pin.png"), expected);
    std::printf(
        "against 8 lens samples: the window after 8 frames %.5f, after 3 %.5f, the pinhole %.5f\n",
        same, three, pinhole);
    EXPECT_LT(same, 0.002);
    EXPECT_GT(three, 2.0 * same);
    EXPECT_GT(pinhole, 4.0 * same);
}

// Antialiasing in the window: a moving frame is one pass through each pixel's centre; still,
// the player adds one pass of Cycles' pixel filter a frame from the second frame on, so its
// frame K + 1 is cslf-render --aa K. --no-antialias keeps the one pass.
TEST(Player, AntialiasingWhileStillConvergesToCslfRendersFilteredImage) {
    const fs::path dir = test::scratchDir();
    writeCameraFile(dir, 32);
    for (const char* aa : {"1", "8"}) {
        const test::CommandResult r = test::runCommand(
            CSLF_RENDER_EXE, q(dir / "camera.cslf") + " --views scene --interp BLI --aa " + aa +
                                 " -o " + q(dir / ("render" + std::string(aa))));
        ASSERT_EQ(r.status, 0) << r.output;
    }
    const Image filtered = readImage(dir / "render8" / "view_000_BLI.png");
    const Image centres = readImage(dir / "render1" / "view_000_BLI.png");
    const Image nine = play(dir / "camera.cslf", dir / "aa9.png", 9, "");
    const Image three = play(dir / "camera.cslf", dir / "aa3.png", 3, "");
    const Image off = play(dir / "camera.cslf", dir / "one9.png", 9, " --no-antialias");
    const double same = meanAbsoluteDifference(nine, filtered);
    const double apart = meanAbsoluteDifference(centres, filtered);
    std::printf(
        "against --aa 8: the window after 9 frames %.5f, after 3 %.5f, one pass %.5f; "
        "--no-antialias against one pass %.5f\n",
        same, meanAbsoluteDifference(three, filtered), apart, meanAbsoluteDifference(off, centres));
    EXPECT_LT(same, 0.0005);
    EXPECT_GT(apart, 4.0 * same);
    EXPECT_GT(meanAbsoluteDifference(three, filtered), 2.0 * same);
    EXPECT_LT(meanAbsoluteDifference(off, centres), 0.0005);
}

}  // namespace
}  // namespace cslf
