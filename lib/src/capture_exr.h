// The capture reader's EXR helpers: opening a view or environment image and finding its
// channels, every problem an Error naming the file.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include <OpenImageIO/imageio.h>

namespace cslf {

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& problem);

struct ExrChannels {
    int r = -1, g = -1, b = -1, a = -1, z = -1;  // channel indices, -1: absent
};
ExrChannels channelsOf(const OIIO::ImageSpec& spec);
std::string channelList(const OIIO::ImageSpec& spec);  // "R,G,B,A" or "none"

// A cropped or offset EXR would be read shifted: its data window must be the whole image.
void requireFullWindow(const std::filesystem::path& file, const OIIO::ImageSpec& spec);
// Opens an image, or fails naming `what` it should have been and OIIO's reason on one line.
std::unique_ptr<OIIO::ImageInput> openImage(const std::filesystem::path& file,
                                            const std::string& what);
// Opens a view: width x width with R, G, B and A (ch gets the channels, Z too when present).
std::unique_ptr<OIIO::ImageInput> openExr(const std::filesystem::path& file, int width,
                                          ExrChannels& ch);

}  // namespace cslf
