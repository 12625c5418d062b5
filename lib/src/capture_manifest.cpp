#include "cslf/capture_reader.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "capture_exr.h"
#include "cslf/error.h"

namespace cslf {

using nlohmann::json;
namespace fs = std::filesystem;

std::string viewName(const ViewId& v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "m%d_i%d_j%d_n%d", v.m, v.i, v.j, v.n);
    return buf;
}

namespace {

// A word for a POSIX shell: as it is when it is safe, else single-quoted.
std::string shellWord(const std::string& w) {
    const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) ||
               std::string_view("_./:=,+-@%").find(c) != std::string_view::npos;
    });
    if (plain) return w;
    std::string q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

}  // namespace

std::string captureRepairCommand(const fs::path& dir, const json& command) {
    const std::string tail = " (it reads every view back and renders again only those that fail)";
    if (command.is_object() && command.contains("scene") && command["scene"].is_string() &&
        command.contains("options") && command["options"].is_array()) {
        std::string cmd = "./cslf capture " + shellWord(command["scene"].get<std::string>()) +
                          " -o " + shellWord(dir.string());
        if (command.contains("blender") && command["blender"].is_string()) {
            cmd += " --blender " + shellWord(command["blender"].get<std::string>());
        }
        for (const json& o : command["options"]) {
            if (o.is_string()) cmd += " " + shellWord(o.get<std::string>());
        }
        return "to repair: " + cmd + " --verify" + tail;
    }
    return "to repair: run the capture again with --verify: ./cslf capture SCENE -o " +
           shellWord(dir.string()) + " --verify with the options it was made with" + tail;
}

namespace {

std::string typeName(const json& v) {
    if (v.is_number_integer()) return "integer " + v.dump();
    if (v.is_number()) return "number " + v.dump();
    std::string s = v.dump();
    if (s.size() > 40) s = s.substr(0, 37) + "...";
    return std::string(v.type_name()) + " " + s;
}

const json& member(const fs::path& file, const json& obj, const std::string& key,
                   const std::string& where) {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(file, "missing \"" + where + key + "\"");
    return *it;
}

long long integerIn(const fs::path& file, const json& v, const std::string& what, long long lo,
                    long long hi) {
    if (!v.is_number_integer()) {
        fail(file, "\"" + what + "\" must be an integer in " + std::to_string(lo) + ".." +
                       std::to_string(hi) + ", got " + typeName(v));
    }
    const long long x = v.is_number_unsigned() ? static_cast<long long>(std::min<std::uint64_t>(
                                                     v.get<std::uint64_t>(), std::uint64_t(hi) + 1))
                                               : v.get<long long>();
    if (x < lo || x > hi) {
        fail(file, "\"" + what + "\" is " + std::to_string(x) + ", outside " + std::to_string(lo) +
                       ".." + std::to_string(hi));
    }
    return x;
}

glm::dvec3 vec3Field(const fs::path& file, const json& box, const std::string& key) {
    const json& v = member(file, box, key, "box.");
    if (!v.is_array() || v.size() != 3) {
        fail(file, "\"box." + key + "\" must be an array of 3 numbers, got " + typeName(v));
    }
    glm::dvec3 out;
    for (int k = 0; k < 3; ++k) {
        if (!v[std::size_t(k)].is_number() || !std::isfinite(v[std::size_t(k)].get<double>())) {
            fail(file,
                 "\"box." + key + "\" must be an array of 3 finite numbers, got " + typeName(v));
        }
        out[k] = v[std::size_t(k)].get<double>();
    }
    return out;
}

}  // namespace

