#include "cslf/analytic_hard_cases.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "cslf/error.h"

namespace cslf {

namespace {

constexpr double kMinDistance = 1e-9;

// Smooth textures, so that what the light field misses is the case's, not aliasing.
glm::vec3 brightTexture(const glm::dvec3& q) {
    return {0.75 + 0.15 * std::sin(7.0 * q.x), 0.7 + 0.15 * std::cos(6.0 * q.y), 0.6};
}
glm::vec3 darkTexture(const glm::dvec3& q) {
    return {0.12 + 0.05 * std::sin(5.0 * q.z), 0.1, 0.15 + 0.05 * std::cos(5.0 * q.x)};
}

// Axis-aligned rectangles in a cube box of half-extent 1: each is the plane q[axis] = at,
// bounded by |q[u] - centre[u]| <= half[u] on the two other axes, minus an optional hole.
struct Rectangle {
    int axis = 0;
    double at = 0.0;
    glm::dvec3 centre{0.0}, half{0.0};  // the other two axes' entries count
    double holeHalfX = 0.0;             // a vertical slit |x| < holeHalfX (0: none)
    bool bright = true;
};

class Rectangles final : public AnalyticScene {
public:
    Rectangles(std::vector<Rectangle> rectangles, bool mirror)
        : rectangles_(std::move(rectangles)), mirror_(mirror) {}

    Box box() const override { return {glm::dvec3(0.0), glm::dvec3(1.0)}; }

    std::optional<SurfaceHit> trace(const glm::dvec3& o, const glm::dvec3& dir) const override {
        std::optional<SurfaceHit> best;
        for (const Rectangle& r : rectangles_) {
            const int a = r.axis;
            if (dir[a] == 0.0) continue;
            const double t = (r.at - o[a]) / dir[a];
            if (!(t > kMinDistance) || (best && t >= best->distance)) continue;
            const glm::dvec3 q = o + t * dir;
            bool inside = true;
            for (int k = 0; k < 3; ++k) {
                inside = inside && (k == a || std::abs(q[k] - r.centre[k]) <= r.half[k]);
            }
            if (!inside || std::abs(q.x) < r.holeHalfX) continue;
            glm::vec3 radiance = r.bright ? brightTexture(q) : darkTexture(q);
            if (mirror_) {  // a perfect mirror of a smooth world at infinity
                glm::dvec3 n(0.0);
                n[a] = 1.0;
                radiance = mirrorWorld(glm::reflect(dir, n));
            }
            best = SurfaceHit{t, radiance};
        }
        return best;
    }

private:
    static glm::vec3 mirrorWorld(const glm::dvec3& d) {
        return {0.45 + 0.35 * std::sin(4.0 * d.x + 0.5), 0.4 + 0.3 * std::cos(3.5 * d.y),
                0.35 + 0.25 * d.z};
    }

