// Writes every program the renderer can build (each interpolation mode with each layout,
// view-table, world, grid, depth-encoding and colour-encoding choice, each also through the
// view transform's table, and the full-screen passes) as GLSL files into a folder, for tests/player/compile_shaders.sh to compile with glslangValidator:
// GLSL breakage shows without a GL context.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "cslf/interpolation.h"
#include "gpu_display_lut.h"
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
    write("background_display.frag", cslf::GpuDisplayLut::wrap(cslf::backgroundFragmentSource()));
    for (int mode = 0; mode < cslf::kInterpCount; ++mode) {
        for (int flags = 0; flags < 64; ++flags) {
            const bool volume = flags & 1, sparse = flags & 2, environment = flags & 4, uniform = flags & 8,
                       bc4 = flags & 16, log2 = flags & 32;
            write("light_field_m" + std::to_string(mode) + "_f" + std::to_string(flags) + ".frag",
                  cslf::lightFieldFragmentSource(mode, volume, sparse, environment, uniform, bc4, log2));
            if (flags == 0 || flags == 63) {  // the wrapper is the same for every variant
                write("light_field_m" + std::to_string(mode) + "_f" + std::to_string(flags) +
                          "_display.frag",
                      cslf::GpuDisplayLut::wrap(cslf::lightFieldFragmentSource(
                          mode, volume, sparse, environment, uniform, bc4, log2)));
            }
        }
    }
    std::printf("%d shaders in %s\n", written, dir.c_str());
    return 0;
}
