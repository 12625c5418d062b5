// The stereo and depth-of-field flags that cslf-render and cslf-play share (docs/cli.md), with
// Blender's defaults: one definition of their names, ranges and meaning.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "cslf/stereo.h"

namespace cslf {

struct StereoFlags {
    std::string layout;                   // sbs, ou, anaglyph; empty: mono
    std::string convergence = "offaxis";  // offaxis, parallel, toe-in
    StereoSettings settings;              // the distances (the layout and mode from the strings)
};

struct LensFlags {
    double fStop = 0.0, apertureRadius = 0.0;  // one of them, or neither: a pinhole
    double focusDistance = 0.0;                // 0: not given
};

inline void addStereoFlags(CLI::App& app, StereoFlags& f) {
    app.add_option(
           "--stereo", f.layout,
           "two eyes: sbs (side by side), ou (over-under, left on top), anaglyph (red-cyan)")
        ->check(CLI::IsMember({"sbs", "ou", "anaglyph"}));
    app.add_option("--interocular", f.settings.interocularDistance,
                   "stereo: distance between the eyes, scene units (default 0.065, Blender's)")
        ->check(CLI::Range(0.0, 1e6));
    app.add_option("--convergence-distance", f.settings.convergenceDistance,
                   "stereo: distance of the convergence plane (default 1.95, Blender's)")
        ->check(CLI::PositiveNumber);
    app.add_option("--convergence", f.convergence,
                   "stereo: offaxis (Blender's default), parallel or toe-in")
        ->check(CLI::IsMember({"offaxis", "parallel", "toe-in"}));
}

inline void addLensFlags(CLI::App& app, LensFlags& f) {
    auto* fStop =
        app.add_option(
               "--fstop", f.fStop,
               "depth of field: Blender's aperture f-stop (36 mm sensor fitted to the wider side)")
            ->check(CLI::PositiveNumber);
    app.add_option(
           "--aperture", f.apertureRadius,
           "depth of field: the lens radius in scene units, instead of --fstop (0: a pinhole)")
        ->check(CLI::NonNegativeNumber)
        ->excludes(fStop);
    app.add_option("--focus-distance", f.focusDistance,
                   "depth of field: distance along the view to the plane in focus")
        ->check(CLI::PositiveNumber);
}

}  // namespace cslf
