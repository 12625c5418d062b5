// The view transform's baked table (cslf/display_lut.h) as a GL 3D texture, and the programs
// that apply it: a scene-linear program's source wrapped so that its output goes through the
// table (shaders/display_lut.glsl, throughDisplayLut), one fetch per pixel in the same pass.
#pragma once

#include <cmath>
#include <string>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

#include "cslf/display_lut.h"
#include "cslf/display_transform.h"
#include "cslf/shader_interface.h"
#include "gl_program.h"

namespace cslf {

class GpuDisplayLut {
public:
    // Bakes (or takes the table of a view baked at capture) and uploads.
    explicit GpuDisplayLut(const DisplayTransform& transform);
    ~GpuDisplayLut();
    GpuDisplayLut(const GpuDisplayLut&) = delete;
    GpuDisplayLut& operator=(const GpuDisplayLut&) = delete;

    const DisplayTransform& transform() const { return transform_; }
    const DisplayLut& table() const { return table_; }
    // Whether shaders may take the transform through the table (DisplayLut::faithful, or a
    // view baked at capture: the table is the transform); else every frame goes through
    // OpenColorIO's own GLSL in DisplayPass.
    bool inShader() const { return table_.faithful() || transform_.baked(); }
    void setExposure(float stops) { exposureScale_ = std::exp2(stops); }
    float exposureScale() const { return exposureScale_; }

    // Sets a program's table uniforms (the program in use) and binds the table.
    void bind(const GlProgram& program) const;
    // The table's colour for one scene-linear colour, as the shader computes it: a world
    // colour cleared to instead of drawn.
    glm::vec3 shown(glm::vec3 linear) const { return table_.lookup(linear * exposureScale_); }

private:
    DisplayTransform transform_;
    DisplayLut table_;
    float exposureScale_ = 1.0f;
    GLuint texture_ = 0;
};

}  // namespace cslf
