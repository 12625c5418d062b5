// A view transform the capture baked into a table because this program's OpenColorIO cannot
// build it (format version 8, docs/format.md "Baked view"): Blender 5.0's ACES 2.0 views need
// OpenColorIO 2.4's built-in transforms, Debian has 2.1. The capture bakes it with
// PyOpenColorIO on the lattice and shaper of bakeDisplayLut (cslf/display_lut.h), without the
// exposure, so that it is the same kind of table the GPU applies for every other view; for such
// a view DisplayLut::lookup of this table is the reference (DisplayTransform::fromBaked).
#pragma once

#include <string>

#include "cslf/colour_settings.h"
#include "cslf/display_lut.h"

namespace cslf {

struct BakedView {
    // The display, view, look and gamma it was baked for; exposure is 0 (the shader scales
    // by 2^exposure before the table).
    ColourSettings settings;
    std::string bakedWith;  // what baked it, e.g. "PyOpenColorIO 2.4.2"
    DisplayLut table;

    bool operator==(const BakedView&) const = default;
    // Whether it shows `s` (its exposure aside).
    bool shows(const ColourSettings& s) const;
};

// Edges of the lattice a baked view may have (bakeDisplayLut's is 65).
inline constexpr int kMinBakedEdge = 2, kMaxBakedEdge = 129;

// What is wrong with it, in words ("" when nothing): the edge, the shaper (finite, low < high),
// the gamma, the probe error, the names and that there are edge^3 finite values.
std::string bakedViewProblem(const BakedView& baked);

}  // namespace cslf
