#include "cslf/colour_choice.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "cslf/baked_view.h"
#include "cslf/colour_origin.h"
#include "cslf/ocio_config.h"

namespace cslf {

std::optional<DisplayTransform> chooseDisplayTransform(const ColourFlags& flags,
                                                       const LightFieldFile* file,
                                                       const std::string& program,
                                                       std::FILE* summary) {
    const bool recorded = file && file->colour;
    const bool asked = flags.view || flags.look || flags.display || flags.exposure || flags.gamma ||
                       !flags.ocioConfig.empty();
    if ((!recorded && !asked) || flags.view == "none") return std::nullopt;
    // a recorded plain Standard is the sRGB curve itself (within 1e-5): no pass to pay for
    if (!asked && *file->colour == ColourSettings{}) return std::nullopt;
    ColourSettings s = recorded ? *file->colour : ColourSettings{};
    if (flags.view) s.view = *flags.view;
    if (flags.look) s.look = *flags.look;
    if (flags.display) s.display = *flags.display;
    if (flags.exposure) s.exposure = *flags.exposure;
    if (flags.gamma) s.gamma = *flags.gamma;
    std::vector<std::filesystem::path> configs =
        flags.ocioConfig.empty() ? blenderConfigCandidates({}) : std::vector{flags.ocioConfig};
    const std::optional<ColourOrigin> origin = file ? file->colourOrigin : std::nullopt;
    if (origin) {  // the config the capture's Blender read, where this machine has it, first
        std::stable_partition(configs.begin(), configs.end(), [&](const auto& c) {
            return sha256OfFile(c) == origin->configSha256;
        });
    }
    // the table the capture baked, where this OpenColorIO cannot build the view itself
    const BakedView* baked =
        file && file->bakedView && file->bakedView->shows(s) ? &*file->bakedView : nullptr;
    DisplayTransform t =
        DisplayTransform::load(s, configs, !baked && (flags.view || !flags.ocioConfig.empty()));
    std::vector<std::string> notes = t.notes();
    if (baked && t.settings().view != s.view) {
        // why this OpenColorIO cannot build it, then the table instead (not Standard)
        std::erase_if(notes, [](const std::string& n) {
            return n.find("showing Standard") != std::string::npos;
        });
        t = DisplayTransform::fromBaked(*baked, s.exposure, configs);
        for (const std::string& n : t.notes()) {
            if (std::find(notes.begin(), notes.end(), n) == notes.end()) notes.push_back(n);
        }
        char line[256];
        std::snprintf(line, sizeof line,
                      "showing '%s' through the %d^3 table %s baked at capture (%.2g codes "
                      "from it at the 99.9th percentile)",
                      s.view.c_str(), baked->table.edge, baked->bakedWith.c_str(),
                      baked->table.probeErrorCodes);
        notes.emplace_back(line);
    }
    for (const std::string& n : notes) {
        std::fprintf(stderr, "%s: note: %s\n", program.c_str(), n.c_str());
    }
    if (origin && !t.baked() &&
        (t.config().empty() || sha256OfFile(t.config()) != origin->configSha256)) {
        std::fprintf(
            stderr,
            "%s: warning: the light field was captured with the OpenColorIO config of "
            "Blender %s (sha256 %s); %s is not that config: its '%s' may differ from "
            "what Blender showed\n",
            program.c_str(),
            origin->blenderBuild.empty() ? "(build not recorded)" : origin->blenderBuild.c_str(),
            origin->configSha256.substr(0, 12).c_str(),
            t.config().empty() ? "the built-in sRGB curve" : t.config().c_str(),
            t.settings().view.c_str());
    }
    std::fprintf(summary,
                 "view transform: %s, look %s, exposure %+.2f EV, gamma %.2f, display %s (%s%s)\n",
                 t.settings().view.c_str(), t.settings().look.c_str(), t.settings().exposure,
                 t.settings().gamma, t.settings().display.c_str(),
                 t.baked()            ? "the table baked at capture"
                 : t.config().empty() ? "built-in sRGB, no config"
                                      : t.config().c_str(),
                 recorded ? ", as the file records it" : "");
    return t;
}

}  // namespace cslf
