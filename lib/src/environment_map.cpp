#include "cslf/environment_map.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cslf {

glm::dvec2 equirectUv(const glm::dvec3& d) {
    const double horizontal = std::hypot(d.x, d.y);
    const double longitude = horizontal > 0.0 ? std::atan2(d.y, d.x) : 0.0;
    // atan2 of the height over the horizontal length: exact to the poles, unlike asin(d.z / |d|).
    const double latitude = std::atan2(d.z, horizontal);
    return {0.5 - longitude / (2.0 * std::numbers::pi), 0.5 + latitude / std::numbers::pi};
}

glm::dvec3 equirectDirection(const glm::dvec2& uv) {
    const double longitude = (0.5 - uv.x) * 2.0 * std::numbers::pi;
    const double latitude = (uv.y - 0.5) * std::numbers::pi;
    return {std::cos(latitude) * std::cos(longitude), std::cos(latitude) * std::sin(longitude),
            std::sin(latitude)};
}

glm::vec3 EnvironmentMap::radiance(const glm::dvec3& direction) const {
    const glm::dvec2 uv = equirectUv(direction);
    const double tx = uv.x * width - 0.5, ty = uv.y * height - 0.5;
    if (!std::isfinite(tx) || !std::isfinite(ty)) return glm::vec3(0.0f);  // a NaN direction
    const double x0 = std::floor(tx), y0 = std::floor(ty);
    const float fx = float(tx - x0), fy = float(ty - y0);
    const auto wrap = [&](double x) { return int(x - std::floor(x / width) * width); };
    const auto clampRow = [&](double y) { return int(std::clamp(y, 0.0, double(height - 1))); };
    const int xa = wrap(x0), xb = wrap(x0 + 1.0), ya = clampRow(y0), yb = clampRow(y0 + 1.0);
    const auto at = [&](int x, int y) { return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; };
    return glm::mix(glm::mix(at(xa, ya), at(xb, ya), fx), glm::mix(at(xa, yb), at(xb, yb), fx), fy);
}

}  // namespace cslf
