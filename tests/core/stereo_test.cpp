// Stereo eyes as Blender's convergence modes place them, the frames that hold two eyes, and
// the turntable orbit.
#include "cslf/stereo.h"

#include <cmath>

#include <gtest/gtest.h>

#include "cslf/camera_path.h"
#include "cslf/error.h"

namespace cslf {
namespace {

Camera centreCamera() {
    Camera c;
    c.eye = {0.5, -4.0, 1.0};
    c.target = {0.5, 0.0, 1.0};  // looking along +Y: the camera's right is +X
    c.fovDeg = 40.0;
    c.width = 160;
    c.height = 100;
    return c;
}

// Normalised device x of a world point in camera c (the inverse of Camera::rayDirection).
double ndcX(const Camera& c, const glm::dvec3& p) {
    const CameraBasis b = cameraBasis(c);
    const glm::dvec3 d = p - c.eye;
    // d = s (forward + x right + y up) with forward, right, up the basis' (not orthogonal once
    // shifted): solve the 3x3 system
    const glm::dmat3 m(b.forward, b.right, b.up);
    const glm::dvec3 sxy = glm::inverse(m) * d;
    return sxy.y / sxy.x;
}

TEST(Stereo, EyesSitHalfTheInterocularDistanceEitherSideAlongTheCameraRight) {
    for (const auto mode :
         {StereoConvergence::OffAxis, StereoConvergence::Parallel, StereoConvergence::ToeIn}) {
        StereoSettings s;
        s.convergence = mode;
        const auto [l, r] = stereoEyes(centreCamera(), s);
        EXPECT_NEAR(l.eye.x, 0.5 - 0.0325, 1e-12);
        EXPECT_NEAR(r.eye.x, 0.5 + 0.0325, 1e-12);
        EXPECT_EQ(l.eye.y, -4.0);
        EXPECT_EQ(l.width, 160);
        EXPECT_EQ(r.fovDeg, 40.0);
    }
}

TEST(Stereo, OffAxisAndToeInEyesMeetOnTheConvergencePlaneParallelOnesDoNot) {
    const Camera c = centreCamera();
    const glm::dvec3 onPlane = c.eye + glm::dvec3(0.0, 1.95, 0.0);  // Blender's default distance
    const glm::dvec3 beyond = c.eye + glm::dvec3(0.0, 6.0, 0.0);
    StereoSettings s;
    for (const auto mode : {StereoConvergence::OffAxis, StereoConvergence::ToeIn}) {
        s.convergence = mode;
        const auto [l, r] = stereoEyes(c, s);
        EXPECT_NEAR(ndcX(l, onPlane), 0.0, 1e-12);  // zero parallax at the convergence plane
        EXPECT_NEAR(ndcX(r, onPlane), 0.0, 1e-12);
        // beyond it, positive (uncrossed) parallax: the left eye sees it further left
        EXPECT_LT(ndcX(l, beyond), ndcX(r, beyond));
    }
    s.convergence = StereoConvergence::OffAxis;
    const auto [l, r] = stereoEyes(c, s);
    EXPECT_EQ(l.target - l.eye, c.target - c.eye);  // off-axis eyes stay parallel
    s.convergence = StereoConvergence::Parallel;
    const auto [pl, pr] = stereoEyes(c, s);
    EXPECT_GT(ndcX(pl, onPlane), 0.0);  // no convergence: the left eye sees it to the right
    EXPECT_LT(ndcX(pr, onPlane), 0.0);
    EXPECT_EQ(pl.shift, glm::dvec2(0.0));
    s.convergenceDistance = 0.0;
    EXPECT_THROW(stereoEyes(c, s), Error);
    s.convergenceDistance = 1.0;
    s.interocularDistance = -0.1;
    EXPECT_THROW(stereoEyes(c, s), Error);
}

TEST(Stereo, FramesHoldTheEyesWhereTheLayoutSays) {
    Image left(3, 2, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f)),
        right(3, 2, glm::vec4(0.7f, 0.8f, 0.9f, 0.5f));
    left.at(0, 0) = glm::vec4(1.0f);
    const Image sbs = composeStereo(StereoLayout::SideBySide, left, right);
    ASSERT_EQ(glm::ivec2(sbs.width, sbs.height), glm::ivec2(6, 2));
    EXPECT_EQ(sbs.at(0, 0), glm::vec4(1.0f));
    EXPECT_EQ(sbs.at(3, 1), right.at(0, 1));
    const Image ou = composeStereo(StereoLayout::OverUnder, left, right);
    ASSERT_EQ(glm::ivec2(ou.width, ou.height), glm::ivec2(3, 4));
    EXPECT_EQ(ou.at(2, 1), left.at(2, 1));  // row 0 is the top: left above
    EXPECT_EQ(ou.at(2, 2), right.at(2, 0));
    const Image ana = composeStereo(StereoLayout::Anaglyph, left, right);
    EXPECT_EQ(ana.at(1, 1), glm::vec4(0.1f, 0.8f, 0.9f, 1.0f));  // red from the left eye
    EXPECT_THROW(composeStereo(StereoLayout::SideBySide, left, Image(2, 2)), Error);
}

TEST(Orbit, EvenlySpacedFromTheFrontLookingAtTheCentreWithTheBoxInView) {
    Box box;
    box.center = {10.0, -3.0, 2.0};
    box.halfExtents = {2.0, 1.0, 0.5};
    OrbitSettings s;
    s.frames = 8;
    const std::vector<Camera> path = orbitPath(box, s);
    ASSERT_EQ(path.size(), 8u);
    const double radius = glm::length(box.halfExtents);
    for (std::size_t k = 0; k < path.size(); ++k) {
        const glm::dvec3 d = path[k].eye - box.center;
        EXPECT_NEAR(std::asin(d.z / glm::length(d)), glm::radians(20.0), 1e-12);
        EXPECT_EQ(path[k].target, box.center);
        // the bounding sphere fits the (narrower, vertical) field of view
        EXPECT_LT(std::asin(radius / glm::length(d)), glm::radians(20.0));
        EXPECT_GT(std::asin(radius / glm::length(d)), glm::radians(18.0));
        const glm::dvec3 e = path[(k + 1) % 8].eye - box.center;
        const double step = std::atan2(d.x * e.y - d.y * e.x, d.x * e.x + d.y * e.y);
        EXPECT_NEAR(step, 2.0 * M_PI / 8.0, 1e-12);  // counter-clockwise seen from above
    }
    EXPECT_NEAR(path[0].eye.x, box.center.x, 1e-9);  // the first in front, on -Y
    EXPECT_LT(path[0].eye.y, box.center.y);
    // an arc: a swing across the front, its ends at +-arc/2 about -Y
    s.arcDeg = 90.0;
    s.frames = 5;
    const std::vector<Camera> swing = orbitPath(box, s);
    const auto azimuth = [&](const Camera& c) {
        return std::atan2(c.eye.y - box.center.y, c.eye.x - box.center.x);
    };
    EXPECT_NEAR(azimuth(swing[0]), glm::radians(-90.0 - 45.0), 1e-12);
    EXPECT_NEAR(azimuth(swing[2]), glm::radians(-90.0), 1e-12);
    EXPECT_NEAR(azimuth(swing[4]), glm::radians(-90.0 + 45.0), 1e-12);
    s.arcDeg = 0.0;
    EXPECT_THROW(orbitPath(box, s), Error);
    s.arcDeg = 360.0;
    s.distance = 1.0;  // inside the bounding sphere
    EXPECT_THROW(orbitPath(box, s), Error);
}

}  // namespace
}  // namespace cslf
