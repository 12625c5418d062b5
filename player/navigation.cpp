#include "navigation.h"

#include <algorithm>
#include <cmath>

namespace cslf {

namespace {
constexpr double kDegreesPerPixel = 0.3;
constexpr double kZoomPerStep = 0.9;
constexpr double kMaxPitchDeg = 89.0;  // never straight up or down: `up` stays usable
}  // namespace

Navigation::Navigation(glm::dvec3 target, double distance, double yawDeg, double pitchDeg)
    : target_(target), distance_(distance), yawDeg_(yawDeg), pitchDeg_(pitchDeg) {}

glm::dvec3 Navigation::forward() const {
    const double yaw = glm::radians(yawDeg_), pitch = glm::radians(pitchDeg_);
    // Yaw about world Z from +Y, pitch downward positive: the eye sits above when pitch > 0.
    return {std::sin(yaw) * std::cos(pitch), std::cos(yaw) * std::cos(pitch), -std::sin(pitch)};
}

glm::dvec3 Navigation::eye() const { return target_ - distance_ * forward(); }

void Navigation::orbit(double dx, double dy) {
    yawDeg_ += dx * kDegreesPerPixel;
    pitchDeg_ = std::clamp(pitchDeg_ + dy * kDegreesPerPixel, -kMaxPitchDeg, kMaxPitchDeg);
}

void Navigation::pan(double dx, double dy, int viewportHeight, double fovDeg) {
    // One pixel of drag moves the target by one pixel's footprint at the target's distance.
    const double metresPerPixel =
        2.0 * distance_ * std::tan(glm::radians(fovDeg) * 0.5) / std::max(viewportHeight, 1);
    const glm::dvec3 f = forward();
    const glm::dvec3 right = glm::normalize(glm::cross(f, glm::dvec3(0, 0, 1)));
    const glm::dvec3 up = glm::cross(right, f);
    target_ += (-dx * right + dy * up) * metresPerPixel;
}

void Navigation::zoom(double steps) { distance_ *= std::pow(kZoomPerStep, steps); }

void Navigation::fly(double forwardMetres, double rightMetres, double upMetres) {
    const glm::dvec3 f = forward();
    const glm::dvec3 right = glm::normalize(glm::cross(f, glm::dvec3(0, 0, 1)));
    // The eye moves and the target with it: the view direction is unchanged.
    target_ += forwardMetres * f + rightMetres * right + upMetres * glm::dvec3(0, 0, 1);
}

void Navigation::look(double dx, double dy) {
    // Turn about the eye, not the target: keep the eye fixed while the angles change.
    const glm::dvec3 e = eye();
    orbit(dx, dy);
    target_ = e + distance_ * forward();
}

void Navigation::setView(const Camera& c) {
    const glm::dvec3 d = c.target - c.eye;
    distance_ = glm::length(d);
    const glm::dvec3 f = d / distance_;
    pitchDeg_ = std::clamp(glm::degrees(std::asin(std::clamp(-f.z, -1.0, 1.0))), -kMaxPitchDeg,
                           kMaxPitchDeg);
    yawDeg_ = glm::degrees(std::atan2(f.x, f.y));
    target_ = c.target;
}

Camera Navigation::camera(double fovDeg, int width, int height) const {
    Camera c;
    c.eye = eye();
    c.target = target_;
    c.up = {0, 0, 1};
    c.fovDeg = fovDeg;
    c.width = std::max(width, 1);
    c.height = std::max(height, 1);
    return c;
}

}  // namespace cslf
