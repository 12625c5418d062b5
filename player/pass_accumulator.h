// Depth of field in the player, progressively: while the camera, lens and mode stand still,
// each frame renders the next lens point (thin_lens.h) and adds it to a running mean in a
// float texture, so the image converges to the headless K-sample image after K frames; any
// change starts again from the pinhole (lens point 0), one pass per frame while moving.
#pragma once

#include <memory>

#include <epoxy/gl.h>

#include "cslf/thin_lens.h"
#include "gl_program.h"
#include "light_field_renderer.h"

namespace cslf {

class LensAccumulator {
public:
    static constexpr int kMaxPasses = 256;  // then the image stands

    LensAccumulator();
    ~LensAccumulator();
    LensAccumulator(const LensAccumulator&) = delete;
    LensAccumulator& operator=(const LensAccumulator&) = delete;

    // Renders the next lens point of `camera` into the mean (or starts again when anything
    // differs from the last call), then draws the mean into framebuffer `target`. Returns
    // false when the eye is inside the box.
    bool draw(LightFieldRenderer& renderer, const GpuLightField& lf, const Camera& camera,
              const ThinLens& lens, Interp mode, const GpuBackground& world, GLuint target);
    int passes() const { return passes_; }  // in the mean now

private:
    void resize(int width, int height);
    GLuint passTexture_ = 0, passFramebuffer_ = 0, meanTexture_ = 0, meanFramebuffer_ = 0;
    GLuint vertexArray_ = 0;
    int width_ = 0, height_ = 0, passes_ = 0;
    std::unique_ptr<GlProgram> copy_;
    // What the mean was made of: a change starts it again.
    Camera camera_;
    ThinLens lens_;
    Interp mode_ = Interp::BLI;
    const GpuLightField* lightField_ = nullptr;
};

}  // namespace cslf
