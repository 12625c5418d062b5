// A light field on the GPU, in one of two layouts (shaders/light_field.frag explains the
// fetch counts of each):
// - Atlas: the file's own layout (docs/format.md), uploaded as it is, block-compressed
//   payloads included: all views in one GL_TEXTURE_2D_ARRAY of T x T tiles per layer.
// - Volume: one GL_TEXTURE_3D whose N slices are the u samples; tile (volumeRowBase(pair) + j)
//   of each slice holds view (pair, i = slice, j) (pair N + j on uniform grids). Uncompressed
//   payloads only (no GPU filters BC1 across slices of a 3D texture portably). Empty and missing
//   views are zero tiles.
// Both come with the view table (docs/format.md) as a GL_R32UI texture, view g at texel
// (g % 4096, g / 4096): the atlas maps views to slots through it, and both layouts find
// missing views (uncovered rays) in it.
// Depth, when the light field has it, is one more texture in either layout: a
// GL_TEXTURE_2D_ARRAY of D x D tiles in the atlas's slot order, read with texelFetch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

#include "cslf/box.h"
#include "cslf/light_field.h"
#include "cslf/light_field_file.h"
#include "cslf/sample_grid.h"

namespace cslf {

enum class GpuLayout { Atlas, Volume };

// Volume layout: the tile of row j = 0 of `pair` (the v rows of the pairs before it).
int volumeRowBase(const Resolution& res, int pair);
// Whether a light field of this resolution fits the current context's 3D texture limit.
bool volumeLayoutFits(Resolution res);

class GpuLightField {
public:
    // Uploads an in-memory light field as 32-bit float RGBA: exact, for tests and analytic
    // scenes.
    GpuLightField(const LightField& lf, GpuLayout layout);
    // Uploads a packed file's payload as stored (Atlas), or re-tiled without decoding
    // (Volume; rgba8 and rgba16f only). Throws Error naming sizes if the GPU cannot hold it.
    GpuLightField(const LightFieldFile& file, GpuLayout layout);
    ~GpuLightField();
    GpuLightField(const GpuLightField&) = delete;
    GpuLightField& operator=(const GpuLightField&) = delete;

    // Binds the texture to the unit the shader samples for this layout (atlas 0, volume 1),
    // the view table to unit 2 and depth to unit 3.
    void bind() const;
    const Box& box() const { return box_; }
    Resolution resolution() const { return res_; }
    GpuLayout layout() const { return layout_; }
    glm::ivec2 tiles() const { return tiles_; }  // tiles across and down one layer or slice
    std::size_t gpuBytes() const { return bytes_ + depthBytes_; }  // colour, view table, depth
    std::size_t depthBytes() const { return depthBytes_; }
    // Some view is empty or missing: the shader must read the view table.
    bool sparse() const { return sparse_; }
    bool hasDepth() const { return depthResolution_ > 0; }
    int depthResolution() const { return depthResolution_; }  // D
    int depthTiles() const { return depthTiles_; }            // T of the depth atlas
    // BC4 depth (docs/format.md): a GL_RG32UI texture, one texel per 4 x 4 block (its 8
    // bytes), decoded in the shader; depthRange() the fractions' range.
    bool bc4Depth() const { return bc4Depth_; }
    glm::vec2 depthRange() const { return depthRange_; }
    // rgba8 / bc1 log2 codes (docs/format.md): uploaded as unsigned normalised codes, decoded
    // in the shader before interpolation; log2Range() the curve's stops. Atlas layout only.
    bool log2Codes() const { return log2Codes_; }
    glm::vec2 log2Range() const { return log2Range_; }

private:
    void allocate(GLenum internalFormat, glm::ivec3 size);
    // viewRow gives nullptr for a view without pixels (a zero tile).
    void uploadVolume(GLenum internalFormat, GLenum type, std::size_t texelBytes,
                      const std::function<const std::byte*(int g, int row)>& viewRow);
    void uploadViewTable(const std::vector<std::uint32_t>& viewSlots);
    // Depth tiles of `slots` stored views, T per layer side; slotDepth(s) gives D x D values
    // of `type` in the view's row order.
    // `resolution` texels per tile side of `format` (GL_RED, or GL_RG_INTEGER for BC4 blocks).
    void uploadDepth(AtlasLayout atlas, int slots, int resolution, GLenum internalFormat,
                     GLenum type, std::size_t texelBytes,
                     const std::function<const void*(int slot)>& slotDepth, GLenum format = GL_RED);

    Box box_;
    Resolution res_;
    GpuLayout layout_;
    glm::ivec2 tiles_{1};
    std::size_t bytes_ = 0;
    std::string formatName_;
    GLenum target_ = GL_TEXTURE_2D_ARRAY;
    GLuint texture_ = 0;
    GLuint viewTable_ = 0;
    bool sparse_ = false;
    int depthResolution_ = 0;
    int depthTiles_ = 0;
    std::size_t depthBytes_ = 0;
    GLuint depthTexture_ = 0;
    bool bc4Depth_ = false;
    glm::vec2 depthRange_{0.0f, 1.0f};
    bool log2Codes_ = false;
    glm::vec2 log2Range_{0.0f};
};

}  // namespace cslf
