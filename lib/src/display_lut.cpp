#include "cslf/display_lut.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "cslf/image.h"

namespace cslf {

float DisplayLut::lattice(float v) const {
    const float t =
        (std::log2(std::max(v, 0.0f) + std::exp2(lowStops)) - lowStops) / (highStops - lowStops);
    return std::clamp(t, 0.0f, 1.0f) * float(edge - 1);
}

glm::vec3 DisplayLut::lookup(glm::vec3 linear) const {
    const glm::vec3 p(lattice(linear.r), lattice(linear.g), lattice(linear.b));
    const glm::ivec3 base = glm::min(glm::ivec3(glm::floor(p)), glm::ivec3(edge - 2));
    const glm::vec3 f = p - glm::vec3(base);
    const auto at = [&](int x, int y, int z) {
        return values[(std::size_t(z) * std::size_t(edge) + std::size_t(y)) * std::size_t(edge) +
                      std::size_t(x)];
    };
    glm::vec3 out(0.0f);
    for (int corner = 0; corner < 8; ++corner) {
        const glm::ivec3 d(corner & 1, (corner >> 1) & 1, corner >> 2);
        const glm::vec3 w = glm::mix(glm::vec3(1.0f) - f, f, glm::vec3(d));
        out += w.x * w.y * w.z * at(base.x + d.x, base.y + d.y, base.z + d.z);
    }
    return out;
}

DisplayLut bakeDisplayLut(const DisplayTransform& transform, int edge) {
    DisplayLut lut;
    lut.edge = edge;
    lut.lowStops = -12.5f;
    // exposure-free: apply() scales by 2^exposure, so the lattice's values are divided by it
    const float unexposed = 1.0f / transform.exposureScale();
    const float white = transform.sceneWhite() / unexposed;
    const double top = std::min(std::log2(double(white)) + 4.0, 16.0);
    // scene-linear 1 on a lattice point: Standard clips there, and a kink between two lattice
    // points is what trilinear interpolation follows worst
    const double one = std::log2(1.0 + std::exp2(double(lut.lowStops))) - lut.lowStops;
    const double steps = std::max(1.0, std::round(one / (top - lut.lowStops) * (edge - 1)));
    lut.highStops = float(lut.lowStops + one * (edge - 1) / steps);
    std::vector<float> axis(static_cast<std::size_t>(edge));
    for (int k = 0; k < edge; ++k) {  // the shaper's inverse at each lattice point
        const float t = float(k) / float(edge - 1);
        axis[std::size_t(k)] = std::max(
            std::exp2(lut.lowStops + t * (lut.highStops - lut.lowStops)) - std::exp2(lut.lowStops),
            0.0f);
    }
    Image lattice(edge, edge * edge);  // one image: OCIO's processor takes it in one call
    for (int z = 0; z < edge; ++z) {
        for (int y = 0; y < edge; ++y) {
            for (int x = 0; x < edge; ++x) {
                lattice.pixels[(std::size_t(z) * std::size_t(edge) + std::size_t(y)) *
                                   std::size_t(edge) +
                               std::size_t(x)] =
                    glm::vec4(axis[std::size_t(x)], axis[std::size_t(y)], axis[std::size_t(z)],
                              1.0f) *
                    glm::vec4(glm::vec3(unexposed), 1.0f);
            }
        }
    }
    const Image shown = transform.apply(lattice);
    lut.values.reserve(shown.pixels.size());
    for (const glm::vec4& p : shown.pixels) lut.values.emplace_back(p);

    std::mt19937 random(14);  // the same probe colours every time
    std::uniform_real_distribution<float> stops(-12.0f, lut.highStops);
    Image probe(4096, 1);
    for (glm::vec4& p : probe.pixels) {
        p = glm::vec4(std::exp2(stops(random)), std::exp2(stops(random)), std::exp2(stops(random)),
                      1.0f);
    }
    const Image exact = transform.apply(probe);
    std::vector<float> codes;
    for (std::size_t k = 0; k < probe.pixels.size(); ++k) {
        const glm::vec3 a = glm::clamp(glm::vec3(exact.pixels[k]), 0.0f, 1.0f);
        const glm::vec3 b = glm::clamp(
            lut.lookup(glm::vec3(probe.pixels[k]) * transform.exposureScale()), 0.0f, 1.0f);
        const glm::vec3 d = glm::abs(a - b);
        codes.push_back(255.0f * std::max(d.r, std::max(d.g, d.b)));
    }
    std::nth_element(codes.begin(), codes.begin() + 4091, codes.end());
    lut.probeErrorCodes = codes[4091];
    return lut;
}

}  // namespace cslf
