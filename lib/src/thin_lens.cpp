#include "cslf/thin_lens.h"

#include <cmath>
#include <numbers>

#include "cslf/error.h"

namespace cslf {

double apertureRadiusForFStop(const Camera& camera, double fStop) {
    if (!(std::isfinite(fStop) && fStop > 0.0))
        throw Error("depth of field: the f-stop must be > 0");
    const double tanHalfV = std::tan(glm::radians(camera.fovDeg) * 0.5);
    const double aspect = double(camera.width) / double(camera.height);
    const double focalLength = 0.5 * 0.036 / (tanHalfV * std::max(aspect, 1.0));  // metres
    return focalLength / (2.0 * fStop);
}

namespace {

double radicalInverse2(unsigned k) {
    double v = 0.0, place = 0.5;
    for (; k; k >>= 1, place *= 0.5) v += (k & 1u) * place;
    return v;
}

}  // namespace

Camera lensSampleCamera(const Camera& camera, const ThinLens& lens, int k) {
    if (k < 0) throw Error("depth of field: a lens point's index must be >= 0");
    if (!(std::isfinite(lens.apertureRadius) && lens.apertureRadius >= 0.0)) {
        throw Error("depth of field: the aperture radius must be finite and >= 0");
    }
    if (!(std::isfinite(lens.focusDistance) && lens.focusDistance > 0.0)) {
        throw Error("depth of field: the focus distance must be finite and > 0");
    }
    const CameraBasis basis = cameraBasis(camera);
    const double rightLength = glm::length(basis.right), upLength = glm::length(basis.up);
    const glm::dvec3 right = basis.right / rightLength, up = basis.up / upLength;
    const double goldenAngle = std::numbers::pi * (3.0 - std::sqrt(5.0));
    const double r = lens.apertureRadius * std::sqrt(radicalInverse2(unsigned(k)));
    const double a = r * std::cos(goldenAngle * k), b = r * std::sin(goldenAngle * k);
    Camera c = camera;
    const glm::dvec3 offset = a * right + b * up;
    c.eye += offset;
    c.target += offset;
    // Rays from the moved eye meet the pinhole's on the focus plane: the image shifts by the
    // offset over the focus distance, in units of the basis' right and up.
    c.shift -=
        glm::dvec2(a / (lens.focusDistance * rightLength), b / (lens.focusDistance * upLength));
    return c;
}

}  // namespace cslf
