// Depth of field and antialiasing in the player, progressively: while the camera, lens, mode
// and filter stand still, each frame renders the next pass (pixel_filter.h: lens point k,
// pixel offset k) and adds it to a running mean in a float texture, so the image converges to
// the headless K-pass image after K frames; any change starts again from pass 0 (the pinhole
// through each pixel's centre), one pass per frame while moving.
#pragma once

#include <memory>
#include <optional>

#include <epoxy/gl.h>

#include "cslf/pixel_filter.h"
#include "cslf/stereo.h"
#include "gl_program.h"
#include "light_field_renderer.h"

namespace cslf {

class PassAccumulator {
public:
    static constexpr int kMaxPasses = 256;  // then the image stands

    PassAccumulator();
    ~PassAccumulator();
    PassAccumulator(const PassAccumulator&) = delete;
    PassAccumulator& operator=(const PassAccumulator&) = delete;

    // Renders the next pass of `camera` (both eyes of it with `stereo`, each eye's pass as
    // cslf-render makes it) into the mean, or starts again when anything differs from the
    // last call, then draws the mean into framebuffer `target`. Returns false when the eye is
    // inside the box.
    bool draw(LightFieldRenderer& renderer, const GpuLightField& lf, const Camera& camera,
              const ThinLens& lens, bool antialias, Interp mode, const GpuBackground& world,
              const std::optional<StereoSettings>& stereo, GLuint target);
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
    bool antialias_ = false;
    std::optional<StereoSettings> stereo_;
    Interp mode_ = Interp::BLI;
    const GpuLightField* lightField_ = nullptr;
};

}  // namespace cslf
