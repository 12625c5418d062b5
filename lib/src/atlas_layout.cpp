#include "atlas_layout.h"

#include <algorithm>
#include <cmath>

#include "cslf/check.h"
#include "cslf/error.h"
#include "file_validation.h"

namespace cslf {

AtlasLayout chooseAtlasLayout(Resolution res, long long tiles) {
    throwIfProblem(angularProblem(res.angular));
    throwIfProblem(spatialProblem(res.spatial));
    const long long views = std::max(1ll, tiles);
    long long side = static_cast<long long>(std::ceil(std::sqrt(double(views))));
    while (side * side < views) ++side;
    while (side > 1 && (side - 1) * (side - 1) >= views) --side;
    const long long across = std::min<long long>(side, kMaxLayerSize / res.spatial);
    const long long layers = (views + across * across - 1) / (across * across);
    if (layers > kMaxLayers) {
        throw Error("light field of " + std::to_string(views) + " stored views of " +
                    std::to_string(res.spatial) + "x" + std::to_string(res.spatial) + " needs " +
                    std::to_string(layers) + " texture layers, more than " +
                    std::to_string(kMaxLayers));
    }
    CSLF_CHECK_GE(across * across * layers, views);
    CSLF_CHECK_LE(across * res.spatial, kMaxLayerSize);
    return {static_cast<int>(across), static_cast<int>(layers)};
}

std::uint64_t layerByteSize(Codec codec, std::uint64_t size) {
    switch (codec) {
        case Codec::Rgba8: return size * size * 4;
        case Codec::Rgba16f: return size * size * 8;
        case Codec::Bc1: return ((size + 3) / 4) * ((size + 3) / 4) * 8;
    }
    return 0;
}

std::span<const std::byte> LightFieldFile::layer(int l) const {
    CSLF_DCHECK_LT(l, layers);
    return std::span<const std::byte>(payload).subspan(std::size_t(l) * layerBytes, layerBytes);
}
std::span<std::byte> LightFieldFile::layer(int l) {
    CSLF_DCHECK_LT(l, layers);
    return std::span<std::byte>(payload).subspan(std::size_t(l) * layerBytes, layerBytes);
}

int LightFieldFile::storedViews() const {
    return int(std::count_if(viewSlots.begin(), viewSlots.end(),
                             [](std::uint32_t s) { return s < kMissingView; }));
}

ViewState LightFieldFile::viewState(int g) const {
    CSLF_DCHECK_LT(std::size_t(g), viewSlots.size());
    const std::uint32_t s = viewSlots[std::size_t(g)];
    return s == kEmptyView     ? ViewState::Empty
           : s == kMissingView ? ViewState::Missing
                               : ViewState::Stored;
}

TileLocation LightFieldFile::tile(int g) const {
    const int perLayer = tilesPerSide * tilesPerSide;
    // Empty and missing views have no tile: their entries are above every slot.
    CSLF_DCHECK_LT(viewSlots[std::size_t(g)], std::uint32_t(perLayer * layers));
    const int slot = int(viewSlots[std::size_t(g)]);
    const int k = slot % perLayer;
    return {slot / perLayer, (k % tilesPerSide) * res.spatial, (k / tilesPerSide) * res.spatial};
}

std::span<const std::uint16_t> LightFieldFile::viewDepth(int g) const {
    if (depthResolution == 0 || depthCodec != DepthCodec::Half || viewState(g) != ViewState::Stored)
        return {};
    const std::size_t n = std::size_t(depthResolution) * std::size_t(depthResolution);
    return std::span<const std::uint16_t>(depth).subspan(std::size_t(viewSlots[std::size_t(g)]) * n,
                                                         n);
}

std::span<const std::uint8_t> LightFieldFile::viewDepthBlocks(int g) const {
    if (depthResolution == 0 || depthCodec != DepthCodec::Bc4 || viewState(g) != ViewState::Stored)
        return {};
    const std::size_t n = std::size_t(depthResolution / 4) * std::size_t(depthResolution / 4) * 8;
    return std::span<const std::uint8_t>(depthBlocks)
        .subspan(std::size_t(viewSlots[std::size_t(g)]) * n, n);
}

TileRows tileRows(const LightFieldFile& f, TileLocation t) {
    const std::size_t w = std::size_t(f.res.spatial), side = std::size_t(f.layerSize());
    if (isBlockCodec(f.codec)) {
        return {w / 4, w / 4 * 8, side / 4 * 8,
                (std::size_t(t.y0) / 4 * (side / 4) + std::size_t(t.x0) / 4) * 8};
    }
    const std::size_t texel = f.codec == Codec::Rgba8 ? 4 : 8;
    return {w, w * texel, side * texel, (std::size_t(t.y0) * side + std::size_t(t.x0)) * texel};
}

std::size_t tileBytes(Codec codec, int w) {
    return std::size_t(layerByteSize(codec, std::uint64_t(w)));
}

}  // namespace cslf
