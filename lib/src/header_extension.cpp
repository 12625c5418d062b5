#include "header_extension.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "byte_fields.h"
#include "utf8_field.h"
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
constexpr std::size_t kCameraShift = 96;   // f64[2], half images
constexpr std::size_t kCameraEnd = 112;    // version 5: bytes 112..251 are zero
// Version 6: colour, after the camera.
constexpr std::size_t kColourEncoding = kCameraEnd;  // u32: ColourEncoding
constexpr std::size_t kLog2Range = 116;              // f32[2]: low, high stops (log2 only)
constexpr std::size_t kExposure = 124;               // f32
constexpr std::size_t kGamma = 128;                  // f32
// Names: UTF-8, NUL-padded, at least one NUL; an empty view transform: none recorded.
constexpr std::size_t kDisplay = 132, kDisplaySize = 24;
constexpr std::size_t kView = 156, kViewSize = 40;
constexpr std::size_t kLook = 196, kLookSize = 56;
constexpr std::size_t kCrc = 252;  // u32: CRC-32 of bytes 0..251
static_assert(kLook + kLookSize == kCrc);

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
        w.f64(kCameraShift, c.shift.x);
        w.f64(kCameraShift + 8, c.shift.y);
    }
    w.u32(kColourEncoding, static_cast<std::uint32_t>(e.colourEncoding));
    if (e.colourEncoding == ColourEncoding::Log2) {
        w.f32(kLog2Range, e.log2Range.low);
        w.f32(kLog2Range + 4, e.log2Range.high);
    }
    if (e.colour) {
        w.f32(kExposure, e.colour->exposure);
        w.f32(kGamma, e.colour->gamma);
        writeName(out.data() + kDisplay, kDisplaySize, e.colour->display, "display");
        writeName(out.data() + kView, kViewSize, e.colour->view, "view transform");
        writeName(out.data() + kLook, kLookSize, e.colour->look, "look");
    }
    w.u32(kCrc, crc32(std::span<const std::byte>(out.data(), kCrc)));
}

namespace {

// Version 6's fields: the colour encoding and its range, the colour management.
void decodeColour(std::span<const std::byte, kHeaderExtensionSize> in, const std::string& name,
                  HeaderExtension& e) {
    const FieldReader r(in.data());
    const std::uint32_t encoding = r.u32(kColourEncoding);
    const float low = r.f32(kLog2Range), high = r.f32(kLog2Range + 4);
    if (encoding == static_cast<std::uint32_t>(ColourEncoding::Log2)) {
        if (!(low >= -kLog2RangeLimit && high <= kLog2RangeLimit && low < high)) {
            throw Error(name + ": log2 colour range [" + std::to_string(low) + ", " +
                        std::to_string(high) + "] is not low < high within [-24, 24]");
        }
        e.colourEncoding = ColourEncoding::Log2;
        e.log2Range = {low, high};
    } else if (encoding != static_cast<std::uint32_t>(ColourEncoding::Srgb)) {
        throw Error(name + ": unknown colour encoding " + std::to_string(encoding));
    } else if (r.u32(kLog2Range) != 0 || r.u32(kLog2Range + 4) != 0) {
        throw Error(name + ": log2 colour range given without the log2 encoding");
    }
    ColourSettings c;
    c.view = readName(in, kView, kViewSize, name, "view transform");
    c.display = readName(in, kDisplay, kDisplaySize, name, "display");
    c.look = readName(in, kLook, kLookSize, name, "look");
    c.exposure = r.f32(kExposure);
    c.gamma = r.f32(kGamma);
    if (c.view.empty()) {
        if (!c.display.empty() || !c.look.empty() || r.u32(kExposure) != 0 || r.u32(kGamma) != 0) {
            throw Error(name + ": colour management fields given without a view transform");
        }
        return;
    }
    if (!(std::abs(c.exposure) <= 32.0f) || !(c.gamma > 0.0f && c.gamma <= 100.0f)) {
        throw Error(name + ": colour management: exposure " + std::to_string(c.exposure) +
                    " or gamma " + std::to_string(c.gamma) +
                    " out of range (|exposure| <= 32, "
                    "0 < gamma <= 100)");
    }
    e.colour = c;
}

}  // namespace

HeaderExtension decodeHeaderExtension(std::span<const std::byte, kHeaderExtensionSize> in,
                                      const std::string& name, std::uint32_t version) {
    const FieldReader r(in.data());
    if (kVerifyChecksums && crc32(in.first(kCrc)) != r.u32(kCrc)) {
        throw Error(name + ": header extension checksum mismatch (corrupt file)");
    }
    const auto zero = [&](std::size_t from, std::size_t to) {
        return std::all_of(in.begin() + std::ptrdiff_t(from), in.begin() + std::ptrdiff_t(to),
                           [](std::byte b) { return b == std::byte{0}; });
    };
    HeaderExtension e;
    if (version >= 6) {
        decodeColour(in, name, e);
    } else if (!zero(kCameraEnd, kCrc)) {
        throw Error(name + ": header extension bytes 112..251 are not zero");
    }
    const std::uint32_t kind = r.u32(kCameraKind);
    if (kind == kNoCamera) {
        if (!zero(0, kCameraEnd)) {
            throw Error(name + ": scene camera fields given without a camera");
        }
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
    c.shift = {r.f64(kCameraShift), r.f64(kCameraShift + 8)};
    c.validate(name + ": scene camera");
    e.sceneCamera = c;
    return e;
}

}  // namespace cslf
