#include "gpu_display_lut.h"

#include "cslf/baked_view.h"
#include "cslf/error.h"

namespace cslf {

GpuDisplayLut::GpuDisplayLut(const DisplayTransform& transform)
    : transform_(transform),
      table_(transform.baked() ? transform.baked()->table : bakeDisplayLut(transform)),
      exposureScale_(transform.exposureScale()) {
    const int e = table_.edge;
    glCreateTextures(GL_TEXTURE_3D, 1, &texture_);
    glTextureStorage3D(texture_, 1, GL_RGBA16F, e, e, e);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage3D(texture_, 0, 0, 0, 0, e, e, e, GL_RGB, GL_FLOAT, table_.values.data());
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum axis : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) {
        glTextureParameteri(texture_, axis, GL_CLAMP_TO_EDGE);
    }
}

GpuDisplayLut::~GpuDisplayLut() { glDeleteTextures(1, &texture_); }

void GpuDisplayLut::bind(const GlProgram& program) const {
    // log2(v + 2^low) to the lattice's texel centres: t (edge - 1) / edge + 0.5 / edge
    const float e = float(table_.edge);
    const float scale = (e - 1.0f) / (e * (table_.highStops - table_.lowStops));
    const float offset = 0.5f / e - table_.lowStops * scale;
    glUniform3f(program.uniform("uDisplayShaper"), std::exp2(table_.lowStops), scale, offset);
    glUniform1f(program.uniform("uExposureScale"), exposureScale_);
    glUniform1i(program.uniform("uDisplayLut"), kDisplayLutUnit);
    glBindTextureUnit(kDisplayLutUnit, texture_);
}

}  // namespace cslf
