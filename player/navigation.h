// Camera navigation as an artist expects from Blender: orbit about a target (middle mouse),
// pan (Shift + middle mouse), zoom (wheel), and a fly mode (WASD + mouse look). Pure state,
// no window: the player feeds it input, tests drive it directly.
#pragma once

#include <glm/glm.hpp>

#include "cslf/camera.h"

namespace cslf {

class Navigation {
public:
    // Starts orbiting the box's centre from a distance that frames it.
    Navigation(glm::dvec3 target, double distance, double yawDeg = -35.0, double pitchDeg = 20.0);

    void orbit(double dxPixels, double dyPixels);  // mouse motion
    void pan(double dxPixels, double dyPixels, int viewportHeight, double fovDeg);
    void zoom(double wheelSteps);
    // Fly mode: moves the eye along the view (forward), right and world-up axes, metres.
    void fly(double forward, double right, double up);
    void look(double dxPixels, double dyPixels);  // fly mode: turns about the eye

    void setView(const Camera& c);  // adopt an eye and target (camera path playback)
    Camera camera(double fovDeg, int width, int height) const;
    glm::dvec3 eye() const;
    glm::dvec3 target() const { return target_; }

private:
    glm::dvec3 forward() const;
    glm::dvec3 target_;
    double distance_;
    double yawDeg_;
    double pitchDeg_;
};

}  // namespace cslf
