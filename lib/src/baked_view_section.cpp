#include "baked_view_section.h"

#include <algorithm>

#include "byte_fields.h"
#include "cslf/error.h"
#include "file_validation.h"
#include "utf8_field.h"

namespace cslf {

namespace {

// Offsets inside the section; docs/format.md lists them.
constexpr std::size_t kVersion = 0, kEdge = 4, kLow = 8, kHigh = 12, kGamma = 16, kProbe = 20;
constexpr std::size_t kNameSize = 64;
constexpr std::size_t kDisplay = 24, kView = 88, kLook = 152, kBakedWith = 216;
constexpr std::size_t kReserved = 280;  // 8 zero bytes up to kBakedViewFieldsSize

}  // namespace

std::vector<std::byte> encodeBakedView(const BakedView& b) {
    throwIfProblem(bakedViewProblem(b));
    std::vector<std::byte> out(bakedViewSectionSize(std::uint64_t(b.table.edge)));
    FieldWriter w(out.data());
    w.u32(kVersion, kBakedViewSectionVersion);
    w.u32(kEdge, std::uint32_t(b.table.edge));
    w.f32(kLow, b.table.lowStops);
    w.f32(kHigh, b.table.highStops);
    w.f32(kGamma, b.settings.gamma);
    w.f32(kProbe, b.table.probeErrorCodes);
    writeName(out.data() + kDisplay, kNameSize, b.settings.display, "baked view display");
    writeName(out.data() + kView, kNameSize, b.settings.view, "baked view name");
    writeName(out.data() + kLook, kNameSize, b.settings.look, "baked view look");
    writeName(out.data() + kBakedWith, kNameSize, b.bakedWith, "baked view's baker");
    for (std::size_t k = 0; k < b.table.values.size(); ++k) {
        for (std::size_t c = 0; c < 3; ++c) {
            w.f32(kBakedViewFieldsSize + 12 * k + 4 * c, b.table.values[k][int(c)]);
        }
    }
    return out;
}

BakedView decodeBakedView(std::span<const std::byte> in, const std::string& name) {
    if (in.size() < kBakedViewFieldsSize) {
        fail(name, "baked view section of " + str(in.size()) + " bytes, shorter than its " +
                       str(kBakedViewFieldsSize) + " bytes of fields");
    }
    const FieldReader r(in.data());
    if (r.u32(kVersion) != kBakedViewSectionVersion) {
        fail(name, "unknown baked view section version " + str(r.u32(kVersion)) +
                       " (this program reads " + str(kBakedViewSectionVersion) + ")");
    }
    const std::uint32_t edge = r.u32(kEdge);
    if (edge < std::uint32_t(kMinBakedEdge) || edge > std::uint32_t(kMaxBakedEdge)) {
        fail(name, "baked view: lattice edge " + str(edge) + " is not " + str(kMinBakedEdge) +
                       ".." + str(kMaxBakedEdge));
    }
    if (in.size() != bakedViewSectionSize(edge)) {
        fail(name, "baked view section is " + str(in.size()) + " bytes, a lattice of edge " +
                       str(edge) + " needs " + str(bakedViewSectionSize(edge)));
    }
    if (std::any_of(in.begin() + kReserved, in.begin() + kBakedViewFieldsSize,
                    [](std::byte b) { return b != std::byte{0}; })) {
        fail(name, "baked view: reserved bytes are not zero");
    }
    BakedView b;
    b.table.edge = int(edge);
    b.table.lowStops = r.f32(kLow);
    b.table.highStops = r.f32(kHigh);
    b.settings.gamma = r.f32(kGamma);
    b.settings.exposure = 0.0f;
    b.table.probeErrorCodes = r.f32(kProbe);
    b.settings.display = readName(in, kDisplay, kNameSize, name, "baked view display");
    b.settings.view = readName(in, kView, kNameSize, name, "baked view name");
    b.settings.look = readName(in, kLook, kNameSize, name, "baked view look");
    b.bakedWith = readName(in, kBakedWith, kNameSize, name, "baked view's baker");
    b.table.values.resize(std::size_t(edge) * edge * edge);
    for (std::size_t k = 0; k < b.table.values.size(); ++k) {
        const std::size_t at = kBakedViewFieldsSize + 12 * k;
        b.table.values[k] = glm::vec3(r.f32(at), r.f32(at + 4), r.f32(at + 8));
    }
    failIfProblem(name, bakedViewProblem(b));
    return b;
}

}  // namespace cslf
