#include "pass_accumulator.h"

#include "shader_sources.h"
#include "stereo_draw.h"

namespace cslf {

namespace {

void makeTarget(int width, int height, GLuint& texture, GLuint& framebuffer) {
    glCreateTextures(GL_TEXTURE_2D, 1, &texture);
    glTextureStorage2D(texture, 1, GL_RGBA32F, width, height);
    glCreateFramebuffers(1, &framebuffer);
    glNamedFramebufferTexture(framebuffer, GL_COLOR_ATTACHMENT0, texture, 0);
}

}  // namespace

PassAccumulator::PassAccumulator()
    : copy_(std::make_unique<GlProgram>(backgroundVertexSource(), lensAverageFragmentSource())) {
    glCreateVertexArrays(1, &vertexArray_);
}

PassAccumulator::~PassAccumulator() {
    resize(0, 0);
    glDeleteVertexArrays(1, &vertexArray_);
}

void PassAccumulator::resize(int width, int height) {
    glDeleteFramebuffers(1, &passFramebuffer_);
    glDeleteFramebuffers(1, &meanFramebuffer_);
    glDeleteTextures(1, &passTexture_);
    glDeleteTextures(1, &meanTexture_);
    passFramebuffer_ = meanFramebuffer_ = passTexture_ = meanTexture_ = 0;
    width_ = width;
    height_ = height;
    if (width > 0 && height > 0) {
        makeTarget(width, height, passTexture_, passFramebuffer_);
        makeTarget(width, height, meanTexture_, meanFramebuffer_);
    }
}

bool PassAccumulator::draw(LightFieldRenderer& renderer, const GpuLightField& lf,
                           const Camera& camera, const ThinLens& lens, bool antialias, Interp mode,
                           const GpuBackground& world, const std::optional<StereoSettings>& stereo,
                           GLuint target) {
    if (camera.width != width_ || camera.height != height_) resize(camera.width, camera.height);
    if (camera != camera_ || lens.apertureRadius != lens_.apertureRadius ||
        lens.focusDistance != lens_.focusDistance || antialias != antialias_ || stereo != stereo_ ||
        mode != mode_ || &lf != lightField_) {
        passes_ = 0;
        camera_ = camera;
        lens_ = lens;
        antialias_ = antialias;
        stereo_ = stereo;
        mode_ = mode;
        lightField_ = &lf;
    }
    bool drawn = true;
    glDisable(GL_FRAMEBUFFER_SRGB);  // linear values into the float targets
    if (passes_ < kMaxPasses) {
        glBindFramebuffer(GL_FRAMEBUFFER, passFramebuffer_);
        const auto pass = [&](const Camera& c) { return passCamera(c, lens, antialias, passes_); };
        drawn = stereo ? drawStereo(renderer, lf, camera, mode, world, *stereo, pass)
                       : renderer.draw(lf, pass(camera), mode, world);
        // mean_n+1 = mean_n + (pass - mean_n) / (n + 1): blend the pass in with weight 1/(n+1)
        glBindFramebuffer(GL_FRAMEBUFFER, meanFramebuffer_);
        glViewport(0, 0, width_, height_);
        glDisable(GL_CULL_FACE);
        glEnable(GL_BLEND);
        glBlendColor(0.0f, 0.0f, 0.0f, 1.0f / float(passes_ + 1));
        glBlendFunc(GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA);
        copy_->use();
        glBindTextureUnit(0, passTexture_);
        glUniform1i(copy_->uniform("uImage"), 0);
        glBindVertexArray(vertexArray_);
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glDisable(GL_BLEND);
        ++passes_;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    glEnable(GL_FRAMEBUFFER_SRGB);
    glViewport(0, 0, width_, height_);
    glDisable(GL_CULL_FACE);
    copy_->use();
    glBindTextureUnit(0, meanTexture_);
    glUniform1i(copy_->uniform("uImage"), 0);
    glBindVertexArray(vertexArray_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    return drawn;
}

}  // namespace cslf
