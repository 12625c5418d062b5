#include "cslf/metrics.h"

#include <algorithm>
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

// encode: sRGB-encode (clamped) first; else the values are display-referred already.
double meanSquaredError(const Image& a, const Image& b, const std::vector<bool>* include = nullptr,
                        bool encode = true) {
    requireSameSize(a, b);
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t k = 0; k < a.pixels.size(); ++k) {
        if (include && !(*include)[k]) continue;
        ++count;
        for (int c = 0; c < 3; ++c) {
            const float x = a.pixels[k][c], y = b.pixels[k][c];
            const double d = encode ? double(srgbEncode(x)) - srgbEncode(y)
                                    : double(std::clamp(x, 0.0f, 1.0f)) - std::clamp(y, 0.0f, 1.0f);
            sum += d * d;
        }
    }
    return count == 0 ? 0.0 : sum / (3.0 * double(count));
}

double psnrOfMse(double mse) {
    return mse == 0.0 ? std::numeric_limits<double>::infinity() : -10.0 * std::log10(mse);
}

// encode: of the sRGB-encoded (clamped) values; else of the display-referred values, clamped.
std::vector<double> luma(const Image& im, bool encode) {
    std::vector<double> y(im.pixels.size());
    for (std::size_t k = 0; k < y.size(); ++k) {
        const glm::vec4& p = im.pixels[k];
        const auto v = [&](float x) {
            return encode ? double(srgbEncode(x)) : double(std::clamp(x, 0.0f, 1.0f));
        };
        y[k] = 0.2126 * v(p.r) + 0.7152 * v(p.g) + 0.0722 * v(p.b);
    }
    return y;
}

double ssimOfLuma(const Image& a, const Image& b, bool encode);
}  // namespace

double rmse(const Image& a, const Image& b) { return std::sqrt(meanSquaredError(a, b)); }

double psnr(const Image& a, const Image& b) { return psnrOfMse(meanSquaredError(a, b)); }

double displayPsnr(const Image& a, const Image& b) {
    return psnrOfMse(meanSquaredError(a, b, nullptr, false));
}

double psnr(const Image& a, const Image& b, const std::vector<bool>& include) {
    if (include.size() != a.pixels.size()) throw Error("PSNR mask size differs from the image's");
    return psnrOfMse(meanSquaredError(a, b, &include));
}

double ssim(const Image& a, const Image& b) { return ssimOfLuma(a, b, true); }

double displaySsim(const Image& a, const Image& b) { return ssimOfLuma(a, b, false); }

namespace {
double ssimOfLuma(const Image& a, const Image& b, bool encode) {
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
    const std::vector<double> x = luma(a, encode), y = luma(b, encode);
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
            total +=
                ((2 * mx * my + c1) * (2 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2));
            ++windows;
        }
    }
    return total / windows;
}
}  // namespace

std::vector<bool> objectMask(const Image& truth) {
    std::vector<bool> mask(truth.pixels.size());
    for (std::size_t k = 0; k < mask.size(); ++k) mask[k] = truth.pixels[k].a > 0.0f;
    return mask;
}

std::vector<bool> edgeBand(const std::vector<float>& depth, int width, int height,
                           double relativeStep, int radius) {
    if (width < 1 || height < 1 || depth.size() != std::size_t(width) * std::size_t(height)) {
        throw Error("edge band: the depth map is not width x height");
    }
    if (radius < 0 || !(relativeStep >= 0.0)) throw Error("edge band: negative radius or step");
    const auto hits = [&](std::size_t k) { return std::isfinite(depth[k]); };
    const auto discontinuous = [&](std::size_t p, std::size_t q) {
        if (hits(p) != hits(q)) return true;
        if (!hits(p)) return false;
        const double a = depth[p], b = depth[q];
        return std::abs(a - b) > relativeStep * std::min(a, b);
    };
    std::vector<bool> edge(depth.size(), false);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::size_t p = std::size_t(y) * width + x;
            if (x + 1 < width && discontinuous(p, p + 1)) edge[p] = edge[p + 1] = true;
            if (y + 1 < height && discontinuous(p, p + width)) edge[p] = edge[p + width] = true;
        }
    }
    // Dilate by the square of side 2 radius + 1: rows, then columns (separable).
    std::vector<bool> rows(depth.size(), false), band(depth.size(), false);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            if (!edge[std::size_t(y) * width + x]) continue;
            for (int dx = std::max(0, x - radius); dx <= std::min(width - 1, x + radius); ++dx) {
                rows[std::size_t(y) * width + dx] = true;
            }
        }
    }
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            if (!rows[std::size_t(y) * width + x]) continue;
            for (int dy = std::max(0, y - radius); dy <= std::min(height - 1, y + radius); ++dy) {
                band[std::size_t(dy) * width + x] = true;
            }
        }
    }
    return band;
}

