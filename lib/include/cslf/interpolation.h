// The paper's interpolation modes (equations 7-12) as tap lists over the sample grids.
// shaders/interpolation.glsl evaluates the same weights.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string_view>

namespace cslf {

// The paper's five modes, then each of them depth-corrected (lib/include/cslf/depth_correction.h):
// the same kernels over the same taps, but every angular tap reads its view where the ray
// from its sample point through the ray's surface point leaves the box; then EBLI, the
// edge-aware BLI (lib/include/cslf/edge_aware.h): one surface's views per pixel at occlusion
// edges, no alignment where the aligned views disagree.
enum class Interp { NNI, LI, BLI, BCI, CBSI, DNNI, DLI, DBLI, DBCI, DCBSI, EBLI };
inline constexpr std::array<Interp, 5> kAllInterps = {Interp::NNI, Interp::LI, Interp::BLI,
                                                      Interp::BCI, Interp::CBSI};
inline constexpr std::array<Interp, 5> kDepthCorrectedInterps = {
    Interp::DNNI, Interp::DLI, Interp::DBLI, Interp::DBCI, Interp::DCBSI};
inline constexpr int kInterpCount = 11;
inline constexpr std::array<Interp, kInterpCount> kEveryInterp = {
    Interp::NNI,  Interp::LI,  Interp::BLI,  Interp::BCI,  Interp::CBSI,
    Interp::DNNI, Interp::DLI, Interp::DBLI, Interp::DBCI, Interp::DCBSI, Interp::EBLI};

// DNNI .. DCBSI (not EBLI).
constexpr bool isDepthCorrected(Interp mode) {
    return static_cast<int>(mode) >= 5 && static_cast<int>(mode) <= 9;
}
constexpr bool isEdgeAware(Interp mode) { return mode == Interp::EBLI; }
// Whether a mode reads the light field's depth.
constexpr bool needsDepth(Interp mode) { return isDepthCorrected(mode) || isEdgeAware(mode); }
// The paper's mode whose kernels a mode uses: itself, or the mode it depth-corrects (EBLI: BLI).
constexpr Interp paperMode(Interp mode) {
    return isEdgeAware(mode)       ? Interp::BLI
           : isDepthCorrected(mode) ? static_cast<Interp>(static_cast<int>(mode) - 5)
                                    : mode;
}
constexpr Interp depthCorrected(Interp mode) {
    return static_cast<Interp>(static_cast<int>(paperMode(mode)) + 5);
}

std::string_view interpName(Interp mode);
std::optional<Interp> parseInterp(std::string_view name);  // case-insensitive

// Keys' cubic convolution kernel (paper eq. 9); a = -0.5 is Catmull-Rom.
template <typename T>
constexpr T keysWeight(T d, T a = T(-0.5)) {
    const T x = std::abs(d);
    if (x <= T(1)) return (a + T(2)) * x * x * x - (a + T(3)) * x * x + T(1);
    if (x <= T(2)) return a * x * x * x - T(5) * a * x * x + T(8) * a * x - T(4) * a;
    return T(0);
}

// Uniform cubic B-spline kernel (paper eq. 12).
template <typename T>
constexpr T bsplineWeight(T d) {
    const T x = std::abs(d);
    if (x <= T(1)) return T(2) / T(3) - (T(1) - x / T(2)) * x * x;
    if (x <= T(2)) return (T(2) - x) * (T(2) - x) * (T(2) - x) / T(6);
    return T(0);
}

// Up to four taps along one grid axis: sample indices (already clamped to [0, count-1]) and
// their weights.
template <typename T>
struct Taps1D {
    int count = 0;
    std::array<int, 4> index{};
    std::array<T, 4> weight{};
};

enum class Kernel1D { Nearest, Linear, Keys, BSpline };

// How each mode filters the angular (u, v) and the spatial (s, t) grids.
constexpr Kernel1D angularKernel(Interp mode) {
    switch (paperMode(mode)) {
        case Interp::NNI:
        case Interp::LI: return Kernel1D::Nearest;
        case Interp::BLI: return Kernel1D::Linear;
        case Interp::BCI: return Kernel1D::Keys;
        case Interp::CBSI: return Kernel1D::BSpline;
        default: break;
    }
    return Kernel1D::Nearest;
}
constexpr Kernel1D spatialKernel(Interp mode) {
    return paperMode(mode) == Interp::NNI ? Kernel1D::Nearest : Kernel1D::Linear;
}

// Taps of kernel k at continuous grid coordinate a (sample k sits at a = k), clamped to edge.
template <typename T>
Taps1D<T> taps1D(Kernel1D k, T a, int count) {
    const auto clampIndex = [count](int i) { return i < 0 ? 0 : (i >= count ? count - 1 : i); };
    Taps1D<T> t;
    if (k == Kernel1D::Nearest) {
        t.count = 1;
        t.index[0] = clampIndex(static_cast<int>(std::floor(a + T(0.5))));
        t.weight[0] = T(1);
        return t;
    }
    const T base = std::floor(a);
    const T f = a - base;
    const int i0 = static_cast<int>(base);
    if (k == Kernel1D::Linear) {
        t.count = 2;
        t.index = {clampIndex(i0), clampIndex(i0 + 1), 0, 0};
        t.weight = {T(1) - f, f, T(0), T(0)};
        return t;
    }
    t.count = 4;
    for (int q = 0; q < 4; ++q) {
        const T d = f - T(q - 1);  // distance from tap i0 - 1 + q
        t.index[q] = clampIndex(i0 - 1 + q);
        t.weight[q] = k == Kernel1D::Keys ? keysWeight(d) : bsplineWeight(d);
    }
    return t;
}

}  // namespace cslf
