#include "cslf/capture_reader.h"

#include <algorithm>
#include <cctype>
#include <iterator>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include <OpenImageIO/imageio.h>
#include <nlohmann/json.hpp>

#include "cslf/atomic_file.h"
#include "cslf/block_codec.h"
#include "cslf/error.h"
#include "cslf/parallel.h"

namespace cslf {

using nlohmann::json;
namespace fs = std::filesystem;

std::string viewName(const ViewId& v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "m%d_i%d_j%d_n%d", v.m, v.i, v.j, v.n);
    return buf;
}

namespace {

[[noreturn]] void fail(const fs::path& file, const std::string& problem) {
    throw Error(file.string() + ": " + problem);
}

// A word for a POSIX shell: as it is when it is safe, else single-quoted.
std::string shellWord(const std::string& w) {
    const bool plain = !w.empty() && std::all_of(w.begin(), w.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || std::string_view("_./:=,+-@%").find(c) != std::string_view::npos;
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
        std::string cmd = "./cslf capture " + shellWord(command["scene"].get<std::string>()) + " -o " +
                          shellWord(dir.string());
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
    const long long x = v.is_number_unsigned()
                            ? static_cast<long long>(std::min<std::uint64_t>(
                                  v.get<std::uint64_t>(), std::uint64_t(hi) + 1))
                            : v.get<long long>();
    if (x < lo || x > hi) {
        fail(file, "\"" + what + "\" is " + std::to_string(x) + ", outside " +
                       std::to_string(lo) + ".." + std::to_string(hi));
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
            fail(file, "\"box." + key + "\" must be an array of 3 finite numbers, got " +
                           typeName(v));
        }
        out[k] = v[std::size_t(k)].get<double>();
    }
    return out;
}

struct ExrChannels {
    int r = -1, g = -1, b = -1, a = -1, z = -1;
};

ExrChannels channelsOf(const OIIO::ImageSpec& spec) {
    ExrChannels c;
    for (int k = 0; k < spec.nchannels; ++k) {
        const std::string& n = spec.channelnames[std::size_t(k)];
        if (n == "R") c.r = k;
        if (n == "G") c.g = k;
        if (n == "B") c.b = k;
        if (n == "A") c.a = k;
        if (n == "Z") c.z = k;
    }
    return c;
}

std::string channelList(const OIIO::ImageSpec& spec) {
    std::string s;
    for (const auto& n : spec.channelnames) s += (s.empty() ? "" : ",") + n;
    return s.empty() ? "none" : s;
}

// A cropped or offset EXR would be read shifted: its data window must be the whole image.
void requireFullWindow(const fs::path& file, const OIIO::ImageSpec& spec) {
    if (spec.x != spec.full_x || spec.y != spec.full_y || spec.width != spec.full_width ||
        spec.height != spec.full_height) {
        fail(file, "data window differs from the display window");
    }
}

// Opens an image, or fails naming `what` it should have been and OIIO's reason on one line.
std::unique_ptr<OIIO::ImageInput> openImage(const fs::path& file, const std::string& what) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) {
        std::string e = OIIO::geterror();
        std::replace(e.begin(), e.end(), '\n', ' ');
        fail(file, "cannot read the " + what + " (truncated, corrupt or not an image): " + e);
    }
    return in;
}

std::unique_ptr<OIIO::ImageInput> openExr(const fs::path& file, int width, ExrChannels& ch) {
    auto in = openImage(file, "view image");
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width != width || spec.height != width || spec.depth != 1) {
        fail(file, "view is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                       ", the manifest says " + std::to_string(width) + "x" +
                       std::to_string(width));
    }
    requireFullWindow(file, spec);
    ch = channelsOf(spec);
    if (ch.r < 0 || ch.g < 0 || ch.b < 0 || ch.a < 0) {
        fail(file, "wrong channel set (" + channelList(spec) + "): a view needs R, G, B and A");
    }
    return in;
}

}  // namespace

