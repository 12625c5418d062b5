// Where each view lives on the GPU: all 30 N^2 views of a light field in one 2D array texture,
// T x T views per layer (docs/format.md). The packer writes this layout; the player and the
// shader (shaders/light_field.frag, viewTile) read it.
#pragma once

#include <algorithm>
#include <cmath>

#include "cslf/box.h"
#include "cslf/sample_grid.h"

namespace cslf {

struct AtlasLayout {
    int tilesPerSide = 1;  // T
    int layers = 1;        // L
    int spatial = 1;       // W: a tile is W x W texels
    int layerSide() const { return tilesPerSide * spatial; }
};

inline constexpr int kMaxAtlasSide = 8192;  // texels; within every GL 4.5 GPU we target

// The squarest atlas within kMaxAtlasSide: T = min(ceil(sqrt(30 N^2)), floor(8192 / W)).
inline AtlasLayout atlasLayoutFor(Resolution res) {
    const long views = long(kFacePairCount) * res.angular * res.angular;
    const int squarest = static_cast<int>(std::ceil(std::sqrt(double(views))));
    const int t = std::max(1, std::min(squarest, kMaxAtlasSide / std::max(res.spatial, 1)));
    return {t, static_cast<int>((views + long(t) * t - 1) / (long(t) * t)), res.spatial};
}

struct AtlasTile {
    int column;
    int row;
    int layer;
};

inline AtlasTile atlasTileOf(const AtlasLayout& a, Resolution res, const ViewId& v) {
    const long g = (long(facePairIndex(v.m, v.n)) * res.angular + v.j) * res.angular + v.i;
    const long perLayer = long(a.tilesPerSide) * a.tilesPerSide;
    const long k = g % perLayer;
    return {static_cast<int>(k % a.tilesPerSide), static_cast<int>(k / a.tilesPerSide),
            static_cast<int>(g / perLayer)};
}

}  // namespace cslf
