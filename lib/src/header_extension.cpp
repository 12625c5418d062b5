#include "header_extension.h"

#include <algorithm>

#include "byte_fields.h"
#include "checksum_policy.h"
#include "cslf/block_codec.h"
#include "cslf/error.h"

namespace cslf {

namespace {

// Offsets inside the extension (file offset = 256 + these); docs/format.md lists them.
constexpr std::size_t kCameraKind = 0;  // u32: 0 none, 1 perspective
constexpr std::size_t kCameraWidth = 4;
constexpr std::size_t kCameraHeight = 8;
constexpr std::size_t kCameraEye = 16;     // f64[3]
constexpr std::size_t kCameraTarget = 40;  // f64[3]
constexpr std::size_t kCameraUp = 64;      // f64[3]
constexpr std::size_t kCameraFov = 88;     // f64, vertical, degrees
constexpr std::size_t kUsedEnd = 96;       // bytes 96..251 are zero in version 5
constexpr std::size_t kCrc = 252;          // u32: CRC-32 of bytes 0..251

constexpr std::uint32_t kNoCamera = 0;
constexpr std::uint32_t kPerspectiveCamera = 1;

void writeVec(FieldWriter& w, std::size_t at, const glm::dvec3& v) {
    for (int k = 0; k < 3; ++k) w.f64(at + 8 * std::size_t(k), v[k]);
}
glm::dvec3 readVec(const FieldReader& r, std::size_t at) {
    return {r.f64(at), r.f64(at + 8), r.f64(at + 16)};
}

}  // namespace

void encodeHeaderExtension(const HeaderExtension& e, HeaderExtensionBytes out) {
    std::fill(out.begin(), out.end(), std::byte{0});
    FieldWriter w(out.data());
    if (e.sceneCamera) {
        const Camera& c = *e.sceneCamera;
        w.u32(kCameraKind, kPerspectiveCamera);
        w.u32(kCameraWidth, std::uint32_t(c.width));
        w.u32(kCameraHeight, std::uint32_t(c.height));
        writeVec(w, kCameraEye, c.eye);
        writeVec(w, kCameraTarget, c.target);
        writeVec(w, kCameraUp, c.up);
        w.f64(kCameraFov, c.fovDeg);
    }
    w.u32(kCrc, crc32(std::span<const std::byte>(out.data(), kCrc)));
}

HeaderExtension decodeHeaderExtension(std::span<const std::byte, kHeaderExtensionSize> in,
                                      const std::string& name) {
    const FieldReader r(in.data());
    if (kVerifyChecksums && crc32(in.first(kCrc)) != r.u32(kCrc)) {
        throw Error(name + ": header extension checksum mismatch (corrupt file)");
    }
    const auto zeroFrom = [&](std::size_t from) {
        return std::all_of(in.begin() + std::ptrdiff_t(from), in.begin() + std::ptrdiff_t(kCrc),
                           [](std::byte b) { return b == std::byte{0}; });
    };
    if (!zeroFrom(kUsedEnd)) throw Error(name + ": header extension bytes 96..251 are not zero");
    HeaderExtension e;
    const std::uint32_t kind = r.u32(kCameraKind);
    if (kind == kNoCamera) {
        if (!zeroFrom(0)) throw Error(name + ": scene camera fields given without a camera");
        return e;
    }
    if (kind != kPerspectiveCamera) {
        throw Error(name + ": unknown scene camera kind " + std::to_string(kind));
    }
    Camera c;
    const std::uint32_t w = r.u32(kCameraWidth), h = r.u32(kCameraHeight);
    if (w < 1 || h < 1 || w > 16384 || h > 16384) {
        throw Error(name + ": scene camera: width and height must be in 1..16384");
    }
    c.width = int(w);
    c.height = int(h);
    c.eye = readVec(r, kCameraEye);
    c.target = readVec(r, kCameraTarget);
    c.up = readVec(r, kCameraUp);
    c.fovDeg = r.f64(kCameraFov);
    c.validate(name + ": scene camera");
    e.sceneCamera = c;
    return e;
}

}  // namespace cslf
