#include "stereo_draw.h"

#include <epoxy/gl.h>

namespace cslf {

bool drawStereo(LightFieldRenderer& renderer, const GpuLightField& lf, const Camera& frame,
                Interp mode, const GpuBackground& world, const StereoSettings& settings,
                const std::function<Camera(const Camera&)>& pass) {
    Camera centre = frame;
    glm::ivec2 leftOrigin(0), rightOrigin(0);
    switch (settings.layout) {
        case StereoLayout::SideBySide:
            centre.width = frame.width / 2;
            rightOrigin.x = centre.width;
            break;
        case StereoLayout::OverUnder:  // GL's rows count from the bottom: the left eye above
            centre.height = frame.height / 2;
            leftOrigin.y = centre.height;
            break;
        case StereoLayout::Anaglyph: break;
    }
    centre.width = std::max(centre.width, 1);
    centre.height = std::max(centre.height, 1);
    auto [left, right] = stereoEyes(centre, settings);
    if (pass) {
        left = pass(left);
        right = pass(right);
    }
    const bool anaglyph = settings.layout == StereoLayout::Anaglyph;
    if (anaglyph) glColorMask(GL_TRUE, GL_FALSE, GL_FALSE, GL_TRUE);
    const bool leftDrawn = renderer.draw(lf, left, mode, world, leftOrigin);
    if (anaglyph) glColorMask(GL_FALSE, GL_TRUE, GL_TRUE, GL_TRUE);
    const bool rightDrawn = renderer.draw(lf, right, mode, world, rightOrigin);
    if (anaglyph) glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glViewport(0, 0, frame.width, frame.height);
    return leftDrawn && rightDrawn;
}

}  // namespace cslf
