// The colour flags of cslf-render, cslf-play and cslf-compare (docs/cli.md): each overrides one
// part of the file's recorded colour management (colour_choice.h).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "cslf/colour_choice.h"

namespace cslf {

inline void addColourFlags(CLI::App& app, ColourFlags& f) {
    app.add_option_function<std::string>(
        "--view-transform", [&f](const std::string& v) { f.view = v; },
        "Blender view transform after shading: Standard, Filmic, AgX, False Color, ... (the "
        "OpenColorIO config's names), none for the plain sRGB curve; default: the file's");
    app.add_option_function<std::string>(
        "--look", [&f](const std::string& v) { f.look = v; },
        "the view transform's look, e.g. 'AgX - Punchy', or None; default: the file's");
    app.add_option_function<float>(
           "--exposure", [&f](float v) { f.exposure = v; },
           "exposure in stops before the view transform")
        ->check(CLI::Range(-32.0f, 32.0f));
    app.add_option_function<float>(
           "--gamma", [&f](float v) { f.gamma = v; }, "display gamma after it (Blender's Gamma)")
        ->check(CLI::Range(0.01f, 100.0f));
    app.add_option_function<std::string>(
        "--display", [&f](const std::string& v) { f.display = v; },
        "display device (default sRGB)");
    app.add_option("--ocio-config", f.ocioConfig,
                   "OpenColorIO config (default: Blender's own found on this machine)")
        ->check(CLI::ExistingFile);
}

}  // namespace cslf
