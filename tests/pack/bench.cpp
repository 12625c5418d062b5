// Measures each codec on an analytic light field: encode speed, file size, PSNR against the
// uncompressed views, the BC1 encoders against each other, and what not storing empty views
// saves against storing every view.
//   cslf_pack_bench [N W [threads [scene [CAPTURE_DIR]]]]   (default 8 64, all threads, glossy)
// With CAPTURE_DIR it also writes the light field there as a capture (half EXRs + manifest),
// for timing cslf-pack on it.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cslf/analytic_scene.h"
#include "cslf/capture_reader.h"
#include "cslf/light_field_file.h"
#include "cslf/metrics.h"

using namespace cslf;

namespace {
Image asImage(const LightField& lf) {
    const int w = lf.spatial();
    const int views = viewCount(lf.resolution());
    Image img(w, w * views);
    for (int g = 0; g < views; ++g) {
        const auto v = lf.view(viewOfGlobalIndex(g, lf.resolution()));
        std::copy(v.begin(), v.end(), img.pixels.begin() + std::ptrdiff_t(g) * w * w);
    }
    return img;
}
}  // namespace

int main(int argc, char** argv) {
    const int n = argc > 2 ? std::atoi(argv[1]) : 8;
    const int w = argc > 2 ? std::atoi(argv[2]) : 64;
    const int threads = argc > 3 ? std::atoi(argv[3]) : 0;
    const std::string sceneName = argc > 4 ? argv[4] : "glossy";
    const auto scene = makeAnalyticScene(sceneName);
    const LightField lf = captureAnalytic(*scene, scene->box(), {n, w});
    if (argc > 5) writeCapture(argv[5], lf);
    const Image ref = asImage(lf);
    const double mpix = double(lf.texelCount()) / 1e6;
    std::printf("scene %s N=%d W=%d: %d views, %.2f Mpixel, threads %d\n", sceneName.c_str(), n, w,
                viewCount(lf.resolution()), mpix, threads);
    std::printf("%-22s %10s %12s %9s %10s %7s %7s %10s\n", "codec", "encode s", "Mpixel/s",
                "PSNR dB", "bytes", "stored", "empty", "saved");
    struct Run {
        Codec codec;
        Bc1Encoder enc;
    };
    for (Run r : {Run{Codec::Rgba16f, Bc1Encoder::Squish}, Run{Codec::Rgba8, Bc1Encoder::Squish},
                  Run{Codec::Bc1, Bc1Encoder::Squish}, Run{Codec::Bc1, Bc1Encoder::SquishIter},
                  Run{Codec::Bc1, Bc1Encoder::Stb}}) {
        EncodeOptions o;
        o.codec = r.codec;
        o.threads = threads;
        o.bc1 = r.enc;
        const auto t0 = std::chrono::steady_clock::now();
        const LightFieldFile f = encodeViews(
            lf.box(), lf.resolution(), o, [&](int g, std::span<glm::vec4> rgba, std::span<float>) {
                const auto v = lf.view(viewOfGlobalIndex(g, lf.resolution()));
                std::copy(v.begin(), v.end(), rgba.begin());
            });
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::size_t bytes = serializeLightFieldFile(f).size();
        const double db = psnr(ref, asImage(decodeLightField(f)));
        std::string name(codecName(r.codec));
        if (r.codec == Codec::Bc1) name += " (" + std::string(bc1EncoderName(r.enc)) + ")";
        const std::uint64_t dense = denseFileSize(f.res, f.codec, f.depthResolution);
        std::printf("%-22s %10.3f %12.2f %9.2f %10zu %7d %7d %10llu\n", name.c_str(), s, mpix / s,
                    db, bytes, f.storedViews(), f.views() - f.storedViews(),
                    static_cast<unsigned long long>(dense - bytes));
    }
    return 0;
}
