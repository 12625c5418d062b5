// An in-memory cube surface light field: for each ordered face pair (m, n), face m's
// Nu x Nv grid of views (N x N on uniform grids), each W x W premultiplied scene-linear RGBA pixels
// (docs/conventions.md), and optionally each view's depth map.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "cslf/box.h"
#include "cslf/interpolation.h"
#include "cslf/ray_coords.h"
#include "cslf/sample_grid.h"

namespace cslf {

// What a view holds. Empty: nothing is hit anywhere in it (transparent black, depth +inf).
// Missing: it was not captured, so rays that need it are uncovered (docs/conventions.md).
// Empty and Missing views read as zeros.
enum class ViewState : std::uint8_t { Stored, Empty, Missing };

class LightField {
public:
    LightField(const Box& box, Resolution res);

    const Box& box() const { return box_; }
    Resolution resolution() const { return res_; }
    int angular() const { return res_.angular; }  // N: the largest count per face side
    glm::ivec2 samples(int face) const { return res_.samples(face); }
    int spatial() const { return res_.spatial; }

    // Pixels of one view, row-major, row y = 0 at t = 0.5 / W.
    std::span<glm::vec4> view(const ViewId& v);
    std::span<const glm::vec4> view(const ViewId& v) const;

    const glm::vec4& texel(int pair, int i, int j, int x, int y) const {
        return texels_[texelIndex(pair, i, j, x, y)];
    }

    // Colour of the ray with coordinates c under an interpolation mode. Depth-corrected modes
    // need depth (throws Error without it).
    glm::vec4 sample(const RayCoords& c, Interp mode) const;
    // One view's colour at (s, t) under a spatial kernel (nearest or bilinear), clamped to
    // the view's edge.
    glm::dvec4 sampleView(int pair, int i, int j, const glm::dvec2& st, Kernel1D spatial) const;

    ViewState viewState(const ViewId& v) const { return states_[viewIndex(v)]; }
    // Marks a view; Empty and Missing also zero its pixels.
    void setViewState(const ViewId& v, ViewState s);
    // False when the view of the ray's nearest angular sample (nearest i, j of its pair) is
    // Missing: the light field cannot answer that ray.
    bool covers(const RayCoords& c) const;

    std::size_t texelCount() const { return texels_.size(); }

    // Depth: per view, D x D distances along the rays from the view's sample point to the
    // first surface (+inf: nothing hit), D = W, W/2 or W/4, row y = 0 at t smallest; a
    // coarser map holds the nearest distance of each block (docs/format.md).
    bool hasDepth() const { return depthResolution_ > 0; }
    int depthResolution() const { return depthResolution_; }
    void allocateDepth(int resolution);  // all +inf
    std::span<float> viewDepth(const ViewId& v);
    std::span<const float> viewDepth(const ViewId& v) const;
    // The depth texel that holds (s, t) (nearest, clamped to the view's edge).
    float depthAt(int pair, int i, int j, const glm::dvec2& st) const;

private:
    std::size_t texelIndex(int pair, int i, int j, int x, int y) const {
        const std::size_t w = static_cast<std::size_t>(res_.spatial);
        return (viewIndex(pair, i, j) * w + static_cast<std::size_t>(y)) * w +
               static_cast<std::size_t>(x);
    }

    std::size_t viewIndex(int pair, int i, int j) const {  // the global view index g
        return static_cast<std::size_t>(pairBase_[std::size_t(pair)] +
                                        j * res_.samples(facePairOf(pair).m).x + i);
    }
    std::size_t viewIndex(const ViewId& v) const {
        return viewIndex(facePairIndex(v.m, v.n), v.i, v.j);
    }

    Box box_;
    Resolution res_;
    std::array<int, kFacePairCount> pairBase_{};  // pairViewBase of each pair
    std::vector<glm::vec4> texels_;
    std::vector<ViewState> states_;
    int depthResolution_ = 0;
    std::vector<float> depth_;  // view after view in texel order, D x D each
};

}  // namespace cslf