namespace {

// "render.colour_management.baked_view" (docs/capture.md, "Baked view"): the recorded view
// transform baked by the capture into FILE, edge^3 little-endian float32 RGB (red fastest),
// on the shaper low_stops..high_stops; the file's size and SHA-256 are checked.
BakedView readBakedView(const fs::path& mf, const json& b, const Capture& cap) {
    const std::string key = "\"render.colour_management.baked_view";
    if (!b.is_object()) fail(mf, key + "\" must be an object, got " + typeName(b));
    const auto field = [&](const char* name) -> const json& {
        const auto it = b.find(name);
        if (it == b.end()) fail(mf, key + "\" has no \"" + name + "\"");
        return *it;
    };
    const auto number = [&](const char* name) {
        const json& v = field(name);
        if (!v.is_number() || !std::isfinite(v.get<double>())) {
            fail(mf, key + "." + name + "\" must be a finite number, got " + typeName(v));
        }
        return v.get<double>();
    };
    const auto text = [&](const char* name) {
        const json& v = field(name);
        if (!v.is_string()) fail(mf, key + "." + name + "\" must be a string, got " + typeName(v));
        return v.get<std::string>();
    };
    BakedView baked;
    baked.settings = *cap.colour;
    baked.settings.exposure = 0.0f;
    baked.bakedWith = text("baked_with");
    baked.table.edge = int(integerIn(mf, field("edge"), "render.colour_management.baked_view.edge",
                                     kMinBakedEdge, kMaxBakedEdge));
    baked.table.lowStops = float(number("low_stops"));
    baked.table.highStops = float(number("high_stops"));
    baked.table.probeErrorCodes = float(number("probe_error_codes"));
    const fs::path file = cap.dir / fs::path(text("file"));
    const std::size_t e = std::size_t(baked.table.edge), bytes = e * e * e * 12;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) fail(file, "the baked view table is missing");
    if (fs::file_size(file, ec) != bytes) {
        fail(file, "the baked view table is " + std::to_string(fs::file_size(file, ec)) +
                       " bytes; a lattice of edge " + std::to_string(e) + " has " +
                       std::to_string(bytes) + " (edge^3 RGB float32)");
    }
    if (sha256OfFile(file) != text("sha256")) {
        fail(file, "the baked view table's SHA-256 is not the manifest's (corrupt or replaced)");
    }
    std::ifstream in(file, std::ios::binary);
    std::vector<float> values(e * e * e * 3);
    in.read(reinterpret_cast<char*>(values.data()), std::streamsize(bytes));
    if (!in) fail(file, "cannot read the baked view table");
    static_assert(std::endian::native == std::endian::little, "the table is little-endian float32");
    baked.table.values.resize(e * e * e);
    for (std::size_t k = 0; k < baked.table.values.size(); ++k) {
        baked.table.values[k] = glm::vec3(values[3 * k], values[3 * k + 1], values[3 * k + 2]);
    }
    if (const std::string p = bakedViewProblem(baked); !p.empty()) fail(file, p);
    return baked;
}

// "render.colour_management" (docs/capture.md): the names as strings, exposure and gamma as
// numbers; a capture made before it was recorded has none of it.
void readColourManagement(const fs::path& mf, const json& cm, Capture& cap) {
    const auto text = [&](const char* key, const std::string& otherwise) {
        const auto it = cm.find(key);
        if (it == cm.end() || it->is_null()) return otherwise;
        if (!it->is_string()) {
            fail(mf, std::string("\"render.colour_management.") + key +
                         "\" must be a string, got " + typeName(*it));
        }
        return it->get<std::string>();
    };
    const auto number = [&](const char* key, double otherwise) {
        const auto it = cm.find(key);
        if (it == cm.end() || it->is_null()) return otherwise;
        if (!it->is_number() || !std::isfinite(it->get<double>())) {
            fail(mf, std::string("\"render.colour_management.") + key +
                         "\" must be a finite number, got " + typeName(*it));
        }
        return it->get<double>();
    };
    ColourSettings c;
    c.view = text("view_transform", "");
    if (c.view.empty()) return;
    c.display = text("display_device", c.display);
    c.look = text("look", c.look);
    c.exposure = float(number("exposure", 0.0));
    c.gamma = float(number("gamma", 1.0));
    cap.colour = c;
    cap.ocioConfig = text("ocio_config", "");
    // the config's identity (captures before it was recorded have the hash alone, or nothing)
    const std::string sha = text("ocio_config_sha256", "");
    if (!sha.empty()) {
        if (sha.size() != 64 || sha.find_first_not_of("0123456789abcdef") != std::string::npos) {
            fail(mf,
                 "\"render.colour_management.ocio_config_sha256\" must be 64 lowercase hex "
                 "digits, got '" +
                     sha + "'");
        }
        cap.colourOrigin =
            ColourOrigin{sha, text("ocio_config_name", ""), text("ocio_config_description", ""),
                         text("blender_build", text("blender_version", ""))};
    }
    if (const auto it = cm.find("baked_view"); it != cm.end() && !it->is_null()) {
        cap.bakedView = readBakedView(mf, *it, cap);
    }
}

}  // namespace

