// Image error metrics on display-referred values: both images are sRGB-encoded (after
// clamping to [0, 1]) before they are compared, as docs/conventions.md states.
#pragma once

#include <vector>

#include "cslf/image.h"

namespace cslf {

// Peak signal-to-noise ratio over R, G, B in dB (peak 1); +inf for identical images.
double psnr(const Image& a, const Image& b);
// PSNR over the pixels where include[k] is true (same layout as Image::pixels); +inf when they
// agree exactly or none is included.
double psnr(const Image& a, const Image& b, const std::vector<bool>& include);
// PSNR over R, G, B of images already display-referred (a view transform's output,
// DisplayTransform::apply), clamped to [0, 1] and compared as they are.
double displayPsnr(const Image& a, const Image& b);
// Root mean square error over R, G, B of the encoded values.
double rmse(const Image& a, const Image& b);
// SSIM (Wang et al. 2004): 11x11 Gaussian window, sigma 1.5, K1 = 0.01, K2 = 0.03, L = 1, on
// the luma Y' = 0.2126 R' + 0.7152 G' + 0.0722 B' of the encoded values; windows that would
// leave the image are skipped (the "valid" region).
double ssim(const Image& a, const Image& b);
// SSIM as above on the luma of images already display-referred (as displayPsnr), clamped to
// [0, 1]: the structure the artist sees through the view transform.
double displaySsim(const Image& a, const Image& b);

// Where the error goes (issue 12). A truth is a Cycles render (`./cslf truth`): premultiplied
// RGBA, alpha the coverage (0 where the camera ray meets nothing), and its Z channel, the ray
// distance from the eye (+inf where nothing is hit).

// Object pixels: truth alpha > 0.
std::vector<bool> objectMask(const Image& truth);

// The edge band of a depth map (row-major, width x height, +inf for no hit). Two 4-neighbours
// are a depth discontinuity when exactly one of them hits something (an object against the
// background), or both do and |z_p - z_q| > relativeStep * min(z_p, z_q). Both pixels of every
// discontinuous pair are edge pixels; the band is every pixel within `radius` pixels of one
// (Chebyshev distance: a (2 radius + 1)^2 square around each), so a straight edge gives a band
// 2 (radius + 1) pixels wide. NaN depths count as no hit.
inline constexpr double kEdgeRelativeStep = 0.05;
inline constexpr int kEdgeRadius = 2;
std::vector<bool> edgeBand(const std::vector<float>& depth, int width, int height,
                           double relativeStep = kEdgeRelativeStep, int radius = kEdgeRadius);

// Phantoms: of the truth's background pixels (truth alpha <= 0), the share where the render
// draws something: its alpha (the light field's coverage) exceeds `threshold`, or any of its
// sRGB-encoded R, G, B differs from the truth's by more than `threshold` (both composited over
// the same background). An uncovered pixel (alpha -1, docs/conventions.md) shows the background
// and counts by its colour alone. NaN when the truth has no background pixel.
inline constexpr double kPhantomThreshold = 0.05;
double phantomShare(const Image& render, const Image& truth, double threshold = kPhantomThreshold);

// Holes, the phantoms' opposite: of the truth's pixels an object covers fully (alpha >= 0.99,
// past the antialiased rim), the share where the render's coverage is under 0.5 (the light
// field shows the background where an object stands; an uncovered pixel, alpha -1, counts).
// NaN when the truth has no such pixel.
inline constexpr double kFullCoverage = 0.99;
double holeShare(const Image& render, const Image& truth);

struct ImageErrors {
    double psnr = 0;          // whole frame, dB
    double ssim = 0;          // whole frame
    double objectPsnr = 0;    // over objectMask(truth); +inf if exact or none
    double edgePsnr = 0;      // over edgeBand(truth depth); +inf if exact or none
    double phantomShare = 0;  // phantomShare(render, truth); NaN without background pixels
    double holeShare = 0;     // holeShare(render, truth); NaN without fully covered pixels
    std::size_t objectPixels = 0, edgePixels = 0, backgroundPixels = 0;
};
// All of the above. `render` and `truth` are both composited over the same background (their
// alpha kept: the coverage); `truthDepth` is the truth's Z channel (width x height).
ImageErrors measureErrors(const Image& render, const Image& truth,
                          const std::vector<float>& truthDepth);

// The error picture: truth | render | gain * |render - truth| side by side (3 width x height),
// all three on sRGB-encoded values (the difference per channel, clamped to 1), stored as the
// linear values whose encoding they are, so writePng shows exactly them.
inline constexpr float kErrorPictureGain = 4.0f;
Image errorPicture(const Image& render, const Image& truth, float gain = kErrorPictureGain);

}  // namespace cslf
