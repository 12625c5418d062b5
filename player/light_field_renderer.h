// Draws a light field for a camera with the ray-casting shaders: the box's front faces are
// rasterised and every fragment looks its ray up (shaders/light_field.frag).
#pragma once

#include <map>
#include <memory>

#include <epoxy/gl.h>
#include <glm/glm.hpp>

#include "cslf/camera.h"
#include "cslf/image.h"
#include "cslf/interpolation.h"
#include "display_pass.h"
#include "gl_program.h"
#include "gpu_display_lut.h"
#include "gpu_environment.h"
#include "gpu_light_field.h"
#include "light_field_uniforms.h"
#include "shader_sources.h"

namespace cslf {

struct FrameTime {
    double wallMs = 0.0;  // CPU clock around the draw and glFinish: what llvmpipe's cost is
    double gpuMs = 0.0;   // GL_TIME_ELAPSED: meaningful on real GPUs only
};

class LightFieldRenderer {
public:
    LightFieldRenderer();
    ~LightFieldRenderer();
    LightFieldRenderer(const LightFieldRenderer&) = delete;
    LightFieldRenderer& operator=(const LightFieldRenderer&) = delete;

    // Draws into the bound framebuffer (viewport camera.width x camera.height at `origin`:
    // one eye of a stereo pair shares the window with the other): the world first (cleared
    // to its colour, or the environment map drawn), then the box. Returns false, drawing only
    // the world, if the eye is inside the box. Throws Error for a depth-corrected mode on a
    // light field without depth. With `display`, every pixel goes through that view transform
    // in the same shaders (display-referred out); without, scene-linear.
    bool draw(const GpuLightField& lf, const Camera& camera, Interp mode,
              const GpuBackground& world, glm::ivec2 origin = glm::ivec2(0),
              const GpuDisplayLut* display = nullptr);
    // draw() with glFinish and a timer query around it; with `display`, through its view
    // transform: inside the shaders where its table may be used, else through its pass.
    FrameTime drawTimed(const GpuLightField& lf, const Camera& camera, Interp mode,
                        const GpuBackground& world, bool* eyeInside = nullptr,
                        DisplayPass* display = nullptr);

private:
    // One program per variant, compiled on first use.
    const GlProgram& program(LightFieldVariant variant);
    // the environment pass (scene-linear or through the view transform), compiled on first use
    const GlProgram& backgroundProgram(bool display = false);
    void drawEnvironment(const GpuEnvironment& environment, const GpuDisplayLut* display);
    std::map<LightFieldVariant, std::unique_ptr<GlProgram>> programs_;
    std::unique_ptr<GlProgram> backgroundPrograms_[2];
    GLuint vertexArray_ = 0;
    GLuint timerQuery_ = 0;
    GLuint uniformBuffer_ = 0;  // LightFieldUniforms, for both passes
};

// An off-screen framebuffer to render into and read back: 32-bit float RGBA keeps the
// scene-linear values for EXR files and tests; Display is 8-bit sRGB, as a window shows it,
// and is what frame times are measured on; Encoded is 8-bit taking values as they come, the
// view transform's display-referred output (GpuDisplayLut, DisplayPass).
enum class TargetFormat { Float, Display, Encoded };

class OffscreenTarget {
public:
    OffscreenTarget(int width, int height, TargetFormat format = TargetFormat::Float);
    ~OffscreenTarget();
    OffscreenTarget(const OffscreenTarget&) = delete;
    OffscreenTarget& operator=(const OffscreenTarget&) = delete;

    void bind() const;
    GLuint framebuffer() const { return framebuffer_; }
    Image read() const;  // row 0 on top, as Image holds it

private:
    int width_, height_;
    TargetFormat format_;
    GLuint framebuffer_ = 0, colour_ = 0;
};

// Reads the bound read framebuffer's colour as float RGBA, row 0 on top as Image holds it.
Image readPixels(int width, int height);

// Box-local view-projection of a camera, computed in double precision.
glm::mat4 boxLocalViewProjection(const Camera& camera, const Box& box);

}  // namespace cslf