Capture openCapture(const fs::path& dirIn) {
    Capture cap;
    cap.dir = dirIn;
    cap.manifest = dirIn / "manifest.json";
    const fs::path& mf = cap.manifest;
    std::error_code ec;
    if (!fs::is_directory(dirIn, ec)) fail(dirIn, "no such capture directory");
    if (!fs::is_regular_file(mf, ec)) {
        bool shards = false;
        for (const auto& e : fs::directory_iterator(dirIn, ec)) {
            const std::string n = e.path().filename().string();
            shards =
                shards || (n.rfind("manifest_shard", 0) == 0 && e.path().extension() == ".json");
        }
        if (shards) {
            fail(mf,
                 "missing, but the directory holds shard manifests: merge the shards first "
                 "(capture --merge)");
        }
        fail(mf, "missing: not a capture directory (no manifest)");
    }
    json man;
    {
        std::ifstream in(mf, std::ios::binary);
        if (!in) fail(mf, "cannot open for reading");
        try {
            man = json::parse(in);
        } catch (const json::exception& e) {
            fail(mf, std::string("not valid JSON: ") + e.what());
        }
    }
    if (!man.is_object()) fail(mf, "the manifest must be a JSON object, got " + typeName(man));
    const json& format = member(mf, man, "format", "");
    if (!format.is_string() || format.get<std::string>() != "cslf-capture") {
        fail(mf, "not a cslf capture manifest (\"format\" is " + typeName(format) +
                     ", expected \"cslf-capture\")");
    }
    const json& version = member(mf, man, "version", "");
    if (!version.is_number_integer() || version.get<long long>() != 1) {
        fail(mf, "unsupported manifest version " + typeName(version) + " (this packer reads 1)");
    }
    const json& views = member(mf, man, "views", "");
    if (!views.is_array()) fail(mf, "\"views\" must be an array, got " + typeName(views));
    const json& complete = member(mf, man, "complete", "");
    if (!complete.is_boolean()) {
        fail(mf, "\"complete\" must be true or false, got " + typeName(complete));
    }
    if (!complete.get<bool>()) {
        std::size_t done = 0;
        for (const json& v : views) {
            done += v.is_object() && v.contains("done") && v["done"].is_boolean() &&
                    v["done"].get<bool>();
        }
        fail(mf, "the capture is unfinished (\"complete\" is false; " + std::to_string(done) +
                     " of " + std::to_string(views.size()) +
                     " listed views done): resume or merge it first");
    }
    const json& box = member(mf, man, "box", "");
    if (!box.is_object()) fail(mf, "\"box\" must be an object, got " + typeName(box));
    cap.box.center = vec3Field(mf, box, "center");
    cap.box.halfExtents = vec3Field(mf, box, "half_extents");
    for (int k = 0; k < 3; ++k) {
        if (!(cap.box.halfExtents[k] > 0.0)) fail(mf, "\"box.half_extents\" must be > 0");
    }
    cap.res.angular = int(integerIn(mf, member(mf, man, "angular_resolution", ""),
                                    "angular_resolution", 1, kMaxCaptureAngular));
    cap.res.spatial = int(integerIn(mf, member(mf, man, "spatial_resolution", ""),
                                    "spatial_resolution", 1, kMaxCaptureSpatial));
    if (const auto it = man.find("face_samples"); it != man.end() && !it->is_null()) {
        if (!it->is_array() || it->size() != std::size_t(kFaceCount)) {
            fail(mf, "\"face_samples\" must be an array of 6 [Nu, Nv] pairs, got " + typeName(*it));
        }
        std::array<glm::ivec2, kFaceCount> samples{};
        for (std::size_t f = 0; f < std::size_t(kFaceCount); ++f) {
            const json& s = (*it)[f];
            const std::string what = "face_samples[" + std::to_string(f) + "]";
            if (!s.is_array() || s.size() != 2)
                fail(mf, "\"" + what + "\" must be [Nu, Nv], got " + typeName(s));
            for (std::size_t k = 0; k < 2; ++k) {
                samples[f][int(k)] = int(
                    integerIn(mf, s[k], what + "[" + std::to_string(k) + "]", 1, cap.res.angular));
            }
        }
        const Resolution res = withFaceSamples(samples, cap.res.spatial);
        if (res.angular != cap.res.angular) {
            fail(mf, "\"face_samples\" count at most " + std::to_string(res.angular) +
                         " per side, but \"angular_resolution\" is " +
                         std::to_string(cap.res.angular));
        }
        cap.res = res;
    }
    const int n = cap.res.angular;
    const std::size_t total = std::size_t(viewCount(cap.res));
    cap.pairCaptured.fill(true);
    if (const auto it = man.find("captured_pairs"); it != man.end()) {
        if (!it->is_array() || it->empty() || it->size() > std::size_t(kFacePairCount)) {
            fail(mf, "\"captured_pairs\" must be an array of 1 to 30 pair indices, got " +
                         typeName(*it));
        }
        cap.pairCaptured.fill(false);
        for (std::size_t k = 0; k < it->size(); ++k) {
            const std::string what = "captured_pairs[" + std::to_string(k) + "]";
            const auto pair = std::size_t(integerIn(mf, (*it)[k], what, 0, kFacePairCount - 1));
            if (cap.pairCaptured[pair])
                fail(mf, "\"" + what + "\": pair " + std::to_string(pair) + " is listed twice");
            cap.pairCaptured[pair] = true;
        }
    }
    if (const auto it = man.find("world_colour"); it != man.end() && !it->is_null()) {
        const json& c = *it;
        bool ok = c.is_array() && c.size() == 3;
        for (std::size_t k = 0; ok && k < 3; ++k) {
            ok = c[k].is_number() && std::isfinite(c[k].get<double>()) && c[k].get<double>() >= 0.0;
            if (ok) cap.background[int(k)] = c[k].get<float>();
        }
        if (!ok) {
            fail(mf, "\"world_colour\" must be null or an array of 3 finite numbers >= 0, got " +
                         typeName(c));
        }
    }
    if (const auto scene = man.find("scene"); scene != man.end() && scene->is_object()) {
        if (const auto it = scene->find("camera"); it != scene->end() && !it->is_null()) {
            cap.sceneCamera = cameraFromJson(*it, mf.string() + ": \"scene.camera\"");
        }
    }
    if (const auto render = man.find("render"); render != man.end() && render->is_object()) {
        const auto it = render->find("colour_management");
        if (it != render->end() && it->is_object()) readColourManagement(mf, *it, cap);
    }
    if (const auto it = man.find("environment"); it != man.end() && !it->is_null()) {
        if (!it->is_object())
            fail(mf, "\"environment\" must be null or an object, got " + typeName(*it));
        const json& file = member(mf, *it, "file", "environment.");
        if (!file.is_string() || file.get<std::string>().empty()) {
            fail(mf, "\"environment.file\" must be a non-empty string");
        }
        const long long w =
            integerIn(mf, member(mf, *it, "width", "environment."), "environment.width",
                      kMinEnvironmentWidth, kMaxEnvironmentWidth);
        const long long h = integerIn(mf, member(mf, *it, "height", "environment."),
                                      "environment.height", 1, kMaxEnvironmentWidth / 2);
        if (w % 2 != 0 || 2 * h != w) {
            fail(mf, "\"environment\" is " + std::to_string(w) + "x" + std::to_string(h) +
                         ", not W x W/2 with W even");
        }
        cap.environmentFile = dirIn / fs::path(file.get<std::string>());
        cap.environmentWidth = int(w);
        if (!fs::is_regular_file(cap.environmentFile, ec))
            fail(cap.environmentFile, "environment map is missing");
    }
    if (views.size() > total) {
        fail(mf, "lists " + std::to_string(views.size()) + " views, more than the " +
                     std::to_string(total) + " of an N = " + std::to_string(n) + " capture" +
                     (cap.res.uniform() ? "" : " on these face_samples"));
    }
    cap.views.resize(total);
    std::vector<bool> seen(total, false);
    for (std::size_t k = 0; k < views.size(); ++k) {
        const json& v = views[k];
        const std::string where = "views[" + std::to_string(k) + "].";
        if (!v.is_object()) fail(mf, "\"views[" + std::to_string(k) + "]\" must be an object");
        ViewId id;
        id.m = int(integerIn(mf, member(mf, v, "m", where), where + "m", 0, 5));
        id.n = int(integerIn(mf, member(mf, v, "n", where), where + "n", 0, 5));
        id.i = int(
            integerIn(mf, member(mf, v, "i", where), where + "i", 0, cap.res.samples(id.m).x - 1));
        id.j = int(
            integerIn(mf, member(mf, v, "j", where), where + "j", 0, cap.res.samples(id.m).y - 1));
        if (id.m == id.n) fail(mf, "\"" + where + "m\" and \"n\" are both " + std::to_string(id.m));
        const std::string name = viewName(id);
        if (v.contains("name") &&
            (!v["name"].is_string() || v["name"].get<std::string>() != name)) {
            fail(mf, "\"" + where + "name\" is " + typeName(v["name"]) + ", but m, i, j, n say " +
                         name);
        }
        const json& done = member(mf, v, "done", where);
        if (!done.is_boolean()) fail(mf, "\"" + where + "done\" must be true or false");
        if (!done.get<bool>()) fail(mf, "view " + name + " is not done (\"done\" is false)");
        const json& file = member(mf, v, "file", where);
        if (!file.is_string() || file.get<std::string>().empty()) {
            fail(mf, "\"" + where + "file\" must be a non-empty string");
        }
        const int g = globalIndex(id, cap.res);
        if (!cap.captured(g)) {
            fail(mf, "view " + name + " is of pair " + std::to_string(facePairIndex(id.m, id.n)) +
                         ", which \"captured_pairs\" leaves out");
        }
        if (seen[std::size_t(g)]) fail(mf, "view " + name + " is listed twice");
        seen[std::size_t(g)] = true;
        CaptureView cv{id, dirIn / fs::path(file.get<std::string>())};
        // the file's record (size and CRC-32), when the capture wrote one
        if (v.contains("bytes") || v.contains("crc32")) {
            cv.bytes = integerIn(mf, member(mf, v, "bytes", where), where + "bytes", 0,
                                 std::numeric_limits<std::int64_t>::max() / 2);
            cv.crc32 = std::uint32_t(
                integerIn(mf, member(mf, v, "crc32", where), where + "crc32", 0, 0xFFFFFFFFll));
        }
        cap.views[std::size_t(g)] = cv;
    }
    cap.repair = captureRepairCommand(dirIn, man.contains("command") ? man["command"] : json());
    std::size_t missing = 0, expected = 0;
    std::string example;
    for (std::size_t g = 0; g < total; ++g) {
        if (!cap.captured(int(g))) continue;
        ++expected;
        if (!seen[g]) {
            if (missing++ == 0) example = viewName(viewOfGlobalIndex(int(g), cap.res));
        }
    }
    if (missing > 0) {
        fail(mf, "lists " + std::to_string(expected - missing) + " of the " +
                     std::to_string(expected) + " views" +
                     (expected < total ? " of the captured pairs" : "") + "; missing " +
                     std::to_string(missing) + ", e.g. " + example);
    }
    missing = 0;
    std::size_t damaged = 0;
    std::string damagedExample;
    const CaptureView* first = nullptr;
    for (const CaptureView& v : cap.views) {
        if (v.file.empty()) continue;
        if (!first) first = &v;
        if (!fs::is_regular_file(v.file, ec)) {
            if (missing++ == 0) example = v.file.string();
            continue;
        }
        const std::uintmax_t size = fs::file_size(v.file, ec);
        if (v.bytes >= 0 && !ec && size != std::uintmax_t(v.bytes) && damaged++ == 0) {
            damagedExample = v.file.string() + ": damaged view: the file is " +
                             std::to_string(size) + " bytes, the manifest records " +
                             std::to_string(v.bytes);
        }
    }
    if (missing > 0) {
        fail(example, "view image is missing" +
                          (missing > 1 ? " (" + std::to_string(missing) + " of " +
                                             std::to_string(expected) + " view images are missing)"
                                       : std::string()) +
                          "; " + cap.repair);
    }
    if (damaged > 0) {
        throw Error(damagedExample +
                    (damaged > 1
                         ? " (" + std::to_string(damaged) + " of " + std::to_string(expected) +
                               " view files have another size than the manifest records)"
                         : std::string()) +
                    "; " + cap.repair);
    }
    ExrChannels ch;
    try {
        cap.hasDepth = openExr(first->file, cap.res.spatial, ch)->spec().nchannels > 0 && ch.z >= 0;
    } catch (const Error& e) {
        throw Error(std::string(e.what()) + "; " + cap.repair);
    }
    return cap;
}

}  // namespace cslf
