#include "cslf/focus_pick.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cslf/ray_coords.h"
#include "cslf/sample_grid.h"

namespace cslf {

std::optional<double> focusDistanceAt(const LightFieldFile& file, const Camera& camera, double x,
                                      double y) {
    const int depthSide = file.depthResolution;
    if (depthSide == 0) return std::nullopt;
    const glm::dvec3 half = file.box.halfExtents;
    const glm::dvec3 eye = camera.eye - file.box.center;
    const ClassifiedRay ray = classifyRay(eye, camera.rayDirection(x, y), half);
    if (ray.kind != RayClass::Hit) return std::nullopt;
    const RayCoords& c = ray.coords;
    const glm::ivec2 samples = file.res.samples(c.m);
    const auto nearest = [](double uv, int count) {
        return std::clamp(int(std::lround(gridCoordinate(uv, count))), 0, count - 1);
    };
    const int i = nearest(c.uv.x, samples.x), j = nearest(c.uv.y, samples.y);
    std::vector<float> depth(std::size_t(depthSide) * std::size_t(depthSide));
    decodeViewDepth(file, globalViewIndex(file.res, facePairIndex(c.m, c.n), i, j), depth);
    const auto texel = [&](double st) { return std::clamp(int(st * depthSide), 0, depthSide - 1); };
    const float distance =
        depth[std::size_t(texel(c.st.y)) * std::size_t(depthSide) + std::size_t(texel(c.st.x))];
    if (!std::isfinite(distance)) return std::nullopt;
    const glm::dvec3 sample = samplePoint(c.m, i, j, samples, half);
    const glm::dvec3 exit = facePoint(c.n, c.st, half);
    const glm::dvec3 surface = sample + double(distance) * glm::normalize(exit - sample);
    return glm::dot(surface - eye, glm::normalize(camera.target - camera.eye));
}

}  // namespace cslf
