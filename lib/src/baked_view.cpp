#include "cslf/baked_view.h"

#include <algorithm>
#include <cmath>

namespace cslf {

bool BakedView::shows(const ColourSettings& s) const {
    return s.display == settings.display && s.view == settings.view && s.look == settings.look &&
           s.gamma == settings.gamma;
}

std::string bakedViewProblem(const BakedView& b) {
    const DisplayLut& t = b.table;
    if (t.edge < kMinBakedEdge || t.edge > kMaxBakedEdge) {
        return "baked view: lattice edge " + std::to_string(t.edge) + " is not " +
               std::to_string(kMinBakedEdge) + ".." + std::to_string(kMaxBakedEdge);
    }
    if (!std::isfinite(t.lowStops) || !std::isfinite(t.highStops) || t.lowStops < -24.0f ||
        t.highStops > 24.0f || t.lowStops >= t.highStops) {
        return "baked view: shaper stops " + std::to_string(t.lowStops) + " .. " +
               std::to_string(t.highStops) + " are not -24 <= low < high <= 24";
    }
    if (!std::isfinite(b.settings.gamma) || b.settings.gamma <= 0.0f) {
        return "baked view: gamma " + std::to_string(b.settings.gamma) + " is not > 0";
    }
    if (b.settings.exposure != 0.0f) return "baked view: exposure is not 0 (it is not baked in)";
    if (!std::isfinite(t.probeErrorCodes) || t.probeErrorCodes < 0.0f) {
        return "baked view: probe error is not a finite number >= 0";
    }
    if (b.settings.view.empty() || b.settings.display.empty() || b.settings.look.empty()) {
        return "baked view: display, view and look must be named";
    }
    const std::size_t e = std::size_t(t.edge);
    if (t.values.size() != e * e * e) {
        return "baked view: " + std::to_string(t.values.size()) +
               " values, not edge^3 = " + std::to_string(e * e * e);
    }
    const auto bad = std::find_if(t.values.begin(), t.values.end(), [](const glm::vec3& v) {
        return !std::isfinite(v.r) || !std::isfinite(v.g) || !std::isfinite(v.b);
    });
    if (bad != t.values.end()) {
        return "baked view: value " + std::to_string(bad - t.values.begin()) + " is not finite";
    }
    return "";
}

}  // namespace cslf
