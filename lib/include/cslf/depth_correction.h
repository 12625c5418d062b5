// Depth-corrected interpolation (the Lumigraph's depth correction, Gortler et al. 1996, with
// per-view depth maps in place of a proxy mesh).
//
// The paper's modes blend, for a ray (m, u, v, n, s, t), the neighbouring sample points' views
// all at the same (s, t): the rays they blend meet on face n, which is right only for a
// surface lying on face n and ghosts everything nearer. The depth-corrected modes find where
// the ray meets the scene, the point X, and read each neighbouring view k along the ray from
// its own sample point P_k through X, wherever that ray leaves the box:
//
// 1. Surface point, z along the ray from its entry point A towards its exit point B. First
//    the nearest surface that the four closest sample points see on their rays towards B
//    (the paper's rays), projected onto the ray: at an occlusion edge some of them see the
//    occluder, so it gets no holes. Then, kDepthIterations times, refined from the nearest
//    sample point P_0: reproject X from P_0, read P_0's depth d there, and move X to the
//    projection onto the ray of P_0 + d (X - P_0) / |X - P_0|, the surface P_0 sees in X's
//    direction. A ray whose four neighbours see nothing keeps X on face n: exactly the
//    paper's interpolation.
// 2. Taps. The paper's angular weights, unchanged. Tap k reads its view at the reprojection of
//    X from P_k, wherever that ray leaves the box (spatial kernel as in the paper's mode).
// 3. Occlusion. Tap k agrees when its own depth there is |X - P_k| within kDepthTolerance
//    depth texels (of the box's longest side), or, where X found no surface, when it also
//    sees nothing. A tap that disagrees sees another surface: X is hidden from P_k, or P_k
//    sees past an edge X is on. Where every tap agrees (almost everywhere) the result is the
//    mode's own blend. Where some disagree, the side with the larger share of the positive
//    parts of the weights wins, as a convex blend of its taps: an occlusion edge falls where
//    the weighted majority of the views puts it, so it is neither ghosted (the paper's blend
//    of both surfaces) nor torn (holes where the views disagree), and Keys' negative lobes
//    cannot amplify a colour there.
//
// The procedure is written once (shaders/shared/depth_correction.glsl) and compiled into this
// library and the shaders; tests/player/gpu_vs_cpu_test.cpp holds the two compilations together.
#pragma once

#include <glm/glm.hpp>

#include "cslf/interpolation.h"
#include "cslf/ray_coords.h"

namespace cslf {

class LightField;

// kDepthIterations and kDepthTolerance are shaders/shared/interface.glsl's; the procedure is
// shaders/shared/depth_correction.glsl, compiled here in double precision.

// kDepthTolerance in distance units: depth texels of a depth map of D x D over the box's
// longest side.
double depthTolerance(const Box& box, int depthResolution);
// The tolerance of the depth-corrected modes and EBLI, for depth at D and views at W:
// depthTolerance at the coarser of D and W / 2. A tap's point is placed to a colour texel
// whatever the depth's resolution, so depth finer than W / 2 (the packer's default) keeps
// the tolerance of W / 2 and places the surfaces better; measured on the open and glossy
// scenes with BC4 depth at W: half the tolerance instead tore holes into grazing surfaces
// and silhouettes (EBLI -1.0 dB on the open scene).
double depthCorrectionTolerance(const Box& box, int depthResolution, int spatial);

// The colour of the ray c under a depth-corrected mode (isDepthCorrected(mode)). Throws Error
// if the light field has no depth.
glm::vec4 sampleDepthCorrected(const LightField& lf, const RayCoords& c, Interp mode);

}  // namespace cslf
