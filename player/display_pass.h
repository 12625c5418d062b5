// The view transform on the GPU (player/gpu_display_lut.h: OpenColorIO's processor baked into
// one 3D table). A plain frame applies it inside its own shaders (lut(), passed to
// LightFieldRenderer::draw); a frame that is a mean or composite of scene-linear passes (depth
// of field, stereo) is drawn into this pass's float frame and resolved by one full-screen pass
// (shaders/display_transform.frag) into the display's framebuffer, so that the transform comes
// after the averaging. A transform the table cannot follow (lut().inShader() false: False
// Color) takes every frame through this pass, with OpenColorIO's own GLSL and LUTs. Exposure is
// a uniform: the slider needs no new table; another view, look or gamma does (a new
// DisplayPass).
#pragma once

#include <memory>
#include <vector>

#include <epoxy/gl.h>

#include "cslf/display_transform.h"
#include "gl_program.h"
#include "gpu_display_lut.h"

namespace cslf {

class DisplayPass {
public:
    explicit DisplayPass(const DisplayTransform& transform);  // bakes, compiles, uploads
    ~DisplayPass();
    DisplayPass(const DisplayPass&) = delete;
    DisplayPass& operator=(const DisplayPass&) = delete;

    const DisplayTransform& transform() const { return lut_.transform(); }
    const GpuDisplayLut& lut() const { return lut_; }
    void setExposure(float stops) { lut_.setExposure(stops); }

    // Binds the scene-linear frame, width x height (made or resized here), to draw into.
    void bindScene(int width, int height);
    // Draws the frame through the transform into framebuffer `target` (0: the window), whose
    // values are taken as they come: display-referred, no sRGB encoding on write.
    void resolve(GLuint target) const;

private:
    GpuDisplayLut lut_;
    std::unique_ptr<GlProgram> program_;
    std::vector<GLuint> ocioLuts_;  // OpenColorIO's tables, when not lut_.inShader()
    GLuint framebuffer_ = 0, scene_ = 0, vertexArray_ = 0;
    int width_ = 0, height_ = 0;
};

}  // namespace cslf
