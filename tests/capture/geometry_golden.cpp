// Writes the C++'s geometry as JSON for test_geometry_golden.py, which compares
// blender_capture/cslf_capture/geometry.py with it: the face frames, the face-pair numbering,
// the sample grids and points of two boxes, global view indices and rays' (m, u, v, n, s, t).
//   cslf_geometry_golden OUT.json
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cslf/box.h"
#include "cslf/ray_coords.h"
#include "cslf/sample_grid.h"

namespace {

using nlohmann::json;

json vec(const glm::dvec3& v) { return json::array({v.x, v.y, v.z}); }

json faceFrames() {
    json out = json::array();
    for (int f = 0; f < cslf::kFaceCount; ++f) {
        out.push_back({{"face", f},
                       {"name", cslf::kFaceNames[std::size_t(f)]},
                       {"normal", vec(cslf::faceNormal(f))},
                       {"u", vec(cslf::faceU(f))},
                       {"v", vec(cslf::faceV(f))}});
    }
    return out;
}

json facePairs() {
    json out = json::array();
    for (int p = 0; p < cslf::kFacePairCount; ++p) {
        const cslf::FacePair fp = cslf::facePairOf(p);
        out.push_back({{"pair", cslf::facePairIndex(fp.m, fp.n)}, {"m", fp.m}, {"n", fp.n}});
    }
    return out;
}

// One box with N along its longest side: its proportional grids, every sample point (box
// local) and the global index of every view.
json grid(const cslf::Box& box, int angular, int spatial) {
    const auto samples = cslf::proportionalFaceSamples(box, angular);
    const cslf::Resolution res = cslf::withFaceSamples(samples, spatial);
    json faces = json::array();
    for (int f = 0; f < cslf::kFaceCount; ++f) {
        const glm::ivec2 s = res.samples(f);
        json points = json::array();
        for (int j = 0; j < s.y; ++j) {
            for (int i = 0; i < s.x; ++i) {
                const glm::dvec2 uv(cslf::cellCentre(i, s.x), cslf::cellCentre(j, s.y));
                points.push_back(
                    {{"i", i}, {"j", j}, {"point", vec(cslf::facePoint(f, uv, box.halfExtents))}});
            }
        }
        faces.push_back({{"samples", json::array({s.x, s.y})}, {"points", points}});
    }
    json views = json::array();
    for (int p = 0; p < cslf::kFacePairCount; ++p) {
        const cslf::FacePair fp = cslf::facePairOf(p);
        const glm::ivec2 s = res.samples(fp.m);
        for (int j = 0; j < s.y; j += std::max(1, s.y - 1)) {
            for (int i = 0; i < s.x; i += std::max(1, s.x - 1)) {
                views.push_back({{"m", fp.m},
                                 {"i", i},
                                 {"j", j},
                                 {"n", fp.n},
                                 {"index", cslf::globalViewIndex(res, p, i, j)}});
            }
        }
    }
    return {{"half_extents", vec(box.halfExtents)},
            {"angular", angular},
            {"view_count", cslf::viewCount(res)},
            {"faces", faces},
            {"views", views}};
}

// Rays from points on the box (box local) to their (m, u, v, n, s, t).
json rays(const glm::dvec3& half) {
    const glm::dvec3 starts[] = {{half.x, 0.1 * half.y, -0.3 * half.z},
                                 {-0.2 * half.x, -half.y, 0.7 * half.z},
                                 {0.45 * half.x, 0.05 * half.y, half.z},
                                 {-half.x, -0.9 * half.y, -0.95 * half.z}};
    const glm::dvec3 directions[] = {{-1.0, 0.2, 0.1},
                                     {0.1, 1.0, -0.3},
                                     {-0.2, 0.3, -1.0},
                                     {1.0, 0.9, 0.8},
                                     {-0.6, -0.05, 0.02}};
    json out = json::array();
    for (const glm::dvec3& o : starts) {
        for (const glm::dvec3& d : directions) {
            const auto c = cslf::rayCoordsFromBoxPoint(o, d, half);
            if (!c) continue;  // leaves the box where it starts
            out.push_back({{"origin", vec(o)},
                           {"direction", vec(d)},
                           {"m", c->m},
                           {"u", c->uv.x},
                           {"v", c->uv.y},
                           {"n", c->n},
                           {"s", c->st.x},
                           {"t", c->st.y}});
        }
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: cslf_geometry_golden OUT.json\n";
        return 2;
    }
    const cslf::Box cube{glm::dvec3(0.0), glm::dvec3(1.5)};
    const cslf::Box flat{glm::dvec3(0.1, 0.2, -0.3), glm::dvec3(2.0, 0.75, 0.4)};
    const json golden = {{"face_frames", faceFrames()},
                         {"face_pairs", facePairs()},
                         {"grids", json::array({grid(cube, 3, 16), grid(flat, 8, 16)})},
                         {"rays", rays(flat.halfExtents)}};
    std::ofstream f(argv[1]);
    f << golden.dump(1) << "\n";
    if (!f) {
        std::cerr << "cslf_geometry_golden: cannot write " << argv[1] << "\n";
        return 1;
    }
    return 0;
}
