// Edge-aware interpolation, EBLI: the depth-corrected BLI of depth_correction.h made to give
// every output pixel one surface's views at an occlusion edge, and to stop aligning where the
// views disagree after alignment (mirrors, glass). Beside the paper's five modes and their
// depth-corrected versions, which stay as they are.
//
// For a ray (m, u, v, n, s, t) from its entry point A along dir, with the four bilinear taps
// k (sample points P_k of face m, weights w_k, as BLI):
//
// 1. Candidates. Each tap proposes one surface point on the ray: the surface P_k sees on its
//    paper ray towards the exit point B, projected onto the ray, then kEdgeRefinements times
//    refined from P_k itself (reproject X from P_k, read P_k's depth there, project the point
//    it sees back onto the ray). A tap that sees nothing towards B proposes nothing. A fifth
//    candidate is DBLI's: the nearest of the four unrefined points, refined from the tap of
//    the largest weight (lower k on ties): it finds a surface that no tap's paper ray meets,
//    such as the top of a box seen past its front edge.
// 2. Verdicts. For a candidate X every tap k reads its depth d_k where its ray through X
//    leaves the box (any exit face) and compares it with e_k = |X - P_k|: consistent when
//    |d_k - e_k| <= tol (kDepthTolerance depth texels of the box's longest side, plus
//    kRelativeTolerance e_k), free when d_k > e_k + kFreeMargin tol or it sees nothing there (P_k sees past X: nothing is at X
//    for P_k), occluded otherwise (something nearer hides X from P_k: no evidence).
// 3. Choice. The candidates are taken nearest first; the first whose consistent weight C is
//    larger than its free weight F is the ray's surface, and the pixel is the convex blend of
//    its consistent taps, sum w_k c_k / C: one surface's views, aligned on it. A candidate the
//    taps see past (F >= C) is not on the ray: the ray passes the object, and an object seen
//    by some taps only makes no phantom. When no candidate holds: "nothing", the taps whose
//    rays parallel to the ray (the point at infinity) see nothing, blended; when there are
//    none either, plain BLI at (s, t).
// 4. View dependence. Where every tap is consistent (no edge) and the aligned colours spread
//    (weighted variance of rgb) more than kSpreadFloor, the unaligned colours at (s, t) (the
//    paper's BLI) are read too; if their spread is below kSpreadRatio times the aligned one,
//    the pixel is plain BLI: on a mirror or through glass what the views show does not sit
//    at the surface's depth, and the views that agree best are the better alignment.
//
// shaders/edge_aware.glsl is the same procedure in float (tests/player/gpu_vs_cpu_test.cpp).
#pragma once

#include <glm/glm.hpp>

#include "cslf/ray_coords.h"

namespace cslf {

class LightField;

inline constexpr int kEdgeRefinements = 2;
inline constexpr double kFreeMargin = 2.0;       // tolerances past e_k before a tap sees past X
// The verdicts' tolerance: tol + kRelativeTolerance e_k. Without it (0, 0.05) grazing
// surfaces failed their own taps on the Cornell box (26.06, 27.73 against 26.22, 27.90 dB at
// bc4 and bc4-half).
inline constexpr double kRelativeTolerance = 0.1;
inline constexpr double kSpreadFloor = 1e-4;     // aligned rgb variance below which no check runs
inline constexpr double kSpreadRatio = 0.5;      // unaligned variance under this x aligned: BLI

// The colour of the ray c under EBLI. Throws Error if the light field has no depth.
glm::vec4 sampleEdgeAware(const LightField& lf, const RayCoords<double>& c);

}  // namespace cslf
