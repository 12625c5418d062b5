// cslf-render: renders camera views of a light field headless, on the GPU through EGL or on
// the CPU reference renderer, to EXR (scene-linear) and PNG (sRGB), printing frame times.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cslf/analytic_scene.h"
#include "cslf/error.h"
#include "cslf/reference_renderer.h"
#include "egl_context.h"
#include "light_field_renderer.h"

namespace {

struct Options {
    std::string analytic = "matte";
    int angular = 8;
    int spatial = 32;
    std::filesystem::path views;
    std::filesystem::path outDir;
    std::vector<std::string> modes{"BLI"};
    std::string backend = "gpu";
    int size = 0;  // 0: the views' own size
    int frames = 1;
    std::vector<float> background{0.0f, 0.0f, 0.0f};
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

int run(const Options& o) {
    using namespace cslf;
    std::vector<Camera> cameras = loadCameras(o.views);
    for (Camera& c : cameras) {
        if (o.size > 0) c.width = c.height = o.size;
    }
    std::vector<Interp> modes;
    for (const std::string& name : o.modes) {
        const auto mode = parseInterp(name);
        if (!mode) throw Error("unknown interpolation mode '" + name + "' (NNI, LI, BLI, BCI, CBSI)");
        modes.push_back(*mode);
    }
    const glm::vec3 background(o.background[0], o.background[1], o.background[2]);
    const auto scene = makeAnalyticScene(o.analytic);
    const LightField lf = captureAnalytic(*scene, scene->box(), {o.angular, o.spatial});
    std::filesystem::create_directories(o.outDir);

    std::unique_ptr<EglContext> context;
    std::unique_ptr<GpuLightField> gpuLf;
    std::unique_ptr<LightFieldRenderer> renderer;
    if (o.backend == "gpu") {
        context = std::make_unique<EglContext>();
        gpuLf = std::make_unique<GpuLightField>(lf);
        renderer = std::make_unique<LightFieldRenderer>();
        std::printf("renderer: %s; light field %d MiB on the GPU\n", context->description().c_str(),
                    int(gpuLf->gpuBytes() >> 20));
    }
    for (std::size_t k = 0; k < cameras.size(); ++k) {
        const Camera& c = cameras[k];
        for (Interp mode : modes) {
            Image image;
            bool eyeInside = false;
            std::vector<double> wall, gpu;
            if (renderer) {
                // Timed on the display format a window uses; saved from a float target.
                OffscreenTarget display(c.width, c.height, TargetFormat::Display);
                display.bind();
                for (int f = 0; f < o.frames; ++f) {
                    const FrameTime t = renderer->drawTimed(*gpuLf, c, mode, background, &eyeInside);
                    wall.push_back(t.wallMs);
                    gpu.push_back(t.gpuMs);
                }
                OffscreenTarget linear(c.width, c.height, TargetFormat::Float);
                linear.bind();
                renderer->draw(*gpuLf, c, mode, background);
                image = linear.read();
            } else {
                for (int f = 0; f < o.frames; ++f) {
                    const auto start = std::chrono::steady_clock::now();
                    Rendering r = renderReference(lf, c, mode, background);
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
            writePng(o.outDir / (std::string(name) + ".png"), image);
            std::printf("%s %dx%d %s: %.2f ms wall (median of %d), %.3f ms GPU timer%s\n", name,
                        c.width, c.height, o.backend.c_str(), median(wall), o.frames, median(gpu),
                        eyeInside ? "  [eye inside the box: background only]" : "");
        }
    }
    std::printf("wrote %zu views to %s\n", cameras.size() * modes.size(), o.outDir.c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Render camera views of a light field headless (EGL GPU or CPU reference)"};
    Options o;
    app.add_option("--analytic", o.analytic, "analytic scene: matte, glossy, matte-offset, glossy-offset");
    app.add_option("--angular", o.angular, "analytic light field: N samples per face side")->check(CLI::Range(1, 64));
    app.add_option("--spatial", o.spatial, "analytic light field: W pixels per view side")->check(CLI::Range(1, 1024));
    app.add_option("--views", o.views, "camera views JSON (docs/conventions.md)")->required()->check(CLI::ExistingFile);
    app.add_option("-o,--out", o.outDir, "output folder")->required();
    app.add_option("--interp", o.modes, "interpolation modes: NNI LI BLI BCI CBSI")->delimiter(',');
    app.add_option("--backend", o.backend, "gpu (EGL) or cpu (reference)")->check(CLI::IsMember({"gpu", "cpu"}));
    app.add_option("--size", o.size, "override every view's size: SIZE x SIZE")->check(CLI::Range(1, 4096));
    app.add_option("--frames", o.frames, "frames per view for timing (median)")->check(CLI::Range(1, 10000));
    app.add_option("--background", o.background, "background colour r,g,b")->delimiter(',')->expected(3);
    CLI11_PARSE(app, argc, argv);
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cslf-render: %s\n", e.what());
        return 1;
    }
}
