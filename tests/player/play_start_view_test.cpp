// The windowed player under Xvfb starts from the scene camera a file records (format version
// 5): its first frame, overlay hidden, is cslf-render's image of that camera (`--views
// scene`), and a file without one starts elsewhere. Both programs draw with the same
// renderer on the same Mesa driver, so they agree to within the sRGB rounding of the window.
#include <gtest/gtest.h>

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
        for (int c = 0; c < 3; ++c) sum += std::abs(double(a.pixels[k][c]) - double(b.pixels[k][c]));
    }
    return sum / double(3 * a.pixels.size());
}

Image playFirstFrame(const fs::path& file, const fs::path& shot) {
    const test::CommandResult r = test::runCommand(
        "xvfb-run", "-a -s '-screen 0 1024x768x24' " CSLF_PLAY_EXE " " + q(file) +
                        " --interp BLI --no-overlay --frames 3 --width 320 --height 240 --screenshot " +
                        q(shot));
    EXPECT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("start view: "), std::string::npos) << r.output;
    return readImage(shot);
}

TEST(Player, StartsFromTheSceneCameraTheFileRecords) {
    const fs::path dir = test::scratchDir();
    LightFieldFile f = encodeLightField(test::analyticLightField({4, 32}), Codec::Rgba8);
    writeLightFieldFile(dir / "plain.cslf", f);
    Camera c;  // off every axis, not the player's default view of the box
    c.eye = {1.9, -2.6, 1.3};
    c.target = {0.1, 0.0, -0.2};
    c.up = {0.0, 0.0, 1.0};
    c.fovDeg = 50.0;
    c.width = 320;
    c.height = 240;
    f.sceneCamera = c;
    writeLightFieldFile(dir / "camera.cslf", f);

    const test::CommandResult r = test::runCommand(
        CSLF_RENDER_EXE, q(dir / "camera.cslf") + " --views scene --interp BLI -o " + q(dir / "render"));
    ASSERT_EQ(r.status, 0) << r.output;
    const Image expected = readImage(dir / "render" / "view_000_BLI.png");
    const Image played = playFirstFrame(dir / "camera.cslf", dir / "camera.png");
    ASSERT_EQ(played.width, 320);
    ASSERT_EQ(played.height, 240);
    // Tolerance: sRGB rounding of the window against the PNG (measured 0.00006 on llvmpipe);
    // another view differs by far more (the box view: 0.07).
    EXPECT_LT(meanAbsoluteDifference(played, expected), 0.01);
    const Image elsewhere = playFirstFrame(dir / "plain.cslf", dir / "plain.png");
    EXPECT_GT(meanAbsoluteDifference(elsewhere, expected), 0.05);

    const test::CommandResult none = test::runCommand(
        CSLF_RENDER_EXE, q(dir / "plain.cslf") + " --views scene -o " + q(dir / "x"));
    EXPECT_EQ(none.status, 1);
    EXPECT_NE(none.output.find("plain.cslf: --views scene: the light field records no scene camera"),
              std::string::npos) << none.output;
}

}  // namespace
}  // namespace cslf
