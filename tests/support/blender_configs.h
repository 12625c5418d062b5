// The OpenColorIO configs of the Blender builds a test machine may have: Debian's, and the
// official bpy modules' that ./cslf installs (found as the players find them).
#pragma once

#include <filesystem>
#include <string>

#include "cslf/ocio_config.h"

namespace cslf::test {

inline const std::filesystem::path kDebianConfig =
    "/usr/share/blender/datafiles/colormanagement/config.ocio";

// The config of the official Blender X.Y (its bpy module's), or empty where it is not installed.
inline std::filesystem::path officialConfig(const std::string& version) {
    for (const auto& p : blenderConfigCandidates({})) {
        if (p.string().find("/bpy/" + version + "/") != std::string::npos) return p;
    }
    return {};
}

}  // namespace cslf::test
