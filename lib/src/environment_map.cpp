#include "cslf/environment_map.h"

#include <algorithm>
#include <cmath>

#include "cslf/glsl_subset.h"

namespace cslf {

namespace glsl {
struct Equirect {
#include "shared/equirect.glsl"
};
}  // namespace glsl

glm::dvec2 equirectUv(const glm::dvec3& d) { return glsl::Equirect().equirectUv(d); }

glm::dvec3 equirectDirection(const glm::dvec2& uv) {
    return glsl::Equirect().equirectDirection(uv);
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
    const auto at = [&](int x, int y) {
        return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    };
    return glm::mix(glm::mix(at(xa, ya), at(xb, ya), fx), glm::mix(at(xa, yb), at(xb, yb), fx), fy);
}

}  // namespace cslf
