// Two eyes from one camera, as Blender's stereoscopy settings define them, and the frame
// that shows them together. Each eye is an ordinary camera (shifted for off-axis), so every
// mode renders each eye as it renders a mono view.
#pragma once

#include <optional>
#include <string_view>
#include <utility>

#include "cslf/camera.h"
#include "cslf/image.h"

namespace cslf {

// Blender's convergence modes (CameraStereoData.convergence_mode).
enum class StereoConvergence {
    OffAxis,   // parallel eyes, frustums shifted to meet on the convergence plane (Blender's
               // default)
    Parallel,  // parallel eyes, no convergence
    ToeIn,     // eyes turned to look at the point at the convergence distance
};
// How the two eyes share one image.
enum class StereoLayout {
    SideBySide,  // left eye on the left, each eye at full size: 2 W x H
    OverUnder,   // left eye on top: W x 2 H
    Anaglyph,    // red from the left eye, green and blue from the right: W x H
};

struct StereoSettings {
    StereoLayout layout = StereoLayout::SideBySide;
    StereoConvergence convergence = StereoConvergence::OffAxis;
    double interocularDistance = 0.065;  // metres, Blender's default
    double convergenceDistance = 1.95;   // metres along the view, Blender's default

    bool operator==(const StereoSettings&) const = default;
};

std::optional<StereoLayout> parseStereoLayout(std::string_view name);  // sbs, ou, anaglyph
std::optional<StereoConvergence> parseStereoConvergence(
    std::string_view name);  // offaxis, parallel, toe-in
std::string_view stereoLayoutName(StereoLayout layout);

// The left and right eyes of `centre`: each moved by half the interocular distance along the
// camera's right axis, looking as the convergence mode says. Throws Error on a distance that
// is negative, not finite, or (convergence) not positive.
std::pair<Camera, Camera> stereoEyes(const Camera& centre, const StereoSettings& s);

// The size of the frame of two eyes of width x height each.
glm::ivec2 stereoFrameSize(StereoLayout layout, int width, int height);
// The frame holding both eyes' images (each width x height, the same size).
Image composeStereo(StereoLayout layout, const Image& left, const Image& right);

}  // namespace cslf
