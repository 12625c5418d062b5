// cslf-compare: PSNR and SSIM of images against a reference (lib/include/cslf/metrics.h: sRGB
// display values, Wang et al. SSIM), as JSON lines. Premultiplied RGBA inputs are composited
// over the background first, as the light field's renders are.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cslf/image.h"
#include "cslf/metrics.h"

int main(int argc, char** argv) {
    CLI::App app{"cslf-compare: PSNR/SSIM of images against a reference image"};
    std::string reference;
    std::vector<std::string> images;
    std::vector<float> background{0.0f, 0.0f, 0.0f};
    app.add_option("reference", reference, "reference image (EXR, PNG, ...)")->required()->check(CLI::ExistingFile);
    app.add_option("images", images, "images to measure")->required()->check(CLI::ExistingFile);
    app.add_option("--background", background, "background r,g,b for premultiplied inputs")->delimiter(',')->expected(3);
    CLI11_PARSE(app, argc, argv);
    try {
        const auto composite = [&](cslf::Image im) {
            for (glm::vec4& p : im.pixels) {
                p = glm::vec4(glm::vec3(p) + (1.0f - p.a) * glm::vec3(background[0], background[1], background[2]), 1.0f);
            }
            return im;
        };
        const cslf::Image ref = composite(cslf::readImage(reference));
        for (const std::string& file : images) {
            const cslf::Image im = composite(cslf::readImage(file));
            const double p = cslf::psnr(im, ref);  // +inf for identical images: JSON has no inf
            std::printf("{\"image\": \"%s\", \"psnr_db\": %s, \"ssim\": %.5f}\n", file.c_str(),
                        std::isfinite(p) ? std::to_string(p).c_str() : "null", cslf::ssim(im, ref));
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cslf-compare: %s\n", e.what());
        return 1;
    }
    return 0;
}
