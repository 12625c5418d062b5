// Edge-aware interpolation, EBLI: the depth-corrected BLI of depth_correction.h made to give
// every output pixel one surface's views at an occlusion edge, and to stop aligning where the
// views disagree after alignment (mirrors, glass). Beside the paper's five modes and their
// depth-corrected versions, which stay as they are.
//
// For a ray (m, u, v, n, s, t) from its entry point A along dir, with the four bilinear taps
// k (sample points P_k of face m, weights w_k, as BLI):
//
// 1. Paper rays. Each tap's depth towards the exit point B, projected onto the ray (z_k),
//    and its colour there (the paper's BLI taps, which steps 4 and 5 use). No tap sees
//    anything: the ray meets nothing (transparent, the background shows). Some tap of weight
//    sees nothing: the ray is at an edge between an object and nothing ("mixed").
// 2. Verdicts of a candidate X: every tap k reads its depth d_k where its ray through X
//    leaves the box (any exit face) and compares it with e_k = |X - P_k|: consistent when
//    |d_k - e_k| <= tol + kRelativeTolerance e_k (tol: kDepthTolerance depth texels of the
//    box's longest side; no relative part at a mixed edge, where the ray itself must meet
//    the object) and its colour there covers X (alpha >= kCovered: a depth texel holds its
//    block's nearest surface, the colour at W says whether it reaches X); free when d_k >
//    e_k + kFreeMargin tol + kFreeRelative e_k, it sees nothing, or its depth holds X but
//    its colour does not (P_k sees past X); occluded otherwise (no evidence). C, F: the
//    consistent and free weights.
// 3. The common case first: DBLI's point (the nearest z_k refined kEdgeRefinements times from
//    the tap of the largest weight, lower k on ties). First a look back: where every view of
//    face n's bilinear taps around B toward face m (read at A) passes DBLI's point nearer
//    than the nearest surface point that a consistent tap sees through it (its distance from
//    the ray), and meets nothing (alpha < kCovered, captured), the ray meets nothing: past a
//    wall's edge near the box's face the taps see the wall within the tolerance of a ray
//    that passes it, and a short ray there runs almost along face n's view. Those views are
//    read only where they pass that near. Every tap of weight consistent: the
//    pixel is sum w_k c_k / C, with step 5; nothing else is read (on llvmpipe, which runs
//    every branch for every pixel, what follows still costs: the candidates are refined in
//    a loop over just the candidates, and every read is shared where it can be).
// 4. An edge. Candidates: DBLI's point and each tap's z_k refined from that tap itself, but
//    where DBLI's point holds (C > F) only the taps that something nearer hides it from
//    propose (only a nearer surface can come first). Nearest first, a candidate within tol
//    after one that failed skipped: the first with C > F is the ray's surface, blended from
//    its consistent taps (one surface's views, never a blend across depths; an object that
//    some taps see but the ray passes is seen past, and makes no phantom). None holds: one
//    more candidate, the surface that the heaviest tap seeing past DBLI's point sees there,
//    refined from that tap (at an outline against nothing the other candidates may all come
//    from paper rays that meet something else: tests/core/edge_aware_test.cpp measures the
//    holes it closes). Still none: where some tap saw nothing (step 1, or through a
//    candidate), nothing; where taps see a surface past DBLI's point, what they see through
//    it (their colours, read in step 2 at DBLI's point; a gap, such as a slit, that their
//    own candidates are not seen through). Else every tap sees a surface nearer than every
//    candidate: no sample point of face m sees into the ray. Then the views looking back
//    along it decide: the bilinear taps of face n around B toward face m, read at A (colour
//    alpha); where every one of them covers less than kCovered (and was captured), the ray
//    crosses a sliver that only face n's sample points see into, such as the outside of a
//    wall seen edge-on when the box's face is within a sample spacing of it, and meets
//    nothing; else a surface hidden from every tap is there, and the pixel is plain BLI at
//    (s, t) (step 1's colours).
// 5. View dependence, where every tap agrees: if the aligned colours spread (weighted
//    variance of rgb) more than kSpreadFloor and every paper ray sees a surface within the
//    free margin of X (not a grazing face, where they see its front and what is behind), the
//    unaligned colours at (s, t) (the paper's BLI, step 1) are compared: if their spread is
//    below kSpreadRatio times the aligned one, the pixel is plain BLI: on a mirror or through
//    glass what the views show does not sit at the surface's depth.
//
// The procedure and its constants are written once (shaders/shared/edge_aware.glsl) and
// compiled into this library and the shaders; tests/player/gpu_vs_cpu_test.cpp holds the two
// compilations together.
#pragma once

#include <glm/glm.hpp>

#include "cslf/ray_coords.h"

namespace cslf {

class LightField;

// The colour of the ray c under EBLI. Throws Error if the light field has no depth.
glm::vec4 sampleEdgeAware(const LightField& lf, const RayCoords& c);

}  // namespace cslf