namespace {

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
            fail(mf, "\"render.colour_management.ocio_config_sha256\" must be 64 lowercase hex "
                     "digits, got '" + sha + "'");
        }
        cap.colourOrigin = ColourOrigin{sha, text("ocio_config_name", ""),
                                        text("ocio_config_description", ""),
                                        text("blender_build", text("blender_version", ""))};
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
            shards = shards || (n.rfind("manifest_shard", 0) == 0 && e.path().extension() == ".json");
        }
        if (shards) {
            fail(mf, "missing, but the directory holds shard manifests: merge the shards first "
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
            if (!s.is_array() || s.size() != 2) fail(mf, "\"" + what + "\" must be [Nu, Nv], got " + typeName(s));
            for (std::size_t k = 0; k < 2; ++k) {
                samples[f][int(k)] = int(integerIn(mf, s[k], what + "[" + std::to_string(k) + "]", 1, cap.res.angular));
            }
        }
        const Resolution res = withFaceSamples(samples, cap.res.spatial);
        if (res.angular != cap.res.angular) {
            fail(mf, "\"face_samples\" count at most " + std::to_string(res.angular) +
                         " per side, but \"angular_resolution\" is " + std::to_string(cap.res.angular));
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
            if (cap.pairCaptured[pair]) fail(mf, "\"" + what + "\": pair " + std::to_string(pair) + " is listed twice");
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
        if (!it->is_object()) fail(mf, "\"environment\" must be null or an object, got " + typeName(*it));
        const json& file = member(mf, *it, "file", "environment.");
        if (!file.is_string() || file.get<std::string>().empty()) {
            fail(mf, "\"environment.file\" must be a non-empty string");
        }
        const long long w = integerIn(mf, member(mf, *it, "width", "environment."), "environment.width",
                                      kMinEnvironmentWidth, kMaxEnvironmentWidth);
        const long long h = integerIn(mf, member(mf, *it, "height", "environment."), "environment.height",
                                      1, kMaxEnvironmentWidth / 2);
        if (w % 2 != 0 || 2 * h != w) {
            fail(mf, "\"environment\" is " + std::to_string(w) + "x" + std::to_string(h) +
                         ", not W x W/2 with W even");
        }
        cap.environmentFile = dirIn / fs::path(file.get<std::string>());
        cap.environmentWidth = int(w);
        if (!fs::is_regular_file(cap.environmentFile, ec)) fail(cap.environmentFile, "environment map is missing");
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
        id.i = int(integerIn(mf, member(mf, v, "i", where), where + "i", 0, cap.res.samples(id.m).x - 1));
        id.j = int(integerIn(mf, member(mf, v, "j", where), where + "j", 0, cap.res.samples(id.m).y - 1));
        if (id.m == id.n) fail(mf, "\"" + where + "m\" and \"n\" are both " + std::to_string(id.m));
        const std::string name = viewName(id);
        if (v.contains("name") && (!v["name"].is_string() || v["name"].get<std::string>() != name)) {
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
            cv.crc32 = std::uint32_t(integerIn(mf, member(mf, v, "crc32", where), where + "crc32", 0,
                                               0xFFFFFFFFll));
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
            damagedExample = v.file.string() + ": damaged view: the file is " + std::to_string(size) +
                             " bytes, the manifest records " + std::to_string(v.bytes);
        }
    }
    if (missing > 0) {
        fail(example, "view image is missing" +
                          (missing > 1 ? " (" + std::to_string(missing) + " of " +
                                             std::to_string(expected) + " view images are missing)"
                                       : std::string()) + "; " + cap.repair);
    }
    if (damaged > 0) {
        throw Error(damagedExample +
                    (damaged > 1 ? " (" + std::to_string(damaged) + " of " + std::to_string(expected) +
                                       " view files have another size than the manifest records)"
                                 : std::string()) + "; " + cap.repair);
    }
    ExrChannels ch;
    try {
        cap.hasDepth = openExr(first->file, cap.res.spatial, ch)->spec().nchannels > 0 && ch.z >= 0;
    } catch (const Error& e) {
        throw Error(std::string(e.what()) + "; " + cap.repair);
    }
    return cap;
}

