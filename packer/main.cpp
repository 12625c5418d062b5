// cslf-pack: packs a capture directory (manifest.json + views/*.exr) into a .cslf file in the
// GPU layout (docs/format.md), prints a .cslf file's header (info) and unpacks one back into
// a capture directory of EXRs (unpack). Every Error is printed and exits 1.
#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cslf/capture_reader.h"
#include "cslf/display_transform.h"
#include "cslf/error.h"
#include "cslf/image.h"
#include "cslf/light_field_file.h"
#include "cslf/ocio_config.h"
#include "cslf/parallel.h"
#include "cslf/progress_line.h"
#include "cslf/view_filter.h"

namespace fs = std::filesystem;
using namespace cslf;

namespace {

using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

// "N x N on every face", or each face's Nu x Nv.
std::string sampleGridsText(const Resolution& res) {
    if (res.uniform())
        return std::to_string(res.angular) + "x" + std::to_string(res.angular) + " on every face";
    std::string s;
    for (int f = 0; f < kFaceCount; ++f) {
        s += (f ? ", " : "") + std::string(kFaceNames[std::size_t(f)]) + " " +
             std::to_string(res.samples(f).x) + "x" + std::to_string(res.samples(f).y);
    }
    return s;
}

std::string bytesText(std::uint64_t b) {
    char buf[64];
    if (b >= (1ull << 30))
        std::snprintf(buf, sizeof buf, "%.2f GiB", double(b) / double(1ull << 30));
    else if (b >= (1ull << 20))
        std::snprintf(buf, sizeof buf, "%.2f MiB", double(b) / double(1ull << 20));
    else if (b >= 1024) std::snprintf(buf, sizeof buf, "%.1f KiB", double(b) / 1024.0);
    else std::snprintf(buf, sizeof buf, "%" PRIu64 " B", b);
    return buf;
}

std::string_view glFormat(Codec c) {
    switch (c) {
        case Codec::Rgba8: return "GL_SRGB8_ALPHA8";
        case Codec::Bc1: return "GL_COMPRESSED_SRGB_ALPHA_S3TC_DXT1_EXT";
        case Codec::Rgba16f: return "GL_RGBA16F";
    }
    return "?";
}

struct ViewCounts {
    int stored = 0, empty = 0, missing = 0;
};
ViewCounts countViews(const LightFieldFile& f) {
    ViewCounts c;
    for (int g = 0; g < f.views(); ++g) {
        switch (f.viewState(g)) {
            case ViewState::Stored: ++c.stored; break;
            case ViewState::Empty: ++c.empty; break;
            case ViewState::Missing: ++c.missing; break;
        }
    }
    return c;
}

// The capture read whole into a light field with depth at W, through the cross-view filter.
template <class ReadView>
LightField filterCapture(const Capture& cap, const ReadView& readView, int threads) {
    if (!cap.hasDepth)
        throw Error(cap.dir.string() + ": --filter-views needs the views' Z channel");
    LightField lf(cap.box, cap.res);
    lf.allocateDepth(cap.res.spatial);
    parallelFor(
        viewCount(cap.res),
        [&](int g) {
            const ViewId v = viewOfGlobalIndex(g, cap.res);
            if (!cap.captured(g)) {
                lf.setViewState(v, ViewState::Missing);
                return;
            }
            readView(g, lf.view(v), lf.viewDepth(v));
        },
        threads);
    ViewFilterOptions options;
    options.threads = threads;
    ViewFilterStats stats;
    LightField filtered = filterViews(lf, options, &stats);
    std::printf("cross-view filter: %lld opaque texels, on average %.1f neighbours' samples each\n",
                static_cast<long long>(stats.texels),
                stats.texels ? double(stats.neighbours) / double(stats.texels) : 0.0);
    return filtered;
}

struct PackArgs {
    std::string dir, output, codec = "bc1", bc1Encoder = "squish", depth = "auto";
    int threads = 0;
    bool sanitize = false;
    bool filterViews = false;  // the cross-view filter (cslf/view_filter.h) before encoding
    bool verbose = false;      // a line per view instead of the terminal's progress line
    std::string colourEncoding = "auto";
    float log2White = 0.0f;  // 0: where the capture's view transform reaches white
};

// "scene camera: eye x y z, target x y z, up x y z, fov 40 deg, 320x240" or "... none".
std::string sceneCameraText(const LightFieldFile& f) {
    if (!f.sceneCamera) return "scene camera: none";
    const Camera& c = *f.sceneCamera;
    char text[400];
    std::snprintf(text, sizeof text,
                  "scene camera: eye %.9g %.9g %.9g, target %.9g %.9g %.9g, up %.9g %.9g %.9g, "
                  "fov %.9g deg, %dx%d",
                  c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y,
                  c.up.z, c.fovDeg, c.width, c.height);
    return text;
}

// "colour: log2 codes over [-8, 4.0001] stops (white 16), view transform AgX, look None,
// exposure +0 EV, gamma 1, display sRGB" (what is not recorded: "shown as Standard").
std::string colourText(const LightFieldFile& f) {
    std::string t = "colour: ";
    if (f.codec == Codec::Rgba16f) t += "linear half floats";
    else if (f.colourEncoding == ColourEncoding::Srgb) t += "sRGB codes of [0, 1]";
    else {
        char b[96];
        std::snprintf(b, sizeof b, "log2 codes over [%.9g, %.9g] stops (white %.6g)",
                      f.log2Range.low, f.log2Range.high,
                      std::exp2(f.log2Range.high) - std::exp2(f.log2Range.low));
        t += b;
    }
    if (!f.colour) return t + ", no view transform recorded (shown as Standard)";
    char b[256];
    std::snprintf(b, sizeof b,
                  ", view transform %s, look %s, exposure %+.3g EV, gamma %.3g, display %s",
                  f.colour->view.c_str(), f.colour->look.c_str(), f.colour->exposure,
                  f.colour->gamma, f.colour->display.c_str());
    t += b;
    if (!f.colourOrigin) return t + "; its OpenColorIO config not recorded";
    const ColourOrigin& o = *f.colourOrigin;
    const std::string name = !o.configName.empty() ? o.configName : o.configDescription;
    return t + "; OpenColorIO config " + (name.empty() ? "" : "'" + name + "' ") + "sha256 " +
           o.configSha256 + (o.blenderBuild.empty() ? "" : " of Blender " + o.blenderBuild);
}

// "baked view: ACES 2.0 (display sRGB, look None, gamma 1), 65^3 table on log2 stops
// [-12.5, 16.1], baked by PyOpenColorIO 2.4.2, 0.81 codes from it (99.9th percentile), N bytes"
// (format version 8); "" without one
std::string bakedViewText(const LightFieldFile& f) {
    if (!f.bakedView) return "";
    const BakedView& b = *f.bakedView;
    char text[512];
    std::snprintf(text, sizeof text,
                  "baked view: %s (display %s, look %s, gamma %.3g), %d^3 table on log2 stops "
                  "[%.9g, %.9g], baked by %s, %.3g codes from it (99.9th percentile), %zu bytes",
                  b.settings.view.c_str(), b.settings.display.c_str(), b.settings.look.c_str(),
                  b.settings.gamma, b.table.edge, b.table.lowStops, b.table.highStops,
                  b.bakedWith.c_str(), b.table.probeErrorCodes, b.table.values.size() * 12);
    return text;
}

// rgba8 / bc1 colour codes: auto takes log2 when the capture shows the scene through a view
// transform other than Standard (its highlights above 1 stay visible), else sRGB; log2's white
// is where that transform reaches display white (docs/format.md, "Colour encodings").
void chooseColourEncoding(const PackArgs& a, const Capture& cap, EncodeOptions& opt) {
    const auto encoding = parseColourEncoding(a.colourEncoding);
    const bool shownThroughAView = cap.colour && cap.colour->view != "Standard";
    const bool log2 = a.colourEncoding == "auto" ? opt.codec != Codec::Rgba16f && shownThroughAView
                                                 : encoding == ColourEncoding::Log2;
    if (!log2) return;
    if (opt.codec == Codec::Rgba16f) {
        throw Error("--colour-encoding log2 is for rgba8 and bc1; rgba16f stays linear");
    }
    float white = a.log2White;
    std::string from = "--log2-white";
    if (white <= 0.0f && cap.colour) {
        const DisplayTransform t =
            DisplayTransform::load(*cap.colour, blenderConfigCandidates(cap.ocioConfig), false);
        if (t.settings().view == cap.colour->view) {
            white = t.sceneWhite();
            from = "where " + cap.colour->view + " of " + t.config().string() + " reaches white";
        } else if (cap.bakedView && cap.bakedView->shows(*cap.colour)) {
            white =
                DisplayTransform::fromBaked(*cap.bakedView, cap.colour->exposure, {}).sceneWhite();
            from = "where the table of " + cap.colour->view + " baked at capture reaches white";
        } else {
            for (const std::string& n : t.notes()) std::cerr << "cslf-pack: note: " << n << "\n";
        }
    }
    if (white <= 0.0f) {
        white = 16.0f;
        from = "Filmic's and AgX's white (the capture's view transform cannot be loaded here)";
    }
    opt.colourEncoding = ColourEncoding::Log2;
    opt.log2Range = log2RangeForWhite(white);
    std::printf("colour encoding: log2 up to %.6g scene-linear, %s\n", white, from.c_str());
}

int runPack(const PackArgs& a) {
    const auto start = Clock::now();
    const auto codec = parseCodec(a.codec);
    if (!codec) throw Error("unknown codec \"" + a.codec + "\" (bc1, rgba8 or rgba16f)");
    EncodeOptions opt;
    opt.codec = *codec;
    opt.threads = a.threads;
    if (a.bc1Encoder == "squish") opt.bc1 = Bc1Encoder::Squish;
    else if (a.bc1Encoder == "squish-iter") opt.bc1 = Bc1Encoder::SquishIter;
    else if (a.bc1Encoder == "stb") opt.bc1 = Bc1Encoder::Stb;
    else throw Error("unknown BC1 encoder \"" + a.bc1Encoder + "\"");

    const Capture cap = openCapture(a.dir);
    chooseColourEncoding(a, cap, opt);
    // auto: BC4 at half resolution (full where W is odd): at the bytes of binary16 at W/4 it
    // measured +0.45 dB (Cornell) and +0.74 dB (open scene) for DBLI over it, and above
    // binary16 at W/2, which takes four times the bytes (docs/format.md)
    if (a.depth == "auto") {
        opt.depthDivisor = !cap.hasDepth ? 0 : cap.res.spatial % 2 == 0 ? 2 : 1;
        opt.depthCodec = DepthCodec::Bc4;
    } else if (a.depth == "none") opt.depthDivisor = 0;
    else {
        // bc4: BC4 blocks of the distance as a fraction of each texel's ray (docs/format.md), at
        // W (bc4) or W/2 (bc4-half); the others binary16 metres.
        const DepthStorage storage = *parseDepthStorage(a.depth);  // CLI11 checked the name
        opt.depthDivisor = storage.divisor;
        opt.depthCodec = storage.codec;
        if (!cap.hasDepth) {
            const auto first = std::find_if(cap.views.begin(), cap.views.end(),
                                            [](const CaptureView& v) { return !v.file.empty(); });
            throw Error(first->file.string() + ": --depth " + a.depth +
                        " asked for, but the views have no Z channel");
        }
    }
    CaptureStats stats;
    CaptureReadOptions ropt;
    ropt.sanitize = a.sanitize;
    std::atomic<std::int64_t> readNs{0};
    const auto encodeStart = Clock::now();
    opt.captured = [&](int g) { return cap.captured(g); };
    // The environment map first: a bad one fails before the views are encoded.
    const EnvironmentMap environment = readCaptureEnvironment(cap, ropt, stats);
    int captured = 0;
    for (int g = 0; g < viewCount(cap.res); ++g) captured += cap.captured(g) ? 1 : 0;
    std::optional<ProgressLine> progress(std::in_place, "packing", "views", captured, a.verbose);
    const auto readView = [&](int g, std::span<glm::vec4> rgba, std::span<float> d) {
        const auto t0 = Clock::now();
        readCaptureView(cap, g, rgba, d, ropt, stats);
        readNs += std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
        progress->step(viewName(viewOfGlobalIndex(g, cap.res)));
    };
    LightFieldFile f;
    if (a.filterViews) {
        // Every view in memory first, and its filtered copy (40 bytes a texel): the filter
        // reads each view's neighbours; then encoded from the filtered views.
        const LightField filtered = filterCapture(cap, readView, a.threads);
        f = encodeViews(cap.box, cap.res, opt,
                        [&](int g, std::span<glm::vec4> rgba, std::span<float> d) {
                            const ViewId v = viewOfGlobalIndex(g, cap.res);
                            std::ranges::copy(filtered.view(v), rgba.begin());
                            if (!d.empty()) std::ranges::copy(filtered.viewDepth(v), d.begin());
                        });
    } else {
        f = encodeViews(cap.box, cap.res, opt, readView);
    }
    progress.reset();  // the line is cleared before the summary
    f.background = cap.background;
    f.sceneCamera = cap.sceneCamera;
    f.colour = cap.colour;
    f.colourOrigin = cap.colourOrigin;
    f.bakedView = cap.bakedView;
    if (!environment.empty()) setEnvironment(f, environment);
    const double encodeWall = secondsSince(encodeStart);
    const auto writeStart = Clock::now();
    writeLightFieldFile(a.output, f);
    const double writeWall = secondsSince(writeStart);
    const double total = secondsSince(start);

    if (stats.negative > 0) {
        std::cerr << "cslf-pack: warning: clamped " << stats.negative
                  << " negative colour/alpha values to 0\n";
    }
    if (stats.alphaAbove1 > 0) {
        std::cerr << "cslf-pack: warning: clamped " << stats.alphaAbove1
                  << " alpha values above 1 to 1\n";
    }
    if (stats.nonFinite > 0) {
        std::cerr << "cslf-pack: warning: --sanitize replaced " << stats.nonFinite
                  << " NaN/Inf colour values by 0\n";
    }
    if (stats.badDepth > 0) {
        std::cerr << "cslf-pack: warning: --sanitize replaced " << stats.badDepth
                  << " NaN/negative depth values by +inf\n";
    }
    const double mpix = double(f.views()) * double(f.res.spatial) * double(f.res.spatial) / 1e6;
    const std::uint64_t size = fs::file_size(a.output);
    std::printf("packed %d views of %dx%d (N=%d, %.2f Mpixel) from %s into %s\n", f.views(),
                f.res.spatial, f.res.spatial, f.res.angular, mpix, a.dir.c_str(), a.output.c_str());
    if (!f.res.uniform()) std::printf("sample grids: %s\n", sampleGridsText(f.res).c_str());
    std::printf(
        "codec %s%s, %d layer(s) of %dx%d tiles (%dx%d texels), depth %s, %s\n",
        std::string(codecName(f.codec)).c_str(),
        f.codec == Codec::Bc1 ? (" (" + std::string(bc1EncoderName(opt.bc1)) + ")").c_str() : "",
        f.layers, f.tilesPerSide, f.tilesPerSide, f.layerSize(), f.layerSize(),
        f.depthResolution
            ? (std::to_string(f.depthResolution) + "x" + std::to_string(f.depthResolution) +
               " per view " + std::string(depthCodecName(f.depthCodec)))
                  .c_str()
            : "none",
        bytesText(size).c_str());
    if (f.environmentWidth > 0) {
        std::printf("environment map %dx%d, RGB half float, %s\n", f.environmentWidth,
                    f.environmentHeight(), bytesText(f.environment.size() * 2).c_str());
    }
    std::printf("%s\n%s\n", sceneCameraText(f).c_str(), colourText(f).c_str());
    if (f.bakedView) std::printf("%s\n", bakedViewText(f).c_str());
    const ViewCounts n = countViews(f);
    const std::uint64_t dense =
        denseFileSize(f.res, f.codec, f.depthResolution, f.environmentWidth, f.depthCodec,
                      f.bakedView ? f.bakedView->table.edge : 0);
    std::printf("views: %d stored, %d empty (not stored), %d missing (not captured)\n", n.stored,
                n.empty, n.missing);
    std::printf("saved %s against storing every view (%s, %.1f%%)\n",
                bytesText(dense - std::min(dense, size)).c_str(), bytesText(dense).c_str(),
                100.0 * double(dense - std::min(dense, size)) / double(dense));
    std::printf(
        "time %.3f s: read+encode %.3f s (EXR reading %.3f thread-s), write %.3f s; "
        "%.2f Mpixel/s\n",
        total, encodeWall, double(readNs.load()) * 1e-9, writeWall, mpix / total);
    return 0;
}

int runInfo(const std::string& file) {
    const LightFieldFile f = readLightFieldFile(file);
    const std::uint64_t size = fs::file_size(file);
    const auto& c = f.box.center;
    const auto& h = f.box.halfExtents;
    std::printf("file: %s\n", file.c_str());
    std::printf("format: cslf version %u, %" PRIu64 " bytes (%s)\n", f.formatVersion, size,
                bytesText(size).c_str());
    std::printf("box center: %.17g %.17g %.17g\n", c.x, c.y, c.z);
    std::printf("box half_extents: %.17g %.17g %.17g\n", h.x, h.y, h.z);
    std::printf("angular resolution (N): %d\n", f.res.angular);
    std::printf("sample grids: %s\n", sampleGridsText(f.res).c_str());
    std::printf("spatial resolution (W): %d\n", f.res.spatial);
    const ViewCounts n = countViews(f);
    std::printf("views: %d\n", f.views());
    std::printf("stored views (S): %d\n", n.stored);
    std::printf("empty views: %d\n", n.empty);
    std::printf("missing views: %d\n", n.missing);
    std::printf("background: %.9g %.9g %.9g\n", f.background.r, f.background.g, f.background.b);
    std::printf("codec: %s (%s)\n", std::string(codecName(f.codec)).c_str(),
                std::string(glFormat(f.codec)).c_str());
    std::printf("tiles per side (T): %d\n", f.tilesPerSide);
    std::printf("layers (L): %d of %dx%d texels\n", f.layers, f.layerSize(), f.layerSize());
    std::printf("layer bytes: %zu\n", f.layerBytes);
    std::printf("payload bytes: %zu\n", f.payload.size());
    if (f.depthResolution > 0 && f.depthCodec == DepthCodec::Bc4) {
        std::printf("depth: %dx%d per view, bc4 fraction of the ray in [%.9g, %.9g], %zu bytes\n",
                    f.depthResolution, f.depthResolution, f.depthRange[0], f.depthRange[1],
                    f.depthBlocks.size());
    } else if (f.depthResolution > 0) {
        std::printf("depth: %dx%d per view, half float, %zu bytes\n", f.depthResolution,
                    f.depthResolution, f.depth.size() * 2);
    } else {
        std::printf("depth: none\n");
    }
    if (f.environmentWidth > 0) {
        std::printf("environment: %dx%d equirectangular, RGB half float, %zu bytes\n",
                    f.environmentWidth, f.environmentHeight(), f.environment.size() * 2);
    } else {
        std::printf("environment: none (the background colour)\n");
    }
    const std::uint64_t dense =
        denseFileSize(f.res, f.codec, f.depthResolution, f.environmentWidth, f.depthCodec,
                      f.bakedView ? f.bakedView->table.edge : 0);
    std::printf("bytes saved against storing every view: %" PRIu64 " of %" PRIu64 "\n",
                dense - std::min(dense, size), dense);
    const double raw = double(f.views()) * f.res.spatial * f.res.spatial * 8.0;
    std::printf("bits per texel: %.3f (%.1fx smaller than rgba16f views)\n",
                double(f.payload.size()) * 8.0 / (raw / 8.0), raw / double(f.payload.size()));
    std::printf("%s\n%s\n", sceneCameraText(f).c_str(), colourText(f).c_str());
    if (f.bakedView) std::printf("%s\n", bakedViewText(f).c_str());
    std::printf("checksums: ok\n");
    return 0;
}

int runUnpack(const std::string& file, const std::string& dir, bool png, int threads) {
    const auto start = Clock::now();
    const LightFieldFile f = readLightFieldFile(file);
    const LightField lf = decodeLightField(f, threads);
    std::vector<float> depth;
    if (f.depthResolution > 0) {
        // Back to W x W per view (nearest) so the views are a capture again.
        const std::vector<float> d = decodeDepth(f);
        const int w = f.res.spatial, dr = f.depthResolution, div = w / dr;
        const std::size_t w2 = std::size_t(w) * std::size_t(w);
        depth.resize(std::size_t(f.views()) * w2);
        for (int g = 0; g < f.views(); ++g) {
            for (int y = 0; y < w; ++y) {
                for (int x = 0; x < w; ++x) {
                    depth[std::size_t(g) * w2 + std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                        d[std::size_t(g) * std::size_t(dr) * std::size_t(dr) +
                          std::size_t(y / div) * std::size_t(dr) + std::size_t(x / div)];
                }
            }
        }
    }
    if (png) {
        std::error_code ec;
        fs::create_directories(fs::path(dir) / "views", ec);
        const int w = f.res.spatial;
        parallelFor(
            f.views(),
            [&](int g) {
                const ViewId id = viewOfGlobalIndex(g, f.res);
                if (lf.viewState(id) == ViewState::Missing) return;  // not in the capture either
                Image img(w, w);
                const auto v = lf.view(id);
                std::copy(v.begin(), v.end(), img.pixels.begin());
                writePng(fs::path(dir) / "views" / (viewName(id) + ".png"), img);
            },
            threads);
    }
    nlohmann::json extra = {{"unpacked_from", fs::absolute(file).string()},
                            {"codec", std::string(codecName(f.codec))},
                            {"world_colour", {f.background.r, f.background.g, f.background.b}}};
    if (f.sceneCamera) extra["scene"] = {{"camera", cameraToJson(*f.sceneCamera)}};
    if (f.colour) {  // a repack takes them again (the config's path is not in the file)
        extra["render"] = {{"colour_management",
                            {{"display_device", f.colour->display},
                             {"view_transform", f.colour->view},
                             {"look", f.colour->look},
                             {"exposure", f.colour->exposure},
                             {"gamma", f.colour->gamma}}}};
        if (f.colourOrigin) {
            auto& cm = extra["render"]["colour_management"];
            cm["ocio_config_sha256"] = f.colourOrigin->configSha256;
            cm["ocio_config_name"] = f.colourOrigin->configName;
            cm["ocio_config_description"] = f.colourOrigin->configDescription;
            cm["blender_build"] = f.colourOrigin->blenderBuild;
        }
        if (f.bakedView) {
            std::error_code ec;
            fs::create_directories(dir, ec);
            extra["render"]["colour_management"]["baked_view"] =
                writeCaptureBakedView(dir, *f.bakedView);
        }
    }
    if (f.environmentWidth > 0) {
        extra["environment"] = {{"file", "environment.exr"},
                                {"width", f.environmentWidth},
                                {"height", f.environmentHeight()}};
        std::error_code ec;
        fs::create_directories(dir, ec);
        writeEnvironmentExr(fs::path(dir) / "environment.exr", decodeEnvironment(f));
    }
    writeCapture(dir, lf, depth, false, extra);
    std::printf("unpacked %d views of %dx%d (%s) from %s into %s%s in %.3f s\n", f.views(),
                f.res.spatial, f.res.spatial, std::string(codecName(f.codec)).c_str(), file.c_str(),
                dir.c_str(), png ? " (EXR and PNG)" : "", secondsSince(start));
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{
        "cslf-pack: pack a capture into a .cslf light field, show or unpack one.\n"
        "  cslf-pack DIR -o SCENE.cslf [--codec bc1|rgba8|rgba16f] [--threads T]\n"
        "  cslf-pack info SCENE.cslf\n"
        "  cslf-pack unpack SCENE.cslf -o DIR [--png]"};
    app.require_subcommand(1, 1);

    PackArgs pack;
    auto* packCmd = app.add_subcommand("pack", "pack a capture directory (the default command)");
    packCmd->add_option("dir", pack.dir, "capture directory (manifest.json + views/)")->required();
    packCmd->add_option("-o,--output", pack.output, "output .cslf file")->required();
    packCmd->add_option("--codec", pack.codec, "bc1 (default), rgba8 or rgba16f")
        ->check(CLI::IsMember({"bc1", "rgba8", "rgba16f"}));
    packCmd->add_option("--threads", pack.threads, "worker threads (0: all cores)")
        ->check(CLI::Range(0, 1024));
    packCmd->add_option("--bc1-encoder", pack.bc1Encoder, "squish (default), squish-iter or stb")
        ->check(CLI::IsMember({"squish", "squish-iter", "stb"}));
    packCmd
        ->add_option("--depth", pack.depth,
                     "depth section: auto (bc4-half if the views have Z), full, half, quarter "
                     "(binary16), bc4, bc4-half (BC4 at W, W/2), none")
        ->check(CLI::IsMember({"auto", "full", "half", "quarter", "bc4", "bc4-half", "none"}));
    packCmd
        ->add_option("--colour-encoding", pack.colourEncoding,
                     "rgba8 / bc1 colour: auto (log2 when the capture's view transform is not "
                     "Standard), srgb (clipped at 1), log2 (up to the view transform's white)")
        ->check(CLI::IsMember({"auto", "srgb", "log2"}));
    packCmd
        ->add_option("--log2-white", pack.log2White,
                     "log2: the scene-linear value stored as white (default: where the view "
                     "transform reaches display white)")
        ->check(CLI::Range(0.01f, 4096.0f));
    packCmd->add_flag(
        "--sanitize", pack.sanitize,
        "replace NaN/Inf colours by 0 and bad depths by +inf (counted) instead of failing");
    packCmd->add_flag("--filter-views", pack.filterViews,
                      "the cross-view filter: each opaque texel averaged with what the "
                      "neighbouring sample points see at its surface point, where they agree "
                      "(capture noise; docs/format.md); reads every view into memory first");
    packCmd->add_flag("--verbose", pack.verbose,
                      "a line per view read (a terminal otherwise shows one progress line)");

    std::string infoFile;
    auto* infoCmd = app.add_subcommand("info", "print a .cslf file's header (checks checksums)");
    infoCmd->add_option("file", infoFile, ".cslf file")->required();

    std::string unpackFile, unpackDir;
    bool png = false;
    int unpackThreads = 0;
    auto* unpackCmd = app.add_subcommand("unpack", "decode a .cslf file into a capture directory");
    unpackCmd->add_option("file", unpackFile, ".cslf file")->required();
    unpackCmd->add_option("-o,--output", unpackDir, "output directory")->required();
    unpackCmd->add_flag("--png", png, "also write sRGB PNGs beside the EXRs");
    unpackCmd->add_option("--threads", unpackThreads, "worker threads (0: all cores)")
        ->check(CLI::Range(0, 1024));

    // `cslf-pack DIR ...` means `cslf-pack pack DIR ...`.
    std::vector<std::string> args(argv + 1, argv + argc);
    if (!args.empty() && args[0] != "pack" && args[0] != "info" && args[0] != "unpack" &&
        args[0] != "-h" && args[0] != "--help") {
        args.insert(args.begin(), "pack");
    }
    std::reverse(args.begin(), args.end());
    try {
        app.parse(args);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        if (*packCmd) return runPack(pack);
        if (*infoCmd) return runInfo(infoFile);
        if (*unpackCmd) return runUnpack(unpackFile, unpackDir, png, unpackThreads);
    } catch (const Error& e) {
        std::cerr << "cslf-pack: error: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "cslf-pack: error: " << e.what() << "\n";
        return 1;
    }
    return 1;
}
