#include "gpu_light_field.h"

#include <vector>

#include "cslf/error.h"

namespace cslf {

void GpuLightField::allocate(GLenum internalFormat) {
    GLint maxLayers = 0, maxSide = 0;
    glGetIntegerv(GL_MAX_ARRAY_TEXTURE_LAYERS, &maxLayers);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSide);
    if (layout_.layers > maxLayers || layout_.layerSide() > maxSide) {
        throw Error("light field needs " + std::to_string(layout_.layers) + " layers of " +
                    std::to_string(layout_.layerSide()) + "^2 texels; this GPU allows " +
                    std::to_string(maxLayers) + " layers of " + std::to_string(maxSide) + "^2");
    }
    glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, &texture_);
    glTextureStorage3D(texture_, 1, internalFormat, layout_.layerSide(), layout_.layerSide(),
                       layout_.layers);
    if (glGetError() == GL_OUT_OF_MEMORY) {
        throw Error("light field of " + std::to_string(bytes_ >> 20) +
                    " MiB does not fit in GPU memory");
    }
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(texture_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

GpuLightField::GpuLightField(const LightField& lf)
    : box_(lf.box()), res_(lf.resolution()), layout_(atlasLayoutFor(lf.resolution())) {
    const int w = res_.spatial, n = res_.angular;
    bytes_ = std::size_t(layout_.layerSide()) * layout_.layerSide() * layout_.layers * 16;
    allocate(GL_RGBA32F);
    for (int p = 0; p < kFacePairCount; ++p) {
        const FacePair fp = facePairOf(p);
        for (int j = 0; j < n; ++j) {
            for (int i = 0; i < n; ++i) {
                const ViewId v{fp.m, i, j, fp.n};
                const AtlasTile t = atlasTileOf(layout_, res_, v);
                glTextureSubImage3D(texture_, 0, t.column * w, t.row * w, t.layer, w, w, 1,
                                    GL_RGBA, GL_FLOAT, lf.view(v).data());
            }
        }
    }
}

GpuLightField::~GpuLightField() { glDeleteTextures(1, &texture_); }

void GpuLightField::bind(GLuint unit) const { glBindTextureUnit(unit, texture_); }

}  // namespace cslf
