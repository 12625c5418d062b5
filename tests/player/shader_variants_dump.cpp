// Writes every program the renderer can build (each interpolation mode with each layout,
// view-table, world, grid, depth-encoding and colour-encoding choice, and the full-screen
// passes but the view transform's, which OpenColorIO writes at run time) as GLSL
// files into a folder, for tests/player/compile_shaders.sh to compile with glslangValidator:
// GLSL breakage shows without a GL context.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "shader_sources.h"

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    int written = 0;
    const auto write = [&](const std::string& name, const std::string& source) {
        std::ofstream(dir / name) << source;
        ++written;
    };
    write("light_field.vert", cslf::lightFieldVertexSource());
    write("background.vert", cslf::backgroundVertexSource());
    write("background.frag", cslf::backgroundFragmentSource());
    write("lens_average.frag", cslf::lensAverageFragmentSource());
    write("display_transform.frag", cslf::displayFragmentSource());
    write("background_display.frag", cslf::backgroundFragmentSource(true));
    for (const cslf::LightFieldVariant& v : cslf::allLightFieldVariants()) {
        write("light_field_" + std::to_string(written) + ".frag",
              cslf::lightFieldFragmentSource(v));
    }
    std::printf("%d shaders in %s\n", written, dir.c_str());
    return 0;
}
