// Navigation: orbiting keeps the distance, panning keeps the direction, zooming shrinks the
// distance geometrically, fly mode moves eye and target together, setView round-trips.
#include "navigation.h"

#include <gtest/gtest.h>

namespace cslf {
namespace {

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double tol = 1e-9) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

TEST(Navigation, OrbitKeepsTheTargetAndDistance) {
    Navigation nav({1, 2, 3}, 5.0);
    nav.orbit(120, -40);
    EXPECT_NEAR(glm::length(nav.eye() - nav.target()), 5.0, 1e-12);
    expectNear(nav.target(), {1, 2, 3});
    nav.orbit(0, 1e6);  // pitch is clamped short of the pole
    const Camera c = nav.camera(40, 100, 100);
    EXPECT_GT(glm::length(glm::cross(c.target - c.eye, c.up)), 1e-3);
}

TEST(Navigation, PanMovesEyeAndTargetAlikeAndZoomScalesTheDistance) {
    Navigation nav({0, 0, 0}, 4.0);
    const glm::dvec3 before = nav.target() - nav.eye();
    nav.pan(30, 10, 600, 40);
    expectNear(nav.target() - nav.eye(), before);
    EXPECT_GT(glm::length(nav.target()), 0.0);
    nav.zoom(2);
    EXPECT_NEAR(glm::length(nav.target() - nav.eye()), 4.0 * 0.81, 1e-12);
}

TEST(Navigation, FlyAndLookTurnAboutTheEye) {
    Navigation nav({0, 0, 0}, 4.0, 0.0, 0.0);  // looking along +Y
    const glm::dvec3 eye = nav.eye();
    nav.fly(1.0, 0.0, 0.0);
    expectNear(nav.eye(), eye + glm::dvec3(0, 1, 0));
    const glm::dvec3 moved = nav.eye();
    nav.look(50, 20);
    expectNear(nav.eye(), moved);
}

TEST(Navigation, SetViewAdoptsACamera) {
    Navigation nav({0, 0, 0}, 1.0);
    Camera c;
    c.eye = {3, -4, 2};
    c.target = {0.5, 0.25, 0.0};
    nav.setView(c);
    expectNear(nav.eye(), c.eye);
    expectNear(nav.target(), c.target);
}

}  // namespace
}  // namespace cslf