EnvironmentMap readCaptureEnvironment(const Capture& cap, const CaptureReadOptions& options,
                                      CaptureStats& stats) {
    EnvironmentMap map;
    if (cap.environmentFile.empty()) return map;
    const fs::path& file = cap.environmentFile;
    auto in = openImage(file, "environment map");
    const OIIO::ImageSpec& spec = in->spec();
    const int w = cap.environmentWidth, h = w / 2;
    if (spec.width != w || spec.height != h || spec.depth != 1) {
        fail(file, "environment map is " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                       ", the manifest says " + std::to_string(w) + "x" + std::to_string(h));
    }
    requireFullWindow(file, spec);
    const ExrChannels ch = channelsOf(spec);
    if (ch.r < 0 || ch.g < 0 || ch.b < 0) {
        fail(file, "wrong channel set (" + channelList(spec) + "): an environment map needs R, G and B");
    }
    std::vector<float> pixels(std::size_t(w) * std::size_t(h) * std::size_t(spec.nchannels));
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
        std::string e = in->geterror();
        std::replace(e.begin(), e.end(), '\n', ' ');
        fail(file, "cannot read the environment map's pixels: " + e);
    }
    map.width = w;
    map.height = h;
    map.texels.resize(std::size_t(w) * std::size_t(h));
    const int channel[3] = {ch.r, ch.g, ch.b};
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            // EXR rows run from the top; the map's row 0 is at v = 0, looking down.
            const float* p = &pixels[(std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)) * std::size_t(spec.nchannels)];
            glm::vec3& out = map.texels[std::size_t(y) * std::size_t(w) + std::size_t(x)];
            for (int c = 0; c < 3; ++c) {
                float v = p[channel[c]];
                if (!std::isfinite(v)) {
                    if (!options.sanitize) {
                        fail(file, "non-finite value at pixel (" + std::to_string(x) + ", " +
                                       std::to_string(h - 1 - y) + ") (use --sanitize to replace by 0)");
                    }
                    ++stats.nonFinite;
                    v = 0.0f;
                } else if (v < 0.0f) {
                    ++stats.negative;
                    v = 0.0f;
                }
                out[c] = v;
            }
        }
    }
    return map;
}

void writeEnvironmentExr(const fs::path& file, const EnvironmentMap& map) {
    const int w = map.width, h = map.height;
    std::vector<float> rows(std::size_t(w) * std::size_t(h) * 3);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const glm::vec3& t = map.texels[std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x)];
            for (int c = 0; c < 3; ++c) rows[(std::size_t(y) * std::size_t(w) + std::size_t(x)) * 3 + std::size_t(c)] = t[c];
        }
    }
    OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"R", "G", "B"};
    spec.attribute("compression", "zip");
    writeAtomically(file, [&](const fs::path& temp) {
        auto out = OIIO::ImageOutput::create("openexr");
        if (!out || !out->open(temp.string(), spec) ||
            !out->write_image(OIIO::TypeDesc::FLOAT, rows.data()) || !out->close()) {
            fail(file, "cannot write the environment map: " + (out ? out->geterror() : OIIO::geterror()));
        }
    });
}

namespace {

void readCaptureViewUnchecked(const Capture& cap, int g, std::span<glm::vec4> rgba,
                              std::span<float> depth, const CaptureReadOptions& options,
                              CaptureStats& stats) {
    const CaptureView& view = cap.views[std::size_t(g)];
    const fs::path& file = view.file;
    if (view.bytes >= 0) {
        std::ifstream in(file, std::ios::binary);
        if (!in) fail(file, "cannot open the view image for reading");
        std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        if (in.bad()) fail(file, "cannot read the view image");
        if (std::int64_t(bytes.size()) != view.bytes) {
            fail(file, "damaged view: the file is " + std::to_string(bytes.size()) +
                           " bytes, the manifest records " + std::to_string(view.bytes));
        }
        const std::uint32_t crc =
            crc32(std::span<const std::byte>(reinterpret_cast<const std::byte*>(bytes.data()), bytes.size()));
        if (crc != view.crc32) {
            char buf[128];
            std::snprintf(buf, sizeof buf, "damaged view: its CRC-32 is %08x, the manifest records %08x",
                          unsigned(crc), unsigned(view.crc32));
            fail(file, buf);
        }
    }
    const int w = cap.res.spatial;
    ExrChannels ch;
    auto in = openExr(file, w, ch);
    if (!depth.empty() && ch.z < 0) {
        fail(file, "wrong channel set (" + channelList(in->spec()) +
                       "): no Z (depth), but the other views have it");
    }
    const int nch = in->spec().nchannels;
    std::vector<float> data(std::size_t(w) * std::size_t(w) * std::size_t(nch));
    if (!in->read_image(0, 0, 0, nch, OIIO::TypeDesc::FLOAT, data.data())) {
        std::string e = in->geterror();
        std::replace(e.begin(), e.end(), '\n', ' ');
        fail(file, "cannot read the pixels (truncated or corrupt EXR): " + e);
    }
    std::uint64_t negative = 0, above = 0, nonFinite = 0, badDepth = 0;
    std::size_t firstBad = std::size_t(-1);
    const int idx[4] = {ch.r, ch.g, ch.b, ch.a};
    for (std::size_t p = 0; p < std::size_t(w) * std::size_t(w); ++p) {
        const float* px = data.data() + p * std::size_t(nch);
        glm::vec4 v;
        for (int c = 0; c < 4; ++c) {
            float x = px[idx[c]];
            if (!std::isfinite(x)) {
                ++nonFinite;
                if (firstBad == std::size_t(-1)) firstBad = p;
                x = 0.0f;
            } else if (x < 0.0f) {
                ++negative;
                x = 0.0f;
            } else if (c == 3 && x > 1.0f) {
                ++above;
                x = 1.0f;
            }
            v[c] = x;
        }
        rgba[p] = v;
        if (!depth.empty()) {
            float z = px[ch.z];
            if (std::isnan(z) || z < 0.0f) {
                ++badDepth;
                if (firstBad == std::size_t(-1)) firstBad = p;
                z = std::numeric_limits<float>::infinity();
            }
            depth[p] = z;
        }
    }
    if ((nonFinite > 0 || badDepth > 0) && !options.sanitize) {
        const std::size_t x = firstBad % std::size_t(w), y = firstBad / std::size_t(w);
        std::string what;
        if (nonFinite > 0) what = std::to_string(nonFinite) + " NaN/Inf colour values";
        if (badDepth > 0) {
            what += (what.empty() ? "" : " and ") + std::to_string(badDepth) +
                    " NaN or negative depth values";
        }
        fail(file, what + " (first at pixel x=" + std::to_string(x) + " y=" + std::to_string(y) +
                       "); rerender the view, or pack with --sanitize to replace them");
    }
    stats.negative += negative;
    stats.alphaAbove1 += above;
    stats.nonFinite += nonFinite;
    stats.badDepth += badDepth;
}

}  // namespace

