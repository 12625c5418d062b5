#include "file_sections.h"

#include <cstring>

#include "baked_view_section.h"
#include "byte_fields.h"
#include "checksum_policy.h"
#include "cslf/block_codec.h"
#include "cslf/error.h"
#include "file_validation.h"

namespace cslf {

std::vector<Section> sectionsOf(const FileHeader& h) {
    std::vector<Section> s{
        {SectionKind::Payload, "payload", "payload", h.payloadOffset, h.payloadSize, h.payloadCrc}};
    if (h.version >= 2) {
        s.push_back({SectionKind::ViewTable, "view table", "view table", h.tableOffset, h.tableSize,
                     h.tableCrc});
    }
    if (h.depthResolution > 0) {
        s.push_back(
            {SectionKind::Depth, "depth section", "depth", h.depthOffset, h.depthSize, h.depthCrc});
    }
    if (h.environmentWidth > 0) {
        s.push_back({SectionKind::Environment, "environment map", "environment",
                     h.environmentOffset, h.environmentSize, h.environmentCrc});
    }
    if (h.bakedView.size > 0) {
        s.push_back({SectionKind::BakedView, "baked view section", "baked view", h.bakedView.offset,
                     h.bakedView.size, h.bakedView.crc});
    }
    return s;
}

namespace {

// Depth and the environment map: little-endian binary16 values (BC4 depth: its bytes).
std::vector<std::byte> halfBytes(const std::vector<std::uint16_t>& values) {
    std::vector<std::byte> out(values.size() * 2);
    FieldWriter w(out.data());
    for (std::size_t k = 0; k < values.size(); ++k) w.u16(2 * k, values[k]);
    return out;
}

void decodeHalfBytes(std::span<const std::byte> bytes, std::vector<std::uint16_t>& out) {
    const FieldReader r(bytes.data());
    out.resize(bytes.size() / 2);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = r.u16(2 * k);
}

std::vector<std::byte> depthBytes(const LightFieldFile& lf) {
    if (lf.depthCodec != DepthCodec::Bc4) return halfBytes(lf.depth);
    std::vector<std::byte> out(lf.depthBlocks.size());
    std::memcpy(out.data(), lf.depthBlocks.data(), out.size());
    return out;
}

void decodeDepthBytes(std::span<const std::byte> bytes, LightFieldFile& f) {
    if (f.depthCodec == DepthCodec::Bc4) {
        f.depthBlocks.resize(bytes.size());
        std::memcpy(f.depthBlocks.data(), bytes.data(), bytes.size());
    } else {
        decodeHalfBytes(bytes, f.depth);
    }
}

std::vector<std::byte> viewTableBytes(const std::vector<std::uint32_t>& slots) {
    std::vector<std::byte> out(slots.size() * 4);
    FieldWriter w(out.data());
    for (std::size_t g = 0; g < slots.size(); ++g) w.u32(4 * g, slots[g]);
    return out;
}

void decodeViewTable(std::span<const std::byte> bytes, const FileHeader& h, LightFieldFile& f,
                     const std::string& name) {
    const FieldReader r(bytes.data());
    f.viewSlots.resize(bytes.size() / 4);
    for (std::size_t g = 0; g < f.viewSlots.size(); ++g) f.viewSlots[g] = r.u32(4 * g);
    failIfProblem(name, viewTableProblem(f.viewSlots, h.storedViews));
}

}  // namespace

SectionBytes encodeSections(const LightFieldFile& lf) {
    return {viewTableBytes(lf.viewSlots), depthBytes(lf), halfBytes(lf.environment),
            lf.bakedView ? encodeBakedView(*lf.bakedView) : std::vector<std::byte>{}};
}

FileHeader makeHeader(const LightFieldFile& lf, const SectionBytes& sections) {
    checkConsistent(lf);
    FileHeader h;
    for (int k = 0; k < 3; ++k) {
        h.center[k] = lf.box.center[k];
        h.half[k] = lf.box.halfExtents[k];
        h.background[k] = lf.background[k];
    }
    h.angular = std::uint32_t(lf.res.angular);
    if (!lf.res.uniform()) {
        for (int f = 0; f < kFaceCount; ++f) {
            for (int k = 0; k < 2; ++k) h.faceSamples[f][k] = std::uint16_t(lf.res.samples(f)[k]);
        }
    }
    h.spatial = std::uint32_t(lf.res.spatial);
    h.codec = static_cast<std::uint32_t>(lf.codec);
    h.tiles = std::uint32_t(lf.tilesPerSide);
    h.layers = std::uint32_t(lf.layers);
    h.layerBytes = lf.layerBytes;
    if (lf.sceneCamera) lf.sceneCamera->validate("light field file: scene camera");
    h.extension.sceneCamera = lf.sceneCamera;
    h.extension.colourEncoding = lf.colourEncoding;
    h.extension.log2Range = lf.log2Range;
    h.extension.colour = lf.colour;
    h.colourOrigin = lf.colourOrigin;
    h.payloadOffset = kPayloadAlignment;
    h.payloadSize = lf.payload.size();
    h.payloadCrc = crc32(lf.payload);
    h.storedViews = std::uint32_t(lf.storedViews());
    h.tableOffset = alignUp(h.payloadOffset + h.payloadSize);
    h.tableSize = sections.table.size();
    h.tableCrc = crc32(sections.table);
    std::uint64_t end = h.tableOffset + h.tableSize;
    if (lf.depthResolution > 0) {
        h.depthResolution = std::uint32_t(lf.depthResolution);
        h.depthEncoding = lf.depthCodec == DepthCodec::Bc4 ? kDepthBc4 : kDepthHalf;
        if (lf.depthCodec == DepthCodec::Bc4) {
            h.depthRange[0] = lf.depthRange[0];
            h.depthRange[1] = lf.depthRange[1];
        }
        h.depthOffset = alignUp(end);
        h.depthSize = sections.depth.size();
        h.depthCrc = crc32(sections.depth);
        end = h.depthOffset + h.depthSize;
    }
    if (lf.environmentWidth > 0) {
        h.environmentWidth = std::uint32_t(lf.environmentWidth);
        h.environmentHeight = std::uint32_t(lf.environmentHeight());
        h.environmentEncoding = kEnvironmentRgbHalf;
        h.environmentOffset = alignUp(end);
        h.environmentSize = sections.environment.size();
        h.environmentCrc = crc32(sections.environment);
        end = h.environmentOffset + h.environmentSize;
    }
    if (lf.bakedView) {
        h.bakedView = {alignUp(end), sections.bakedView.size(), crc32(sections.bakedView)};
        end = h.bakedView.offset + h.bakedView.size;
    }
    h.fileSize = end;
    return h;
}

// makeHeader's layout with every view stored (S = V).
std::uint64_t denseFileSize(Resolution res, Codec codec, int depthResolution, int environmentWidth,
                            DepthCodec depthCodec, int bakedViewEdge) {
    const std::uint64_t views = std::uint64_t(viewCount(res));
    const AtlasLayout a = chooseAtlasLayout(res, (long long)views);
    const std::uint64_t payload =
        layerByteSize(codec, std::uint64_t(a.tilesPerSide) * std::uint64_t(res.spatial)) *
        std::uint64_t(a.layers);
    std::uint64_t end = alignUp(kPayloadAlignment + payload) + views * 4;
    if (depthResolution > 0) {
        const std::uint64_t d = std::uint64_t(depthResolution);
        end = alignUp(end) +
              views * (depthCodec == DepthCodec::Bc4 ? (d / 4) * (d / 4) * 8 : d * d * 2);
    }
    if (environmentWidth > 0) {
        const std::uint64_t w = std::uint64_t(environmentWidth);
        end = alignUp(end) + w * (w / 2) * 6;
    }
    if (bakedViewEdge > 0) end = alignUp(end) + bakedViewSectionSize(std::uint64_t(bakedViewEdge));
    return end;
}

LightFieldFile fromHeader(const FileHeader& h, const std::string& name) {
    LightFieldFile f;
    f.formatVersion = h.version;
    f.box.center = {h.center[0], h.center[1], h.center[2]};
    f.box.halfExtents = {h.half[0], h.half[1], h.half[2]};
    f.res = headerResolution(h, name);
    f.codec = static_cast<Codec>(h.codec);
    f.tilesPerSide = int(h.tiles);
    f.layers = int(h.layers);
    f.layerBytes = static_cast<std::size_t>(h.layerBytes);
    f.depthResolution = int(h.depthResolution);
    f.depthCodec = h.depthEncoding == kDepthBc4 ? DepthCodec::Bc4 : DepthCodec::Half;
    if (f.depthCodec == DepthCodec::Bc4) f.depthRange = {h.depthRange[0], h.depthRange[1]};
    f.background = {h.background[0], h.background[1], h.background[2]};
    f.environmentWidth = int(h.environmentWidth);
    f.sceneCamera = h.extension.sceneCamera;
    f.colourEncoding = h.extension.colourEncoding;
    f.log2Range = h.extension.log2Range;
    f.colour = h.extension.colour;
    f.colourOrigin = h.colourOrigin;
    return f;
}

void setEveryViewStored(LightFieldFile& f) {
    f.viewSlots.resize(std::size_t(f.views()));
    for (std::size_t g = 0; g < f.viewSlots.size(); ++g) f.viewSlots[g] = std::uint32_t(g);
}

void decodeSection(const FileHeader& h, const Section& s, std::vector<std::byte> bytes,
                   LightFieldFile& f, const std::string& name) {
    if (kVerifyChecksums && crc32(bytes) != s.crc) {
        fail(name, std::string(s.checksumName) + " checksum mismatch (corrupt file)");
    }
    switch (s.kind) {
        case SectionKind::Payload: f.payload = std::move(bytes); break;
        case SectionKind::ViewTable: decodeViewTable(bytes, h, f, name); break;
        case SectionKind::Depth: decodeDepthBytes(bytes, f); break;
        case SectionKind::Environment: decodeHalfBytes(bytes, f.environment); break;
        case SectionKind::BakedView: f.bakedView = decodeBakedView(bytes, name); break;
    }
}

}  // namespace cslf
