// cslf-compare end to end: against a truth EXR with R, G, B, A, Z (as `./cslf truth` writes
// it) it reports the object, edge-band and phantom errors beside PSNR/SSIM, the same numbers as
// the library's measureErrors, and writes the error picture; against a reference without Z,
// PSNR/SSIM only.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "cslf/image.h"
#include "cslf/metrics.h"
#include "../pack/test_util.h"

namespace cslf {
namespace {

namespace fs = std::filesystem;

using Result = test::CommandResult;

Result runCompare(const std::string& args) { return test::runCommand(CSLF_COMPARE_EXE, args); }

std::string q(const fs::path& p) {  // quoted for the shell (GCC 12 warns on "'" + string)
    std::string s(1, '\'');
    s.append(p.string());
    s.push_back('\'');
    return s;
}

// R, G, B, A and Z (float), as the truth renders are.
void writeTruth(const fs::path& file, const Image& im, const std::vector<float>& z) {
    OIIO::ImageSpec spec(im.width, im.height, 5, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A", "Z"};
    std::vector<float> data;
    for (std::size_t k = 0; k < im.pixels.size(); ++k) {
        for (int c = 0; c < 4; ++c) data.push_back(im.pixels[k][c]);
        data.push_back(z[k]);
    }
    auto out = OIIO::ImageOutput::create(file.string());
    ASSERT_TRUE(out && out->open(file.string(), spec) &&
                out->write_image(OIIO::TypeDesc::FLOAT, data.data()) && out->close());
}

TEST(CompareCli, ReportsObjectEdgeAndPhantomErrorsAgainstATruthWithDepth) {
    const fs::path dir = fs::temp_directory_path() / ("cslf_compare_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // 24 x 16: an object (depth 2) in columns 0..11, nothing beyond. The render is off by 0.1
    // (encoded) on object columns 0..9 and draws a ghost (alpha 0.3) on background columns 20..23.
    const int w = 24, h = 16;
    Image truth(w, h, glm::vec4(0.0f)), render(w, h, glm::vec4(0.0f));
    std::vector<float> z(std::size_t(w) * h, std::numeric_limits<float>::infinity());
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (x < 12) {
                truth.at(x, y) = glm::vec4(glm::vec3(srgbDecode(0.5f)), 1.0f);
                // column 11: the right colour at coverage 0.4, a hole
                render.at(x, y) =
                    glm::vec4(glm::vec3(srgbDecode(x < 10 ? 0.6f : 0.5f)), x == 11 ? 0.4f : 1.0f);
                z[std::size_t(y) * w + x] = 2.0f;
            } else if (x >= 20) {
                render.at(x, y) = glm::vec4(glm::vec3(0.0f), 0.3f);
            }
        }
    }
    writeTruth(dir / "truth.exr", truth, z);
    writeExr(dir / "render.exr", render);
    const Result r = runCompare(q(dir / "truth.exr") + " " + q(dir / "render.exr") +
                                " --error-pictures " + q(dir / "errors"));
    ASSERT_EQ(r.status, 0) << r.output;
    const nlohmann::json j = nlohmann::json::parse(r.output.substr(r.output.find('{')));
    const ImageErrors e = measureErrors(render, truth, z);
    EXPECT_NEAR(j["psnr_db"].get<double>(), e.psnr, 1e-5);
    EXPECT_NEAR(j["ssim"].get<double>(), e.ssim, 1e-5);
    EXPECT_NEAR(j["object_psnr_db"].get<double>(), e.objectPsnr, 1e-5);
    EXPECT_NEAR(j["edge_psnr_db"].get<double>(), e.edgePsnr, 1e-5);
    EXPECT_NEAR(j["phantom_share"].get<double>(), e.phantomShare, 1e-6);
    EXPECT_NEAR(j["hole_share"].get<double>(), e.holeShare, 1e-6);
    // By hand: object MSE 0.01 * 10/12; the band (columns 9..14) has 1 wrong column of 6;
    // 4 of the 12 background columns are phantoms; 1 of the 12 object columns is a hole.
    EXPECT_NEAR(j["object_psnr_db"].get<double>(), -10.0 * std::log10(0.01 * 10.0 / 12.0), 1e-3);
    EXPECT_NEAR(j["edge_psnr_db"].get<double>(), -10.0 * std::log10(0.01 / 6.0), 1e-3);
    EXPECT_NEAR(j["phantom_share"].get<double>(), 4.0 / 12.0, 1e-6);
    EXPECT_NEAR(j["hole_share"].get<double>(), 1.0 / 12.0, 1e-6);
    EXPECT_EQ(j["object_pixels"].get<int>(), 12 * h);
    EXPECT_EQ(j["edge_pixels"].get<int>(), 6 * h);
    EXPECT_EQ(j["background_pixels"].get<int>(), 12 * h);
    const fs::path png = dir / "errors" / "render_error.png";
    ASSERT_TRUE(fs::exists(png)) << r.output;
    EXPECT_EQ(j["error_picture"].get<std::string>(), png.string());
    const Image picture = readImage(png);
    EXPECT_EQ(picture.width, 3 * w);
    EXPECT_EQ(picture.height, h);

    // A reference without depth: PSNR and SSIM only.
    writeExr(dir / "plain.exr", truth);
    const Result p = runCompare(q(dir / "plain.exr") + " " + q(dir / "render.exr"));
    ASSERT_EQ(p.status, 0) << p.output;
    const nlohmann::json q = nlohmann::json::parse(p.output.substr(p.output.find('{')));
    EXPECT_NEAR(q["psnr_db"].get<double>(), e.psnr, 1e-5);
    EXPECT_FALSE(q.contains("object_psnr_db"));
    fs::remove_all(dir);
}

}  // namespace
}  // namespace cslf
