#include "cslf/camera.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cslf/atomic_file.h"
#include "cslf/error.h"

namespace cslf {

CameraBasis cameraBasis(const Camera& camera) {
    const glm::dvec3 f = glm::normalize(camera.target - camera.eye);
    const glm::dvec3 r = glm::normalize(glm::cross(f, camera.up));
    const glm::dvec3 u = glm::cross(r, f);
    const double tanHalf = std::tan(glm::radians(camera.fovDeg) * 0.5);
    const double aspect = double(camera.width) / double(camera.height);
    const glm::dvec3 right = r * (tanHalf * aspect), up = u * tanHalf;
    return {f + camera.shift.x * right + camera.shift.y * up, right, up};
}

glm::dvec3 Camera::rayDirection(double x, double y) const {
    const CameraBasis b = cameraBasis(*this);
    return b.forward + (2.0 * (x + 0.5) / width - 1.0) * b.right +
           (1.0 - 2.0 * (y + 0.5) / height) * b.up;
}

void Camera::validate(const std::string& what) const {
    const auto finite = [](const glm::dvec3& v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    if (!finite(eye) || !finite(target) || !finite(up)) throw Error(what + ": non-finite vector");
    if (glm::length(target - eye) <= 0.0) throw Error(what + ": eye and target coincide");
    if (glm::length(glm::cross(target - eye, up)) <= 1e-12 * glm::length(target - eye)) {
        throw Error(what + ": up is parallel to the viewing direction");
    }
    if (!(fovDeg > 0.0 && fovDeg < 180.0)) throw Error(what + ": fov_deg must be in (0, 180)");
    if (!(std::abs(shift.x) <= kMaxShift && std::abs(shift.y) <= kMaxShift)) {
        throw Error(what + ": shift must be finite, within +-" + std::to_string(int(kMaxShift)) +
                    " half images");
    }
    if (width < 1 || height < 1 || width > 16384 || height > 16384) {
        throw Error(what + ": width and height must be in 1..16384");
    }
}

namespace {
glm::dvec3 vec3From(const nlohmann::json& j, const char* key, const std::string& where) {
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) {
        throw Error(where + ": '" + key + "' must be an array of 3 numbers");
    }
    glm::dvec3 v;
    for (int k = 0; k < 3; ++k) {
        if (!j[key][k].is_number()) throw Error(where + ": '" + key + "' must hold numbers");
        v[k] = j[key][k].get<double>();
    }
    return v;
}
}  // namespace

Camera cameraFromJson(const nlohmann::json& v, const std::string& where) {
    if (!v.is_object()) throw Error(where + ": must be an object");
    Camera c;
    c.eye = vec3From(v, "eye", where);
    c.target = vec3From(v, "target", where);
    if (v.contains("up")) c.up = vec3From(v, "up", where);
    const auto number = [&](const char* key, double fallback) {
        if (!v.contains(key)) return fallback;
        if (!v[key].is_number()) throw Error(where + ": '" + key + "' must be a number");
        return v[key].get<double>();
    };
    c.fovDeg = number("fov_deg", c.fovDeg);
    if (v.contains("shift")) {
        const auto& s = v["shift"];
        if (!s.is_array() || s.size() != 2 || !s[0].is_number() || !s[1].is_number()) {
            throw Error(where + ": 'shift' must be an array of 2 numbers");
        }
        c.shift = {s[0].get<double>(), s[1].get<double>()};
    }
    const double w = number("width", c.width), h = number("height", c.height);
    if (w != std::floor(w) || h != std::floor(h) || w < 1 || h < 1 || w > 16384 || h > 16384) {
        throw Error(where + ": width and height must be whole numbers in 1..16384");
    }
    c.width = static_cast<int>(w);
    c.height = static_cast<int>(h);
    c.validate(where);
    return c;
}

std::vector<Camera> loadCameras(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw Error(file.string() + ": cannot open camera file");
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
        throw Error(file.string() + ": not valid JSON (" + e.what() + ")");
    }
    if (!doc.is_object() || !doc.contains("views") || !doc["views"].is_array()) {
        throw Error(file.string() + ": expected an object with a 'views' array");
    }
    std::vector<Camera> cameras;
    for (std::size_t k = 0; k < doc["views"].size(); ++k) {
        cameras.push_back(
            cameraFromJson(doc["views"][k], file.string() + ": view " + std::to_string(k)));
    }
    if (cameras.empty()) throw Error(file.string() + ": 'views' is empty");
    return cameras;
}

nlohmann::json cameraToJson(const Camera& c) {
    nlohmann::json j = {{"eye", {c.eye.x, c.eye.y, c.eye.z}},
                        {"target", {c.target.x, c.target.y, c.target.z}},
                        {"up", {c.up.x, c.up.y, c.up.z}},
                        {"fov_deg", c.fovDeg},
                        {"width", c.width},
                        {"height", c.height}};
    if (c.shift != glm::dvec2(0.0)) j["shift"] = {c.shift.x, c.shift.y};
    return j;
}

void saveCameras(const std::filesystem::path& file, const std::vector<Camera>& cameras) {
    nlohmann::json views = nlohmann::json::array();
    for (const Camera& c : cameras) views.push_back(cameraToJson(c));
    writeFileAtomically(file, nlohmann::json{{"views", views}}.dump(2) + "\n");
}

}  // namespace cslf
