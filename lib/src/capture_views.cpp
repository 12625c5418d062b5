// Reading a capture's views and environment map, pixel values checked (CaptureReadOptions).
#include "cslf/capture_reader.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "capture_exr.h"
#include "cslf/block_codec.h"
#include "cslf/error.h"
#include "cslf/parallel.h"

namespace cslf {

namespace fs = std::filesystem;

EnvironmentMap readCaptureEnvironment(const Capture& cap, const CaptureReadOptions& options,
                                      CaptureStats& stats) {
    EnvironmentMap map;
    if (cap.environmentFile.empty()) return map;
    const fs::path& file = cap.environmentFile;
    auto in = openImage(file, "environment map");
    const OIIO::ImageSpec& spec = in->spec();
    const int w = cap.environmentWidth, h = w / 2;
    if (spec.width != w || spec.height != h || spec.depth != 1) {
        fail(file, "environment map is " + std::to_string(spec.width) + "x" +
                       std::to_string(spec.height) + ", the manifest says " + std::to_string(w) +
                       "x" + std::to_string(h));
    }
    requireFullWindow(file, spec);
    const ExrChannels ch = channelsOf(spec);
    if (ch.r < 0 || ch.g < 0 || ch.b < 0) {
        fail(file,
             "wrong channel set (" + channelList(spec) + "): an environment map needs R, G and B");
    }
    std::vector<float> pixels(std::size_t(w) * std::size_t(h) * std::size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
        std::string e = in->geterror();
        std::replace(e.begin(), e.end(), '\n', ' ');
        fail(file, "cannot read the environment map's pixels: " + e);
    }
    map.width = w;
    map.height = h;
    map.texels.resize(std::size_t(w) * std::size_t(h));
    const int channel[3] = {ch.r, ch.g, ch.b};
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            // EXR rows run from the top; the map's row 0 is at v = 0, looking down.
            const float* p = &pixels[(std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)) *
                                     std::size_t(spec.nchannels)];
            glm::vec3& out = map.texels[std::size_t(y) * std::size_t(w) + std::size_t(x)];
            for (int c = 0; c < 3; ++c) {
                float v = p[channel[c]];
                if (!std::isfinite(v)) {
                    if (!options.sanitize) {
                        fail(file, "non-finite value at pixel (" + std::to_string(x) + ", " +
                                       std::to_string(h - 1 - y) +
                                       ") (use --sanitize to replace by 0)");
                    }
                    ++stats.nonFinite;
                    v = 0.0f;
                } else if (v < 0.0f) {
                    ++stats.negative;
                    v = 0.0f;
                }
                out[c] = v;
            }
        }
    }
    return map;
}

namespace {

void readCaptureViewUnchecked(const Capture& cap, int g, std::span<glm::vec4> rgba,
                              std::span<float> depth, const CaptureReadOptions& options,
                              CaptureStats& stats) {
    const CaptureView& view = cap.views[std::size_t(g)];
    const fs::path& file = view.file;
    if (view.bytes >= 0) {
        std::ifstream in(file, std::ios::binary);
        if (!in) fail(file, "cannot open the view image for reading");
        std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
        if (in.bad()) fail(file, "cannot read the view image");
        if (std::int64_t(bytes.size()) != view.bytes) {
            fail(file, "damaged view: the file is " + std::to_string(bytes.size()) +
                           " bytes, the manifest records " + std::to_string(view.bytes));
        }
        const std::uint32_t crc = crc32(std::span<const std::byte>(
            reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()));
        if (crc != view.crc32) {
            char buf[128];
            std::snprintf(buf, sizeof buf,
                          "damaged view: its CRC-32 is %08x, the manifest records %08x",
                          unsigned(crc), unsigned(view.crc32));
            fail(file, buf);
        }
    }
    const int w = cap.res.spatial;
    ExrChannels ch;
    auto in = openExr(file, w, ch);
    if (!depth.empty() && ch.z < 0) {
        fail(file, "wrong channel set (" + channelList(in->spec()) +
                       "): no Z (depth), but the other views have it");
    }
    const int nch = in->spec().nchannels;
    std::vector<float> data(std::size_t(w) * std::size_t(w) * std::size_t(nch));
    if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, data.data())) {
        std::string e = in->geterror();
        std::replace(e.begin(), e.end(), '\n', ' ');
        fail(file, "cannot read the pixels (truncated or corrupt EXR): " + e);
    }
    std::uint64_t negative = 0, above = 0, nonFinite = 0, badDepth = 0;
    std::size_t firstBad = std::size_t(-1);
    const int idx[4] = {ch.r, ch.g, ch.b, ch.a};
    for (std::size_t p = 0; p < std::size_t(w) * std::size_t(w); ++p) {
        const float* px = data.data() + p * std::size_t(nch);
        glm::vec4 v;
        for (int c = 0; c < 4; ++c) {
            float x = px[idx[c]];
            if (!std::isfinite(x)) {
                ++nonFinite;
                if (firstBad == std::size_t(-1)) firstBad = p;
                x = 0.0f;
            } else if (x < 0.0f) {
                ++negative;
                x = 0.0f;
            } else if (c == 3 && x > 1.0f) {
                ++above;
                x = 1.0f;
            }
            v[c] = x;
        }
        rgba[p] = v;
        if (!depth.empty()) {
            float z = px[ch.z];
            if (std::isnan(z) || z < 0.0f) {
                ++badDepth;
                if (firstBad == std::size_t(-1)) firstBad = p;
                z = std::numeric_limits<float>::infinity();
            }
            depth[p] = z;
        }
    }
    if ((nonFinite > 0 || badDepth > 0) && !options.sanitize) {
        const std::size_t x = firstBad % std::size_t(w), y = firstBad / std::size_t(w);
        std::string what;
        if (nonFinite > 0) what = std::to_string(nonFinite) + " NaN/Inf colour values";
        if (badDepth > 0) {
            what += (what.empty() ? "" : " and ") + std::to_string(badDepth) +
                    " NaN or negative depth values";
        }
        fail(file, what + " (first at pixel x=" + std::to_string(x) + " y=" + std::to_string(y) +
                       "); rerender the view, or pack with --sanitize to replace them");
    }
    stats.negative += negative;
    stats.alphaAbove1 += above;
    stats.nonFinite += nonFinite;
    stats.badDepth += badDepth;
}

}  // namespace

void readCaptureView(const Capture& cap, int g, std::span<glm::vec4> rgba, std::span<float> depth,
                     const CaptureReadOptions& options, CaptureStats& stats) {
    try {
        readCaptureViewUnchecked(cap, g, rgba, depth, options, stats);
    } catch (const Error& e) {
        if (cap.repair.empty()) throw;
        throw Error(std::string(e.what()) + "; " + cap.repair);
    }
}

LightField readCapture(const fs::path& dir, const CaptureReadOptions& options,
                       CaptureStats* statsOut) {
    const Capture cap = openCapture(dir);
    LightField lf(cap.box, cap.res);
    CaptureStats local;
    CaptureStats& stats = statsOut ? *statsOut : local;
    parallelFor(int(cap.views.size()), [&](int g) {
        const ViewId id = viewOfGlobalIndex(g, cap.res);
        if (!cap.captured(g)) {
            lf.setViewState(id, ViewState::Missing);
            return;
        }
        readCaptureView(cap, g, lf.view(id), {}, options, stats);
    });
    return lf;
}

}  // namespace cslf
