// Cameras: the documented ray formula and the views file, including its bad inputs.
#include "cslf/camera.h"

#include <fstream>

#include <gtest/gtest.h>

#include "cslf/error.h"

namespace cslf {
namespace {

TEST(Camera, CentralPixelLooksAtTheTargetAndRowZeroIsOnTop) {
    Camera c;
    c.eye = {0, -5, 0};
    c.target = {0, 0, 0};
    c.width = c.height = 3;
    c.fovDeg = 90;
    EXPECT_EQ(glm::normalize(c.rayDirection(1, 1)), glm::dvec3(0, 1, 0));
    const glm::dvec3 top = c.rayDirection(1, 0);
    EXPECT_GT(top.z, 0.0);                   // row 0 is up (+Z)
    EXPECT_NEAR(top.z, 2.0 / 3.0, 1e-12);    // tan(45 deg) * (1 - 2 * 0.5 / 3)
    EXPECT_GT(c.rayDirection(2, 1).x, 0.0);  // column 2 is right (+X when looking along +Y)
}

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
    const auto p = std::filesystem::temp_directory_path() / name;
    std::ofstream(p) << text;
    return p;
}

TEST(Camera, LoadsAndSavesTheViewsFormat) {
    const auto p =
        writeTemp("cslf_views_ok.json", R"({"views":[{"eye":[1,2,3],"target":[0,0,0],"up":[0,0,1],)"
                                        R"("fov_deg":30,"width":64,"height":32}]})");
    const auto cams = loadCameras(p);
    ASSERT_EQ(cams.size(), 1u);
    EXPECT_EQ(cams[0].eye, glm::dvec3(1, 2, 3));
    EXPECT_EQ(cams[0].width, 64);
    EXPECT_EQ(cams[0].height, 32);
    saveCameras(p, cams);
    EXPECT_EQ(loadCameras(p)[0].fovDeg, 30.0);
}

void expectError(const std::string& json, const std::string& fragment) {
    const auto p = writeTemp("cslf_views_bad.json", json);
    try {
        loadCameras(p);
        ADD_FAILURE() << "accepted: " << json;
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("cslf_views_bad.json"), std::string::npos);
    }
}

TEST(Camera, BadViewsFilesNameTheFileAndTheProblem) {
    expectError("{", "not valid JSON");
    expectError(R"({"cams":[]})", "'views' array");
    expectError(R"({"views":[]})", "empty");
    expectError(R"({"views":[{"eye":[1,2],"target":[0,0,0]}]})", "'eye' must be an array of 3");
    expectError(R"({"views":[{"eye":[0,0,5],"target":[0,0,0]}]})", "parallel");
    expectError(R"({"views":[{"eye":[1,2,3],"target":[0,0,0],"width":1e9}]})", "1..16384");
    expectError(R"({"views":[{"eye":[1,2,3],"target":[0,0,0],"fov_deg":180}]})", "fov_deg");
    EXPECT_THROW(loadCameras("/nonexistent/views.json"), Error);
}

}  // namespace
}  // namespace cslf
