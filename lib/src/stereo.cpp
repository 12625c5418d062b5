#include "cslf/stereo.h"

#include <cmath>

#include "cslf/error.h"

namespace cslf {

std::optional<StereoLayout> parseStereoLayout(std::string_view name) {
    if (name == "sbs") return StereoLayout::SideBySide;
    if (name == "ou") return StereoLayout::OverUnder;
    if (name == "anaglyph") return StereoLayout::Anaglyph;
    return std::nullopt;
}

std::optional<StereoConvergence> parseStereoConvergence(std::string_view name) {
    if (name == "offaxis") return StereoConvergence::OffAxis;
    if (name == "parallel") return StereoConvergence::Parallel;
    if (name == "toe-in") return StereoConvergence::ToeIn;
    return std::nullopt;
}

std::string_view stereoLayoutName(StereoLayout layout) {
    switch (layout) {
        case StereoLayout::SideBySide: return "sbs";
        case StereoLayout::OverUnder: return "ou";
        case StereoLayout::Anaglyph: return "anaglyph";
    }
    return "?";
}

std::pair<Camera, Camera> stereoEyes(const Camera& centre, const StereoSettings& s) {
    if (!(std::isfinite(s.interocularDistance) && s.interocularDistance >= 0.0)) {
        throw Error("stereo: the interocular distance must be finite and >= 0");
    }
    if (!(std::isfinite(s.convergenceDistance) && s.convergenceDistance > 0.0)) {
        throw Error("stereo: the convergence distance must be finite and > 0");
    }
    const CameraBasis basis = cameraBasis(centre);
    const glm::dvec3 forward = glm::normalize(centre.target - centre.eye);
    const glm::dvec3 right = glm::normalize(basis.right);
    const double half = 0.5 * s.interocularDistance;
    const glm::dvec3 convergencePoint = centre.eye + s.convergenceDistance * forward;
    Camera eyes[2] = {centre, centre};
    for (int k = 0; k < 2; ++k) {
        const double side = k == 0 ? -1.0 : 1.0;  // the left eye is on the camera's left
        Camera& e = eyes[k];
        e.eye = centre.eye + side * half * right;
        e.target = centre.target + side * half * right;
        if (s.convergence == StereoConvergence::ToeIn) e.target = convergencePoint;
        if (s.convergence == StereoConvergence::OffAxis) {
            // The image centre of each eye looks at the convergence point: it sees
            // convergencePoint - eye = D forward - side half right, a shift of
            // -side half / D in units of the basis' right (tan(fov / 2) aspect long).
            e.shift.x -= side * half / s.convergenceDistance / glm::length(basis.right);
        }
    }
    return {eyes[0], eyes[1]};
}

glm::ivec2 stereoFrameSize(StereoLayout layout, int width, int height) {
    switch (layout) {
        case StereoLayout::SideBySide: return {2 * width, height};
        case StereoLayout::OverUnder: return {width, 2 * height};
        case StereoLayout::Anaglyph: return {width, height};
    }
    return {width, height};
}

Image composeStereo(StereoLayout layout, const Image& left, const Image& right) {
    if (left.width != right.width || left.height != right.height) {
        throw Error("stereo: the two eyes' images differ in size");
    }
    const int w = left.width, h = left.height;
    const glm::ivec2 size = stereoFrameSize(layout, w, h);
    Image out(size.x, size.y);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const glm::vec4 l = left.at(x, y), r = right.at(x, y);
            switch (layout) {
                case StereoLayout::SideBySide:
                    out.at(x, y) = l;
                    out.at(w + x, y) = r;
                    break;
                case StereoLayout::OverUnder:  // row 0 is the top: the left eye's rows first
                    out.at(x, y) = l;
                    out.at(x, h + y) = r;
                    break;
                case StereoLayout::Anaglyph:
                    out.at(x, y) = glm::vec4(l.r, r.g, r.b, std::max(l.a, r.a));
                    break;
            }
        }
    }
    return out;
}

}  // namespace cslf
