// The shader against the CPU reference, pixel for pixel, per mode (the paper's and the
// depth-corrected ones), on analytic light fields and the hard cases: axis-aligned, edge and corner
// eyes, far and near eyes, an off-origin box.
#include <cmath>
#include <cstdio>
#include <memory>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include "cslf/analytic_hard_cases.h"
#include "cslf/analytic_scene.h"
#include "cslf/error.h"
#include "cslf/image.h"
#include "cslf/ray_coords.h"
#include "cslf/reference_renderer.h"
#include "egl_context.h"
#include "gpu_environment.h"
#include "image_compare.h"
#include "light_field_renderer.h"

namespace cslf {
namespace {

const glm::vec3 kBackground(0.05f, 0.1f, 0.2f);

class GpuVsCpu : public ::testing::Test {
protected:
    static void SetUpTestSuite() { context_ = std::make_unique<EglContext>(); }
    static void TearDownTestSuite() { context_.reset(); }
    static std::unique_ptr<EglContext> context_;
};
std::unique_ptr<EglContext> GpuVsCpu::context_;

// Pixels on the box's outline: the pixel's ray and a 4-neighbour's disagree on hitting the
// box, so pixel coverage there is the rasteriser's call (the top-left rule), not the math's.
bool onBoxOutline(const Camera& c, const Box& box, int x, int y) {
    const auto hits = [&](int px, int py) {
        return classifyRay(c.eye - box.center, c.rayDirection(px, py), box.halfExtents).kind ==
               RayClass::Hit;
    };
    const bool h = hits(x, y);
    return hits(x - 1, y) != h || hits(x + 1, y) != h || hits(x, y - 1) != h || hits(x, y + 1) != h;
}

using test::ImageComparison;
using test::ImageTolerance;

constexpr double kPixelTolerance = 4e-3;
constexpr double kFlippedShare = 0.005;  // of pixels allowed over the tolerance
constexpr double kCrackError = 0.1;      // no pixel off the outline may be off by this (a crack)
// The depth-corrected modes make discrete choices per tap (which depth texel, which side of
// the depth tolerance, which side of the weighted majority). At an exact tie float and double
// may choose differently, and the pixel then shows another surface's colour: a handful of
// pixels with an axis-aligned eye, where ties are common. This bounds how many may.
constexpr double kDepthChoiceShare = 0.001;

// Within the threshold but for rare flips, no pixel over it by a crack's error.
ImageTolerance flipsOnly(double threshold) {
    ImageTolerance t;
    t.failThreshold = threshold;
    t.failShare = kFlippedShare;
    return t;
}

// What a mode must meet: flipsOnly and no cracks (for the depth-corrected modes: rare flips of
// a choice, counted by kDepthChoiceShare).
ImageTolerance modeTolerance(Interp mode, double threshold = kPixelTolerance) {
    ImageTolerance t = flipsOnly(threshold);
    t.hardFail = kCrackError;
    t.hardFailShare = needsDepth(mode) ? kDepthChoiceShare : 0.0;
    return t;
}

// The GPU's image against the CPU reference's, the image border and the box's outline left
// out; a failure leaves both images and their difference in the test artifacts.
ImageComparison expectAgrees(const std::string& what, const Image& gpu, const Image& cpu,
                             const Camera& c, const Box& box, const ImageTolerance& t) {
    const auto borderOrOutline = [&](int x, int y) {
        return x == 0 || y == 0 || x == c.width - 1 || y == c.height - 1 ||
               onBoxOutline(c, box, x, y);
    };
    ImageComparison r;
    EXPECT_TRUE(test::imagesMatch(what, cpu, gpu, t, borderOrOutline, &r));
    return r;
}

std::string layoutName(GpuLayout layout) { return layout == GpuLayout::Atlas ? "atlas" : "volume"; }

void expectAgreement(const std::string& sceneName, Resolution res, const Camera& camera,
                     const std::string& label) {
    const auto scene = makeAnalyticScene(sceneName);
    const LightField lf = captureAnalytic(*scene, scene->box(), res);
    for (GpuLayout layout : {GpuLayout::Atlas, GpuLayout::Volume}) {
        const GpuLightField gpuLf(lf, layout);
        const std::string what = label + (layout == GpuLayout::Atlas ? "/atlas" : "/volume");
        LightFieldRenderer renderer;
        OffscreenTarget target(camera.width, camera.height);
        for (Interp mode : kEveryInterp) {
            target.bind();
            ASSERT_TRUE(renderer.draw(gpuLf, camera, mode, kBackground));
            const Image gpu = target.read();
            const Image cpu = renderReference(lf, camera, mode, kBackground).image;
            const ImageComparison r = expectAgrees(what + "_" + std::string(interpName(mode)), gpu,
                                                   cpu, camera, lf.box(), modeTolerance(mode));
            std::printf(
                "%-14s %-5s compared %5d px, max error %.2e, %d over %.0e, %d non-finite, "
                "%d at or over %.0e\n",
                what.c_str(), std::string(interpName(mode)).c_str(), r.compared, r.maxError,
                r.failed, kPixelTolerance, r.nonFinite, r.hardFailed, kCrackError);
            EXPECT_GT(r.compared, camera.width * camera.height / 10) << what;
        }
    }
}

Camera lookingAt(glm::dvec3 eye, glm::dvec3 target, double fovDeg, int size = 96) {
    Camera c;
    c.eye = eye;
    c.target = target;
    c.fovDeg = fovDeg;
    c.width = c.height = size;
    if (glm::length(glm::cross(target - eye, c.up)) < 1e-9 * glm::length(target - eye)) {
        c.up = {0, 1, 0};
    }
    return c;
}

TEST_F(GpuVsCpu, NovelView) {
    expectAgreement("glossy", {6, 24}, lookingAt({3.1, -2.4, 1.3}, {0, 0, 0}, 45), "novel");
}

// A shifted (off-axis) camera sees exactly one half of a camera twice as wide: shift.x = 1
// moves the image by half its width, so its pixel i is the wide camera's pixel W + i. Held on
// the GPU and the CPU, and the GPU against the CPU for the shifted camera itself.
TEST_F(GpuVsCpu, ShiftedCameraIsTheMatchingHalfOfAWiderOne) {
    const auto scene = makeAnalyticScene("glossy");
    const LightField lf = captureAnalytic(*scene, scene->box(), {6, 24});
    const GpuLightField gpuLf(lf, GpuLayout::Atlas);
    LightFieldRenderer renderer;
    Camera wide = lookingAt({3.1, -2.4, 1.3}, {0, 0, 0}, 45);
    wide.width = 2 * wide.height;
    for (const glm::dvec2 shift : {glm::dvec2(1.0, 0.0), glm::dvec2(-1.0, 0.0)}) {
        Camera half = wide;
        half.width = wide.width / 2;
        half.shift = shift;
        const int x0 = shift.x > 0 ? half.width : 0;
        OffscreenTarget wideTarget(wide.width, wide.height), halfTarget(half.width, half.height);
        wideTarget.bind();
        ASSERT_TRUE(renderer.draw(gpuLf, wide, Interp::BLI, kBackground));
        const Image gpuWide = wideTarget.read();
        halfTarget.bind();
        ASSERT_TRUE(renderer.draw(gpuLf, half, Interp::BLI, kBackground));
        const Image gpuHalf = halfTarget.read();
        const Image cpuWide = renderReference(lf, wide, Interp::BLI, kBackground).image;
        const Image cpuHalf = renderReference(lf, half, Interp::BLI, kBackground).image;
        double gpuMax = 0.0, cpuMax = 0.0;
        for (int y = 0; y < half.height; ++y) {
            for (int x = 0; x < half.width; ++x) {
                const glm::vec4 dg = glm::abs(gpuHalf.at(x, y) - gpuWide.at(x0 + x, y));
                const glm::vec4 dc = glm::abs(cpuHalf.at(x, y) - cpuWide.at(x0 + x, y));
                gpuMax =
                    std::max<double>(gpuMax, std::max(std::max(dg.r, dg.g), std::max(dg.b, dg.a)));
                cpuMax =
                    std::max<double>(cpuMax, std::max(std::max(dc.r, dc.g), std::max(dc.b, dc.a)));
            }
        }
        // The same rays up to rounding (the CPU in double); the GPU rasterises the box
        // outline of each frustum on its own, so its outline pixels may differ.
        EXPECT_LT(cpuMax, 1e-5) << shift.x;
        EXPECT_LT(gpuMax, kPixelTolerance) << shift.x;
        const ImageComparison outline =
            expectAgrees(shift.x > 0 ? "shifted_right" : "shifted_left", gpuHalf, cpuHalf, half,
                         lf.box(), modeTolerance(Interp::BLI));
        EXPECT_GT(outline.compared, half.width * half.height / 10);
        std::printf(
            "shift %+.0f: CPU half against wide max %.2e, GPU %.2e; GPU against CPU max %.2e\n",
            shift.x, cpuMax, gpuMax, outline.maxError);
    }
}

TEST_F(GpuVsCpu, AxisAlignedEye) {
    expectAgreement("matte", {5, 20}, lookingAt({0, -4, 0}, {0, 0, 0}, 50), "axis");
    expectAgreement("matte", {5, 20}, lookingAt({0, 0, 4}, {0, 0, 0}, 50), "axis-top");
}

TEST_F(GpuVsCpu, EyeOnAnEdgesExtensionAndACornersDiagonal) {
    expectAgreement("matte", {5, 20}, lookingAt({3, 3, 0}, {0, 0, 0}, 50), "edge");
    expectAgreement("matte", {5, 20}, lookingAt({-2.5, 2.5, 2.5}, {0, 0, 0}, 55), "corner");
}

TEST_F(GpuVsCpu, FarEye) {
    // A million box sizes away, with a field of view that the box just fills.
    const glm::dvec3 eye = 1e6 * glm::normalize(glm::dvec3(1.0, -0.7, 0.4));
    const double fov = glm::degrees(2.0 * std::atan(1.9 / glm::length(eye)));
    expectAgreement("matte", {5, 20}, lookingAt(eye, {0, 0, 0}, fov), "far");
}

TEST_F(GpuVsCpu, NearEye) {
    // A micrometre in front of face -Y, looking in with a wide lens. Every ray enters within
    // a micrometre of the eye, so the eye sits off the exact half-way points between samples
    // (u = 0.65, v = 0.615 at N = 5), where nearest-neighbour choice is a tie for all pixels.
    expectAgreement("matte", {5, 20}, lookingAt({0.3, -1.0 - 1e-6, 0.23}, {0.2, 0, 0.1}, 100),
                    "near");
}

// Per-face sample grids (a rectangular box, grids proportional to its sides: 2 x 2 on +-X,
// 6 x 2 on +-Y and +-Z): both layouts, every mode, a novel view and an axis-aligned one. The
// axis-aligned eye is off the box's diagonal planes: on them (y = +-z here, hy = hz) whole
// pixel lines leave exactly through an edge, and float and double may pick its two faces
// differently (the tie rule of docs/conventions.md, decided by rounding).
TEST_F(GpuVsCpu, PerFaceSampleGrids) {
    const auto scene = makeAnalyticScene("glossy-wide");
    const Resolution res = withFaceSamples(proportionalFaceSamples(scene->box(), 6), 16);
    ASSERT_EQ(res.samples(0), glm::ivec2(2, 2));
    ASSERT_EQ(res.samples(2), glm::ivec2(6, 2));
    ASSERT_EQ(res.samples(5), glm::ivec2(6, 2));
    expectAgreement("glossy-wide", res, lookingAt({2.2, -4.6, 1.6}, {0, 0, -0.1}, 55), "grids");
    expectAgreement("glossy-wide", res, lookingAt({6.0, 0.2, -0.15}, {0, 0.2, -0.15}, 40),
                    "grids-axis");
}

TEST_F(GpuVsCpu, OffOriginBox) {
    const glm::dvec3 centre(1000.0, -2000.0, 500.0);
    expectAgreement("glossy-offset", {5, 20},
                    lookingAt(centre + glm::dvec3(-2.8, -2.2, 1.5), centre, 50), "offset");
}

// Draws each mode from a packed file in each layout that can hold it, and hands the GPU's
// image and the CPU reference's rendering of the file's own decode to check.
template <typename Check>
void forEachLayoutAndMode(const LightFieldFile& file, const Camera& camera,
                          std::span<const Interp> modes, const Check& check) {
    const LightField decoded = decodeLightField(file);
    for (GpuLayout layout : {GpuLayout::Atlas, GpuLayout::Volume}) {
        if (layout == GpuLayout::Volume &&
            (isBlockCodec(file.codec) || file.colourEncoding == ColourEncoding::Log2)) {
            continue;  // the atlas only (GpuLightField)
        }
        const GpuLightField gpuLf(file, layout);
        LightFieldRenderer renderer;
        OffscreenTarget target(camera.width, camera.height);
        for (Interp mode : modes) {
            target.bind();
            ASSERT_TRUE(renderer.draw(gpuLf, camera, mode, kBackground));
            check(layout, mode, target.read(), renderReference(decoded, camera, mode, kBackground));
        }
    }
}

// A packed light field: the GPU samples the payload as stored (BC1 decoded by the GPU), the
// CPU reference renders the packer's own decode of it. They differ by how each rounds BC1's
// palette and the sRGB decode (the GPU may filter before or after it), by up to about two
// 8-bit codes in linear units: 2/255 more than the filter tolerance.
TEST_F(GpuVsCpu, PackedFilesAgreeWithTheirCpuDecode) {
    const auto scene = makeAnalyticScene("glossy");
    const LightField lf = captureAnalytic(*scene, scene->box(), {5, 20});
    const Camera camera = lookingAt({2.7, -2.6, 1.1}, {0, 0, 0}, 45);
    for (Codec codec : {Codec::Rgba8, Codec::Bc1, Codec::Rgba16f}) {
        const LightFieldFile file = encodeLightField(lf, codec);
        forEachLayoutAndMode(
            file, camera, kEveryInterp,
            [&](GpuLayout layout, Interp mode, const Image& gpu, const Rendering& cpu) {
                const ImageComparison r =
                    expectAgrees(std::string(codecName(codec)) + "_" + layoutName(layout) + "_" +
                                     std::string(interpName(mode)),
                                 gpu, cpu.image, camera, lf.box(),
                                 modeTolerance(mode, kPixelTolerance + 2.0 / 255.0));
                std::printf("%-8s %-6s %-5s compared %5d px, max error %.2e, %d over tolerance\n",
                            std::string(codecName(codec)).c_str(), layoutName(layout).c_str(),
                            std::string(interpName(mode)).c_str(), r.compared, r.maxError,
                            r.failed);
            });
    }
}

// Log2 codes (docs/format.md, version 6) of a light field 8 times as bright, highlights up to
// about 10: the shader decodes every texel before the bilinear weights, as the CPU decode does.
// rgba8 agrees to float rounding. BC1's palette thirds are the GPU decoder's own rounding (a
// GPU may truncate where the CPU rounds to nearest): one code apart, 2^(12/255) - 1 of the
// value.
TEST_F(GpuVsCpu, Log2CodesAgreeWithTheirCpuDecode) {
    const auto scene = makeAnalyticScene("glossy");
    LightField lf = captureAnalytic(*scene, scene->box(), {5, 20});
    for (int g = 0; g < viewCount(lf.resolution()); ++g) {
        for (glm::vec4& p : lf.view(viewOfGlobalIndex(g, lf.resolution()))) {
            p = glm::vec4(glm::vec3(p) * 8.0f, p.a);
        }
    }
    const Camera camera = lookingAt({2.7, -2.6, 1.1}, {0, 0, 0}, 45);
    const Interp modes[] = {Interp::NNI, Interp::BLI, Interp::CBSI, Interp::DBLI, Interp::EBLI};
    for (Codec codec : {Codec::Rgba8, Codec::Bc1}) {
        const LightFieldFile file = encodeLightField(
            lf, codec, 0, DepthCodec::Bc4, ColourEncoding::Log2, log2RangeForWhite(16.0f));
        forEachLayoutAndMode(
            file, camera, modes,
            [&](GpuLayout, Interp mode, const Image& gpu, const Rendering& cpu) {
                // relative: the error of a code grows with its value
                Image g = gpu, c = cpu.image;
                float brightest = 0.0f;
                for (std::size_t k = 0; k < g.pixels.size(); ++k) {
                    for (int ch = 0; ch < 3; ++ch) {
                        brightest = std::max(brightest, c.pixels[k][ch]);
                        const float scale = 1.0f / std::max(1.0f, c.pixels[k][ch]);
                        g.pixels[k][ch] *= scale;
                        c.pixels[k][ch] *= scale;
                    }
                }
                const double oneCode = std::exp2(12.0 / 255.0) - 1.0;
                const ImageComparison r = expectAgrees(
                    "log2_" + std::string(codecName(codec)) + "_" + std::string(interpName(mode)),
                    g, c, camera, lf.box(),
                    modeTolerance(mode, kPixelTolerance + (codec == Codec::Bc1 ? oneCode : 0.0)));
                std::printf(
                    "log2 %-6s %-5s compared %5d px, brightest %.2f, max relative error %.2e, "
                    "%d over tolerance\n",
                    std::string(codecName(codec)).c_str(), std::string(interpName(mode)).c_str(),
                    r.compared, brightest, r.maxError, r.failed);
                EXPECT_GT(brightest, 4.0f);
            });
    }
}

// BC4 depth (docs/format.md, version 4): the shader decodes the blocks itself, as the CPU
// does, so every depth-reading mode agrees with the CPU reference on the file's own decode.
TEST_F(GpuVsCpu, Bc4DepthAgreesWithItsCpuDecode) {
    const auto scene = makeAnalyticScene("glossy");
    const LightField lf = captureAnalytic(*scene, scene->box(), {5, 20});
    const Camera camera = lookingAt({2.7, -2.6, 1.1}, {0, 0, 0}, 45);
    const Interp modes[] = {Interp::DNNI, Interp::DBLI, Interp::DCBSI, Interp::EBLI};
    for (Codec codec : {Codec::Rgba8, Codec::Bc1}) {
        const LightFieldFile file = encodeLightField(lf, codec, 0, DepthCodec::Bc4);
        ASSERT_EQ(file.depthCodec, DepthCodec::Bc4);
        forEachLayoutAndMode(
            file, camera, modes,
            [&](GpuLayout layout, Interp mode, const Image& gpu, const Rendering& cpu) {
                const ImageComparison r =
                    expectAgrees("bc4_depth_" + std::string(codecName(codec)) + "_" +
                                     layoutName(layout) + "_" + std::string(interpName(mode)),
                                 gpu, cpu.image, camera, lf.box(),
                                 modeTolerance(mode, kPixelTolerance + 2.0 / 255.0));
                std::printf(
                    "bc4 depth %-6s %-6s %-5s compared %5d px, max error %.2e, %d over tolerance, "
                    "%d cracks\n",
                    std::string(codecName(codec)).c_str(), layoutName(layout).c_str(),
                    std::string(interpName(mode)).c_str(), r.compared, r.maxError, r.failed,
                    r.hardFailed);
            });
    }
}

// EBLI's hard cases (tests/core/edge_aware_hard_cases_test.cpp: a wall through a slit one
// column of samples sees it through, a grazing top, a mirror, the sliver beside a wall seen
// edge-on), packed as cslf-pack packs a capture (BC4 depth at W/2): the shader makes the same
// choices as the CPU reference there.
TEST_F(GpuVsCpu, EdgeAwareHardCases) {
    const Interp modes[] = {Interp::DBLI, Interp::EBLI};
    for (const std::string& name : hardCaseSceneNames()) {
        const auto scene = makeHardCaseScene(name);
        const LightFieldFile file =
            packAnalytic(*scene, hardCaseResolution(name), Codec::Rgba16f, 2, DepthCodec::Bc4);
        const Camera camera = hardCaseCamera(name, 96);
        const auto check = [&](GpuLayout layout, Interp mode, const Image& gpu,
                               const Rendering& cpu) {
            const ImageComparison r =
                expectAgrees(name + "_" + layoutName(layout) + "_" + std::string(interpName(mode)),
                             gpu, cpu.image, camera, scene->box(),
                             modeTolerance(mode, kPixelTolerance + 2.0 / 255.0));
            std::printf(
                "%-11s %-6s %-5s compared %5d px, max error %.2e, %d over tolerance, "
                "%d cracks\n",
                name.c_str(), layoutName(layout).c_str(), std::string(interpName(mode)).c_str(),
                r.compared, r.maxError, r.failed, r.hardFailed);
        };
        forEachLayoutAndMode(file, camera, modes, check);
    }
}

// A packed file on per-face grids (and so sparse: the wide scene's views past its floor see
// nothing): the file's atlas and its re-tiled volume against the CPU decode.
TEST_F(GpuVsCpu, PackedFilesOnPerFaceGrids) {
    const auto scene = makeAnalyticScene("glossy-wide");
    const Resolution res = withFaceSamples(proportionalFaceSamples(scene->box(), 5), 16);
    const LightFieldFile file =
        encodeLightField(captureAnalytic(*scene, scene->box(), res), Codec::Rgba8);
    ASSERT_FALSE(file.res.uniform());
    const Camera camera = lookingAt({-2.9, -4.1, 2.0}, {0, 0, -0.2}, 60);
    forEachLayoutAndMode(
        file, camera, kEveryInterp,
        [&](GpuLayout layout, Interp mode, const Image& gpu, const Rendering& cpu) {
            const ImageComparison r = expectAgrees(
                "grids_rgba8_" + layoutName(layout) + "_" + std::string(interpName(mode)), gpu,
                cpu.image, camera, file.box, modeTolerance(mode, kPixelTolerance + 2.0 / 255.0));
            std::printf(
                "grids rgba8 %-6s %-5s compared %5d px, max error %.2e, %d over tolerance\n",
                layoutName(layout).c_str(), std::string(interpName(mode)).c_str(), r.compared,
                r.maxError, r.failed);
        });
}

// Empty views (not stored; the matte scene has whole views that see nothing) and missing
// views (not captured): the shader maps views to slots through the view table, and marks a
// pixel whose nearest angular sample's view is missing as uncovered (background, alpha -1),
// as the CPU reference does. Missing here: the views of pair (-Y, +Y) with i < 2, so the
// coverage edge runs through the image between samples 1 and 2.
TEST_F(GpuVsCpu, SparseFilesAndMissingViewsAgreeUncoveredPixelsIncluded) {
    const auto scene = makeAnalyticScene("matte");
    const Resolution res{5, 20};
    const LightField lf = captureAnalytic(*scene, scene->box(), res);
    const int missingPair = facePairIndex(3, 2);
    const auto captured = [&](int g) { return !(g / 25 == missingPair && g % 5 < 2); };
    const Camera camera = lookingAt({0.4, -3.6, 0.5}, {0, 0, 0}, 50);
    for (Codec codec : {Codec::Rgba8, Codec::Bc1, Codec::Rgba16f}) {
        EncodeOptions o;
        o.codec = codec;
        o.captured = captured;
        const LightFieldFile file =
            encodeViews(lf.box(), res, o, [&](int g, std::span<glm::vec4> rgba, std::span<float>) {
                const auto v = lf.view(viewOfGlobalIndex(g, res));
                std::copy(v.begin(), v.end(), rgba.begin());
            });
        int empty = 0, missing = 0;
        for (int g = 0; g < file.views(); ++g) {
            empty += file.viewState(g) == ViewState::Empty;
            missing += file.viewState(g) == ViewState::Missing;
        }
        EXPECT_GT(empty, 0) << codecName(codec);
        EXPECT_EQ(missing, 10);
        forEachLayoutAndMode(
            file, camera, kAllInterps,
            [&](GpuLayout layout, Interp mode, const Image& gpu, const Rendering& cpu) {
                int gpuUncovered = 0;
                for (const glm::vec4& p : gpu.pixels) gpuUncovered += isUncovered(p);
                const ImageComparison r = expectAgrees(
                    "sparse_" + std::string(codecName(codec)) + "_" + layoutName(layout) + "_" +
                        std::string(interpName(mode)),
                    gpu, cpu.image, camera, lf.box(), flipsOnly(kPixelTolerance + 2.0 / 255.0));
                std::printf(
                    "sparse %-8s %-6s %-4s %4d stored, %d empty, %d uncovered px (gpu %d), "
                    "max error %.2e, %d over tolerance\n",
                    std::string(codecName(codec)).c_str(), layoutName(layout).c_str(),
                    std::string(interpName(mode)).c_str(), file.storedViews(), empty,
                    cpu.uncoveredPixels, gpuUncovered, r.maxError, r.failed);
                EXPECT_GT(cpu.uncoveredPixels, camera.width * camera.height / 40);
                EXPECT_LE(std::abs(gpuUncovered - cpu.uncoveredPixels), kFlippedShare * r.compared);
            });
    }
}

// The same from an in-memory light field, whose missing views the upload also marks.
TEST_F(GpuVsCpu, InMemoryMissingViewsAreUncoveredToo) {
    const auto scene = makeAnalyticScene("matte");
    LightField lf = captureAnalytic(*scene, scene->box(), {5, 20});
    for (int i = 0; i < 2; ++i) {
        for (int j = 0; j < 5; ++j) lf.setViewState({3, i, j, 2}, ViewState::Missing);
    }
    const Camera camera = lookingAt({0.4, -3.6, 0.5}, {0, 0, 0}, 50);
    for (GpuLayout layout : {GpuLayout::Atlas, GpuLayout::Volume}) {
        const GpuLightField gpuLf(lf, layout);
        LightFieldRenderer renderer;
        OffscreenTarget target(camera.width, camera.height);
        for (Interp mode : {Interp::NNI, Interp::BLI, Interp::CBSI}) {
            target.bind();
            ASSERT_TRUE(renderer.draw(gpuLf, camera, mode, kBackground));
            const Rendering cpu = renderReference(lf, camera, mode, kBackground);
            ImageTolerance t = flipsOnly(kPixelTolerance);
            t.allowNonFinite = true;
            expectAgrees(layoutName(layout) + "_" + std::string(interpName(mode)), target.read(),
                         cpu.image, camera, lf.box(), t);
            EXPECT_GT(cpu.uncoveredPixels, 0);
        }
    }
}

TEST_F(GpuVsCpu, DepthCorrectedModesWithoutDepthSayWhatIsMissing) {
    const LightField lf(Box{}, {2, 4});  // no depth
    const GpuLightField gpuLf(lf, GpuLayout::Atlas);
    LightFieldRenderer renderer;
    const Camera c = lookingAt({0, -4, 0}, {0, 0, 0}, 40, 16);
    OffscreenTarget target(c.width, c.height);
    target.bind();
    try {
        renderer.draw(gpuLf, c, Interp::DBLI, kBackground);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(),
                     "DBLI needs the light field's depth, and it has none "
                     "(pack with --depth full, half or quarter)");
    }
    EXPECT_TRUE(renderer.draw(gpuLf, c, Interp::BLI, kBackground));
}

// An HDRI world: the environment map behind the box and through its empty rays, on the GPU
// as on the CPU; views across the map's -X seam and straight at its poles included.
TEST_F(GpuVsCpu, EnvironmentMapBehindAndThroughTheBox) {
    const auto scene = makeAnalyticScene("glossy");
    const LightField lf = captureAnalytic(*scene, scene->box(), {4, 16});
    LightFieldFile file = encodeLightField(lf, Codec::Rgba16f);
    setEnvironment(file, analyticSky(128));
    const EnvironmentMap sky = decodeEnvironment(file);
    const GpuEnvironment gpuSky(file);
    const LightField decoded = decodeLightField(file);
    const GpuLightField gpuLf(file, GpuLayout::Atlas);
    ASSERT_TRUE(gpuLf.sparse());  // the glossy scene has empty views: the sky shows through them
    LightFieldRenderer renderer;
    const glm::dvec3 c = scene->box().center;
    const std::pair<const char*, Camera> cameras[] = {
        {"novel", lookingAt(c + glm::dvec3(2.7, -2.6, 1.1), c, 75)},
        {"seam", lookingAt(c + glm::dvec3(3.0, 0.0, 0.3), c, 90)},  // looks along -X
        {"zenith", lookingAt(c + glm::dvec3(0.0, 0.0, -3.0), c, 100)},
        {"nadir", lookingAt(c + glm::dvec3(0.4, 0.3, 3.0), c + glm::dvec3(0.4, 0.3, 0.0), 100)},
    };
    for (const auto& [name, camera] : cameras) {
        OffscreenTarget target(camera.width, camera.height);
        for (Interp mode : {Interp::NNI, Interp::BLI, Interp::DBLI}) {
            target.bind();
            ASSERT_TRUE(renderer.draw(gpuLf, camera, mode, GpuBackground(gpuSky)));
            const Image gpu = target.read();
            const Image cpu = renderReference(decoded, camera, mode, Background(sky)).image;
            const ImageComparison r =
                expectAgrees(std::string(name) + "_" + std::string(interpName(mode)), gpu, cpu,
                             camera, lf.box(), modeTolerance(mode));
            int skyPixels = 0;
            for (const glm::vec4& p : cpu.pixels) skyPixels += p.a == 0.0f;
            std::printf("%-7s %-5s compared %5d px (%d sky), max error %.2e, %d over tolerance\n",
                        name, std::string(interpName(mode)).c_str(), r.compared, skyPixels,
                        r.maxError, r.failed);
            EXPECT_GT(skyPixels, camera.width * camera.height / 10) << name;
        }
    }
    // From inside the box: only the sky.
    const Camera inside = lookingAt(c, c + glm::dvec3(-1.0, 0.1, 0.2), 90, 32);
    OffscreenTarget target(inside.width, inside.height);
    target.bind();
    EXPECT_FALSE(renderer.draw(gpuLf, inside, Interp::BLI, GpuBackground(gpuSky)));
    ImageTolerance none;  // no pixel over the threshold
    none.failThreshold = kPixelTolerance;
    none.allowNonFinite = true;
    expectAgrees("inside", target.read(),
                 renderReference(decoded, inside, Interp::BLI, Background(sky)).image, inside,
                 lf.box(), none);
}

TEST_F(GpuVsCpu, EyeInsideTheBoxDrawsOnlyTheBackground) {
    const auto scene = makeAnalyticScene("matte");
    const LightField lf = captureAnalytic(*scene, scene->box(), {2, 4});
    const GpuLightField gpuLf(lf, GpuLayout::Atlas);
    LightFieldRenderer renderer;
    const Camera c = lookingAt({0.1, 0.2, 0.3}, {1, 1, 1}, 60, 16);
    OffscreenTarget target(c.width, c.height);
    target.bind();
    EXPECT_FALSE(renderer.draw(gpuLf, c, Interp::BLI, kBackground));
    for (const glm::vec4& p : target.read().pixels) EXPECT_EQ(p, glm::vec4(kBackground, 0.0f));
}

}  // namespace
}  // namespace cslf
