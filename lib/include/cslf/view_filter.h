// The cross-view filter: capture noise (speckle) removed at pack time with the light field's
// own redundancy. Every surface point a view sees is seen again by the neighbouring sample
// points of its face; each opaque texel with a depth is averaged with what those neighbours
// see at the same point (its depth reprojected into their views), where they see the same
// surface there (their depth agrees) and about the same colour (so that view-dependent
// surfaces, mirrors and highlights, and the occluded keep their own). Outline texels
// (alpha < 1) and texels that see nothing are left as they are.
#pragma once

#include "cslf/light_field.h"

namespace cslf {

struct ViewFilterOptions {
    int radius = 1;  // neighbours within this many sample spacings along each axis
    // A neighbour's colour counts with weight 1 - (difference / allowed)^2, the difference
    // being its largest channel's from the texel's, allowed = absolute + relative * the
    // larger of the two's largest channel: above the capture noise, below what changes
    // with the view.
    double agreeAbsolute = 0.02;
    double agreeRelative = 0.1;
    int threads = 0;
};

struct ViewFilterStats {
    std::int64_t texels = 0;      // opaque texels with a depth: the ones filtered
    std::int64_t neighbours = 0;  // neighbour samples that counted (weight > 0)
};

// lf needs depth at W (the capture's own resolution); returns the filtered light field (its
// depth and view states unchanged).
LightField filterViews(const LightField& lf, const ViewFilterOptions& options = {},
                       ViewFilterStats* stats = nullptr);

}  // namespace cslf
