// Where a stored view's texels lie in the atlas (light_field_file.h describes the layout).
#pragma once

#include <cstddef>

#include "cslf/light_field_file.h"

namespace cslf {

// A tile's bytes as rows of its codec's units (texels, or 4x4 blocks for BC1): `rows` rows of
// `rowBytes`, contiguous in a tile buffer, `layerRowBytes` apart in the layer from `first`.
struct TileRows {
    std::size_t rows = 0, rowBytes = 0, layerRowBytes = 0, first = 0;
};
TileRows tileRows(const LightFieldFile& f, TileLocation t);

// Bytes of one W x W tile, contiguous, in a codec.
std::size_t tileBytes(Codec codec, int w);

}  // namespace cslf
