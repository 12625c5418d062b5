// Which OpenColorIO config a light field's colour names belong to (format version 7): what the
// capture recorded of the config its Blender read (manifest render.colour_management), so that
// a player can tell whether the config it shows the view transform with is that one.
#pragma once

#include <filesystem>
#include <string>

namespace cslf {

struct ColourOrigin {
    std::string configSha256;       // SHA-256 of the config.ocio's bytes, 64 lowercase hex
    std::string configName;         // its top-level name: (Blender's configs have none)
    std::string configDescription;  // its top-level description:, at most 63 bytes kept
    std::string blenderBuild;       // e.g. "5.0.1 (build a3db93c5b259)"

    bool operator==(const ColourOrigin&) const = default;
};

// SHA-256 of a file's bytes as 64 lowercase hex digits. Throws Error naming the file when it
// cannot be read.
std::string sha256OfFile(const std::filesystem::path& file);

// `text` cut to at most `bytes` bytes of UTF-8 without splitting a character.
std::string utf8Prefix(const std::string& text, std::size_t bytes);

}  // namespace cslf
