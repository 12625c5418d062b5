#include "gpu_light_field.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "cslf/check.h"
#include "cslf/error.h"

namespace cslf {

namespace {

// Volume tiles: one W x W tile per v row of every pair (30 N on uniform grids) per slice, as
// square as the GPU's 3D size allows.
glm::ivec2 volumeTiles(Resolution res, int max3D) {
    const int count = volumeRowBase(res, kFacePairCount);
    const int across =
        std::max(1, std::min(int(std::ceil(std::sqrt(double(count)))), max3D / res.spatial));
    return {across, (count + across - 1) / across};
}

int max3DTextureSize() {
    GLint max3D = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3D);
    return max3D;
}

std::string mib(std::size_t bytes) { return std::to_string((bytes + (1 << 19)) >> 20) + " MiB"; }

}  // namespace

int volumeRowBase(const Resolution& res, int pair) {
    int rows = 0;
    for (int p = 0; p < pair; ++p) rows += res.samples(facePairOf(p).m).y;
    return rows;
}

bool volumeLayoutFits(Resolution res) {
    const int max3D = max3DTextureSize();
    const glm::ivec2 t = volumeTiles(res, max3D);
    return t.x * res.spatial <= max3D && t.y * res.spatial <= max3D && res.angular <= max3D;
}

void GpuLightField::allocate(GLenum internalFormat, glm::ivec3 size) {
    GLint maxLayers = 0, maxSide = 0, max3D = 0;
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSide);
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3D);
    const bool fits = target_ == GL_TEXTURE_3D
                          ? std::max({size.x, size.y, size.z}) <= max3D
                          : size.x <= maxSide && size.y <= maxSide && size.z <= maxLayers;
    if (!fits) {
        throw Error("light field needs a texture of " + std::to_string(size.x) + " x " +
                    std::to_string(size.y) + " x " + std::to_string(size.z) + "; this GPU allows " +
                    std::to_string(maxSide) + "^2 x " + std::to_string(maxLayers) +
                    " layers (2D arrays), " + std::to_string(max3D) + "^3 (3D)");
    }
    while (glGetError() != GL_NO_ERROR) {
    }
    glCreateTextures(target_, 1, &texture_);
    glTextureStorage3D(texture_, 1, internalFormat, size.x, size.y, size.z);
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
        throw Error("light field of " + mib(bytes_) + " (" + formatName_ +
                    ") does not fit in GPU memory (GL error " + std::to_string(e) + ")");
    }
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) {
        glTextureParameteri(texture_, wrap, GL_CLAMP_TO_EDGE);
    }
}

void GpuLightField::uploadVolume(GLenum internalFormat, GLenum type, std::size_t texelBytes,
                                 const std::function<const std::byte*(int g, int row)>& viewRow) {
    const int n = res_.angular, w = res_.spatial;
    tiles_ = volumeTiles(res_, max3DTextureSize());
    target_ = GL_TEXTURE_3D;
    const glm::ivec3 size(tiles_.x * w, tiles_.y * w, n);
    bytes_ = std::size_t(size.x) * size.y * size.z * texelBytes;
    allocate(internalFormat, size);
    // One slice at a time: slice i holds view (pair, i, j) in tile rowBase(pair) + j; slices
    // past a face's Nu are zeros.
    std::vector<std::byte> slice(std::size_t(size.x) * size.y * texelBytes);
    std::vector<glm::ivec2> rows;  // tile k holds row rows[k].y of pair rows[k].x
    for (int pair = 0; pair < kFacePairCount; ++pair) {
        for (int j = 0; j < res_.samples(facePairOf(pair).m).y; ++j) rows.push_back({pair, j});
    }
    for (int i = 0; i < n; ++i) {
        for (int k = 0; k < int(rows.size()); ++k) {
            const int pair = rows[std::size_t(k)].x, j = rows[std::size_t(k)].y;
            const bool exists = i < res_.samples(facePairOf(pair).m).x;
            const int g = exists ? globalViewIndex(res_, pair, i, j) : -1;
            const int x0 = (k % tiles_.x) * w, y0 = (k / tiles_.x) * w;
            for (int y = 0; y < w; ++y) {
                const auto to = slice.begin() +
                                std::ptrdiff_t(((std::size_t(y0) + y) * size.x + x0) * texelBytes);
                const std::byte* from = exists ? viewRow(g, y) : nullptr;
                if (from) {
                    std::copy_n(from, std::size_t(w) * texelBytes, to);
                } else {
                    std::fill_n(to, std::size_t(w) * texelBytes, std::byte{0});
                }
            }
        }
        glTextureSubImage3D(texture_, 0, 0, 0, i, size.x, size.y, 1, GL_RGBA, type, slice.data());
    }
}

