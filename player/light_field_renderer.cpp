#include "light_field_renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "cslf/depth_correction.h"
#include "cslf/error.h"
#include "cslf/ray_coords.h"
#include "shader_sources.h"

namespace cslf {

glm::mat4 boxLocalViewProjection(const Camera& camera, const Box& box) {
    const glm::dvec3 eye = camera.eye - box.center;
    const glm::dvec3 half = box.halfExtents;
    // Near plane halfway to the box's closest point, far plane past its farthest corner:
    // nothing of the box is clipped, however near or far the eye.
    const double closest = glm::length(glm::max(glm::abs(eye) - half, glm::dvec3(0.0)));
    const double farthest = glm::length(glm::abs(eye) + half);
    const double nearPlane = std::max(0.5 * closest, 1e-9 * glm::length(half));
    const glm::dmat4 view = glm::lookAt(eye, camera.target - box.center, camera.up);
    const glm::dmat4 projection =
        glm::perspective(glm::radians(camera.fovDeg), double(camera.width) / camera.height,
                         nearPlane, 2.0 * farthest);
    // The lens shift moves what the image shows by -shift in NDC: clip x' = x - shift.x w.
    glm::dmat4 shift(1.0);
    shift[3][0] = -camera.shift.x;  // column 3: the w coordinate's factor
    shift[3][1] = -camera.shift.y;
    return glm::mat4(shift * projection * view);
}

LightFieldRenderer::LightFieldRenderer() {
    // a shader that does not compile fails here
    program(Interp::BLI, GpuLayout::Atlas, true, false, false, false, false);
    glCreateVertexArrays(1, &vertexArray_);
    glCreateQueries(GL_TIME_ELAPSED, 1, &timerQuery_);
}

LightFieldRenderer::~LightFieldRenderer() {
    glDeleteQueries(1, &timerQuery_);
    glDeleteVertexArrays(1, &vertexArray_);
}

const GlProgram& LightFieldRenderer::program(Interp mode, GpuLayout layout, bool sparse,
                                            bool environment, bool uniformGrid, bool bc4Depth,
                                            bool log2Codes, bool display) {
    const int m = static_cast<int>(mode);
    const bool volume = layout == GpuLayout::Volume;
    bc4Depth = bc4Depth && needsDepth(mode);  // the other modes do not read depth: one program
    std::unique_ptr<GlProgram>& p =
        programs_[m][volume ? 1 : 0][sparse ? 1 : 0][environment ? 1 : 0][uniformGrid ? 1 : 0]
                 [bc4Depth ? 1 : 0][log2Codes ? 1 : 0][display ? 1 : 0];
    if (!p) {
        const std::string linear = lightFieldFragmentSource(m, volume, sparse, environment,
                                                            uniformGrid, bc4Depth, log2Codes);
        p = std::make_unique<GlProgram>(lightFieldVertexSource(),
                                        display ? GpuDisplayLut::wrap(linear) : linear);
    }
    return *p;
}

namespace {

// Sets the camera basis of a program's per-pixel rays (docs/conventions.md), for a viewport
// at `origin` (gl_FragCoord counts from the framebuffer's corner).
void setRayUniforms(const GlProgram& prog, const Camera& camera, glm::ivec2 origin) {
    const CameraBasis basis = cameraBasis(camera);
    const glm::vec3 forward(basis.forward), right(basis.right), up(basis.up);
    const glm::vec2 viewport(camera.width, camera.height);
    glUniform3fv(prog.uniform("uForward"), 1, &forward[0]);
    glUniform3fv(prog.uniform("uRight"), 1, &right[0]);
    glUniform3fv(prog.uniform("uUp"), 1, &up[0]);
    glUniform2fv(prog.uniform("uViewportSize"), 1, &viewport[0]);
    const glm::vec2 corner(origin);
    glUniform2fv(prog.uniform("uViewportOrigin"), 1, &corner[0]);
}

}  // namespace

const GlProgram& LightFieldRenderer::backgroundProgram(bool display) {
    std::unique_ptr<GlProgram>& p = backgroundPrograms_[display ? 1 : 0];
    if (!p) {
        const std::string linear = backgroundFragmentSource();
        p = std::make_unique<GlProgram>(backgroundVertexSource(),
                                        display ? GpuDisplayLut::wrap(linear) : linear);
    }
    return *p;
}

void LightFieldRenderer::drawEnvironment(const Camera& camera, const GpuEnvironment& environment,
                                         glm::ivec2 origin, const GpuDisplayLut* display) {
    const GlProgram& prog = backgroundProgram(display != nullptr);
    prog.use();
    if (display) display->bind(prog);
    setRayUniforms(prog, camera, origin);
    glUniform1i(prog.uniform("uEnvironment"), GpuEnvironment::kTextureUnit);
    environment.bind();
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glBindVertexArray(vertexArray_);
    glDrawArrays(GL_TRIANGLES, 0, 3);
}

bool LightFieldRenderer::draw(const GpuLightField& lf, const Camera& camera, Interp mode,
                              const GpuBackground& world, glm::ivec2 origin,
                              const GpuDisplayLut* display) {
    glViewport(origin.x, origin.y, camera.width, camera.height);
    if (world.environment) {
        drawEnvironment(camera, *world.environment, origin, display);
    } else {  // the clear kept to the viewport: the other eye may be beside it
        glScissor(origin.x, origin.y, camera.width, camera.height);
        glEnable(GL_SCISSOR_TEST);
        const glm::vec3 clear = display ? display->shown(world.colour) : world.colour;
        glClearColor(clear.r, clear.g, clear.b, 0.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glDisable(GL_SCISSOR_TEST);
    }
    const glm::dvec3 eye = camera.eye - lf.box().center;
    if (insideClosedBox(eye, lf.box().halfExtents)) return false;

    if (needsDepth(mode) && !lf.hasDepth()) {
        throw Error(std::string(interpName(mode)) + " needs the light field's depth, and it has none "
                    "(pack with --depth full, half or quarter)");
    }
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glEnable(GL_CULL_FACE);  // front faces only: one fragment per pixel, no seams
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    const GlProgram& prog = program(mode, lf.layout(), lf.sparse(), world.environment != nullptr,
                                    lf.resolution().uniform(), lf.bc4Depth(), lf.log2Codes(),
                                    display != nullptr);
    prog.use();
    if (display) display->bind(prog);
    const glm::mat4 viewProjection = boxLocalViewProjection(camera, lf.box());
    glUniformMatrix4fv(prog.uniform("uViewProjection"), 1, GL_FALSE, &viewProjection[0][0]);
    const glm::vec3 half(lf.box().halfExtents);
    glUniform3fv(prog.uniform("uHalfExtents"), 1, &half[0]);
    setRayUniforms(prog, camera, origin);
    const Resolution& res = lf.resolution();
    glUniform1i(prog.uniform("uAngular"), res.angular);
    std::array<glm::ivec2, kFaceCount> faceSamples{};
    for (int f = 0; f < kFaceCount; ++f) faceSamples[std::size_t(f)] = res.samples(f);
    std::array<GLint, kFacePairCount> samplesU{}, viewBase{}, rowBase{};
    for (int p = 0; p < kFacePairCount; ++p) {
        samplesU[std::size_t(p)] = res.samples(facePairOf(p).m).x;
        viewBase[std::size_t(p)] = pairViewBase(res, p);
        rowBase[std::size_t(p)] = volumeRowBase(res, p);
    }
    glUniform2iv(prog.uniform("uFaceSamples"), kFaceCount, &faceSamples[0][0]);
    glUniform1iv(prog.uniform("uPairSamplesU"), kFacePairCount, samplesU.data());
    glUniform1iv(prog.uniform("uPairViewBase"), kFacePairCount, viewBase.data());
    glUniform1iv(prog.uniform("uPairRowBase"), kFacePairCount, rowBase.data());
    glUniform1i(prog.uniform("uSpatial"), lf.resolution().spatial);
    glUniform2iv(prog.uniform("uTiles"), 1, &lf.tiles()[0]);
    if (world.environment) {
        glUniform1i(prog.uniform("uEnvironment"), GpuEnvironment::kTextureUnit);
        world.environment->bind();
    } else {
        glUniform3fv(prog.uniform("uBackground"), 1, &world.colour[0]);
    }
    glUniform1i(prog.uniform("uAtlas"), 0);
    if (lf.log2Codes()) glUniform2fv(prog.uniform("uLog2Range"), 1, &lf.log2Range()[0]);
    glUniform1i(prog.uniform("uVolume"), 1);
    glUniform1i(prog.uniform("uViewTable"), 2);
    if (needsDepth(mode)) {
        const glm::dvec3 h = lf.box().halfExtents;
        const double faceSize = 2.0 * std::max(h.x, std::max(h.y, h.z));
        glUniform1i(prog.uniform("uDepth"), 3);
        glUniform1i(prog.uniform("uDepthResolution"), lf.depthResolution());
        glUniform1i(prog.uniform("uDepthTiles"), lf.depthTiles());
        glUniform1f(prog.uniform("uDepthTolerance"),
                    float(kDepthTolerance * faceSize / lf.depthResolution()));
        if (lf.bc4Depth()) {
            const glm::vec2 range = lf.depthRange();  // q = low + (code - 1) step
            glUniform2f(prog.uniform("uDepthRange"), range.x, float((double(range.y) - range.x) / 254.0));
        }
    }
    lf.bind();
    glBindVertexArray(vertexArray_);
    glDrawArrays(GL_TRIANGLES, 0, 36);
    return true;
}

FrameTime LightFieldRenderer::drawTimed(const GpuLightField& lf, const Camera& camera,
                                        Interp mode, const GpuBackground& world, bool* eyeInside,
                                        DisplayPass* display) {
    GLint target = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
    const GpuDisplayLut* inShader = display && display->lut().inShader() ? &display->lut() : nullptr;
    DisplayPass* pass = display && !inShader ? display : nullptr;
    // Compiled on first use: not part of a frame.
    program(mode, lf.layout(), lf.sparse(), world.environment != nullptr, lf.resolution().uniform(),
            lf.bc4Depth(), lf.log2Codes(), inShader != nullptr);
    if (world.environment) backgroundProgram(inShader != nullptr);
    glFinish();
    const auto start = std::chrono::steady_clock::now();
    glBeginQuery(GL_TIME_ELAPSED, timerQuery_);
    if (pass) pass->bindScene(camera.width, camera.height);
    const bool drawn = draw(lf, camera, mode, world, glm::ivec2(0), inShader);
    if (pass) pass->resolve(GLuint(target));
    glEndQuery(GL_TIME_ELAPSED);
    glFinish();
    const auto end = std::chrono::steady_clock::now();
    GLuint64 ns = 0;
    glGetQueryObjectui64v(timerQuery_, GL_QUERY_RESULT, &ns);
    if (eyeInside) *eyeInside = !drawn;
    return {std::chrono::duration<double, std::milli>(end - start).count(), double(ns) * 1e-6};
}

OffscreenTarget::OffscreenTarget(int width, int height, TargetFormat format)
    : width_(width), height_(height), format_(format) {
    glCreateRenderbuffers(1, &colour_);
    const GLenum internal = format == TargetFormat::Float     ? GL_RGBA32F
                            : format == TargetFormat::Display ? GL_SRGB8_ALPHA8
                                                              : GL_RGBA8;
    glNamedRenderbufferStorage(colour_, internal, width, height);
    glCreateFramebuffers(1, &framebuffer_);
    glNamedFramebufferRenderbuffer(framebuffer_, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
    if (glCheckNamedFramebufferStatus(framebuffer_, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
        throw Error("cannot create a " + std::to_string(width) + "x" + std::to_string(height) +
                    " off-screen framebuffer");
    }
}

OffscreenTarget::~OffscreenTarget() {
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteRenderbuffers(1, &colour_);
}

void OffscreenTarget::bind() const {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    // Linear shader output is encoded to sRGB on write, as on a window's sRGB framebuffer.
    if (format_ == TargetFormat::Display) {
        glEnable(GL_FRAMEBUFFER_SRGB);
    } else {
        glDisable(GL_FRAMEBUFFER_SRGB);
    }
}

Image readPixels(int width, int height) {
    Image image(width, height);
    std::vector<glm::vec4> rows(image.pixels.size());
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rows.data());
    for (int y = 0; y < height; ++y) {  // GL's row 0 is at the bottom
        std::copy_n(rows.begin() + std::ptrdiff_t(height - 1 - y) * width, width,
                    image.pixels.begin() + std::ptrdiff_t(y) * width);
    }
    return image;
}

Image OffscreenTarget::read() const {
    glNamedFramebufferReadBuffer(framebuffer_, GL_COLOR_ATTACHMENT0);
    glBindFramebuffer(GL_READ_FRAMEBUFFER, framebuffer_);
    return readPixels(width_, height_);
}

}  // namespace cslf
