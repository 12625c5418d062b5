#include "cslf/camera_path.h"

#include <cmath>
#include <numbers>
#include <string>

#include "cslf/error.h"

namespace cslf {

std::vector<Camera> orbitPath(const Box& box, const OrbitSettings& s) {
    if (s.frames < 1 || s.frames > 100000)
        throw Error("orbit: the frame count must be in 1..100000");
    if (!(std::abs(s.elevationDeg) < 90.0))
        throw Error("orbit: the elevation must be within (-90, 90) degrees");
    if (!(s.arcDeg > 0.0 && s.arcDeg <= 360.0))
        throw Error("orbit: the arc must be within (0, 360] degrees");
    const double radius = glm::length(box.halfExtents);  // the box's bounding sphere
    const double tanHalf = std::tan(glm::radians(s.fovDeg) * 0.5);
    const double aspect = double(s.width) / double(s.height);
    // the sphere fills the narrower of the two fields of view, with 5 % to spare
    const double fit = radius / std::sin(std::atan(tanHalf * std::min(1.0, aspect))) * 1.05;
    const double distance = s.distance > 0.0 ? s.distance : fit;
    if (!(std::isfinite(distance) && distance > radius)) {
        throw Error("orbit: the distance " + std::to_string(distance) +
                    " puts the eye inside the box's bounding sphere (radius " +
                    std::to_string(radius) + ")");
    }
    std::vector<Camera> path;
    const double elevation = glm::radians(s.elevationDeg);
    for (int k = 0; k < s.frames; ++k) {
        // angle 0 is -Y (in front), growing counter-clockwise seen from +Z
        const double arc = glm::radians(s.arcDeg);
        const double a = (s.arcDeg >= 360.0 ? arc * double(k) / double(s.frames)
                          : s.frames == 1   ? 0.0
                                            : arc * (double(k) / double(s.frames - 1) - 0.5)) -
                         0.5 * std::numbers::pi;
        Camera c;
        c.eye = box.center + distance * glm::dvec3(std::cos(elevation) * std::cos(a),
                                                   std::cos(elevation) * std::sin(a),
                                                   std::sin(elevation));
        c.target = box.center;
        c.up = {0.0, 0.0, 1.0};
        c.fovDeg = s.fovDeg;
        c.width = s.width;
        c.height = s.height;
        c.validate("orbit camera " + std::to_string(k));
        path.push_back(c);
    }
    return path;
}

}  // namespace cslf
