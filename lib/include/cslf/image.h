// RGBA float images and their files (OpenImageIO): EXR keeps scene-linear values, PNG is
// display-referred (sRGB transfer function, docs/conventions.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace cslf {

struct Image {
    int width = 0;
    int height = 0;
    std::vector<glm::vec4> pixels;  // row-major, row 0 on top

    Image() = default;
    Image(int w, int h, glm::vec4 fill = glm::vec4(0.0f))
        : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, fill) {}
    glm::vec4& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
    const glm::vec4& at(int x, int y) const {
        return pixels[static_cast<std::size_t>(y) * width + x];
    }
};

float srgbEncode(float linear);  // clamps to [0, 1] first
float srgbDecode(float encoded);

// Both write to a temporary name and rename; both throw Error naming the file on failure.
void writeExr(const std::filesystem::path& file, const Image& image);
void writePng(const std::filesystem::path& file, const Image& image);  // RGB, sRGB-encoded
// RGB already display-referred (a view transform's output): clamped to [0, 1], quantised.
void writeDisplayPng(const std::filesystem::path& file, const Image& image);
Image readImage(const std::filesystem::path& file);  // any format OpenImageIO reads, as RGBA
// One channel by name (e.g. "Z", the ray depth of a truth or view EXR), row-major; throws Error
// naming the file and its channels when it has none of that name.
std::vector<float> readChannel(const std::filesystem::path& file, const std::string& name);
bool hasChannel(const std::filesystem::path& file, const std::string& name);

}  // namespace cslf
