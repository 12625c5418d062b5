// The thin lens: a pinhole is the camera itself; every lens point sees the focus plane where
// the pinhole does, and other depths spread with the aperture; Blender's f-stop.
#include "cslf/thin_lens.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "cslf/error.h"

namespace cslf {
namespace {

Camera camera() {
    Camera c;
    c.eye = {1.0, -5.0, 0.5};
    c.target = {0.0, 0.0, 0.0};
    c.fovDeg = 30.0;
    c.width = 200;
    c.height = 100;
    return c;
}

// NDC of a world point in camera c (the inverse of Camera::rayDirection).
glm::dvec2 ndc(const Camera& c, const glm::dvec3& p) {
    const CameraBasis b = cameraBasis(c);
    const glm::dvec3 sxy = glm::inverse(glm::dmat3(b.forward, b.right, b.up)) * (p - c.eye);
    return {sxy.y / sxy.x, sxy.z / sxy.x};
}

// Lens points 0 .. count - 1.
std::vector<Camera> lensPoints(const Camera& c, const ThinLens& lens, int count) {
    std::vector<Camera> points;
    for (int k = 0; k < count; ++k) points.push_back(lensSampleCamera(c, lens, k));
    return points;
}

TEST(ThinLens, APinholeIsTheCameraItself) {
    for (const Camera& c : lensPoints(camera(), {0.0, 3.0}, 8)) {
        EXPECT_EQ(c.eye, camera().eye);
        EXPECT_EQ(c.target, camera().target);
        EXPECT_EQ(c.shift, camera().shift);
    }
}

TEST(ThinLens, TheFocusPlaneIsSharpOtherDepthsSpreadWithTheAperture) {
    const Camera c = camera();
    const glm::dvec3 f = glm::normalize(c.target - c.eye);
    const glm::dvec3 side = glm::normalize(glm::cross(f, c.up));
    const double focus = 4.0;
    const glm::dvec3 onPlane = c.eye + focus * f + 0.3 * side;  // off the axis, in focus
    const glm::dvec3 nearer = c.eye + 2.0 * f + 0.3 * side;
    const auto spread = [&](double radius, const glm::dvec3& p) {
        double m = 0.0;
        const glm::dvec2 pin = ndc(c, p);
        for (const Camera& l : lensPoints(c, {radius, focus}, 32)) {
            m = std::max(m, glm::length(ndc(l, p) - pin));
            EXPECT_LE(glm::length(l.eye - c.eye), radius * (1.0 + 1e-12));
        }
        return m;
    };
    EXPECT_LT(spread(0.05, onPlane), 1e-12);
    EXPECT_GT(spread(0.05, nearer), 1e-3);
    EXPECT_NEAR(spread(0.10, nearer) / spread(0.05, nearer), 2.0, 1e-9);  // linear in the radius
    // the lens points are centred on the eye, the first is the pinhole, and any first K are
    // spread over the disc: their mean is near the centre
    const std::vector<Camera> points = lensPoints(c, {0.05, focus}, 64);
    EXPECT_EQ(points[0].eye, c.eye);
    EXPECT_EQ(points[0].shift, c.shift);
    for (int k : {8, 16, 64}) {
        glm::dvec3 mean(0.0);
        for (int i = 0; i < k; ++i) mean += (points[std::size_t(i)].eye - c.eye) / double(k);
        EXPECT_LT(glm::length(mean), 0.2 * 0.05) << k;
    }
    EXPECT_THROW(lensSampleCamera(c, {0.05, 0.0}, 4), Error);
    EXPECT_THROW(lensSampleCamera(c, {0.05, 1.0}, -1), Error);
}

TEST(ThinLens, BlenderFStopGivesFocalLengthOverTwiceIt) {
    // 50 mm on a 36 mm sensor fitted to the wider side: tan(h / 2) = 18 / 50
    Camera c = camera();
    const double aspect = 2.0;
    c.fovDeg = glm::degrees(2.0 * std::atan(18.0 / 50.0 / aspect));
    EXPECT_NEAR(apertureRadiusForFStop(c, 2.8), 0.050 / (2.0 * 2.8), 1e-12);
    c.width = 100;  // taller than wide: the sensor fits the height
    c.height = 200;
    c.fovDeg = glm::degrees(2.0 * std::atan(18.0 / 50.0));
    EXPECT_NEAR(apertureRadiusForFStop(c, 4.0), 0.050 / 8.0, 1e-12);
    EXPECT_THROW(apertureRadiusForFStop(c, 0.0), Error);
}

}  // namespace
}  // namespace cslf
