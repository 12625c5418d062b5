#include "gpu_environment.h"

#include "cslf/error.h"

namespace cslf {

void GpuEnvironment::allocate(int width, int height) {
    glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
    glTextureStorage2D(texture_, 1, GL_RGB16F, width, height);
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTextureParameteri(texture_, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);  // rows of W RGB halfs, W even: 4-byte multiples
    bytes_ = std::size_t(width) * std::size_t(height) * 6;
}

GpuEnvironment::GpuEnvironment(const LightFieldFile& file) {
    if (file.environmentWidth == 0) throw Error("the light field file has no environment map");
    allocate(file.environmentWidth, file.environmentHeight());
    glTextureSubImage2D(texture_, 0, 0, 0, file.environmentWidth, file.environmentHeight(), GL_RGB,
                        GL_HALF_FLOAT, file.environment.data());
}

GpuEnvironment::~GpuEnvironment() { glDeleteTextures(1, &texture_); }

}  // namespace cslf
