// Which view transform the player and cslf-render apply: the file's recorded colour management
// (version 6), each part overridden by its flag; none (the plain sRGB curve, clipped at 1) for
// files without it or with plain Standard (no look, exposure 0, gamma 1) unless a flag asks,
// or with --view-transform none.
#pragma once

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "cslf/display_transform.h"
#include "cslf/light_field_file.h"

namespace cslf {

struct ColourFlags {
    std::optional<std::string> view, look, display;  // view "none": no transform
    std::optional<float> exposure, gamma;
    std::filesystem::path ocioConfig;  // else Blender's configs found on this machine
};

// The transform, or none; notes (configs skipped, a fallback to Standard) go to stderr as
// "PROGRAM: note: ...", the one line saying which transform to `summary`. Throws Error when a
// view asked for by flag has no config.
std::optional<DisplayTransform> chooseDisplayTransform(const ColourFlags& flags,
                                                       const LightFieldFile* file,
                                                       const std::string& program,
                                                       std::FILE* summary = stdout);

}  // namespace cslf