double phantomShare(const Image& render, const Image& truth, double threshold) {
    requireSameSize(render, truth);
    std::size_t background = 0, phantoms = 0;
    for (std::size_t k = 0; k < truth.pixels.size(); ++k) {
        if (truth.pixels[k].a > 0.0f) continue;
        ++background;
        const glm::vec4& r = render.pixels[k];
        bool drawn =
            r.a > float(threshold);  // in the image's own precision: 0.05f is not over 0.05
        for (int c = 0; c < 3 && !drawn; ++c) {
            drawn = std::abs(double(srgbEncode(r[c])) - srgbEncode(truth.pixels[k][c])) > threshold;
        }
        phantoms += drawn;
    }
    return background == 0 ? std::numeric_limits<double>::quiet_NaN()
                           : double(phantoms) / double(background);
}

double holeShare(const Image& render, const Image& truth) {
    requireSameSize(render, truth);
    std::size_t covered = 0, holes = 0;
    for (std::size_t k = 0; k < truth.pixels.size(); ++k) {
        if (!(truth.pixels[k].a >= float(kFullCoverage))) continue;
        ++covered;
        holes += render.pixels[k].a < 0.5f;
    }
    return covered == 0 ? std::numeric_limits<double>::quiet_NaN()
                        : double(holes) / double(covered);
}

ImageErrors measureErrors(const Image& render, const Image& truth,
                          const std::vector<float>& truthDepth) {
    requireSameSize(render, truth);
    ImageErrors e;
    e.psnr = psnr(render, truth);
    e.ssim = ssim(render, truth);
    const std::vector<bool> objects = objectMask(truth);
    const std::vector<bool> band = edgeBand(truthDepth, truth.width, truth.height);
    e.objectPsnr = psnr(render, truth, objects);
    e.edgePsnr = psnr(render, truth, band);
    e.phantomShare = phantomShare(render, truth);
    e.holeShare = holeShare(render, truth);
    e.objectPixels = std::size_t(std::count(objects.begin(), objects.end(), true));
    e.edgePixels = std::size_t(std::count(band.begin(), band.end(), true));
    e.backgroundPixels = objects.size() - e.objectPixels;
    return e;
}

Image errorPicture(const Image& render, const Image& truth, float gain) {
    requireSameSize(render, truth);
    const int w = truth.width;
    Image out(3 * w, truth.height, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    for (int y = 0; y < truth.height; ++y) {
        for (int x = 0; x < w; ++x) {
            const glm::vec4 &t = truth.at(x, y), &r = render.at(x, y);
            glm::vec4 d(0.0f, 0.0f, 0.0f, 1.0f);
            for (int c = 0; c < 3; ++c) {
                d[c] = srgbDecode(
                    std::min(1.0f, gain * std::abs(srgbEncode(r[c]) - srgbEncode(t[c]))));
            }
            out.at(x, y) = glm::vec4(glm::vec3(t), 1.0f);
            out.at(w + x, y) = glm::vec4(glm::vec3(r), 1.0f);
            out.at(2 * w + x, y) = d;
        }
    }
    return out;
}

}  // namespace cslf
