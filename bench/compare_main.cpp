// cslf-compare: the error of images against a reference (lib/include/cslf/metrics.h: sRGB
// display values, Wang et al. SSIM), as JSON lines. Premultiplied RGBA inputs are composited
// over the background first, as the light field's renders are (their alpha, the coverage, is
// kept). With --covered-in RENDER, only the pixels that RENDER covers count (alpha >= -0.5,
// docs/conventions.md): the error of one light field where another one answers.
// When the reference has a Z channel (a truth render, `./cslf truth`: the ray distance), each
// line also gives the error over the objects' pixels, over the edge band of the reference's
// depth and the share of background pixels where the image draws something (phantoms);
// --error-pictures DIR writes DIR/<image>_error.png: reference | image | 4 x |difference|.
// With a view transform (--view-transform, ..., docs/conventions.md "View transforms") each line
// also gives display_psnr_db and display_ssim: PSNR and SSIM of both images through it, what
// the artist sees.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cslf/colour_choice.h"
#include "cslf/colour_flags.h"
#include "cslf/image.h"
#include "cslf/error.h"
#include "cslf/metrics.h"
#include "cslf/reference_renderer.h"

namespace {
std::string number(double v, const char* format = "%.6f") {  // JSON has no inf or NaN
    if (!std::isfinite(v)) return "null";
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}
}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"cslf-compare: PSNR/SSIM (and, against a truth with depth, object, edge-band and phantom errors) "
                 "of images against a reference image"};
    std::string reference;
    std::vector<std::string> images;
    std::vector<float> background{0.0f, 0.0f, 0.0f};
    std::string coveredIn;
    std::string errorPictures;
    app.add_option("reference", reference, "reference image (EXR, PNG, ...)")->required()->check(CLI::ExistingFile);
    app.add_option("images", images, "images to measure")->required()->check(CLI::ExistingFile);
    app.add_option("--background", background, "background r,g,b for premultiplied inputs")->delimiter(',')->expected(3);
    app.add_option("--covered-in", coveredIn, "count only the pixels this render covers")->check(CLI::ExistingFile);
    app.add_option("--error-pictures", errorPictures,
                   "write FOLDER/<image>_error.png: reference | image | 4 x |difference| (sRGB)");
    cslf::ColourFlags colour;
    cslf::addColourFlags(app, colour);
    CLI11_PARSE(app, argc, argv);
    try {
        const std::optional<cslf::DisplayTransform> transform =
            cslf::chooseDisplayTransform(colour, nullptr, "cslf-compare", stderr);
        const auto composite = [&](cslf::Image im) {
            for (glm::vec4& p : im.pixels) {
                p = glm::vec4(glm::vec3(p) + (1.0f - p.a) * glm::vec3(background[0], background[1], background[2]), p.a);
            }
            return im;
        };
        const cslf::Image ref = composite(cslf::readImage(reference));
        const std::optional<cslf::Image> refShown =
            transform ? std::optional(transform->apply(ref)) : std::nullopt;
        const bool depth = cslf::hasChannel(reference, "Z");
        const std::vector<float> refDepth = depth ? cslf::readChannel(reference, "Z") : std::vector<float>{};
        std::vector<bool> include(ref.pixels.size(), true);
        if (!coveredIn.empty()) {
            const cslf::Image mask = cslf::readImage(coveredIn);
            if (mask.pixels.size() != include.size()) throw cslf::Error(coveredIn + ": size differs from the reference's");
            for (std::size_t k = 0; k < include.size(); ++k) include[k] = !cslf::isUncovered(mask.pixels[k]);
        }
        if (!errorPictures.empty()) std::filesystem::create_directories(errorPictures);
        for (const std::string& file : images) {
            const cslf::Image im = composite(cslf::readImage(file));
            if (im.width != ref.width || im.height != ref.height) throw cslf::Error(file + ": size differs from the reference's");
            std::string line = "{\"image\": \"" + file + "\", \"psnr_db\": " + number(cslf::psnr(im, ref, include)) +
                               ", \"ssim\": " + number(cslf::ssim(im, ref), "%.5f");
            if (refShown) {
                const cslf::Image shown = transform->apply(im);
                line += ", \"display_psnr_db\": " + number(cslf::displayPsnr(shown, *refShown)) +
                        ", \"display_ssim\": " +
                        number(cslf::displaySsim(shown, *refShown), "%.5f");
            }
            if (depth) {
                const cslf::ImageErrors e = cslf::measureErrors(im, ref, refDepth);
                line += ", \"object_psnr_db\": " + number(e.objectPsnr) + ", \"edge_psnr_db\": " + number(e.edgePsnr) +
                        ", \"phantom_share\": " + number(e.phantomShare) +
                        ", \"hole_share\": " + number(e.holeShare) +
                        ", \"object_pixels\": " + std::to_string(e.objectPixels) +
                        ", \"edge_pixels\": " + std::to_string(e.edgePixels) +
                        ", \"background_pixels\": " + std::to_string(e.backgroundPixels);
            }
            if (!errorPictures.empty()) {
                const std::filesystem::path png =
                    std::filesystem::path(errorPictures) / (std::filesystem::path(file).stem().string() + "_error.png");
                cslf::writePng(png, cslf::errorPicture(im, ref));
                line += ", \"error_picture\": \"" + png.string() + "\"";
            }
            std::printf("%s}\n", line.c_str());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "cslf-compare: %s\n", e.what());
        return 1;
    }
    return 0;
}
