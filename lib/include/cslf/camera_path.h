// Camera paths made rather than recorded: the turntable orbit a video of a light field
// shows (`cslf-render --orbit K`).
#pragma once

#include <vector>

#include "cslf/box.h"
#include "cslf/camera.h"

namespace cslf {

struct OrbitSettings {
    int frames = 120;
    double elevationDeg = 20.0;  // above the box centre's horizontal plane (Z up)
    double distance = 0.0;       // from the box centre; 0: the box's bounding sphere fills the fov
    double fovDeg = 40.0;        // vertical
    double arcDeg = 360.0;       // < 360: a swing across the front, from the left, for rooms
    int width = 640, height = 480;
};

// K cameras on a circle about the box centre's vertical axis, evenly spaced in angle (the
// last one step before the first, so a looping video does not repeat a frame), starting in
// front of the box (on -Y, as Blender's front view) and turning counter-clockwise seen from
// above, each looking at the centre. An arc under 360 degrees instead swings across the
// front, centred on -Y, first and last frame at its ends: a room seen from behind is its
// walls' backs. Throws Error on settings that put the eye inside the box or are out of range.
std::vector<Camera> orbitPath(const Box& box, const OrbitSettings& s);

}  // namespace cslf
