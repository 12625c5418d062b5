// The files of shaders/, embedded into the binary at build time (embed_shaders.cmake).
#pragma once

#include <span>
#include <string_view>

namespace cslf {

struct ShaderFile {
    std::string_view name;  // its path under shaders/, as #include names it
    std::string_view text;
};
std::span<const ShaderFile> shaderFiles();

}  // namespace cslf
