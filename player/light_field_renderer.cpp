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
    program(LightFieldVariant{.mode = Interp::BLI, .sparse = true});
    glCreateVertexArrays(1, &vertexArray_);
    glCreateQueries(GL_TIME_ELAPSED, 1, &timerQuery_);
    glCreateBuffers(1, &uniformBuffer_);
    glNamedBufferStorage(uniformBuffer_, sizeof(LightFieldUniforms), nullptr,
                         GL_DYNAMIC_STORAGE_BIT);
}

LightFieldRenderer::~LightFieldRenderer() {
    glDeleteBuffers(1, &uniformBuffer_);
    glDeleteQueries(1, &timerQuery_);
    glDeleteVertexArrays(1, &vertexArray_);
}

namespace {

LightFieldVariant variantFor(const GpuLightField& lf, Interp mode, const GpuBackground& world,
                             bool display) {
    return {mode,
            lf.layout() == GpuLayout::Volume,
            lf.sparse(),
            world.environment != nullptr,
            lf.resolution().uniform(),
            lf.bc4Depth(),
            lf.log2Codes(),
            display};
}

}  // namespace

const GlProgram& LightFieldRenderer::program(LightFieldVariant variant) {
    variant.bc4Depth = variant.bc4Depth && needsDepth(variant.mode);  // others read no depth
    std::unique_ptr<GlProgram>& p = programs_[variant];
    if (!p)
        p = std::make_unique<GlProgram>(lightFieldVertexSource(),
                                        lightFieldFragmentSource(variant));
    return *p;
}

namespace {

// Everything both passes read (shaders/shared/light_field_uniforms.glsl): the camera basis of
// the per-pixel rays (docs/conventions.md), the box, the grids and the codecs' ranges.
LightFieldUniforms lightFieldUniforms(const GpuLightField& lf, const Camera& camera,
                                      const GpuBackground& world) {
    LightFieldUniforms u{};
    u.uViewProjection = boxLocalViewProjection(camera, lf.box());
    u.uHalfExtents = glm::vec3(lf.box().halfExtents);
    const CameraBasis basis = cameraBasis(camera);
    u.uForward = glm::vec3(basis.forward);
    u.uRight = glm::vec3(basis.right);
    u.uUp = glm::vec3(basis.up);
    u.uBackground = world.colour;
    const Resolution& res = lf.resolution();
    u.uAngular = res.angular;
    u.uSpatial = res.spatial;
    u.uTiles = lf.tiles();
    for (int f = 0; f < kFaceCount; ++f) u.uFaceSamples[f] = glm::ivec4(res.samples(f), 0, 0);
    for (int p = 0; p < kFacePairCount; ++p) {
        u.uPairs[p] = {res.samples(facePairOf(p).m).x, pairViewBase(res, p), volumeRowBase(res, p),
                       0};
    }
    if (lf.log2Codes()) u.uLog2Range = lf.log2Range();
    if (lf.hasDepth()) {
        u.uDepthResolution = lf.depthResolution();
        u.uDepthTiles = lf.depthTiles();
        u.uDepthTolerance =
            float(depthCorrectionTolerance(lf.box(), lf.depthResolution(), res.spatial));
        if (lf.bc4Depth()) {
            const glm::vec2 range = lf.depthRange();  // q = low + (code - 1) step
            u.uDepthRange = {range.x, float((double(range.y) - range.x) / 254.0)};
        }
    }
    return u;
}

}  // namespace

const GlProgram& LightFieldRenderer::backgroundProgram(bool display) {
    std::unique_ptr<GlProgram>& p = backgroundPrograms_[display ? 1 : 0];
    if (!p)
        p = std::make_unique<GlProgram>(backgroundVertexSource(),
                                        backgroundFragmentSource(display));
    return *p;
}

void LightFieldRenderer::drawEnvironment(const GpuEnvironment& environment,
                                         const GpuDisplayLut* display) {
    const GlProgram& prog = backgroundProgram(display != nullptr);
    prog.use();
    if (display) display->bind(prog);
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
    // the world pass reads the camera basis from them, the light field all of them
    const LightFieldUniforms uniforms = lightFieldUniforms(lf, camera, world);
    glNamedBufferSubData(uniformBuffer_, 0, sizeof(uniforms), &uniforms);
    glBindBufferBase(GL_UNIFORM_BUFFER, kLightFieldUniformsBinding, uniformBuffer_);
    if (world.environment) {
        drawEnvironment(*world.environment, display);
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
        throw Error(std::string(interpName(mode)) +
                    " needs the light field's depth, and it has none "
                    "(pack with --depth full, half or quarter)");
    }
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glEnable(GL_CULL_FACE);  // front faces only: one fragment per pixel, no seams
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    const GlProgram& prog = program(variantFor(lf, mode, world, display != nullptr));
    prog.use();
    if (display) display->bind(prog);
    if (world.environment) world.environment->bind();
    lf.bind();
    glBindVertexArray(vertexArray_);
    glDrawArrays(GL_TRIANGLES, 0, 36);
    return true;
}

FrameTime LightFieldRenderer::drawTimed(const GpuLightField& lf, const Camera& camera, Interp mode,
                                        const GpuBackground& world, bool* eyeInside,
                                        DisplayPass* display) {
    GLint target = 0;
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
    const GpuDisplayLut* inShader =
        display && display->lut().inShader() ? &display->lut() : nullptr;
    DisplayPass* pass = display && !inShader ? display : nullptr;
    // Compiled on first use: not part of a frame.
    program(variantFor(lf, mode, world, inShader != nullptr));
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
