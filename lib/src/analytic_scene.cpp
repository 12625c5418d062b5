#include "cslf/analytic_scene.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "cslf/error.h"
#include "cslf/parallel.h"
#include "cslf/sample_grid.h"

namespace cslf {

namespace {

constexpr double kMinDistance = 1e-9;

// Smooth procedural textures, so the exact image is band-limited enough to converge on.
glm::vec3 sphereTexture(const glm::dvec3& q) {
    return {0.55 + 0.35 * std::sin(4.0 * q.x + 1.0) * std::cos(3.0 * q.y),
            0.45 + 0.30 * std::sin(5.0 * q.z + 2.0), 0.40 + 0.30 * std::cos(3.0 * q.x - 4.0 * q.z)};
}
glm::vec3 floorTexture(const glm::dvec3& q) {
    const double c = std::sin(6.0 * q.x) * std::sin(6.0 * q.y);
    return {0.5 + 0.4 * c, 0.5 + 0.3 * c, 0.35 - 0.25 * c};
}

// Spheres of radius 0.5 over a textured floor rectangle; the cube scenes have one sphere over
// a square, the wide one (an elongated scene, for per-face grids) three in a row along X.
class SphereAndFloor final : public AnalyticScene {
public:
    SphereAndFloor(glm::dvec3 offset, bool glossy, bool wide)
        : offset_(offset), glossy_(glossy), floorHalfX_(wide ? 2.45 : 0.85),
          halfExtents_(wide ? glm::dvec3(2.6, 1.0, 1.0) : glm::dvec3(1.0)) {
        if (wide) {
            centres_ = {{-1.6, 0.05, 0.1}, {0.1, 0.05, 0.1}, {1.7, -0.1, 0.0}};
        } else {
            centres_ = {kSphereCentre};
        }
    }

    Box box() const override { return {offset_, halfExtents_}; }

