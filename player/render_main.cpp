// cslf-render: renders camera views of a light field headless, on the GPU through EGL or on
// the CPU reference renderer, to EXR (scene-linear) and PNG (sRGB, or through a Blender view
// transform with --view-transform: OpenColorIO on the GPU and CPU alike), printing frame times;
// or a camera path (a turntable orbit, or any views) to an H.264 video; mono or stereo, with
// depth of field or without.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <nlohmann/json.hpp>

#include "cslf/analytic_scene.h"
#include "cslf/atomic_file.h"
#include "cslf/camera_path.h"
#include "cslf/display_transform.h"
#include "cslf/metrics.h"
#include "cslf/error.h"
#include "cslf/progress_line.h"
#include "cslf/reference_renderer.h"
#include "cslf/stereo.h"
#include "cslf/pixel_filter.h"
#include "cslf/thin_lens.h"
#include "cslf/colour_choice.h"
#include "cslf/colour_flags.h"
#include "egl_context.h"
#include "light_field_renderer.h"
#include "light_field_source.h"
#include "video_writer.h"
#include "view_effect_flags.h"

namespace {

struct Options {
    std::filesystem::path scene;  // .cslf; empty: analytic
    std::string analytic = "matte";
    std::string codec;           // analytic only: store through this codec first
    std::string depth = "full";  // analytic only: and its depth so
    std::string layout = "auto";
    int angular = 8;
    int spatial = 32;
    std::filesystem::path views;
    std::filesystem::path outDir;
    std::vector<std::string> modes{"BLI"};
    std::string backend = "gpu";
    int size = 0;               // 0: the views' own size
    int width = 0, height = 0;  // 0: the views' own (one alone keeps each view's aspect)
    int frames = 1;
    std::vector<float> background;  // empty: the file's (the scene's world colour), else black
    std::string truth;              // folder of view_NNN.exr ground truth, or "analytic"
    std::filesystem::path json;
    cslf::ColourFlags colour;
    // --orbit K: a turntable path instead of --views
    cslf::OrbitSettings orbit{0};
    cslf::StereoFlags stereo;  // --stereo LAYOUT: two eyes per view
    // --video FILE: the views as the frames of one H.264 video (per mode)
    std::filesystem::path video;
    double fps = 30.0;
    cslf::LensFlags lens;  // depth of field
    int lensSamples = 16;
    int antialiasSamples = 1;  // --aa K: K pixel filter passes (1: each pixel's centre)
};

// One rendering of one camera: its image (scene-linear, and through the view transform when
// there is one) and frame times.
struct Shot {
    cslf::Image image, shown;
    bool eyeInside = false;
    std::vector<double> wall, gpu;  // per timed frame, ms
    int passes = 1;                 // depth of field, antialiasing: the times are all of theirs
};

// The ground truth of view k over the background: an analytic scene's exact image, or a
// Cycles render (premultiplied RGBA) composited the way the light field's pixels are.
cslf::Image truthImage(const Options& o, std::size_t k, const cslf::Camera& c,
                       const cslf::Background& world) {
    using namespace cslf;
    if (o.truth == "analytic") return renderAnalytic(*makeAnalyticScene(o.analytic), c, world);
    char name[32];
    std::snprintf(name, sizeof name, "view_%03zu.exr", k);
    Image t = readImage(std::filesystem::path(o.truth) / name);
    if (t.width != c.width || t.height != c.height) {
        throw Error((std::filesystem::path(o.truth) / name).string() + ": ground truth is " +
                    std::to_string(t.width) + "x" + std::to_string(t.height) + ", the view " +
                    std::to_string(c.width) + "x" + std::to_string(c.height));
    }
    for (int y = 0; y < t.height; ++y) {
        for (int x = 0; x < t.width; ++x) {
            glm::vec4& p = t.at(x, y);
            p = glm::vec4(glm::vec3(p) + (1.0f - p.a) * world.radiance(c.rayDirection(x, y)), p.a);
        }
    }
    return t;
}

// Whether a timer query's figure is possible: positive and at most the wall time measured
// around the same frame (with 5 % and 0.1 ms of slack for the clocks' resolutions).
bool gpuTimerTrusted(double gpuMs, double wallMs) {
    return gpuMs > 0.0 && gpuMs <= 1.05 * wallMs + 0.1;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

int run(const Options& o) {
    using namespace cslf;
    std::vector<Interp> modes;
    for (const std::string& name : o.modes) {
        const auto mode = parseInterp(name);
        if (!mode)
            throw Error("unknown interpolation mode '" + name +
                        "' (NNI, LI, BLI, BCI, CBSI, D and one of them, or EBLI)");
        modes.push_back(*mode);
    }
    std::optional<Codec> codec;
    if (!o.codec.empty()) {
        codec = parseCodec(o.codec);
        if (!codec) throw Error("unknown codec '" + o.codec + "' (rgba8, bc1, rgba16f)");
    }
    const auto depth = parseDepthStorage(o.depth);
    if (!depth)
        throw Error("unknown --depth '" + o.depth + "' (full, half, quarter, bc4, bc4-half)");
    const LightFieldSource source =
        o.scene.empty() ? analyticSource(o.analytic, {o.angular, o.spatial}, codec, *depth)
                        : fileSource(o.scene);
    // --views scene: the camera the file recorded (version 5), as the player starts from it.
    std::vector<Camera> cameras;
    if ((o.orbit.frames > 0) == !o.views.empty()) throw Error("give either --views or --orbit");
    if (o.orbit.frames > 0) {
        OrbitSettings orbit = o.orbit;
        orbit.width = o.width > 0 ? o.width : 640;
        orbit.height = o.height > 0 ? o.height : o.width > 0 ? o.width * 3 / 4 : 480;
        cameras = orbitPath(source.file ? source.file->box : source.exact->box(), orbit);
    } else if (o.views == "scene") {
        if (!source.file || !source.file->sceneCamera) {
            throw Error((o.scene.empty() ? std::string("the analytic scene") : o.scene.string()) +
                        ": --views scene: the light field records no scene camera (packed "
                        "before format version 5, or captured without a perspective camera)");
        }
        cameras.push_back(*source.file->sceneCamera);
    } else {
        cameras = loadCameras(o.views);
    }
    for (Camera& c : cameras) {
        if (o.size > 0) c.width = c.height = o.size;
        if (o.width > 0 || o.height > 0) {  // the vertical field of view is kept
            const double aspect = double(c.width) / double(c.height);
            c.width = o.width > 0 ? o.width : std::max(1, int(std::lround(o.height * aspect)));
            c.height = o.height > 0 ? o.height : std::max(1, int(std::lround(o.width / aspect)));
        }
    }
    // The world: --background, else the file's environment map, else its world colour.
    const bool useEnvironment =
        o.background.empty() && source.file && source.file->environmentWidth > 0;
    const EnvironmentMap environment =
        useEnvironment ? decodeEnvironment(*source.file) : EnvironmentMap{};
    const Background background =
        useEnvironment ? Background(environment)
        : !o.background.empty()
            ? Background(glm::vec3(o.background[0], o.background[1], o.background[2]))
        : source.file ? Background(source.file->background)
                      : Background(glm::vec3(0.0f));
    const std::optional<DisplayTransform> transform =
        chooseDisplayTransform(o.colour, source.file ? &*source.file : nullptr, "cslf-render");
    if (!o.outDir.empty()) std::filesystem::create_directories(o.outDir);

    std::unique_ptr<EglContext> context;
    std::unique_ptr<GpuLightField> gpuLf;
    std::unique_ptr<LightFieldRenderer> renderer;
    std::unique_ptr<GpuEnvironment> gpuEnvironment;
    std::unique_ptr<DisplayPass> displayPass;
    std::optional<LightField> cpuLf;
    if (o.backend == "gpu") {
        context = std::make_unique<EglContext>();
        gpuLf = upload(source, resolveLayout(*parseLayoutChoice(o.layout), source));
        renderer = std::make_unique<LightFieldRenderer>();
        if (useEnvironment) gpuEnvironment = std::make_unique<GpuEnvironment>(*source.file);
        if (transform) displayPass = std::make_unique<DisplayPass>(*transform);
        std::printf("renderer: %s\nlight field: %s, N=%d W=%d, %s layout, %.1f MiB on the GPU\n",
                    context->description().c_str(), source.description.c_str(),
                    gpuLf->resolution().angular, gpuLf->resolution().spatial,
                    gpuLf->layout() == GpuLayout::Volume ? "volume" : "atlas",
                    double(gpuLf->gpuBytes()) / (1 << 20));
        if (gpuEnvironment) {
            std::printf("environment map: %dx%d, %.1f MiB on the GPU\n", environment.width,
                        environment.height, double(gpuEnvironment->gpuBytes()) / (1 << 20));
        }
    } else {
        cpuLf = source.decoded();
    }
    if (!o.truth.empty() && o.truth == "analytic" && !o.scene.empty()) {
        throw Error("--truth analytic needs an analytic scene, not a file");
    }
    // One camera in one mode: timed over o.frames on the display format a window uses, the
    // image read from a float target (GPU), or the CPU reference's.
    const auto renderPinhole = [&](const Camera& c, Interp mode) {
        Shot shot;
        if (renderer) {
            // timed through the view transform (inside the light field's shaders, or the
            // pass of a transform its table cannot follow) when there is one
            DisplayPass* pass = displayPass.get();
            OffscreenTarget display(c.width, c.height,
                                    pass ? TargetFormat::Encoded : TargetFormat::Display);
            display.bind();
            const GpuBackground world =
                gpuEnvironment ? GpuBackground(*gpuEnvironment) : GpuBackground(background.colour);
            for (int f = 0; f < o.frames; ++f) {
                const FrameTime t =
                    renderer->drawTimed(*gpuLf, c, mode, world, &shot.eyeInside, pass);
                shot.wall.push_back(t.wallMs);
                shot.gpu.push_back(t.gpuMs);
            }
            OffscreenTarget linear(c.width, c.height, TargetFormat::Float);
            linear.bind();
            renderer->draw(*gpuLf, c, mode, world);
            shot.image = linear.read();
            if (pass) {  // the transform's float output, before 8-bit rounding
                OffscreenTarget encoded(c.width, c.height, TargetFormat::Float);
                encoded.bind();
                renderer->drawTimed(*gpuLf, c, mode, world, nullptr, pass);
                shot.shown = encoded.read();
            }
        } else {
            for (int f = 0; f < o.frames; ++f) {
                const auto start = std::chrono::steady_clock::now();
                Rendering r = renderReference(*cpuLf, c, mode, background);
                if (transform) shot.shown = transform->apply(r.image);
                shot.wall.push_back(std::chrono::duration<double, std::milli>(
                                        std::chrono::steady_clock::now() - start)
                                        .count());
                shot.gpu.push_back(0.0);
                shot.image = std::move(r.image);
                shot.eyeInside = r.eyeInside;
            }
        }
        return shot;
    };
    // With depth of field or antialiasing: the mean of the passes' pinhole images (lens point
    // k, pixel offset k: pixel_filter.h); the frame time is all of theirs.
    if ((o.lens.fStop > 0.0 || o.lens.apertureRadius > 0.0) && !(o.lens.focusDistance > 0.0)) {
        throw Error("depth of field needs --focus-distance");
    }
    const auto render = [&](const Camera& c, Interp mode) {
        const double radius =
            o.lens.fStop > 0.0 ? apertureRadiusForFStop(c, o.lens.fStop) : o.lens.apertureRadius;
        const bool dof = radius > 0.0;
        const int passes = std::max(dof ? o.lensSamples : 1, o.antialiasSamples);
        if (passes == 1) return renderPinhole(c, mode);
        const ThinLens lens{radius, dof ? o.lens.focusDistance : 1.0};
        Shot shot;
        double wall = 0.0, gpu = 0.0;
        std::vector<bool> uncovered;  // in any pass: the mean holds some of the background
        for (int k = 0; k < passes; ++k) {
            Shot pass = renderPinhole(passCamera(c, lens, o.antialiasSamples > 1, k), mode);
            if (shot.image.pixels.empty()) {
                shot.image = Image(pass.image.width, pass.image.height);
                uncovered.assign(pass.image.pixels.size(), false);
            }
            for (std::size_t p = 0; p < pass.image.pixels.size(); ++p) {
                shot.image.pixels[p] += pass.image.pixels[p] / float(passes);
                uncovered[p] = uncovered[p] || isUncovered(pass.image.pixels[p]);
            }
            shot.eyeInside = shot.eyeInside || pass.eyeInside;
            wall += median(pass.wall);
            gpu += median(pass.gpu);
        }
        for (std::size_t p = 0; p < uncovered.size(); ++p) {
            if (uncovered[p]) shot.image.pixels[p].a = -1.0f;  // docs/conventions.md
        }
        shot.wall = {wall};
        shot.gpu = {gpu};
        shot.passes = passes;
        // the mean through the transform (OCIO's CPU processor, which the GPU pass agrees with)
        if (transform) shot.shown = transform->apply(shot.image);
        return shot;
    };
    std::optional<StereoLayout> stereo;
    StereoSettings stereoSettings = o.stereo.settings;
    if (!o.stereo.layout.empty()) {
        stereo = parseStereoLayout(o.stereo.layout);
        stereoSettings.layout = *stereo;
        stereoSettings.convergence = *parseStereoConvergence(o.stereo.convergence);
        if (!o.truth.empty()) throw Error("--truth compares mono views: leave out --stereo");
    }
    // --video: one file per mode (FILE, or FILE's name with _MODE before .mp4 for several)
    std::vector<std::unique_ptr<VideoWriter>> videos;
    std::optional<ProgressLine> progress;
    const auto displayed = [](Image image) {  // the sRGB encoding of the PNGs
        for (glm::vec4& p : image.pixels)
            p = glm::vec4(srgbEncode(p.r), srgbEncode(p.g), srgbEncode(p.b), 1.0f);
        return image;
    };
    if (!o.video.empty()) {
        if (!o.truth.empty()) throw Error("--truth measures views: leave out --video");
        const glm::ivec2 frame = stereoFrameSize(stereo.value_or(StereoLayout::Anaglyph),
                                                 cameras.front().width, cameras.front().height);
        for (const Camera& c : cameras) {
            if (c.width != cameras.front().width || c.height != cameras.front().height) {
                throw Error("--video: every view must have the same size (give --size)");
            }
        }
        for (Interp mode : modes) {
            std::filesystem::path file = o.video;
            if (modes.size() > 1) {
                file.replace_filename(o.video.stem().string() + "_" +
                                      std::string(interpName(mode)) + o.video.extension().string());
            }
            videos.push_back(std::make_unique<VideoWriter>(file, frame.x, frame.y, o.fps));
        }
        progress.emplace("rendering", "frames", int(cameras.size() * modes.size()), false);
    }
    const auto videoStart = std::chrono::steady_clock::now();
    nlohmann::json results = nlohmann::json::array();
    bool gpuTimerWarned = false;  // say once that the timer is left out
    for (std::size_t k = 0; k < cameras.size(); ++k) {
        const Camera& c = cameras[k];
        const std::optional<Image> truth =
            o.truth.empty() ? std::nullopt : std::optional<Image>(truthImage(o, k, c, background));
        const std::optional<Image> truthShown =
            truth && transform ? std::optional<Image>(transform->apply(*truth)) : std::nullopt;
        if (o.truth == "analytic") {  // the exact image beside the renders, to look at
            char name[64];
            std::snprintf(name, sizeof name, "view_%03zu_truth", k);
            writeExr(o.outDir / (std::string(name) + ".exr"), *truth);
            writePng(o.outDir / (std::string(name) + ".png"), *truth);
        }
        for (std::size_t mi = 0; mi < modes.size(); ++mi) {
            const Interp mode = modes[mi];
            Shot shot;
            if (stereo) {  // each eye as a mono view; the frame time is both eyes'
                const auto [leftEye, rightEye] = stereoEyes(c, stereoSettings);
                Shot left = render(leftEye, mode), right = render(rightEye, mode);
                shot.image = composeStereo(*stereo, left.image, right.image);
                if (transform) shot.shown = composeStereo(*stereo, left.shown, right.shown);
                shot.eyeInside = left.eyeInside || right.eyeInside;
                shot.wall = {median(left.wall) + median(right.wall)};
                shot.gpu = {median(left.gpu) + median(right.gpu)};
                shot.passes = left.passes;
            } else {
                shot = render(c, mode);
            }
            const Image& image = shot.image;
            const Image& shown = shot.shown;
            const bool eyeInside = shot.eyeInside;
            const std::vector<double>& wall = shot.wall;
            const std::vector<double>& gpu = shot.gpu;
            const int passes = shot.passes;
            if (!videos.empty()) {  // a frame of the video; no files, lines or errors per view
                videos[mi]->write(transform ? shown : displayed(image));
                progress->step(std::to_string(k));
                continue;
            }
            char name[64];
            std::snprintf(name, sizeof name, "view_%03zu_%s", k,
                          std::string(interpName(mode)).c_str());
            writeExr(o.outDir / (std::string(name) + ".exr"), image);
            if (transform) {
                writeDisplayPng(o.outDir / (std::string(name) + ".png"), shown);
            } else {
                writePng(o.outDir / (std::string(name) + ".png"), image);
            }
            std::printf("%s %dx%d%s %s%s: %.2f ms wall (%s%s)", name, image.width, image.height,
                        stereo ? (" " + std::string(stereoLayoutName(*stereo))).c_str() : "",
                        o.backend.c_str(), transform ? " + view transform" : "", median(wall),
                        passes > 1 ? (std::to_string(passes) + " passes").c_str()
                                   : ("median of " + std::to_string(o.frames)).c_str(),
                        stereo ? ", both eyes" : "");
            nlohmann::json r = {{"view", k},
                                {"mode", interpName(mode)},
                                {"width", image.width},
                                {"height", image.height},
                                {"backend", o.backend},
                                {"wall_ms", median(wall)},
                                {"frames", o.frames},
                                {"passes", passes},
                                {"eye_inside", eyeInside}};
            if (stereo) r["stereo"] = stereoLayoutName(*stereo);
            // The GPU's own timer, where it can be trusted: a frame's GPU time cannot exceed
            // the wall time around it (draw to glFinish); llvmpipe's timer queries report
            // such impossible figures (a million ms for a 27 ms frame), so they are left out.
            if (renderer) {
                if (gpuTimerTrusted(median(gpu), median(wall))) {
                    std::printf(", %.3f ms GPU timer", median(gpu));
                    r["gpu_timer_ms"] = median(gpu);
                } else if (!gpuTimerWarned) {
                    std::printf(" (this GPU's timer reported %.1f ms: not trusted, left out)",
                                median(gpu));
                    gpuTimerWarned = true;
                }
            }
            if (truth) {
                const double p = psnr(image, *truth), q = ssim(image, *truth);
                std::printf(", PSNR %.2f dB, SSIM %.4f", p, q);
                r["psnr_db"] = p;
                r["ssim"] = q;
                if (truthShown) {  // what the artist sees, through the same transform
                    const double d = displayPsnr(shown, *truthShown);
                    const double e = displaySsim(shown, *truthShown);
                    std::printf(", display-referred PSNR %.2f dB, SSIM %.4f", d, e);
                    r["display_psnr_db"] = d;
                    r["display_ssim"] = e;
                }
            }
            // Rays the light field does not cover (docs/conventions.md): how many, and the
            // error where it does.
            std::vector<bool> covered(image.pixels.size());
            std::size_t uncovered = 0;
            for (std::size_t p = 0; p < covered.size(); ++p) {
                covered[p] = !isUncovered(image.pixels[p]);
                uncovered += !covered[p];
            }
            if (uncovered > 0) {
                const double share = double(uncovered) / double(covered.size());
                std::printf(", %.1f%% uncovered", 100.0 * share);
                r["uncovered_share"] = share;
                if (truth && uncovered < covered.size()) {
                    const double p = psnr(image, *truth, covered);
                    std::printf(" (PSNR %.2f dB where covered)", p);
                    r["covered_psnr_db"] = p;
                }
            }
            std::printf("%s\n", eyeInside ? "  [eye inside the box: background only]" : "");
            results.push_back(r);
        }
    }
    if (!o.json.empty()) {
        nlohmann::json doc = {
            {"source", source.description},
            {"renderer", context ? context->description() : std::string("cpu reference")},
            {"angular", source.file ? source.file->res.angular : source.exact->angular()},
            {"spatial", source.file ? source.file->res.spatial : source.exact->spatial()},
            {"results", results}};
        if (gpuLf) {
            doc["layout"] = gpuLf->layout() == GpuLayout::Volume ? "volume" : "atlas";
            doc["gpu_bytes"] = gpuLf->gpuBytes();  // colour and depth
            doc["gpu_depth_bytes"] = gpuLf->depthBytes();
        }
        writeFileAtomically(o.json, doc.dump(2) + "\n");
    }
    if (!videos.empty()) {
        progress.reset();
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - videoStart).count();
        const glm::ivec2 frame = stereoFrameSize(stereo.value_or(StereoLayout::Anaglyph),
                                                 cameras.front().width, cameras.front().height);
        for (std::size_t mi = 0; mi < videos.size(); ++mi) {
            videos[mi]->finish();
            std::printf("wrote %s: %d frames of %dx%d at %.4g fps, H.264, %s\n",
                        videos[mi]->file().c_str(), videos[mi]->frames(), frame.x, frame.y, o.fps,
                        std::string(interpName(modes[mi])).c_str());
        }
        std::printf("rendered and encoded %zu frames in %.1f s (%.1f ms per frame)\n",
                    cameras.size() * modes.size(), seconds,
                    1e3 * seconds / double(cameras.size() * modes.size()));
        return 0;
    }
    std::printf("wrote %zu views to %s\n", cameras.size() * modes.size(), o.outDir.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Render camera views of a light field headless (EGL GPU or CPU reference)"};
    Options o;
    app.add_option("scene", o.scene, "light-field file (.cslf); without it, an analytic scene")
        ->check(CLI::ExistingFile);
    app.add_option("--codec", o.codec,
                   "analytic scene: store through this codec first (rgba8, bc1, rgba16f)");
    app.add_option("--depth", o.depth,
                   "analytic scene with --codec: its depth as cslf-pack stores it: full (default), "
                   "half, quarter (binary16 at W, W/2, W/4), bc4, bc4-half (BC4 at W, W/2)");
    app.add_option(
           "--layout", o.layout,
           "GPU layout: auto (volume unless block-compressed), atlas (the paper's way), volume")
        ->check(CLI::IsMember({"auto", "atlas", "volume"}));
    app.add_option("--analytic", o.analytic,
                   "analytic scene: matte, glossy, matte-offset, glossy-offset, glossy-wide");
    app.add_option("--angular", o.angular, "analytic light field: N samples per face side")
        ->check(CLI::Range(1, 64));
    app.add_option("--spatial", o.spatial, "analytic light field: W pixels per view side")
        ->check(CLI::Range(1, 1024));
    app.add_option("--views", o.views,
                   "camera views JSON (docs/conventions.md), or 'scene': the scene camera the file "
                   "recorded")
        ->check(CLI::ExistingFile | CLI::IsMember({"scene"}));
    app.add_option("--orbit", o.orbit.frames,
                   "instead of --views: a turntable of K views about the box")
        ->check(CLI::Range(1, 100000));
    app.add_option("--elevation", o.orbit.elevationDeg,
                   "orbit: degrees above the box centre (default 20)")
        ->check(CLI::Range(-89.0, 89.0));
    app.add_option("--distance", o.orbit.distance,
                   "orbit: distance from the box centre (default: the box fills the view)");
    app.add_option("--arc", o.orbit.arcDeg,
                   "orbit: degrees of the circle (default 360; less: a swing across the front)")
        ->check(CLI::Range(1.0, 360.0));
    app.add_option("--fov", o.orbit.fovDeg, "orbit: vertical field of view, degrees (default 40)")
        ->check(CLI::Range(1.0, 170.0));
    app.add_option(
           "--width", o.width,
           "every view's width (alone: the height follows each view's aspect); orbit: default 640")
        ->check(CLI::Range(1, 16384));
    app.add_option("--height", o.height,
                   "every view's height (alone: the width follows); orbit: default 480")
        ->check(CLI::Range(1, 16384));
    addStereoFlags(app, o.stereo);
    addLensFlags(app, o.lens);
    app.add_option("--lens-samples", o.lensSamples,
                   "depth of field: lens points per pixel (default 16)")
        ->check(CLI::Range(1, 4096));
    app.add_option("--aa", o.antialiasSamples,
                   "antialiasing: K rays per pixel through Cycles' pixel filter (Blackman-Harris, "
                   "1.5 px), as the truth renders have it; with depth of field each pass is also "
                   "a lens point (default 1: each pixel's centre)")
        ->check(CLI::Range(1, 4096));
    app.add_option(
        "--video", o.video,
        "write the views as the frames of an H.264 MP4 video (per mode) instead of images");
    app.add_option("--fps", o.fps, "video frame rate (default 30)")->check(CLI::Range(1.0, 240.0));
    app.add_option("-o,--out", o.outDir, "output folder (not needed with --video)");
    app.add_option("--interp", o.modes,
                   "interpolation modes: NNI LI BLI BCI CBSI, DNNI DLI DBLI DBCI DCBSI "
                   "(depth-corrected), EBLI (edge-aware)")
        ->delimiter(',');
    app.add_option("--backend", o.backend, "gpu (EGL) or cpu (reference)")
        ->check(CLI::IsMember({"gpu", "cpu"}));
    app.add_option("--size", o.size, "override every view's size: SIZE x SIZE")
        ->check(CLI::Range(1, 4096));
    app.add_option("--frames", o.frames, "frames per view for timing (median)")
        ->check(CLI::Range(1, 10000));
    app.add_option("--truth", o.truth,
                   "ground truth to measure against: a folder of view_NNN.exr, or 'analytic'");
    app.add_option("--json", o.json, "write frame times and errors as JSON here");
    app.add_option(
           "--background", o.background,
           "background colour r,g,b (default: the file's environment map, else its world colour)")
        ->delimiter(',')
        ->expected(3);
    cslf::addColourFlags(app, o.colour);
    CLI11_PARSE(app, argc, argv);
    if (o.outDir.empty() && o.video.empty()) {
        std::fprintf(stderr, "cslf-render: -o DIR is required (unless --video FILE)\n");
        return 1;
    }
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cslf-render: %s\n", e.what());
        return 1;
    }
}
