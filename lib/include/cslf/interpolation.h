// The paper's interpolation modes (equations 7-12) as tap lists over the sample grids.
// The kernels are written once, in shaders/shared/interpolation.glsl.
#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "cslf/glsl_subset.h"
#include "cslf/shader_interface.h"

namespace cslf {

// The paper's five modes, then each of them depth-corrected (lib/include/cslf/depth_correction.h):
// the same kernels over the same taps, but every angular tap reads its view where the ray
// from its sample point through the ray's surface point leaves the box; then EBLI, the
// edge-aware BLI (lib/include/cslf/edge_aware.h): one surface's views per pixel at occlusion
// edges, no alignment where the aligned views disagree.
enum class Interp {
    NNI = kNNI,
    LI = kLI,
    BLI = kBLI,
    BCI = kBCI,
    CBSI = kCBSI,
    DNNI = kDNNI,
    DLI = kDLI,
    DBLI = kDBLI,
    DBCI = kDBCI,
    DCBSI = kDCBSI,
    EBLI = kEBLI
};
inline constexpr std::array<Interp, 5> kAllInterps = {Interp::NNI, Interp::LI, Interp::BLI,
                                                      Interp::BCI, Interp::CBSI};
inline constexpr std::array<Interp, 5> kDepthCorrectedInterps = {
    Interp::DNNI, Interp::DLI, Interp::DBLI, Interp::DBCI, Interp::DCBSI};
inline constexpr std::array<Interp, kInterpCount> kEveryInterp = {
    Interp::NNI, Interp::LI,   Interp::BLI,  Interp::BCI,   Interp::CBSI, Interp::DNNI,
    Interp::DLI, Interp::DBLI, Interp::DBCI, Interp::DCBSI, Interp::EBLI};

// DNNI .. DCBSI (not EBLI).
constexpr bool isDepthCorrected(Interp mode) {
    return static_cast<int>(mode) >= 5 && static_cast<int>(mode) <= 9;
}
constexpr bool isEdgeAware(Interp mode) { return mode == Interp::EBLI; }
// Whether a mode reads the light field's depth.
constexpr bool needsDepth(Interp mode) { return isDepthCorrected(mode) || isEdgeAware(mode); }
// The paper's mode whose kernels a mode uses: itself, or the mode it depth-corrects (EBLI: BLI).
constexpr Interp paperMode(Interp mode) {
    return isEdgeAware(mode)        ? Interp::BLI
           : isDepthCorrected(mode) ? static_cast<Interp>(static_cast<int>(mode) - 5)
                                    : mode;
}
constexpr Interp depthCorrected(Interp mode) {
    return static_cast<Interp>(static_cast<int>(paperMode(mode)) + 5);
}

std::string_view interpName(Interp mode);
std::optional<Interp> parseInterp(std::string_view name);  // case-insensitive

// The kernels are shaders/shared/interpolation.glsl, compiled here in double precision.
namespace glsl {
struct Interpolation {
#include "shared/interpolation.glsl"
};
}  // namespace glsl

// Keys' cubic convolution kernel (paper eq. 9), Catmull-Rom (a = -0.5).
inline double keysWeight(double d) { return glsl::Interpolation().keysWeight(d); }
// Uniform cubic B-spline kernel (paper eq. 12).
inline double bsplineWeight(double d) { return glsl::Interpolation().bsplineWeight(d); }

enum class Kernel1D { Nearest = kNearest, Linear = kLinear, Keys = kKeys, BSpline = kBSpline };

// How each mode filters the angular (u, v) and the spatial (s, t) grids.
inline Kernel1D angularKernel(Interp mode) {
    return Kernel1D(glsl::Interpolation().angularKernel(int(paperMode(mode))));
}
inline Kernel1D spatialKernel(Interp mode) {
    return Kernel1D(glsl::Interpolation().spatialKernel(int(paperMode(mode))));
}

// Up to four taps along one grid axis: sample indices (clamped to [0, count - 1]) and weights.
using Taps1D = glsl::Interpolation::Taps1D;

// Taps of kernel k at continuous grid coordinate a (sample k sits at a = k), clamped to edge.
inline Taps1D taps1D(Kernel1D k, double a, int count) {
    return glsl::Interpolation().taps1D(int(k), a, count);
}

}  // namespace cslf
