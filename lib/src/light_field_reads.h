// The CPU's host of the shared depth-corrected modes (shaders/shared/depth_correction.glsl,
// edge_aware.glsl): what the shader reads from its uniforms and textures, read from the
// light field, under the shader's names. A sampler derives from it and includes the shared
// files into its own body.
#pragma once

#include "cslf/box.h"
#include "cslf/depth_correction.h"
#include "cslf/interpolation.h"
#include "cslf/light_field.h"

namespace cslf::glsl {

class LightFieldReads : protected BoxMath, protected Interpolation {
protected:
    // mode: the depth-corrected mode or EBLI whose kernels the taps use
    LightFieldReads(const LightField& lf, Interp mode)
        : lf_(lf), spatial_(cslf::spatialKernel(mode)), kKernels(int(paperMode(mode))),
          uHalfExtents(lf.box().halfExtents),
          uDepthTolerance(depthCorrectionTolerance(lf.box(), lf.depthResolution(), lf.spatial())) {}

    ivec2 faceSamples(int m) const { return lf_.samples(m); }
    real depthAt(int pair, int i, int j, vec2 st) const { return lf_.depthAt(pair, i, j, st); }
    vec4 sampleView(int pair, int i, int j, vec2 st) const {
        return lf_.sampleView(pair, i, j, st, spatial_);
    }
    bool viewCaptured(int pair, int i, int j) const {
        const FacePair p = facePairOf(pair);
        return lf_.viewState({p.m, i, j, p.n}) != ViewState::Missing;
    }

    const LightField& lf_;
    const Kernel1D spatial_;
    const int kKernels;
    const vec3 uHalfExtents;
    const real uDepthTolerance;
};

}  // namespace cslf::glsl