    std::optional<SurfaceHit> trace(const glm::dvec3& origin,
                                    const glm::dvec3& dir) const override {
        const glm::dvec3 o = origin - offset_;  // scene-local keeps precision off-origin
        std::optional<SurfaceHit> best;
        const auto consider = [&](double t, glm::vec3 radiance) {
            if (t > kMinDistance && (!best || t < best->distance)) best = SurfaceHit{t, radiance};
        };
        // Sphere: |o + t d - c|^2 = r^2 with the stable quadratic form.
        for (const glm::dvec3& centre : centres_) {
            const glm::dvec3 oc = o - centre;
            const double b = glm::dot(oc, dir);
            const double disc = b * b - (glm::dot(oc, oc) - kSphereRadius * kSphereRadius);
            if (disc >= 0.0) {
                const double root = std::sqrt(disc);
                const double t = (-b - root > kMinDistance) ? -b - root : -b + root;
                const glm::dvec3 q = o + t * dir - centre;
                glm::vec3 radiance = sphereTexture(q);
                if (glossy_) {
                    const glm::dvec3 normal = q / kSphereRadius;
                    const glm::dvec3 mirrored = glm::reflect(dir, normal);
                    const double lobe = std::max(0.0, glm::dot(mirrored, kLight));
                    radiance += glm::vec3(float(0.9 * std::pow(lobe, 16.0)));
                }
                consider(t, radiance);
            }
        }
        // Floor: the rectangle |x| <= 0.85 (wide: 2.45), |y| <= 0.85 at z = -0.7, seen from
        // either side.
        if (dir.z != 0.0) {
            const double t = (kFloorZ - o.z) / dir.z;
            const glm::dvec3 q = o + t * dir;
            if (std::abs(q.x) <= floorHalfX_ && std::abs(q.y) <= 0.85) consider(t, floorTexture(q));
        }
        return best;
    }

private:
    static constexpr glm::dvec3 kSphereCentre{0.1, 0.05, 0.1};
    static constexpr double kSphereRadius = 0.5;
    static constexpr double kFloorZ = -0.7;
    inline static const glm::dvec3 kLight = glm::normalize(glm::dvec3(1.0, -1.0, 2.0));
    glm::dvec3 offset_;
    bool glossy_;
    double floorHalfX_;
    glm::dvec3 halfExtents_;
    std::vector<glm::dvec3> centres_;
};

}  // namespace

std::vector<std::string> analyticSceneNames() {
    return {"matte", "glossy", "matte-offset", "glossy-offset", "glossy-wide"};
}

std::unique_ptr<AnalyticScene> makeAnalyticScene(std::string_view name) {
    const glm::dvec3 farAway(1000.0, -2000.0, 500.0);
    if (name == "matte") return std::make_unique<SphereAndFloor>(glm::dvec3(0.0), false, false);
    if (name == "glossy") return std::make_unique<SphereAndFloor>(glm::dvec3(0.0), true, false);
    if (name == "matte-offset") return std::make_unique<SphereAndFloor>(farAway, false, false);
    if (name == "glossy-offset") return std::make_unique<SphereAndFloor>(farAway, true, false);
    if (name == "glossy-wide") return std::make_unique<SphereAndFloor>(glm::dvec3(0.0), true, true);
    throw Error("unknown analytic scene '" + std::string(name) +
                "' (known: matte, glossy, matte-offset, glossy-offset, glossy-wide)");
}

LightField captureAnalytic(const AnalyticScene& scene, const Box& box, Resolution res) {
    LightField lf(box, res);
    lf.allocateDepth(res.spatial);
    const int w = res.spatial;
    // One job per row j of a pair's views.
    std::vector<glm::ivec2> rows;
    for (int pair = 0; pair < kFacePairCount; ++pair) {
        for (int j = 0; j < res.samples(facePairOf(pair).m).y; ++j) rows.push_back({pair, j});
    }
    parallelFor(int(rows.size()), [&](int job) {
        const FacePair fp = facePairOf(rows[std::size_t(job)].x);
        const int j = rows[std::size_t(job)].y;
        const glm::ivec2 n = res.samples(fp.m);
        for (int i = 0; i < n.x; ++i) {
            const glm::dvec3 from = box.center + samplePoint(fp.m, i, j, n, box.halfExtents);
            auto pixels = lf.view({fp.m, i, j, fp.n});
            auto depth = lf.viewDepth({fp.m, i, j, fp.n});
            for (int y = 0; y < w; ++y) {
                for (int x = 0; x < w; ++x) {
                    const glm::dvec3 to =
                        box.center +
                        facePoint(fp.n, {cellCentre(x, w), cellCentre(y, w)}, box.halfExtents);
                    const auto hit = scene.trace(from, glm::normalize(to - from));
                    const std::size_t k = static_cast<std::size_t>(y) * w + x;
                    pixels[k] = hit ? glm::vec4(hit->radiance, 1.0f) : glm::vec4(0.0f);
                    if (hit) depth[k] = static_cast<float>(hit->distance);
                }
            }
        }
    });
    return lf;
}

LightFieldFile packAnalytic(const AnalyticScene& scene, Resolution res, Codec codec,
                            int depthDivisor, DepthCodec depthCodec) {
    const LightField lf = captureAnalytic(scene, scene.box(), res);
    EncodeOptions options;
    options.codec = codec;
    options.depthDivisor = depthDivisor;
    options.depthCodec = depthCodec;
    const auto source = [&](int g, std::span<glm::vec4> rgba, std::span<float> depth) {
        const ViewId v = viewOfGlobalIndex(g, res);
        std::ranges::copy(lf.view(v), rgba.begin());
        std::ranges::copy(lf.viewDepth(v), depth.begin());
    };
    return encodeViews(scene.box(), res, options, source);
}

Image renderAnalytic(const AnalyticScene& scene, const Camera& camera, const Background& world) {
    Image image(camera.width, camera.height);
    parallelFor(camera.height, [&](int y) {
        for (int x = 0; x < camera.width; ++x) {
            const glm::dvec3 direction = camera.rayDirection(x, y);
            const auto hit = scene.trace(camera.eye, glm::normalize(direction));
            image.at(x, y) =
                hit ? glm::vec4(hit->radiance, 1.0f) : glm::vec4(world.radiance(direction), 0.0f);
        }
    });
    return image;
}

glm::vec3 analyticSkyRadiance(const glm::dvec3& direction) {
    const glm::dvec3 d = glm::normalize(direction);
    const glm::dvec3 ground(0.30, 0.25, 0.20), zenith(0.35, 0.55, 1.00);
    const glm::dvec3 tint = 0.1 * glm::dvec3(d.x, d.y, -d.x);
    const double elevation = glm::radians(40.0), azimuth = glm::radians(30.0);
    const glm::dvec3 sun(std::cos(elevation) * std::cos(azimuth),
                         std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const double glow = 8.0 * std::pow(std::max(0.0, glm::dot(d, sun)), 64.0);
    return glm::vec3(glm::mix(ground, zenith, 0.5 + 0.5 * d.z) + tint + glow);
}

EnvironmentMap analyticSky(int width) {
    EnvironmentMap map;
    map.width = width;
    map.height = width / 2;
    map.texels.resize(std::size_t(map.width) * std::size_t(map.height));
    for (int y = 0; y < map.height; ++y) {
        for (int x = 0; x < map.width; ++x) {
            const glm::dvec2 uv((x + 0.5) / map.width, (y + 0.5) / map.height);
            map.texels[std::size_t(y) * std::size_t(map.width) + std::size_t(x)] =
                analyticSkyRadiance(equirectDirection(uv));
        }
    }
    return map;
}

}  // namespace cslf