void readCaptureView(const Capture& cap, int g, std::span<glm::vec4> rgba, std::span<float> depth,
                     const CaptureReadOptions& options, CaptureStats& stats) {
    try {
        readCaptureViewUnchecked(cap, g, rgba, depth, options, stats);
    } catch (const Error& e) {
        if (cap.repair.empty()) throw;
        throw Error(std::string(e.what()) + "; " + cap.repair);
    }
}

LightField readCapture(const fs::path& dir, const CaptureReadOptions& options,
                       CaptureStats* statsOut) {
    const Capture cap = openCapture(dir);
    LightField lf(cap.box, cap.res);
    CaptureStats local;
    CaptureStats& stats = statsOut ? *statsOut : local;
    parallelFor(int(cap.views.size()), [&](int g) {
        const ViewId id = viewOfGlobalIndex(g, cap.res);
        if (!cap.captured(g)) {
            lf.setViewState(id, ViewState::Missing);
            return;
        }
        readCaptureView(cap, g, lf.view(id), {}, options, stats);
    });
    return lf;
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
            missing += lf.viewState(viewOfGlobalIndex(pairViewBase(res, pair) + k, res)) == ViewState::Missing;
        }
        if (missing != 0 && missing != views) {
            throw Error(dir.string() + ": face pair " + std::to_string(pair) + " is missing " +
                        std::to_string(missing) + " of its " + std::to_string(views) +
                        " views; a capture holds whole pairs only");
        }
        if (missing == 0) capturedPairs.push_back(pair);
    }
    if (capturedPairs.empty()) throw Error(dir.string() + ": no view was captured, nothing to write");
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
                    views.push_back({{"index", ids.size()}, {"name", name}, {"m", m}, {"i", i},
                                     {"j", j}, {"n", nn}, {"pair", facePairIndex(m, nn)},
                                     {"file", "views/" + name + ".exr"}, {"done", true}});
                    ids.push_back(id);
                }
            }
        }
    }
    parallelFor(int(ids.size()), [&](int k) {
        const ViewId& id = ids[std::size_t(k)];
        const int g = globalIndex(id, res);
        const auto d = depth.empty() ? std::span<const float>()
                                     : depth.subspan(std::size_t(g) * w2, w2);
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
        for (int f = 0; f < kFaceCount; ++f) man["face_samples"].push_back({res.samples(f).x, res.samples(f).y});
    }
    for (const auto& [key, value] : extra.items()) man[key] = value;
    writeFileAtomically(dir / "manifest.json", man.dump(1) + "\n");
}

}  // namespace cslf
