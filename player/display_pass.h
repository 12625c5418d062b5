// The view transform on the GPU: the light field is drawn into a scene-linear float frame,
// which one full-screen pass takes through OpenColorIO's shader and LUTs (shaders/
// display_transform.frag) into the display's framebuffer. Exposure is a uniform: the slider
// needs no new shader; another view, look or gamma does (a new DisplayPass).
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include <epoxy/gl.h>

#include "cslf/display_transform.h"
#include "gl_program.h"

namespace cslf {

class DisplayPass {
public:
    explicit DisplayPass(const DisplayTransform& transform);  // compiles, uploads the LUTs
    ~DisplayPass();
    DisplayPass(const DisplayPass&) = delete;
    DisplayPass& operator=(const DisplayPass&) = delete;

    const DisplayTransform& transform() const { return transform_; }
    void setExposure(float stops) { exposureScale_ = std::exp2(stops); }

    // Binds the scene-linear frame, width x height (made or resized here), to draw into.
    void bindScene(int width, int height);
    // Draws the frame through the transform into framebuffer `target` (0: the window), whose
    // values are taken as they come: display-referred, no sRGB encoding on write.
    void resolve(GLuint target) const;

private:
    DisplayTransform transform_;
    std::unique_ptr<GlProgram> program_;
    std::vector<GLuint> luts_;
    std::vector<GLint> lutUnits_;
    float exposureScale_ = 1.0f;
    GLuint framebuffer_ = 0, scene_ = 0, vertexArray_ = 0;
    int width_ = 0, height_ = 0;
};

}  // namespace cslf
