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
// Root mean square error over R, G, B of the encoded values.
double rmse(const Image& a, const Image& b);
// SSIM (Wang et al. 2004): 11x11 Gaussian window, sigma 1.5, K1 = 0.01, K2 = 0.03, L = 1, on
// the luma Y' = 0.2126 R' + 0.7152 G' + 0.0722 B' of the encoded values; windows that would
// leave the image are skipped (the "valid" region).
double ssim(const Image& a, const Image& b);

}  // namespace cslf
