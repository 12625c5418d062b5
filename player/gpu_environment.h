// A file's environment map on the GPU (lib/include/cslf/environment_map.h): a GL_RGB16F
// texture, bilinear, repeating in u and clamped in v, without mipmaps, as
// EnvironmentMap::radiance samples decodeEnvironment's floats. Bound to texture unit 4.
#pragma once

#include <cstddef>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

#include "cslf/light_field_file.h"
#include "cslf/shader_interface.h"

namespace cslf {

class GpuEnvironment {
public:
    // The file's map as stored (binary16), unconverted. Throws Error if it has none.
    explicit GpuEnvironment(const LightFieldFile& file);
    ~GpuEnvironment();
    GpuEnvironment(const GpuEnvironment&) = delete;
    GpuEnvironment& operator=(const GpuEnvironment&) = delete;

    void bind() const { glBindTextureUnit(kEnvironmentUnit, texture_); }
    std::size_t gpuBytes() const { return bytes_; }

private:
    void allocate(int width, int height);
    GLuint texture_ = 0;
    std::size_t bytes_ = 0;
};

// The world behind a light field on the GPU: an environment map, or one colour.
struct GpuBackground {
    glm::vec3 colour{0.0f};
    const GpuEnvironment* environment = nullptr;  // not owned; null: colour

    GpuBackground(glm::vec3 c) : colour(c) {}  // NOLINT: a uniform world converts implicitly
    explicit GpuBackground(const GpuEnvironment& map) : environment(&map) {}
};

}  // namespace cslf
