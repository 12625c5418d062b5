#include "capture_exr.h"

#include <algorithm>

#include "cslf/error.h"

namespace cslf {

namespace fs = std::filesystem;

void fail(const fs::path& file, const std::string& problem) {
    throw Error(file.string() + ": " + problem);
}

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

void requireFullWindow(const fs::path& file, const OIIO::ImageSpec& spec) {
    if (spec.x != spec.full_x || spec.y != spec.full_y || spec.width != spec.full_width ||
        spec.height != spec.full_height) {
        fail(file, "data window differs from the display window");
    }
}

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

}  // namespace cslf
