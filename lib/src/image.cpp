#include "cslf/image.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <OpenImageIO/imageio.h>

#include "cslf/atomic_file.h"
#include "cslf/error.h"

namespace cslf {

float srgbEncode(float linear) {
    const float x = std::clamp(linear, 0.0f, 1.0f);
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

float srgbDecode(float encoded) {
    const float x = std::clamp(encoded, 0.0f, 1.0f);
    return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

namespace {
void writeWithOiio(const std::filesystem::path& file, const OIIO::ImageSpec& spec,
                   OIIO::TypeDesc pixelType, const void* data) {
    writeAtomically(file, [&](const std::filesystem::path& temp) {
        auto out = OIIO::ImageOutput::create(temp.string());
        if (!out) throw Error(file.string() + ": cannot create image writer: " + OIIO::geterror());
        if (!out->open(temp.string(), spec) || !out->write_image(pixelType, data) ||
            !out->close()) {
            throw Error(file.string() + ": cannot write image: " + out->geterror());
        }
    });
}
}  // namespace

void writeExr(const std::filesystem::path& file, const Image& image) {
    OIIO::ImageSpec spec(image.width, image.height, 4, OIIO::TypeDesc::FLOAT);
    spec.attribute("compression", "zip");
    writeWithOiio(file, spec, OIIO::TypeDesc::FLOAT, image.pixels.data());
}

namespace {
template <class Encode>
void writeRgb8(const std::filesystem::path& file, const Image& image, Encode encode) {
    std::vector<std::uint8_t> bytes(image.pixels.size() * 3);
    for (std::size_t k = 0; k < image.pixels.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
            bytes[3 * k + c] =
                static_cast<std::uint8_t>(std::lround(encode(image.pixels[k][c]) * 255.0f));
        }
    }
    OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::UINT8);
    writeWithOiio(file, spec, OIIO::TypeDesc::UINT8, bytes.data());
}
}  // namespace

void writePng(const std::filesystem::path& file, const Image& image) {
    writeRgb8(file, image, srgbEncode);
}

void writeDisplayPng(const std::filesystem::path& file, const Image& image) {
    // NaN (a transform's output never is) would round to an unspecified code: 0
    writeRgb8(file, image,
              [](float v) { return std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f); });
}

Image readImage(const std::filesystem::path& file) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) throw Error(file.string() + ": cannot open image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    if (spec.width < 1 || spec.height < 1 || spec.width > 65536 || spec.height > 65536) {
        throw Error(file.string() + ": unsupported image size");
    }
    const int channels = std::min(spec.nchannels, 4);
    std::vector<float> data(static_cast<std::size_t>(spec.width) * spec.height * channels);
    if (!in->read_image(0, 0, 0, channels, OIIO::TypeDesc::FLOAT, data.data())) {
        throw Error(file.string() + ": cannot read image: " + in->geterror());
    }
    Image image(spec.width, spec.height, glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    for (std::size_t k = 0; k < image.pixels.size(); ++k) {
        for (int c = 0; c < channels; ++c) image.pixels[k][c] = data[k * channels + c];
    }
    return image;
}

namespace {
int channelIndex(const OIIO::ImageSpec& spec, const std::string& name) {
    for (int c = 0; c < spec.nchannels; ++c) {
        if (std::string(spec.channel_name(c)) == name) return c;
    }
    return -1;
}
}  // namespace

bool hasChannel(const std::filesystem::path& file, const std::string& name) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) throw Error(file.string() + ": cannot open image: " + OIIO::geterror());
    return channelIndex(in->spec(), name) >= 0;
}

std::vector<float> readChannel(const std::filesystem::path& file, const std::string& name) {
    auto in = OIIO::ImageInput::open(file.string());
    if (!in) throw Error(file.string() + ": cannot open image: " + OIIO::geterror());
    const OIIO::ImageSpec& spec = in->spec();
    const int c = channelIndex(spec, name);
    if (c < 0) {
        std::string names;
        for (int k = 0; k < spec.nchannels; ++k)
            names += (k ? ", " : "") + std::string(spec.channel_name(k));
        throw Error(file.string() + ": no channel " + name + " (it has " + names + ")");
    }
    std::vector<float> data(static_cast<std::size_t>(spec.width) * spec.height);
    if (!in->read_image(0, 0, c, c + 1, OIIO::TypeDesc::FLOAT, data.data())) {
        throw Error(file.string() + ": cannot read channel " + name + ": " + in->geterror());
    }
    return data;
}

}  // namespace cslf
