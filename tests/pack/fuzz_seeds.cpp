// Writes small valid .cslf files (every codec, with and without depth (binary16, BC4) and an
// environment map, uniform and per-face sample grids, colour fields and a baked view (version 8),
// every view table entry: stored, empty and missing views) as fuzzer seeds.
#include <cstdio>
#include <string>

#include "cslf/light_field_file.h"

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    int k = 0;
    for (cslf::Codec c : {cslf::Codec::Rgba8, cslf::Codec::Bc1, cslf::Codec::Rgba16f}) {
        // depth: none, binary16 at W and W/4, BC4 at W (the 4 x 4 views are one BC4 block)
        for (int div : {0, 1, 4, -1}) {
            cslf::EncodeOptions o;
            o.codec = c;
            o.depthDivisor = div < 0 ? 1 : div;
            if (div < 0) o.depthCodec = cslf::DepthCodec::Bc4;
            o.threads = 1;
            o.captured = [](int g) { return g % 7 != 3; };
            // Depth at W/4 goes with per-face grids of 1 to 2 samples a side.
            const cslf::Resolution res =
                div == 4
                    ? cslf::withFaceSamples({{{1, 2}, {2, 1}, {1, 1}, {2, 2}, {1, 2}, {2, 1}}}, 4)
                    : cslf::Resolution{1, 4};
            auto f = cslf::encodeViews(cslf::Box{}, res, o,
                                       [](int g, std::span<glm::vec4> p, std::span<float> d) {
                                           if (g % 5 == 1) return;  // empty
                                           for (std::size_t i = 0; i < p.size(); ++i) {
                                               p[i] = glm::vec4(float(g) / 30.0f, float(i) / 16.0f,
                                                                0.5f, i % 3 ? 1.0f : 0.0f);
                                               if (!d.empty()) d[i] = float(i);
                                           }
                                       });
            if (div == 1) {  // a 4 x 2 environment map
                cslf::EnvironmentMap sky;
                sky.width = 4;
                sky.height = 2;
                for (int t = 0; t < 8; ++t) sky.texels.push_back(glm::vec3(float(t), 0.5f, 2.0f));
                cslf::setEnvironment(f, sky);
            }
            if (div == 2) {  // a scene camera (version 5's header extension)
                cslf::Camera camera;
                camera.eye = {0.5, -3.0, 0.25};
                camera.shift = {0.25, -0.125};
                f.sceneCamera = camera;
            }
            if (div == 4 && c != cslf::Codec::Rgba16f) {  // version 6's colour fields
                f.colour = cslf::ColourSettings{"sRGB", "AgX", "AgX - Punchy", 0.5f, 1.0f};
                f.colourEncoding = cslf::ColourEncoding::Log2;
                f.log2Range = {-8.0f, 4.0f};
                // version 7's colour origin
                f.colourOrigin = cslf::ColourOrigin{std::string(64, 'e'), "", "RRT version ut33",
                                                    "5.0.1 (build a3db93c5b259)"};
            }
            if (div == 4 && c == cslf::Codec::Rgba16f) {  // version 8's baked view section
                f.colour = cslf::ColourSettings{"sRGB", "ACES 2.0", "None", 0.0f, 1.0f};
                cslf::BakedView baked;
                baked.settings = *f.colour;
                baked.bakedWith = "PyOpenColorIO 2.4.2";
                baked.table.edge = 2;
                baked.table.lowStops = -12.5f;
                baked.table.highStops = 10.0f;
                for (int v = 0; v < 8; ++v) baked.table.values.emplace_back(float(v) / 7.0f);
                f.bakedView = baked;
            }
            cslf::writeLightFieldFile(
                std::string(argv[1]) + "/seed" + std::to_string(k++) + ".cslf", f);
        }
    }
    return 0;
}
