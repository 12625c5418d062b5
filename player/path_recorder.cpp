#include "path_recorder.h"

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cslf/atomic_file.h"

namespace cslf {

void PathRecorder::add(const Camera& camera, double seconds) {
    if (views_.empty()) {
        views_.push_back(camera);
        return;
    }
    owed_ += seconds * kRecordedViewsPerSecond;
    for (; owed_ >= 1.0; owed_ -= 1.0) views_.push_back(camera);
}

void PathRecorder::save(const std::filesystem::path& file) const {
    nlohmann::json views = nlohmann::json::array();
    for (const Camera& c : views_) views.push_back(cameraToJson(c));
    writeFileAtomically(
        file,
        nlohmann::json{{"views_per_second", kRecordedViewsPerSecond}, {"views", views}}.dump(1) +
            "\n");
}

double pathViewsPerSecond(const std::filesystem::path& file) {
    std::ifstream in(file);
    const nlohmann::json doc = nlohmann::json::parse(in, nullptr, false);
    if (doc.is_object() && doc.contains("views_per_second") &&
        doc["views_per_second"].is_number()) {
        const double rate = doc["views_per_second"].get<double>();
        if (std::isfinite(rate) && rate > 0.0) return rate;
    }
    return 1.0;
}

}  // namespace cslf
