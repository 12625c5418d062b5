// EBLI's hard cases (lib/include/cslf/analytic_hard_cases.h), pixel by pixel against the
// exact render, on a light field packed as the player reads it (rgba16f, BC4 depth at W/2):
// a wall that one column of sample points sees through a slit, a block's top seen at a
// grazing angle above its front, a mirror, the sliver beside a wall seen edge-on, and the rays
// past the edge of a wall that ends just inside the box's face. The shader is
// held to the same answers by tests/player/gpu_vs_cpu_test.cpp (HardCases).
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <utility>

#include <gtest/gtest.h>

#include "cslf/analytic_hard_cases.h"
#include "cslf/light_field_file.h"
#include "cslf/ray_coords.h"
#include "cslf/reference_renderer.h"

namespace cslf {
namespace {

const glm::vec3 kBackground(0.0f);

double maxChannelError(const glm::vec4& a, const glm::vec4& b) {
    const glm::vec3 d = glm::abs(glm::vec3(a) - glm::vec3(b));
    return std::max(d.r, std::max(d.g, d.b));
}

struct Selection {
    int pixels = 0;
    int within = 0;  // within the tolerance of the truth
    double squared = 0.0;
    double db() const { return 10.0 * std::log10(1.0 / (squared / (3.0 * pixels))); }
};

// The pixels `chosen` picks (by their ray), measured against the truth.
Selection measure(const Image& image, const Image& truth, const Camera& camera, double tolerance,
                  const std::function<bool(const glm::dvec3& dir)>& chosen) {
    Selection s;
    for (int y = 0; y < camera.height; ++y) {
        for (int x = 0; x < camera.width; ++x) {
            if (!chosen(glm::normalize(camera.rayDirection(x, y)))) continue;
            const glm::vec4 a = image.at(x, y), b = truth.at(x, y);
            const glm::vec3 d = glm::vec3(a) - glm::vec3(b);
            ++s.pixels;
            s.within += maxChannelError(a, b) <= tolerance;
            s.squared += glm::dot(d, d);
        }
    }
    return s;
}

struct Case {
    std::unique_ptr<AnalyticScene> scene;
    Camera camera;
    LightField lf;
    Image truth;
    Case(const std::string& name, int size)
        : scene(makeHardCaseScene(name)), camera(hardCaseCamera(name, size)),
          lf(decodeLightField(
              packAnalytic(*scene, hardCaseResolution(name), Codec::Rgba16f, 2, DepthCodec::Bc4))),
          truth(renderAnalytic(*scene, camera, kBackground)) {}
    Image render(Interp mode) const { return renderReference(lf, camera, mode, kBackground).image; }
    // Whether the ray from the eye along dir first meets a surface on which `on` holds.
    bool hits(const glm::dvec3& dir, const std::function<bool(const glm::dvec3&)>& on) const {
        const auto hit = scene->trace(camera.eye, dir);
        return hit && on(camera.eye + hit->distance * dir);
    }
};

using RaySelector = std::function<bool(const glm::dvec3& dir)>;

// Beside a wall: per mode, the rays that meet nothing (`nothing`) and those that meet the wall
// (`wall`) against the truth within 0.05, printed; EBLI's two selections returned.
std::pair<Selection, Selection> nothingAndWall(const Case& c, std::initializer_list<Interp> modes,
                                               const char* label, const RaySelector& nothing,
                                               const RaySelector& wall) {
    std::pair<Selection, Selection> ebli;
    for (Interp mode : modes) {
        const Image image = c.render(mode);
        const Selection n = measure(image, c.truth, c.camera, 0.05, nothing);
        const Selection w = measure(image, c.truth, c.camera, 0.05, wall);
        std::printf(
            "%s %-4s %d px that meet nothing, %d within 0.05 of it; wall %d px, %d within "
            "0.05\n",
            label, std::string(interpName(mode)).c_str(), n.pixels, n.within, w.pixels, w.within);
        if (mode == Interp::EBLI) ebli = {n, w};
    }
    return ebli;
}

TEST(EdgeAwareHardCases, AWallThatOneColumnOfSamplesSeesThroughASlit) {
    const Case c("slit", 96);
    // Rays that cross the screen's plane in the slit's middle half and meet the wall.
    const auto throughSlit = [&](const glm::dvec3& dir) {
        const double t = (-0.2 - c.camera.eye.y) / dir.y;
        return std::abs(c.camera.eye.x + t * dir.x) < 0.03 &&
               c.hits(dir, [](const glm::dvec3& q) { return std::abs(q.y - 0.6) < 1e-6; });
    };
    for (Interp mode : {Interp::BLI, Interp::DBLI, Interp::EBLI}) {
        const Selection s = measure(c.render(mode), c.truth, c.camera, 0.05, throughSlit);
        std::printf("slit %-4s %d px through the slit, %d within 0.05, %.2f dB\n",
                    std::string(interpName(mode)).c_str(), s.pixels, s.within, s.db());
        if (mode != Interp::EBLI) continue;
        // Measured: 237 of 270 (BLI, which reads the screen, none); before EBLI read what the
        // taps see through the gap, none either.
        EXPECT_GT(s.pixels, 200);
        EXPECT_GE(s.within, 0.85 * s.pixels);
    }
}

TEST(EdgeAwareHardCases, AGrazingTopAboveItsFront) {
    const Case c("grazing-top", 128);
    const auto onTop = [](const glm::dvec3& q) { return std::abs(q.z + 0.3) < 1e-6; };
    // Top pixels whose neighbours' rays meet the top too (not its outline).
    const auto top = [&](const glm::dvec3& dir) {
        bool all = c.hits(dir, onTop);
        for (const glm::dvec3 e : {glm::dvec3(0.004, 0, 0), glm::dvec3(0, 0, 0.004),
                                   glm::dvec3(-0.004, 0, 0), glm::dvec3(0, 0, -0.004)}) {
            all = all && c.hits(glm::normalize(dir + e), onTop);
        }
        return all;
    };
    std::array<Selection, 3> s;
    const Interp modes[] = {Interp::BLI, Interp::DBLI, Interp::EBLI};
    for (int k = 0; k < 3; ++k) {
        s[std::size_t(k)] = measure(c.render(modes[k]), c.truth, c.camera, 0.1, top);
        std::printf("grazing %-4s %d px on the top, %d within 0.1, %.2f dB\n",
                    std::string(interpName(modes[k])).c_str(), s[std::size_t(k)].pixels,
                    s[std::size_t(k)].within, s[std::size_t(k)].db());
    }
    // Measured: EBLI 149 of 173 within 0.1, 28.2 dB; DBLI 164, 22.4 dB (a few pixels far
    // off); EBLI with the tolerance of 0.1 e_k, mixing in the front's taps, 81 and 16.1 dB.
    const Selection& e = s[2];
    EXPECT_GT(e.pixels, 100);
    EXPECT_GE(e.within, 0.8 * e.pixels);
    EXPECT_GT(e.db(), s[1].db());
}

TEST(EdgeAwareHardCases, AMirrorShowsTheViewsThatAgree) {
    const Case c("mirror", 96);
    const auto onMirror = [&](const glm::dvec3& dir) {
        return c.hits(dir, [](const glm::dvec3&) { return true; });
    };
    std::array<Selection, 3> s;
    const Interp modes[] = {Interp::BLI, Interp::DBLI, Interp::EBLI};
    for (int k = 0; k < 3; ++k) {
        s[std::size_t(k)] = measure(c.render(modes[k]), c.truth, c.camera, 0.05, onMirror);
        std::printf("mirror %-4s %d px, %d within 0.05, %.2f dB\n",
                    std::string(interpName(modes[k])).c_str(), s[std::size_t(k)].pixels,
                    s[std::size_t(k)].within, s[std::size_t(k)].db());
    }
    // Measured: BLI 24.36 dB, DBLI 22.87, EBLI 23.05 (2511 of 2977 within 0.05): EBLI beats
    // the alignment on the mirror, and still loses 1.3 dB to BLI (its check keeps aligned
    // colours where the unaligned ones do not agree twice as well).
    const Selection& e = s[2];
    EXPECT_GT(e.pixels, 2000);
    EXPECT_GE(e.within, 0.8 * e.pixels);
    EXPECT_GT(e.db(), s[1].db());
    EXPECT_GT(e.db(), s[0].db() - 1.5);
}

TEST(EdgeAwareHardCases, NothingBesideAWallSeenEdgeOn) {
    const Case c("edge-on-wall", 96);
    // Rays that meet nothing and cross the box from face -Y to face +X (the box is at the
    // origin): the sliver beside the side wall, where every tap of face -Y sees the wall
    // nearer than any point of the ray.
    const auto sliver = [&](const glm::dvec3& dir) {
        const ClassifiedRay r = classifyRay(c.camera.eye, dir, c.scene->box().halfExtents);
        return r.kind == RayClass::Hit && r.coords.m == 3 && r.coords.n == 0 &&
               !c.scene->trace(c.camera.eye, dir);
    };
    // Pixels on the back wall, left of the side wall's line, away from the corner.
    const auto backWall = [&](const glm::dvec3& dir) {
        return c.hits(dir, [](const glm::dvec3& q) { return q.y > 0.9 && q.x < 0.8; });
    };
    const auto [beside, wall] =
        nothingAndWall(c, {Interp::BLI, Interp::DBLI, Interp::EBLI}, "edge-on", sliver, backWall);
    // Measured: 1344 of 1344 beside the wall (1340 before EBLI looked back before its common
    // case), every back-wall pixel; before EBLI asked the views from face +X at all it drew
    // the wall's BLI over 848 of them (DBLI 168 of them, BLI 1248).
    EXPECT_GT(beside.pixels, 100);
    EXPECT_GE(beside.within, 0.95 * beside.pixels);
    EXPECT_GE(wall.within, 0.9 * wall.pixels);
}

TEST(EdgeAwareHardCases, NothingPastTheEdgeOfAWallNearTheBoxFace) {
    const Case c("wall-near-face", 128);
    // Rays that meet nothing and cross the box from face -Y to face +X away from its top and
    // bottom: past the side wall's front edge, between the wall and face +X.
    const auto past = [&](const glm::dvec3& dir) {
        const ClassifiedRay r = classifyRay(c.camera.eye, dir, c.scene->box().halfExtents);
        const double z = c.camera.eye.z + dir.z * (-1.0 - c.camera.eye.y) / dir.y;
        return r.kind == RayClass::Hit && r.coords.m == 3 && r.coords.n == 0 && std::abs(z) < 0.8 &&
               !c.scene->trace(c.camera.eye, dir);
    };
    const auto sideWall = [&](const glm::dvec3& dir) {
        return c.hits(dir, [](const glm::dvec3& q) { return std::abs(q.x - 0.98) < 1e-6; });
    };
    const auto [beside, wall] =
        nothingAndWall(c, {Interp::DBLI, Interp::EBLI}, "wall near face", past, sideWall);
    // Measured: 47 of 79 past the edge, 664 of 692 on the side wall; 25 of the 79 before EBLI
    // asked the view from face +X where it passes nearer than the wall its taps see (DBLI 5 of
    // them). The rest lie within a colour texel of the edge, where the taps' texels hold the
    // wall and face +X's view passes outside.
    EXPECT_GT(beside.pixels, 40);
    EXPECT_GE(beside.within, 0.5 * beside.pixels);
    EXPECT_GE(wall.within, 0.9 * wall.pixels);
}

}  // namespace
}  // namespace cslf