void GpuLightField::uploadViewTable(const std::vector<std::uint32_t>& viewSlots) {
    for (std::size_t g = 0; g < viewSlots.size(); ++g) sparse_ |= viewSlots[g] != std::uint32_t(g);
    const int count = int(viewSlots.size());
    const int width = std::min(count, kViewTableWidth);
    const int height = (count + kViewTableWidth - 1) / kViewTableWidth;
    std::vector<std::uint32_t> texels(std::size_t(width) * std::size_t(height), kMissingView);
    std::copy(viewSlots.begin(), viewSlots.end(), texels.begin());
    glCreateTextures(GL_TEXTURE_2D, 1, &viewTable_);
    glTextureStorage2D(viewTable_, 1, GL_R32UI, width, height);
    glTextureParameteri(viewTable_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // integer texture
    glTextureParameteri(viewTable_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTextureSubImage2D(viewTable_, 0, 0, 0, width, height, GL_RED_INTEGER, GL_UNSIGNED_INT,
                        texels.data());
    bytes_ += texels.size() * sizeof(std::uint32_t);
}

void GpuLightField::uploadDepth(AtlasLayout atlas, int slots, int resolution, GLenum internalFormat,
                                GLenum type, std::size_t texelBytes,
                                const std::function<const void*(int slot)>& slotDepth,
                                GLenum format) {
    depthResolution_ = resolution;
    depthTiles_ = atlas.tilesPerSide;
    const int side = atlas.tilesPerSide * resolution;
    depthBytes_ = std::size_t(side) * side * atlas.layers * texelBytes;
    while (glGetError() != GL_NO_ERROR) {
    }
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &depthTexture_);
    glTextureStorage3D(depthTexture_, 1, internalFormat, side, side, atlas.layers);
    if (const GLenum e = glGetError(); e != GL_NO_ERROR) {
        throw Error("light field depth of " + mib(depthBytes_) +
                    " does not fit in GPU memory (GL error " + std::to_string(e) + ")");
    }
    const int perLayer = atlas.tilesPerSide * atlas.tilesPerSide;
    CSLF_CHECK_LE(slots, perLayer * atlas.layers);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    for (int s = 0; s < slots; ++s) {
        const int k = s % perLayer;
        glTextureSubImage3D(depthTexture_, 0, (k % atlas.tilesPerSide) * resolution,
                            (k / atlas.tilesPerSide) * resolution, s / perLayer, resolution,
                            resolution, 1, format, type, slotDepth(s));
    }
    if (format == GL_RG_INTEGER) {  // an integer texture is complete only with nearest filters
        glTextureParameteri(depthTexture_, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTextureParameteri(depthTexture_, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
}

GpuLightField::GpuLightField(const LightField& lf, GpuLayout layout)
    : box_(lf.box()), res_(lf.resolution()), layout_(layout), formatName_("rgba32f") {
    const int w = res_.spatial;
    const auto viewOf = [&](int g) { return lf.view(viewOfGlobalIndex(g, res_)); };
    // Every view has its own tile (slot g); the table still says which are empty or missing.
    std::vector<std::uint32_t> slots(std::size_t(viewCount(res_)));
    for (int g = 0; g < viewCount(res_); ++g) {
        const ViewState state = lf.viewState(viewOfGlobalIndex(g, res_));
        slots[std::size_t(g)] = state == ViewState::Stored  ? std::uint32_t(g)
                                : state == ViewState::Empty ? kEmptyView
                                                            : kMissingView;
    }
    const AtlasLayout atlas = chooseAtlasLayout(res_, viewCount(res_));  // slot g is view g
    if (lf.hasDepth()) {
        uploadDepth(atlas, viewCount(res_), lf.depthResolution(), GL_R32F, GL_FLOAT, sizeof(float),
                    [&](int g) { return lf.viewDepth(viewOfGlobalIndex(g, res_)).data(); });
    }
    if (layout == GpuLayout::Volume) {
        uploadVolume(GL_RGBA32F, GL_FLOAT, sizeof(glm::vec4), [&](int g, int row) {
            return reinterpret_cast<const std::byte*>(viewOf(g).data() + std::size_t(row) * w);
        });
        uploadViewTable(slots);
        return;
    }
    tiles_ = glm::ivec2(atlas.tilesPerSide);
    const int side = atlas.tilesPerSide * w;
    bytes_ = std::size_t(side) * side * atlas.layers * sizeof(glm::vec4);
    allocate(GL_RGBA32F, {side, side, atlas.layers});
    const int perLayer = atlas.tilesPerSide * atlas.tilesPerSide;
    for (int g = 0; g < viewCount(res_); ++g) {
        const int k = g % perLayer;
        CSLF_CHECK_EQ(viewOf(g).size(), std::size_t(w) * std::size_t(w));  // what GL reads
        glTextureSubImage3D(texture_, 0, (k % atlas.tilesPerSide) * w, (k / atlas.tilesPerSide) * w,
                            g / perLayer, w, w, 1, GL_RGBA, GL_FLOAT, viewOf(g).data());
    }
    uploadViewTable(slots);
}

GpuLightField::GpuLightField(const LightFieldFile& file, GpuLayout layout)
    : box_(file.box), res_(file.res), layout_(layout),
      formatName_(std::string(codecName(file.codec))) {
    GLenum internalFormat = GL_SRGB8_ALPHA8, type = GL_UNSIGNED_BYTE;
    std::size_t texelBytes = 4;
    log2Codes_ = file.colourEncoding == ColourEncoding::Log2;
    log2Range_ = {file.log2Range.low, file.log2Range.high};
    switch (file.codec) {  // log2 codes: the sampler returns the codes, the shader decodes them
        case Codec::Rgba8: internalFormat = log2Codes_ ? GL_RGBA8 : GL_SRGB8_ALPHA8; break;
        case Codec::Rgba16f:
            internalFormat = GL_RGBA16F;
            type = GL_HALF_FLOAT;
            texelBytes = 8;
            break;
        case Codec::Bc1:
            internalFormat = log2Codes_ ? GL_COMPRESSED_RGBA_S3TC_DXT1_EXT
                                        : GL_COMPRESSED_SRGB_ALPHA_S3TC_DXT1_EXT;
            break;
    }
    if (log2Codes_ && layout == GpuLayout::Volume) {
        throw Error(
            "the volume layout filters colour codes across views, which log2 codes "
            "(decoded before interpolation) cannot take; use the atlas layout");
    }
    if (file.depthResolution > 0 && file.depthCodec == DepthCodec::Bc4) {  // blocks, in slot order
        const int blocks = file.depthResolution / 4;
        const std::size_t bytes = std::size_t(blocks) * std::size_t(blocks) * 8;
        uploadDepth(
            {file.tilesPerSide, file.layers}, int(file.storedViews()), blocks, GL_RG32UI,
            GL_UNSIGNED_INT, 8,
            [&](int slot) { return file.depthBlocks.data() + std::size_t(slot) * bytes; },
            GL_RG_INTEGER);
        depthResolution_ = file.depthResolution;
        bc4Depth_ = true;
        depthRange_ = file.depthRange;
    } else if (file.depthResolution > 0) {  // the file's depth is already in slot order
        const std::size_t d2 =
            std::size_t(file.depthResolution) * std::size_t(file.depthResolution);
        uploadDepth({file.tilesPerSide, file.layers}, int(file.storedViews()), file.depthResolution,
                    GL_R16F, GL_HALF_FLOAT, sizeof(std::uint16_t),
                    [&](int slot) { return file.depth.data() + std::size_t(slot) * d2; });
    }
    if (layout == GpuLayout::Volume) {
        if (isBlockCodec(file.codec)) {
            throw Error(
                "the volume layout needs an uncompressed light field (rgba8 or rgba16f), "
                "this one is " +
                formatName_ + "; use the atlas layout");
        }
        const std::size_t rowBytes = std::size_t(file.layerSize()) * texelBytes;
        uploadVolume(internalFormat, type, texelBytes, [&](int g, int row) -> const std::byte* {
            if (file.viewState(g) != ViewState::Stored) return nullptr;
            const TileLocation t = file.tile(g);
            return file.layer(t.layer).data() + (std::size_t(t.y0) + row) * rowBytes +
                   std::size_t(t.x0) * texelBytes;
        });
        uploadViewTable(file.viewSlots);
        return;
    }
    tiles_ = glm::ivec2(file.tilesPerSide);
    const int side = file.layerSize();
    bytes_ = file.payload.size();
    allocate(internalFormat, {side, side, file.layers});
    for (int l = 0; l < file.layers; ++l) {
        const auto bytes = file.layer(l);
        // GL reads a whole layer of the codec's bytes.
        CSLF_CHECK_EQ(bytes.size(), layerByteSize(file.codec, std::uint64_t(side)));
        if (isBlockCodec(file.codec)) {
            glCompressedTextureSubImage3D(texture_, 0, 0, 0, l, side, side, 1, internalFormat,
                                          GLsizei(bytes.size()), bytes.data());
        } else {
            glTextureSubImage3D(texture_, 0, 0, 0, l, side, side, 1, GL_RGBA, type, bytes.data());
        }
    }
    uploadViewTable(file.viewSlots);
}

GpuLightField::~GpuLightField() {
    glDeleteTextures(1, &depthTexture_);
    glDeleteTextures(1, &viewTable_);
    glDeleteTextures(1, &texture_);
}

void GpuLightField::bind() const {
    glBindTextureUnit(layout_ == GpuLayout::Volume ? kVolumeUnit : kAtlasUnit, texture_);
    glBindTextureUnit(kViewTableUnit, viewTable_);
    if (depthTexture_ != 0) glBindTextureUnit(kDepthUnit, depthTexture_);
}

}  // namespace cslf
