#include "cslf/pixel_filter.h"

#include <cmath>
#include <numbers>

#include "cslf/error.h"

namespace cslf {

namespace {

// Cycles builds its Blackman-Harris table over twice the filter width: the window's support
// is [-width, width] (intern/cycles/scene/film.cpp, filter_table).
double windowPhase(double x, double width) {
    return 2.0 * std::numbers::pi * (x / (2.0 * width) + 0.5);
}

constexpr double kA0 = 0.35875, kA1 = 0.48829, kA2 = 0.14128, kA3 = 0.01168;

double radicalInverse(unsigned k, unsigned base) {
    double v = 0.0, place = 1.0 / base;
    for (; k; k /= base, place /= base) v += (k % base) * place;
    return v;
}

// x with blackmanHarrisCdf(x) = p, by bisection: the distribution is strictly increasing.
double inverseCdf(double p, double width) {
    double lo = -width, hi = width;
    for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (blackmanHarrisCdf(mid, width) < p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

}  // namespace

double blackmanHarris(double x, double width) {
    if (!(std::abs(x) < width)) return 0.0;
    const double t = windowPhase(x, width);
    return kA0 - kA1 * std::cos(t) + kA2 * std::cos(2.0 * t) - kA3 * std::cos(3.0 * t);
}

double blackmanHarrisCdf(double x, double width) {
    if (!(x > -width)) return 0.0;
    if (!(x < width)) return 1.0;
    const double t = windowPhase(x, width);
    const double area =
        kA0 * t - kA1 * std::sin(t) + kA2 * std::sin(2.0 * t) / 2.0 - kA3 * std::sin(3.0 * t) / 3.0;
    return area / (kA0 * 2.0 * std::numbers::pi);
}

glm::dvec2 pixelFilterOffset(int k) {
    if (k < 0) throw Error("antialiasing: a pass's index must be >= 0");
    const auto axis = [&](unsigned base) {
        double p = radicalInverse(unsigned(k), base) + 0.5;
        if (p >= 1.0) p -= 1.0;
        return p == 0.5 ? 0.0 : inverseCdf(p, kCyclesFilterWidth);  // the window's centre
    };
    return {axis(3), axis(5)};
}

Camera pixelOffsetCamera(const Camera& camera, glm::dvec2 offset) {
    // Camera::rayDirection: x moves the image right by 2 / width of a half image, y (rows,
    // downward) moves it down by 2 / height.
    Camera c = camera;
    c.shift += glm::dvec2(2.0 * offset.x / camera.width, -2.0 * offset.y / camera.height);
    return c;
}

Camera passCamera(const Camera& camera, const ThinLens& lens, bool antialias, int k) {
    const Camera lensPoint = lensSampleCamera(camera, lens, k);
    return antialias ? pixelOffsetCamera(lensPoint, pixelFilterOffset(k)) : lensPoint;
}

}  // namespace cslf
