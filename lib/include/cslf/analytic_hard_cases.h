// Analytic scenes made for what interpolation gets wrong (the edge-aware EBLI's hard cases,
// lib/include/cslf/edge_aware.h), each in the cube box of half-extent 1 at the origin:
// - "slit": a wall seen through a slit in a screen, narrower than the sample spacing at
//   N = 8: each point of the wall through the slit is seen by one column of sample points.
// - "grazing-top": a block whose bright top is seen at a grazing angle above its dark front.
// - "mirror": a planar mirror of a smooth world at infinity (view-dependent, and what it
//   shows is not at the mirror's depth).
// - "edge-on-wall": a side wall seen edge-on near the box's face, the room's outline: beside
//   it a sliver that no sample point of the entry face sees into, where the ray meets nothing.
// - "wall-near-face": a room's side wall 0.02 inside the box's face, seen from the front: the
//   rays past its front edge cross the box closer to the wall than the depth tolerance.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cslf/analytic_scene.h"

namespace cslf {

std::unique_ptr<AnalyticScene> makeHardCaseScene(std::string_view name);
std::vector<std::string> hardCaseSceneNames();
// The novel view that shows the case, size x size pixels.
Camera hardCaseCamera(std::string_view name, int size);
// The resolution its light field is captured at: N = 8, W = 32, or the grids of a plan.
Resolution hardCaseResolution(std::string_view name);

}  // namespace cslf
