// Capture directories (docs/capture.md): DIR/manifest.json and one EXR per view
// (DIR/views/m{m}_i{i}_j{j}_n{n}.exr, channels R, G, B, A and optionally Z). A capture may
// hold only some face pairs ("captured_pairs"); the views of the others are missing. Reading
// validates the manifest and every view; every problem is an Error naming the file and what
// is wrong.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "cslf/baked_view.h"
#include "cslf/box.h"
#include "cslf/camera.h"
#include "cslf/colour_origin.h"
#include "cslf/colour_settings.h"
#include "cslf/environment_map.h"
#include "cslf/light_field.h"
#include "cslf/light_field_file.h"
#include "cslf/limits.h"
#include "cslf/sample_grid.h"

namespace cslf {

struct CaptureView {
    ViewId id;
    std::filesystem::path file;  // absolute or relative to the working directory
    // The manifest's record of the file ("bytes", "crc32": CRC-32 of all its bytes), when it
    // has one (docs/capture.md, "Damaged views"); bytes < 0: none.
    std::int64_t bytes = -1;
    std::uint32_t crc32 = 0;
};

struct Capture {
    std::filesystem::path dir;
    std::filesystem::path manifest;
    Box box;
    Resolution res;
    bool hasDepth = false;  // the views carry Z (decided by the first view; all must agree)
    std::array<bool, kFacePairCount> pairCaptured{};  // all true unless "captured_pairs" says
    glm::vec3 background{0.0f};  // "world_colour": linear RGB of rays that hit nothing, or 0
    // "environment": the world as an equirectangular map (environment_map.h), or none.
    std::filesystem::path environmentFile;  // empty: none
    int environmentWidth = 0;
    // "scene.camera": the scene's active camera when the capture ran, or none.
    std::optional<Camera> sceneCamera;
    // "render.colour_management": how Blender showed the scene (view transform, look, exposure,
    // gamma, display) and the OpenColorIO config it came from; none in captures without it.
    std::optional<ColourSettings> colour;
    std::filesystem::path ocioConfig;
    std::optional<ColourOrigin> colourOrigin;  // the config's hash, name, Blender build
    // "render.colour_management.baked_view": the view transform baked at capture, where the
    // capture's OpenColorIO is newer than this one (cslf/baked_view.h); none otherwise.
    std::optional<BakedView> bakedView;
    std::vector<CaptureView> views;  // by global view index g (sample_grid.h); a view of
                                     // a pair not captured has an empty file name
    // How to repair a damaged or missing view: the capture command with --verify, from the
    // manifest's "command" when it has one (captureRepairCommand). Ends every view error.
    std::string repair;

    bool captured(int g) const { return pairCaptured[std::size_t(pairOfGlobalIndex(g, res))]; }
};

// Pixel values the capture reader does not pass on as they are. Negative RGBA and alpha
// above 1 are always clamped (and counted); NaN / Inf in RGBA and NaN or negative depth are
// errors unless `sanitize` is set, which replaces them (RGBA by 0, depth by +inf) and counts
// them.
struct CaptureReadOptions {
    bool sanitize = false;
};
struct CaptureStats {
    std::atomic<std::uint64_t> negative{0};     // RGBA components < 0, clamped to 0
    std::atomic<std::uint64_t> alphaAbove1{0};  // alpha > 1, clamped to 1
    std::atomic<std::uint64_t> nonFinite{0};    // NaN / Inf RGBA components replaced by 0
    std::atomic<std::uint64_t> badDepth{0};     // NaN / negative depth replaced by +inf
};

// Parses and checks DIR/manifest.json: format, version, complete, box, resolutions, captured
// pairs, world colour, every view of a captured pair listed exactly once, done and present on
// disk with the size the manifest records; probes the first view for its channels.
Capture openCapture(const std::filesystem::path& dir);

// Reads captured view g into rgba (W*W, row 0 at t smallest) and, when depth is not empty,
// its Z (W*W); first checks the file's size and CRC-32 against the manifest's record, when
// it has one. Every problem is an Error naming the file, the problem and capture.repair.
// Thread-safe.
void readCaptureView(const Capture& capture, int g, std::span<glm::vec4> rgba,
                     std::span<float> depth, const CaptureReadOptions& options,
                     CaptureStats& stats);

// Reads the capture's environment map (EXR, top row first: flipped to row 0 at v smallest),
// RGB; non-finite and negative values as for views. Empty when the capture has none.
EnvironmentMap readCaptureEnvironment(const Capture& capture, const CaptureReadOptions& options,
                                      CaptureStats& stats);
// Writes a baked view's table as DIR/baked_view.f32 (edge^3 little-endian float32 RGB, red
// fastest), atomically, and returns its "render.colour_management.baked_view" entry.
nlohmann::json writeCaptureBakedView(const std::filesystem::path& dir, const BakedView& baked);
// Writes an environment map as a float RGB EXR, top row first, atomically.
void writeEnvironmentExr(const std::filesystem::path& file, const EnvironmentMap& map);

// The whole capture in memory (views read in parallel; views of pairs not captured Missing).
LightField readCapture(const std::filesystem::path& dir, const CaptureReadOptions& options = {},
                       CaptureStats* stats = nullptr);

// Writes one view EXR: channels R, G, B, A (and Z when depth is not empty), `half` or float
// pixels, zip compression; atomically.
void writeCaptureView(const std::filesystem::path& file, int width, std::span<const glm::vec4> rgba,
                      std::span<const float> depth, bool half);

// Writes a complete capture directory: views/NAME.exr for every view that is not Missing and
// manifest.json (with "complete": true, and "captured_pairs" when some pairs are Missing; a
// pair only partly Missing is an Error). depth: empty, or V W^2 distances (V views) in view order
// g. `extra` entries are merged into the manifest's top level.
void writeCapture(const std::filesystem::path& dir, const LightField& lf,
                  std::span<const float> depth = {}, bool half = true,
                  const nlohmann::json& extra = nlohmann::json::object());

std::string viewName(const ViewId& v);  // m{m}_i{i}_j{j}_n{n}
// "to repair: ./cslf capture SCENE -o DIR OPTIONS --verify ..." from a manifest's "command"
// ({"scene", "blender", "options"}; null or absent: the general form).
std::string captureRepairCommand(const std::filesystem::path& dir, const nlohmann::json& command);
// Global view index g of a view (sample_grid.h): base(pair) + j Nu + i.
inline int globalIndex(const ViewId& v, const Resolution& res) {
    return globalViewIndex(res, facePairIndex(v.m, v.n), v.i, v.j);
}

}  // namespace cslf
