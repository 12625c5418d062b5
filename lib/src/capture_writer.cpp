// Writing capture folders: what tests and `cslf-pack unpack` make, in the layout the capture
// writes (docs/capture.md).
#include "cslf/capture_reader.h"

#include <bit>
#include <fstream>

#include <nlohmann/json.hpp>

#include "capture_exr.h"
#include "cslf/atomic_file.h"
#include "cslf/error.h"
#include "cslf/parallel.h"

namespace cslf {

using nlohmann::json;
namespace fs = std::filesystem;

void writeEnvironmentExr(const fs::path& file, const EnvironmentMap& map) {
    const int w = map.width, h = map.height;
    std::vector<float> rows(std::size_t(w) * std::size_t(h) * 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const glm::vec3& t =
                map.texels[std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)];
            for (int c = 0; c < 3; ++c)
                rows[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3 + std::size_t(c)] =
                    t[c];
        }
    }
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B"};
    spec.attribute("compression", "zip");
    writeAtomically(file, [&](const fs::path& temp) {
        auto out = OIIO::ImageOutput::create("openexr");
        if (!out || !out->open(temp.string(), spec) ||
            !out->write_image(OIIO::TypeDesc::FLOAT, rows.data()) || !out->close()) {
            fail(file,
                 "cannot write the environment map: " + (out ? out->geterror() : OIIO::geterror()));
        }
    });
}

nlohmann::json writeCaptureBakedView(const fs::path& dir, const BakedView& baked) {
    if (const std::string p = bakedViewProblem(baked); !p.empty()) throw Error(p);
    const fs::path file = dir / "baked_view.f32";
    static_assert(std::endian::native == std::endian::little, "the table is little-endian float32");
    writeAtomically(file, [&](const fs::path& temp) {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        out.write(reinterpret_cast<const char*>(baked.table.values.data()),
                  std::streamsize(baked.table.values.size() * sizeof(glm::vec3)));
        out.close();
        if (!out) fail(file, "cannot write the baked view table");
    });
    return {{"file", file.filename().string()},
            {"edge", baked.table.edge},
            {"low_stops", baked.table.lowStops},
            {"high_stops", baked.table.highStops},
            {"probe_error_codes", baked.table.probeErrorCodes},
            {"baked_with", baked.bakedWith},
            {"sha256", sha256OfFile(file)},
            {"bytes", baked.table.values.size() * sizeof(glm::vec3)}};
}

void writeCaptureView(const fs::path& file, int width, std::span<const glm::vec4> rgba,
                      std::span<const float> depth, bool half) {
    const int nch = depth.empty() ? 4 : 5;
    OIIO::ImageSpec spec(width, width, nch, half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B", "A"};
    spec.alpha_channel = 3;
    if (nch == 5) {
        spec.channelnames.push_back("Z");
        spec.z_channel = 4;
        spec.channelformats = {spec.format, spec.format, spec.format, spec.format,
                               OIIO::TypeDesc::FLOAT};
    }
    spec.attribute("compression", "zip");
    std::vector<float> data(std::size_t(width) * std::size_t(width) * std::size_t(nch));
    for (std::size_t p = 0; p < std::size_t(width) * std::size_t(width); ++p) {
        for (int c = 0; c < 4; ++c) data[p * std::size_t(nch) + std::size_t(c)] = rgba[p][c];
        if (nch == 5) data[p * 5 + 4] = depth[p];
    }
    writeAtomically(file, [&](const fs::path& temp) {
        auto out = OIIO::ImageOutput::create(temp.string());
        if (!out) fail(file, "cannot create an EXR writer: " + OIIO::geterror());
        if (!out->open(temp.string(), spec) ||
            !out->write_image(OIIO::TypeDesc::FLOAT, data.data()) || !out->close()) {
            fail(file, "cannot write: " + out->geterror());
        }
    });
}

void writeCapture(const fs::path& dir, const LightField& lf, std::span<const float> depth,
                  bool half, const json& extra) {
    const Resolution res = lf.resolution();
    const int w = lf.spatial();
    const std::size_t w2 = std::size_t(w) * std::size_t(w);
    const std::size_t total = std::size_t(viewCount(res));
    if (!depth.empty() && depth.size() != total * w2) {
        throw Error(dir.string() + ": depth has " + std::to_string(depth.size()) +
                    " values, the light field needs " + std::to_string(total * w2));
    }
    std::error_code ec;
    fs::create_directories(dir / "views", ec);
    if (ec) fail(dir / "views", "cannot create directory: " + ec.message());
    // Pairs whose views are all Missing are left out; a pair partly Missing cannot be said.
    json capturedPairs = json::array();
    for (int pair = 0; pair < kFacePairCount; ++pair) {
        int missing = 0;
        const int views = viewsOfPair(res, pair);
        for (int k = 0; k < views; ++k) {
            missing += lf.viewState(viewOfGlobalIndex(pairViewBase(res, pair) + k, res)) ==
                       ViewState::Missing;
        }
        if (missing != 0 && missing != views) {
            throw Error(dir.string() + ": face pair " + std::to_string(pair) + " is missing " +
                        std::to_string(missing) + " of its " + std::to_string(views) +
                        " views; a capture holds whole pairs only");
        }
        if (missing == 0) capturedPairs.push_back(pair);
    }
    if (capturedPairs.empty())
        throw Error(dir.string() + ": no view was captured, nothing to write");
    json views = json::array();
    std::vector<ViewId> ids;
    for (int m = 0; m < 6; ++m) {
        for (int i = 0; i < res.samples(m).x; ++i) {
            for (int j = 0; j < res.samples(m).y; ++j) {
                for (int nn = 0; nn < 6; ++nn) {
                    if (nn == m) continue;
                    const ViewId id{m, i, j, nn};
                    if (lf.viewState(id) == ViewState::Missing) continue;
                    const std::string name = viewName(id);
                    views.push_back({{"index", ids.size()},
                                     {"name", name},
                                     {"m", m},
                                     {"i", i},
                                     {"j", j},
                                     {"n", nn},
                                     {"pair", facePairIndex(m, nn)},
                                     {"file", "views/" + name + ".exr"},
                                     {"done", true}});
                    ids.push_back(id);
                }
            }
        }
    }
    parallelFor(int(ids.size()), [&](int k) {
        const ViewId& id = ids[std::size_t(k)];
        const int g = globalIndex(id, res);
        const auto d =
            depth.empty() ? std::span<const float>() : depth.subspan(std::size_t(g) * w2, w2);
        writeCaptureView(dir / "views" / (viewName(id) + ".exr"), w, lf.view(id), d, half);
    });
    const Box& b = lf.box();
    json man = {{"format", "cslf-capture"},
                {"version", 1},
                {"complete", true},
                {"box",
                 {{"center", {b.center.x, b.center.y, b.center.z}},
                  {"half_extents", {b.halfExtents.x, b.halfExtents.y, b.halfExtents.z}}}},
                {"angular_resolution", res.angular},
                {"spatial_resolution", w},
                {"pair_numbering", "pair = 5*m + (n < m ? n : n - 1)"},
                {"total_views", total},
                {"views", views}};
    if (capturedPairs.size() < std::size_t(kFacePairCount)) man["captured_pairs"] = capturedPairs;
    if (!res.uniform()) {
        man["face_samples"] = json::array();
        for (int f = 0; f < kFaceCount; ++f)
            man["face_samples"].push_back({res.samples(f).x, res.samples(f).y});
    }
    for (const auto& [key, value] : extra.items()) man[key] = value;
    writeFileAtomically(dir / "manifest.json", man.dump(1) + "\n");
}

}  // namespace cslf
