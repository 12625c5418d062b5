// cslf-render: renders camera views of a light field headless, on the GPU through EGL or on
// the CPU reference renderer, to EXR (scene-linear) and PNG (sRGB, or through a Blender view
// transform with --view-transform: OpenColorIO on the GPU and CPU alike), printing frame times.
#include <algorithm>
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
#include "cslf/display_transform.h"
#include "cslf/metrics.h"
#include "cslf/error.h"
#include "cslf/reference_renderer.h"
#include "cslf/colour_choice.h"
#include "cslf/colour_flags.h"
#include "egl_context.h"
#include "light_field_renderer.h"
#include "light_field_source.h"

namespace {

struct Options {
    std::filesystem::path scene;  // .cslf; empty: analytic
    std::string analytic = "matte";
    std::string codec;            // analytic only: store through this codec first
    std::string layout = "auto";
    int angular = 8;
    int spatial = 32;
    std::filesystem::path views;
    std::filesystem::path outDir;
    std::vector<std::string> modes{"BLI"};
    std::string backend = "gpu";
    int size = 0;  // 0: the views' own size
    int frames = 1;
    std::vector<float> background;  // empty: the file's (the scene's world colour), else black
    std::string truth;  // folder of view_NNN.exr ground truth, or "analytic"
    std::filesystem::path json;
    cslf::ColourFlags colour;
};

// The ground truth of view k over the background: an analytic scene's exact image, or a
// Cycles render (premultiplied RGBA) composited the way the light field's pixels are.
cslf::Image truthImage(const Options& o, std::size_t k, const cslf::Camera& c, const cslf::Background& world) {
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
bool gpuTimerTrusted(double gpuMs, double wallMs) { return gpuMs > 0.0 && gpuMs <= 1.05 * wallMs + 0.1; }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

int run(const Options& o) {
    using namespace cslf;
    std::vector<Interp> modes;
    for (const std::string& name : o.modes) {
        const auto mode = parseInterp(name);
        if (!mode) throw Error("unknown interpolation mode '" + name + "' (NNI, LI, BLI, BCI, CBSI, D and one of them, or EBLI)");
        modes.push_back(*mode);
    }
    std::optional<Codec> codec;
    if (!o.codec.empty()) {
        codec = parseCodec(o.codec);
        if (!codec) throw Error("unknown codec '" + o.codec + "' (rgba8, bc1, rgba16f)");
    }
    const LightFieldSource source = o.scene.empty()
                                        ? analyticSource(o.analytic, {o.angular, o.spatial}, codec)
                                        : fileSource(o.scene);
    // --views scene: the camera the file recorded (version 5), as the player starts from it.
    std::vector<Camera> cameras;
    if (o.views == "scene") {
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
    }
    // The world: --background, else the file's environment map, else its world colour.
    const bool useEnvironment = o.background.empty() && source.file && source.file->environmentWidth > 0;
    const EnvironmentMap environment = useEnvironment ? decodeEnvironment(*source.file) : EnvironmentMap{};
    const Background background = useEnvironment ? Background(environment)
                                  : !o.background.empty()
                                      ? Background(glm::vec3(o.background[0], o.background[1], o.background[2]))
                                  : source.file ? Background(source.file->background)
                                                : Background(glm::vec3(0.0f));
    const std::optional<DisplayTransform> transform =
        chooseDisplayTransform(o.colour, source.file ? &*source.file : nullptr, "cslf-render");
    std::filesystem::create_directories(o.outDir);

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
    nlohmann::json results = nlohmann::json::array();
    bool gpuTimerWarned = false;  // say once that the timer is left out
    for (std::size_t k = 0; k < cameras.size(); ++k) {
        const Camera& c = cameras[k];
        const std::optional<Image> truth =
            o.truth.empty() ? std::nullopt : std::optional<Image>(truthImage(o, k, c, background));
        if (o.truth == "analytic") {  // the exact image beside the renders, to look at
            char name[64];
            std::snprintf(name, sizeof name, "view_%03zu_truth", k);
            writeExr(o.outDir / (std::string(name) + ".exr"), *truth);
            writePng(o.outDir / (std::string(name) + ".png"), *truth);
        }
        const std::optional<Image> truthShown =
            truth && transform ? std::optional<Image>(transform->apply(*truth)) : std::nullopt;
        for (Interp mode : modes) {
            Image image, shown;  // scene-linear; through the view transform
            bool eyeInside = false;
            std::vector<double> wall, gpu;
            if (renderer) {
                // Timed on the display format a window uses; saved from a float target.
                const TargetFormat shownAs =
                    displayPass ? TargetFormat::Encoded : TargetFormat::Display;
                OffscreenTarget display(c.width, c.height, shownAs);
                display.bind();
                const GpuBackground world = gpuEnvironment ? GpuBackground(*gpuEnvironment)
                                                           : GpuBackground(background.colour);
                for (int f = 0; f < o.frames; ++f) {
                    const FrameTime t = renderer->drawTimed(*gpuLf, c, mode, world, &eyeInside,
                                                            displayPass.get());
                    wall.push_back(t.wallMs);
                    gpu.push_back(t.gpuMs);
                }
                OffscreenTarget linear(c.width, c.height, TargetFormat::Float);
                linear.bind();
                renderer->draw(*gpuLf, c, mode, world);
                image = linear.read();
                if (displayPass) {  // the transform's float output, before 8-bit rounding
                    OffscreenTarget encoded(c.width, c.height, TargetFormat::Float);
                    displayPass->bindScene(c.width, c.height);
                    renderer->draw(*gpuLf, c, mode, world);
                    displayPass->resolve(encoded.framebuffer());
                    shown = encoded.read();
                }
            } else {
                for (int f = 0; f < o.frames; ++f) {
                    const auto start = std::chrono::steady_clock::now();
                    Rendering r = renderReference(*cpuLf, c, mode, background);
                    if (transform) shown = transform->apply(r.image);
                    wall.push_back(std::chrono::duration<double, std::milli>(
                                       std::chrono::steady_clock::now() - start).count());
                    gpu.push_back(0.0);
                    image = std::move(r.image);
                    eyeInside = r.eyeInside;
                }
            }
            char name[64];
            std::snprintf(name, sizeof name, "view_%03zu_%s", k, std::string(interpName(mode)).c_str());
            writeExr(o.outDir / (std::string(name) + ".exr"), image);
            if (transform) {
                writeDisplayPng(o.outDir / (std::string(name) + ".png"), shown);
            } else {
                writePng(o.outDir / (std::string(name) + ".png"), image);
            }
            std::printf("%s %dx%d %s%s: %.2f ms wall (median of %d)", name, c.width, c.height,
                        o.backend.c_str(), transform ? " + view transform" : "", median(wall),
                        o.frames);
            nlohmann::json r = {{"view", k}, {"mode", interpName(mode)}, {"width", c.width},
                                {"height", c.height}, {"backend", o.backend},
                                {"wall_ms", median(wall)}, {"frames", o.frames},
                                {"eye_inside", eyeInside}};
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
                    std::printf(", display-referred PSNR %.2f dB", d);
                    r["display_psnr_db"] = d;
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
        nlohmann::json doc = {{"source", source.description},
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
    std::printf("wrote %zu views to %s\n", cameras.size() * modes.size(), o.outDir.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Render camera views of a light field headless (EGL GPU or CPU reference)"};
    Options o;
    app.add_option("scene", o.scene, "light-field file (.cslf); without it, an analytic scene")->check(CLI::ExistingFile);
    app.add_option("--codec", o.codec, "analytic scene: store through this codec first (rgba8, bc1, rgba16f)");
    app.add_option("--layout", o.layout, "GPU layout: auto (volume unless block-compressed), atlas (the paper's way), volume")
        ->check(CLI::IsMember({"auto", "atlas", "volume"}));
    app.add_option("--analytic", o.analytic, "analytic scene: matte, glossy, matte-offset, glossy-offset, glossy-wide");
    app.add_option("--angular", o.angular, "analytic light field: N samples per face side")->check(CLI::Range(1, 64));
    app.add_option("--spatial", o.spatial, "analytic light field: W pixels per view side")->check(CLI::Range(1, 1024));
    app.add_option("--views", o.views, "camera views JSON (docs/conventions.md), or 'scene': the scene camera the file recorded")
        ->required()
        ->check(CLI::ExistingFile | CLI::IsMember({"scene"}));
    app.add_option("-o,--out", o.outDir, "output folder")->required();
    app.add_option("--interp", o.modes, "interpolation modes: NNI LI BLI BCI CBSI, DNNI DLI DBLI DBCI DCBSI (depth-corrected), EBLI (edge-aware)")->delimiter(',');
    app.add_option("--backend", o.backend, "gpu (EGL) or cpu (reference)")->check(CLI::IsMember({"gpu", "cpu"}));
    app.add_option("--size", o.size, "override every view's size: SIZE x SIZE")->check(CLI::Range(1, 4096));
    app.add_option("--frames", o.frames, "frames per view for timing (median)")->check(CLI::Range(1, 10000));
    app.add_option("--truth", o.truth, "ground truth to measure against: a folder of view_NNN.exr, or 'analytic'");
    app.add_option("--json", o.json, "write frame times and errors as JSON here");
    app.add_option("--background", o.background, "background colour r,g,b (default: the file's environment map, else its world colour)")->delimiter(',')->expected(3);
    cslf::addColourFlags(app, o.colour);
    CLI11_PARSE(app, argc, argv);
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cslf-render: %s\n", e.what());
        return 1;
    }
}