    std::vector<Rectangle> rectangles_;
    bool mirror_;
};

}  // namespace

std::vector<std::string> hardCaseSceneNames() {
    return {"slit", "grazing-top", "mirror", "edge-on-wall", "wall-near-face"};
}

std::unique_ptr<AnalyticScene> makeHardCaseScene(std::string_view name) {
    const glm::dvec3 wide(0.95, 0.95, 0.95);
    if (name == "slit") {
        // A bright back wall at y = 0.6 behind a dark screen at y = -0.2 with a slit |x| <
        // 0.06: from face -Y (y = -1) a wall point through the slit is seen by sample points
        // within 0.12 of one x, less than the spacing of 8 samples (0.25): one column only.
        return std::make_unique<Rectangles>(
            std::vector<Rectangle>{{1, 0.6, glm::dvec3(0.0), wide, 0.0, true},
                                   {1, -0.2, glm::dvec3(0.0), wide, 0.06, false}},
            false);
    }
    if (name == "grazing-top") {
        // A block |x|, |y| <= 0.5, z in [-0.9, -0.3]: bright top, dark sides; its top is seen
        // at a few degrees above the front face from the cameras of the test.
        const glm::dvec3 block(0.5, 0.5, 0.3);
        const glm::dvec3 c(0.0, 0.0, -0.6);
        return std::make_unique<Rectangles>(std::vector<Rectangle>{{2, -0.3, c, block, 0.0, true},
                                                                   {1, -0.5, c, block, 0.0, false},
                                                                   {0, -0.5, c, block, 0.0, false},
                                                                   {0, 0.5, c, block, 0.0, false}},
                                            false);
    }
    if (name == "mirror") {
        // A horizontal mirror at z = -0.5: what it shows depends on the direction alone.
        return std::make_unique<Rectangles>(
            std::vector<Rectangle>{{2, -0.5, glm::dvec3(0.0), glm::dvec3(0.9), 0.0, true}}, true);
    }
    if (name == "edge-on-wall") {
        // A side wall at x = 0.9 from y = -0.99 (the front face's plane, as a room's wall
        // reaches its box) to 0.95 and a back wall at y = 0.95 that ends at it: the sliver
        // 0.9 < x < 1 beside the side wall is seen by no sample point of face -Y at N = 8 (the
        // last column is at x = 0.875), only by those of face +X, outside the wall.
        return std::make_unique<Rectangles>(
            std::vector<Rectangle>{
                {0, 0.9, glm::dvec3(0.0, -0.02, 0.0), glm::dvec3(0.0, 0.97, 0.95), 0.0, true},
                {1, 0.95, glm::dvec3(-0.025, 0.0, 0.0), glm::dvec3(0.925, 0.0, 0.95), 0.0, false}},
            false);
    }
    if (name == "wall-near-face") {
        // A room as a capture's box holds it: a side wall at x = 0.98 and a back wall at
        // y = 0.98, each ending 0.02 inside the box's faces, as the box's margin leaves them.
        // Past the side wall's front edge a ray crosses the box in the 0.02 between the wall
        // and face +X: within the depth tolerance of the wall that face -Y's taps see.
        const glm::dvec3 room(0.98, 0.98, 0.98);
        return std::make_unique<Rectangles>(
            std::vector<Rectangle>{{0, 0.98, glm::dvec3(0.0), room, 0.0, true},
                                   {1, 0.98, glm::dvec3(0.0), room, 0.0, false}},
            false);
    }
    throw Error("unknown hard-case scene '" + std::string(name) +
                "' (known: slit, grazing-top, mirror, edge-on-wall, wall-near-face)");
}

Camera hardCaseCamera(std::string_view name, int size) {
    Camera c;
    c.width = c.height = size;
    if (name == "slit") {
        c.eye = {0.03, -3.2, 0.05};
        c.target = {0.0, 0.6, 0.0};
        c.fovDeg = 30.0;
    } else if (name == "grazing-top") {
        c.eye = {0.15, -3.0, -0.05};  // 0.25 above the top: about 5 degrees at its front edge
        c.target = {0.0, 0.0, -0.3};
        c.fovDeg = 40.0;
    } else if (name == "mirror") {
        c.eye = {0.4, -2.8, 1.2};
        c.target = {0.0, 0.0, -0.5};
        c.fovDeg = 40.0;
    } else if (name == "edge-on-wall") {
        c.eye = {0.9, -2.2, 0.0};  // in the side wall's plane: it is a line down the middle
        c.target = {0.9, 0.95, 0.0};
        c.fovDeg = 20.0;
    } else if (name == "wall-near-face") {
        // from the front, near the side wall's plane: past its front edge the rays run
        // almost along face +X, whose one sample point looks back along them
        c.eye = {0.5, -4.5, 0.3};
        c.target = {0.6, 0.0, 0.0};
        c.fovDeg = 40.0;
    } else {
        throw Error("unknown hard-case scene '" + std::string(name) + "'");
    }
    return c;
}

Resolution hardCaseResolution(std::string_view name) {
    if (name != "wall-near-face") return {8, 32};
    // A plan's grids for a room open at the front (the Cornell box's at 1.5 times the cube's
    // bytes): face -Y's sample points, and one at the middle of every other face.
    std::array<glm::ivec2, kFaceCount> grids;
    grids.fill(glm::ivec2(1));
    grids[3] = glm::ivec2(10, 14);
    return withFaceSamples(grids, 64);
}

}  // namespace cslf
