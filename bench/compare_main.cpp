// cslf-compare: PSNR and SSIM of images against a reference (lib/include/cslf/metrics.h: sRGB
// display values, Wang et al. SSIM), as JSON lines. Premultiplied RGBA inputs are composited
// over the background first, as the light field's renders are. With --covered-in RENDER, only
// the pixels that RENDER covers count (alpha >= -0.5, docs/conventions.md): the error of one
// light field where another one answers.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cslf/image.h"
#include "cslf/error.h"
#include "cslf/metrics.h"
#include "cslf/reference_renderer.h"

int main(int argc, char** argv) {
    CLI::App app{"cslf-compare: PSNR/SSIM of images against a reference image"};
    std::string reference;
    std::vector<std::string> images;
    std::vector<float> background{0.0f, 0.0f, 0.0f};
    std::string coveredIn;
    app.add_option("reference", reference, "reference image (EXR, PNG, ...)")->required()->check(CLI::ExistingFile);
    app.add_option("images", images, "images to measure")->required()->check(CLI::ExistingFile);
    app.add_option("--background", background, "background r,g,b for premultiplied inputs")->delimiter(',')->expected(3);
    app.add_option("--covered-in", coveredIn, "count only the pixels this render covers")->check(CLI::ExistingFile);
    CLI11_PARSE(app, argc, argv);
    try {
        const auto composite = [&](cslf::Image im) {
            for (glm::vec4& p : im.pixels) {
                p = glm::vec4(glm::vec3(p) + (1.0f - p.a) * glm::vec3(background[0], background[1], background[2]), 1.0f);
            }
            return im;
        };
        const cslf::Image ref = composite(cslf::readImage(reference));
        std::vector<bool> include(ref.pixels.size(), true);
        if (!coveredIn.empty()) {
            const cslf::Image mask = cslf::readImage(coveredIn);
            if (mask.pixels.size() != include.size()) throw cslf::Error(coveredIn + ": size differs from the reference's");
            for (std::size_t k = 0; k < include.size(); ++k) include[k] = !cslf::isUncovered(mask.pixels[k]);
        }
        for (const std::string& file : images) {
            const cslf::Image im = composite(cslf::readImage(file));
            const double p = cslf::psnr(im, ref, include);  // +inf if identical: JSON has no inf
            std::printf("{\"image\": \"%s\", \"psnr_db\": %s, \"ssim\": %.5f}\n", file.c_str(),
                        std::isfinite(p) ? std::to_string(p).c_str() : "null", cslf::ssim(im, ref));
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cslf-compare: %s\n", e.what());
        return 1;
    }
    return 0;
}
