// What rays that hit nothing see: the scene's world, as one colour or as an equirectangular
// environment map (docs/conventions.md, "Environment map"). The mapping is Blender's own
// environment-texture convention, so an HDRI world looks as it does in Blender:
//   u = 0.5 - atan2(d.y, d.x) / (2 pi),   v = 0.5 + asin(d.z / |d|) / pi
// for a world direction d; texel (x, y) of a width x height map (height = width / 2) holds
// (u, v) = ((x + 0.5) / width, (y + 0.5) / height), row 0 at v = 0 (looking down, -Z).
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace cslf {

// (u, v) of a direction (any length > 0). Straight up or down (d.x = d.y = 0), where atan2 is
// undefined, u is 0.5. shaders/environment.glsl is the same formula.
glm::dvec2 equirectUv(const glm::dvec3& direction);
// A unit direction of (u, v): the inverse of equirectUv.
glm::dvec3 equirectDirection(const glm::dvec2& uv);

struct EnvironmentMap {
    int width = 0;                  // 0: no map
    int height = 0;                 // width / 2
    std::vector<glm::vec3> texels;  // linear RGB, row-major, row 0 at v smallest

    bool empty() const { return width == 0; }
    // Bilinear, as GL's sampler with GL_LINEAR: repeating in u (across the -X seam), clamped
    // to the edge in v. Black for a direction with a NaN.
    glm::vec3 radiance(const glm::dvec3& direction) const;
};

// The background of a rendering: the environment map when there is one, else one colour.
struct Background {
    glm::vec3 colour{0.0f};
    const EnvironmentMap* environment = nullptr;  // not owned; null or empty: colour

    Background() = default;
    Background(glm::vec3 c) : colour(c) {}  // NOLINT: a uniform world converts implicitly
    explicit Background(const EnvironmentMap& map) : environment(&map) {}

    bool hasEnvironment() const { return environment != nullptr && !environment->empty(); }
    glm::vec3 radiance(const glm::dvec3& direction) const {
        return hasEnvironment() ? environment->radiance(direction) : colour;
    }
};

}  // namespace cslf
