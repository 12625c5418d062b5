#include "cslf/metrics.h"

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "cslf/error.h"

namespace cslf {

namespace {
void requireSameSize(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height || a.pixels.empty()) {
        throw Error("images to compare differ in size or are empty");
    }
}

double meanSquaredError(const Image& a, const Image& b, const std::vector<bool>* include = nullptr) {
    requireSameSize(a, b);
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < a.pixels.size(); ++k) {
        if (include && !(*include)[k]) continue;
        ++count;
        for (int c = 0; c < 3; ++c) {
            const double d = double(srgbEncode(a.pixels[k][c])) - srgbEncode(b.pixels[k][c]);
            sum += d * d;
        }
    }
    return count == 0 ? 0.0 : sum / (3.0 * double(count));
}

double psnrOfMse(double mse) {
    return mse == 0.0 ? std::numeric_limits<double>::infinity() : -10.0 * std::log10(mse);
}

std::vector<double> luma(const Image& im) {
    std::vector<double> y(im.pixels.size());
    for (std::size_t k = 0; k < y.size(); ++k) {
        const glm::vec4& p = im.pixels[k];
        y[k] = 0.2126 * srgbEncode(p.r) + 0.7152 * srgbEncode(p.g) + 0.0722 * srgbEncode(p.b);
    }
    return y;
}
}  // namespace

double rmse(const Image& a, const Image& b) { return std::sqrt(meanSquaredError(a, b)); }

double psnr(const Image& a, const Image& b) { return psnrOfMse(meanSquaredError(a, b)); }

double psnr(const Image& a, const Image& b, const std::vector<bool>& include) {
    if (include.size() != a.pixels.size()) throw Error("PSNR mask size differs from the image's");
    return psnrOfMse(meanSquaredError(a, b, &include));
}

double ssim(const Image& a, const Image& b) {
    requireSameSize(a, b);
    constexpr int kRadius = 5;
    if (a.width < 2 * kRadius + 1 || a.height < 2 * kRadius + 1) {
        throw Error("SSIM needs images of at least 11x11 pixels");
    }
    std::array<double, 2 * kRadius + 1> g{};
    double gsum = 0.0;
    for (int k = -kRadius; k <= kRadius; ++k) {
        g[k + kRadius] = std::exp(-(k * k) / (2.0 * 1.5 * 1.5));
        gsum += g[k + kRadius];
    }
    for (double& w : g) w /= gsum;
    const std::vector<double> x = luma(a), y = luma(b);
    const double c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    double total = 0.0;
    int windows = 0;
    for (int cy = kRadius; cy < a.height - kRadius; ++cy) {
        for (int cx = kRadius; cx < a.width - kRadius; ++cx) {
            double mx = 0, my = 0, sxx = 0, syy = 0, sxy = 0;
            for (int dy = -kRadius; dy <= kRadius; ++dy) {
                for (int dx = -kRadius; dx <= kRadius; ++dx) {
                    const double w = g[dx + kRadius] * g[dy + kRadius];
                    const std::size_t k = std::size_t(cy + dy) * a.width + std::size_t(cx + dx);
                    mx += w * x[k];
                    my += w * y[k];
                    sxx += w * x[k] * x[k];
                    syy += w * y[k] * y[k];
                    sxy += w * x[k] * y[k];
                }
            }
            const double vx = sxx - mx * mx, vy = syy - my * my, cxy = sxy - mx * my;
            total += ((2 * mx * my + c1) * (2 * cxy + c2)) /
                     ((mx * mx + my * my + c1) * (vx + vy + c2));
            ++windows;
        }
    }
    return total / windows;
}

}  // namespace cslf
