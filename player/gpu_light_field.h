// A light field on the GPU: every view in one GL_TEXTURE_2D_ARRAY in the atlas layout of
// docs/format.md (T x T views per layer, view g = (pair N + j) N + i).
#pragma once

#include <cstddef>

#include <epoxy/gl.h>

#include "cslf/atlas_layout.h"
#include "cslf/box.h"
#include "cslf/light_field.h"
#include "cslf/sample_grid.h"

namespace cslf {

class GpuLightField {
public:
    // Uploads an in-memory light field as 32-bit float RGBA (exact; for analytic scenes).
    explicit GpuLightField(const LightField& lf);
    ~GpuLightField();
    GpuLightField(const GpuLightField&) = delete;
    GpuLightField& operator=(const GpuLightField&) = delete;

    void bind(GLuint unit) const;
    const Box& box() const { return box_; }
    Resolution resolution() const { return res_; }
    const AtlasLayout& layout() const { return layout_; }
    std::size_t gpuBytes() const { return bytes_; }

private:
    void allocate(GLenum internalFormat);

    Box box_;
    Resolution res_;
    AtlasLayout layout_;
    std::size_t bytes_ = 0;
    GLuint texture_ = 0;
};

}  // namespace cslf
