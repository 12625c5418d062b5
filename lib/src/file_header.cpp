#include "file_header.h"

#include <algorithm>
#include <cstring>

#include "byte_fields.h"
#include "checksum_policy.h"
#include "cslf/block_codec.h"
#include "file_validation.h"

namespace cslf {

std::array<std::byte, kHeaderSize> encodeHeader(const FileHeader& h) {
    std::array<std::byte, kHeaderSize> b{};
    std::memcpy(b.data(), kMagic.data(), kMagic.size());
    FieldWriter w(b.data());
    forEachHeaderField(h, [&](std::size_t at, std::uint32_t, auto v) { w.put(at, v); });
    w.u32(kHeaderCrcOffset, crc32(std::span<const std::byte>(b.data(), kHeaderCrcOffset)));
    encodeHeaderExtension(
        h.extension, HeaderExtensionBytes(b.data() + kHeaderExtensionOffset, kHeaderExtensionSize));
    encodeColourOrigin(
        h.colourOrigin, h.bakedView,
        std::span<std::byte, kColourOriginSize>(b.data() + kColourOriginOffset, kColourOriginSize));
    return b;
}

FileHeader decodeHeader(std::span<const std::byte> bytes, std::uint64_t actualSize,
                        const std::string& name) {
    if (actualSize == 0 || bytes.empty())
        fail(name, "empty file, not a .cslf light field (bad magic)");
    const std::size_t magicHave = std::min(bytes.size(), kMagic.size());
    if (std::memcmp(bytes.data(), kMagic.data(), magicHave) != 0) {
        fail(name, "not a .cslf light field file (bad magic)");
    }
    if (actualSize < kBaseHeaderSize || bytes.size() < kBaseHeaderSize) {
        fail(name, "truncated: " + str(actualSize) + " bytes, shorter than the " +
                       str(kBaseHeaderSize) + "-byte header");
    }
    const FieldReader r(bytes.data());
    FileHeader h;
    h.version = r.u32(kVersionOffset);
    if (h.version < 1 || h.version > kLightFieldFileVersion) {
        fail(name, "unsupported .cslf version " + str(h.version) + " (this program reads 1 to " +
                       str(kLightFieldFileVersion) + ")");
    }
    h.headerSize = r.u32(kHeaderSizeOffset);
    if (h.headerSize != headerSizeOf(h.version)) {
        fail(name, "bad header size " + str(h.headerSize) + " (version " + str(h.version) +
                       " has " + str(headerSizeOf(h.version)) + ")");
    }
    if (actualSize < h.headerSize || bytes.size() < h.headerSize) {
        fail(name, "truncated: " + str(actualSize) + " bytes, shorter than the " +
                       str(h.headerSize) + "-byte header");
    }
    if (kVerifyChecksums && crc32(bytes.first(kHeaderCrcOffset)) != r.u32(kHeaderCrcOffset)) {
        fail(name, "header checksum mismatch (corrupt file)");
    }
    const std::uint32_t version = h.version;
    forEachHeaderField(h, [&](std::size_t at, std::uint32_t since, auto& v) {
        if (version >= since) r.get(at, v);
    });
    if (h.version >= 5) {
        h.extension =
            decodeHeaderExtension(std::span<const std::byte, kHeaderExtensionSize>(
                                      bytes.data() + kHeaderExtensionOffset, kHeaderExtensionSize),
                                  name, h.version);
    }
    if (h.version >= 7) {
        h.colourOrigin =
            decodeColourOrigin(std::span<const std::byte, kColourOriginSize>(
                                   bytes.data() + kColourOriginOffset, kColourOriginSize),
                               name, h.version, h.bakedView);
    }
    validateHeader(h, actualSize, name);
    return h;
}

}  // namespace cslf
