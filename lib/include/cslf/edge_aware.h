// Edge-aware interpolation, EBLI: the depth-corrected BLI of depth_correction.h made to give
// every output pixel one surface's views at an occlusion edge, and to stop aligning where the
// views disagree after alignment (mirrors, glass). Beside the paper's five modes and their
// depth-corrected versions, which stay as they are.
//
// For a ray (m, u, v, n, s, t) from its entry point A along dir, with the four bilinear taps
// k (sample points P_k of face m, weights w_k, as BLI):
//
// 1. Paper rays. Each tap's depth towards the exit point B, projected onto the ray (z_k). No
//    tap sees anything: the ray meets nothing (transparent, the background shows). Some tap
//    of weight sees nothing: the ray is at an edge between an object and nothing ("mixed").
// 2. Verdicts of a candidate X: every tap k reads its depth d_k where its ray through X
//    leaves the box (any exit face) and compares it with e_k = |X - P_k|: consistent when
//    |d_k - e_k| <= tol_k (kDepthTolerance depth texels of the box's longest side, plus
//    kRelativeTolerance e_k except at a mixed edge, where the ray itself must meet the object)
//    and its colour there covers X (alpha >= kCovered: a depth texel holds its block's
//    nearest surface, the colour at W says whether it reaches X); free when d_k > e_k +
//    kFreeMargin tol_k, it sees nothing, or its depth holds X but its colour does not (P_k
//    sees past X); occluded otherwise (no evidence). C, F: the consistent and free weights.
// 3. The common case first: DBLI's point (the nearest z_k refined kEdgeRefinements times from
//    the tap of the largest weight, lower k on ties). Every tap of weight consistent: the
//    pixel is sum w_k c_k / C, with step 5. Otherwise an edge, and only there the candidates
//    of each tap (its z_k refined from that tap itself) beside DBLI's, nearest first: the
//    first with C > F is the ray's surface, blended from its consistent taps (one surface's
//    views, never a blend across depths). None holds: where some tap saw nothing (step 1, or
//    through a candidate), nothing; between two surfaces, plain BLI at (s, t).
// 4. So an object that some taps see but the ray passes (its taps are seen past, or its
//    depth block reaches X and its colour does not) makes no phantom.
// 5. View dependence, where every tap agrees: if the aligned colours spread (weighted
//    variance of rgb) more than kSpreadFloor and the paper rays see this surface too (every
//    z_k within tol_k of X: not a grazing face, where they see two surfaces), the unaligned
//    colours at (s, t) (the paper's BLI) are read; if their spread is below kSpreadRatio
//    times the aligned one, the pixel is plain BLI: on a mirror or through glass what the
//    views show does not sit at the surface's depth.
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
inline constexpr double kCovered = 0.5;          // colour alpha under which a tap sees past X
inline constexpr double kSpreadFloor = 1e-4;     // aligned rgb variance below which no check runs
inline constexpr double kSpreadRatio = 0.5;      // unaligned variance under this x aligned: BLI

// The colour of the ray c under EBLI. Throws Error if the light field has no depth.
glm::vec4 sampleEdgeAware(const LightField& lf, const RayCoords<double>& c);

}  // namespace cslf
