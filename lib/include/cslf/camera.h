// Pinhole cameras as the player, the capture and the tests describe them (docs/conventions.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json_fwd.hpp>

namespace cslf {

inline constexpr double kMaxShift = 100.0;  // |shift| per axis, in half images

struct Camera {
    glm::dvec3 eye{0.0, -5.0, 0.0};
    glm::dvec3 target{0.0};
    glm::dvec3 up{0.0, 0.0, 1.0};
    double fovDeg = 40.0;  // vertical
    int width = 256;
    int height = 256;
    // Lens shift (an off-axis frustum, Blender's shift_x/y): the image centre looks along
    // forward + shift.x right + shift.y up in cameraBasis' units, i.e. the image moves by
    // shift half-images (1: by half its width or height). Stereo eyes and thin-lens samples
    // are shifted cameras; the scene camera keeps the artist's shift.
    glm::dvec2 shift{0.0};

    bool operator==(const Camera&) const = default;

    // Direction (not normalised) of the ray through the centre of pixel (x, y), row 0 on top.
    glm::dvec3 rayDirection(double x, double y) const;
    // Checks the camera is usable; throws Error naming `what` otherwise.
    void validate(const std::string& what) const;
};

// The pixel at normalised device coordinates (x, y) in [-1, 1]^2 (y up) looks along
// forward + x right + y up: right and up carry the tangent of the half field of view, and
// forward is the unit view direction plus the lens shift (shift.x right + shift.y up).
struct CameraBasis {
    glm::dvec3 forward;
    glm::dvec3 right;
    glm::dvec3 up;
};
CameraBasis cameraBasis(const Camera& camera);

// One view object {"eye":[x,y,z], "target":[...], "up":[...], "fov_deg":40, "width":W,
// "height":H} (up, fov_deg, width and height optional), validated; errors name `where`.
Camera cameraFromJson(const nlohmann::json& view, const std::string& where);
nlohmann::json cameraToJson(const Camera& camera);

// {"views": [view, ...]}, each view as cameraFromJson reads it.
std::vector<Camera> loadCameras(const std::filesystem::path& file);
void saveCameras(const std::filesystem::path& file, const std::vector<Camera>& cameras);

}  // namespace cslf
