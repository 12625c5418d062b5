#include "display_pass.h"

#include <string>

#include "cslf/error.h"
#include "shader_sources.h"

namespace cslf {

namespace {

// One OpenColorIO table as a GL texture: 1D, a 1D table wrapped into 2D, or a 3D cube; float
// texels.
GLuint uploadLut(const OcioLut& lut) {
    const GLenum target = lut.dimensions == 3   ? GL_TEXTURE_3D
                          : lut.dimensions == 2 ? GL_TEXTURE_2D
                                                : GL_TEXTURE_1D;
    const GLenum internal = lut.channels == 1 ? GL_R32F : GL_RGB32F;
    const GLenum format = lut.channels == 1 ? GL_RED : GL_RGB;
    GLuint t = 0;
    glCreateTextures(target, 1, &t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    if (target == GL_TEXTURE_3D) {
        glTextureStorage3D(t, 1, internal, lut.width, lut.height, lut.depth);
        glTextureSubImage3D(t, 0, 0, 0, 0, lut.width, lut.height, lut.depth, format, GL_FLOAT,
                            lut.values.data());
    } else if (target == GL_TEXTURE_2D) {
        glTextureStorage2D(t, 1, internal, lut.width, lut.height);
        glTextureSubImage2D(t, 0, 0, 0, lut.width, lut.height, format, GL_FLOAT, lut.values.data());
    } else {
        glTextureStorage1D(t, 1, internal, lut.width);
        glTextureSubImage1D(t, 0, 0, lut.width, format, GL_FLOAT, lut.values.data());
    }
    const GLint filter = lut.linear ? GL_LINEAR : GL_NEAREST;
    glTextureParameteri(t, GL_TEXTURE_MIN_FILTER, filter);
    glTextureParameteri(t, GL_TEXTURE_MAG_FILTER, filter);
    glTextureParameteri(t, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(t, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTextureParameteri(t, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
    return t;
}

}  // namespace

DisplayPass::DisplayPass(const DisplayTransform& transform) : lut_(transform) {
    if (lut_.inShader()) {
        program_ = std::make_unique<GlProgram>(backgroundVertexSource(), displayFragmentSource());
        program_->use();
    } else {
        const OcioShader shader = transform.ocioShader("cslfOcio");
        program_ = std::make_unique<GlProgram>(backgroundVertexSource(),
                                               displayOcioFragmentSource(shader.glsl));
        program_->use();
        for (std::size_t k = 0; k < shader.luts.size(); ++k) {
            ocioLuts_.push_back(uploadLut(shader.luts[k]));
            // unit 0 is the scene
            glUniform1i(program_->uniform(shader.luts[k].sampler.c_str()), GLint(k + 1));
        }
    }
    glUniform1i(program_->uniform("uScene"), 0);
    glCreateVertexArrays(1, &vertexArray_);
}

DisplayPass::~DisplayPass() {
    glDeleteVertexArrays(1, &vertexArray_);
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteTextures(1, &scene_);
    glDeleteTextures(GLsizei(ocioLuts_.size()), ocioLuts_.data());
}

void DisplayPass::bindScene(int width, int height) {
    if (width != width_ || height != height_) {
        glDeleteFramebuffers(1, &framebuffer_);
        glDeleteTextures(1, &scene_);
        glCreateTextures(GL_TEXTURE_2D, 1, &scene_);
        glTextureStorage2D(scene_, 1, GL_RGBA32F, width, height);
        glCreateFramebuffers(1, &framebuffer_);
        glNamedFramebufferTexture(framebuffer_, GL_COLOR_ATTACHMENT0, scene_, 0);
        if (glCheckNamedFramebufferStatus(framebuffer_, GL_FRAMEBUFFER) !=
            GL_FRAMEBUFFER_COMPLETE) {
            throw Error("cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                        " float frame for the view transform");
        }
        width_ = width;
        height_ = height;
    }
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glDisable(GL_FRAMEBUFFER_SRGB);
}

void DisplayPass::resolve(GLuint target) const {
    glBindFramebuffer(GL_FRAMEBUFFER, target);
    glDisable(GL_FRAMEBUFFER_SRGB);  // the transform's output is already display-encoded
    glViewport(0, 0, width_, height_);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    program_->use();
    if (lut_.inShader()) {
        lut_.bind(*program_);
    } else {
        glUniform1f(program_->uniform("uExposureScale"), lut_.exposureScale());
        for (std::size_t k = 0; k < ocioLuts_.size(); ++k) {
            glBindTextureUnit(GLuint(k + 1), ocioLuts_[k]);
        }
    }
    glBindTextureUnit(0, scene_);
    glBindVertexArray(vertexArray_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindTextureUnit(0, 0);  // the next frame renders into it: no texture bound and attached
}

}  // namespace cslf
