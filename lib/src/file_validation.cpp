#include "file_validation.h"

#include "baked_view_section.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "cslf/error.h"

namespace cslf {

void fail(const std::string& name, const std::string& problem) {
    throw Error(name + ": " + problem);
}

void failIfProblem(const std::string& name, const std::string& problem) {
    if (!problem.empty()) fail(name, problem);
}

void throwIfProblem(const std::string& problem) {
    if (!problem.empty()) throw Error(problem);
}

std::string str(std::uint64_t v) { return std::to_string(v); }

namespace {
std::string num(std::int64_t v) { return std::to_string(v); }
}  // namespace

std::string angularProblem(std::int64_t n) {
    if (n >= 1 && n <= kMaxAngular) return "";
    return "angular resolution " + num(n) + " is outside 1.." + num(kMaxAngular);
}

std::string spatialProblem(std::int64_t w) {
    if (w >= 1 && w <= kMaxLayerSize) return "";
    return "spatial resolution " + num(w) + " is outside 1.." + num(kMaxLayerSize) +
           " (a view must fit one texture layer)";
}

std::string blockCodecSpatialProblem(Codec codec, std::int64_t w) {
    if (!isBlockCodec(codec) || w % 4 == 0) return "";
    return "spatial resolution " + num(w) + " is not a multiple of 4, which " +
           std::string(codecName(codec)) + " needs (4x4 blocks)";
}

std::string bc4DepthProblem(std::int64_t depthResolution) {
    if (depthResolution % 4 == 0) return "";
    return "bc4 depth of " + num(depthResolution) +
           " texels per view side is not a multiple of 4 (4x4 blocks)";
}

std::string depthRangeProblem(float lo, float hi) {
    if (lo >= 0.0f && lo <= hi && hi <= 1.0f) return "";  // false for NaN
    return "bad depth range (bc4 needs 0 <= low <= high <= 1)";
}

std::string environmentSizeProblem(std::int64_t width, std::int64_t height) {
    if (width % 2 == 0 && width >= kMinEnvironmentWidth && width <= kMaxEnvironmentWidth &&
        height * 2 == width) {
        return "";
    }
    return "environment map " + num(width) + "x" + num(height) + " is not W x W/2 with W even, " +
           num(kMinEnvironmentWidth) + ".." + num(kMaxEnvironmentWidth);
}

std::string log2CodecProblem(ColourEncoding encoding, Codec codec) {
    if (encoding != ColourEncoding::Log2 || codec != Codec::Rgba16f) return "";
    return "the log2 colour encoding is for rgba8 and bc1, not rgba16f (linear)";
}

std::string viewTableProblem(const std::vector<std::uint32_t>& slots, std::uint64_t stored) {
    std::uint64_t next = 0;
    for (std::size_t g = 0; g < slots.size(); ++g) {
        const std::uint32_t s = slots[g];
        if (s == kEmptyView || s == kMissingView) continue;
        if (s != next) {
            return "view table entry " + str(g) + " is slot " + str(s) + ", expected slot " +
                   str(next) + " (slots must be 0, 1, ... in view order, below " + str(stored) +
                   ")";
        }
        ++next;
    }
    if (next != stored) {
        return "view table holds " + str(next) + " stored views, the header says " + str(stored);
    }
    return "";
}

Resolution headerResolution(const FileHeader& h, const std::string& name) {
    const Resolution uniform{int(h.angular), int(h.spatial)};
    bool any = false;
    for (const auto& s : h.faceSamples) any = any || s[0] != 0 || s[1] != 0;
    if (!any) return uniform;
    std::array<glm::ivec2, kFaceCount> samples{};
    int largest = 0;
    for (int f = 0; f < kFaceCount; ++f) {
        samples[std::size_t(f)] = {h.faceSamples[f][0], h.faceSamples[f][1]};
        for (int k = 0; k < 2; ++k) {
            if (h.faceSamples[f][k] < 1 || h.faceSamples[f][k] > h.angular) {
                fail(name, "face " + std::string(kFaceNames[std::size_t(f)]) + "'s sample grid " +
                               str(h.faceSamples[f][0]) + "x" + str(h.faceSamples[f][1]) +
                               " is not within 1.." + str(h.angular) + " (N) on both sides");
            }
            largest = std::max<int>(largest, h.faceSamples[f][k]);
        }
    }
    if (largest != int(h.angular)) {
        fail(name, "the largest face sample count is " + str(std::uint64_t(largest)) + ", N is " +
                       str(h.angular));
    }
    return withFaceSamples(samples, int(h.spatial));
}

namespace {

// A section at `offset` of `size` bytes: aligned to 4096 at or after `sectionsEnd` (the end of
// the one before it, named `after`), and inside the file. Overflow-free: offset <= actualSize
// is checked before actualSize - offset.
void checkSectionPlace(const std::string& name, const std::string& offsetName,
                       const std::string& section, const std::string& after, std::uint64_t offset,
                       std::uint64_t size, std::uint64_t sectionsEnd, std::uint64_t actualSize) {
    if (offset % kPayloadAlignment != 0 || offset < sectionsEnd) {
        fail(name, offsetName + " " + str(offset) + " is not aligned to 4096 after " + after);
    }
    if (offset > actualSize || size > actualSize - offset) {
        fail(name, "truncated: " + section + " (" + str(size) + " bytes at " + str(offset) +
                       ") runs past the end of the file");
    }
}

void checkBox(const FileHeader& h, const std::string& name) {
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(h.center[k]) || !std::isfinite(h.half[k]) || !(h.half[k] > 0.0)) {
            fail(name, "bad box (centre and half-extents must be finite, half-extents > 0)");
        }
    }
}

// The atlas: tiles per side, layers and the payload they give.
void checkAtlas(const FileHeader& h, Codec codec, std::uint64_t actualSize,
                const std::string& name) {
    const std::uint64_t tilesNeeded = std::max<std::uint64_t>(h.storedViews, 1);
    if (h.tiles < 1 || std::uint64_t(h.tiles) * h.spatial > std::uint64_t(kMaxLayerSize)) {
        fail(name, "bad tiles per side " + str(h.tiles));
    }
    const std::uint64_t perLayer = std::uint64_t(h.tiles) * h.tiles;
    if (h.layers < 1 || h.layers > std::uint32_t(kMaxLayers) || perLayer * h.layers < tilesNeeded ||
        perLayer * (h.layers - 1) >= tilesNeeded) {
        fail(name, "layer count " + str(h.layers) + " does not fit " + str(h.storedViews) +
                       " stored views of " + str(perLayer) + " tiles per layer");
    }
    const std::uint64_t layerSide = std::uint64_t(h.tiles) * h.spatial;
    if (h.layerBytes != layerByteSize(codec, layerSide)) {
        fail(name, "layer size " + str(h.layerBytes) + " bytes is wrong for " +
                       std::string(codecName(codec)) + " layers of " + str(layerSide) + "x" +
                       str(layerSide));
    }
    // layerBytes <= 8192^2 * 8 and layers <= 2048: the product fits 64 bits.
    if (h.payloadSize != h.layerBytes * h.layers) {
        fail(name, "payload size " + str(h.payloadSize) + " is not layers x layer size");
    }
    if (h.payloadOffset % kPayloadAlignment != 0 || h.payloadOffset < kHeaderSize) {
        fail(name, "payload offset " + str(h.payloadOffset) + " is not a multiple of " +
                       str(kPayloadAlignment) + " after the header");
    }
    if (h.payloadOffset > actualSize || h.payloadSize > actualSize - h.payloadOffset) {
        fail(name, "truncated: the payload (" + str(h.payloadSize) + " bytes at " +
                       str(h.payloadOffset) + ") runs past the end of the file (" +
                       str(actualSize) + " bytes)");
    }
}

// The depth section's encoding and size (its place is checked with the others).
void checkDepthFields(const FileHeader& h, const std::string& name) {
    if (h.depthResolution == 0) {
        if (h.depthEncoding != kDepthNone || h.depthSize != 0 || h.depthOffset != 0) {
            fail(name, "depth section given without a depth resolution");
        }
    } else {
        if (h.depthEncoding != kDepthHalf && !(h.depthEncoding == kDepthBc4 && h.version >= 4)) {
            fail(name, "unknown depth encoding " + str(h.depthEncoding));
        }
        if (h.depthResolution > h.spatial || h.spatial % h.depthResolution != 0 ||
            (h.spatial / h.depthResolution != 1 && h.spatial / h.depthResolution != 2 &&
             h.spatial / h.depthResolution != 4)) {
            fail(name, "depth resolution " + str(h.depthResolution) + " is not W, W/2 or W/4");
        }
        const std::uint64_t d = h.depthResolution;
        if (h.depthEncoding == kDepthHalf &&
            h.depthSize != std::uint64_t(h.storedViews) * d * d * 2) {
            fail(name,
                 "depth size " + str(h.depthSize) + " is not stored views x resolution^2 x 2");
        }
        if (h.depthEncoding == kDepthBc4) {
            failIfProblem(name, bc4DepthProblem(h.depthResolution));
            if (h.depthSize != std::uint64_t(h.storedViews) * (d / 4) * (d / 4) * 8) {
                fail(name, "depth size " + str(h.depthSize) +
                               " is not stored views x (resolution / 4)^2 x 8 (bc4)");
            }
            failIfProblem(name, depthRangeProblem(h.depthRange[0], h.depthRange[1]));
        }
    }
    if (h.depthEncoding != kDepthBc4 && (h.depthRange[0] != 0.0f || h.depthRange[1] != 0.0f)) {
        fail(name, "depth range given without bc4 depth");
    }
}

// The environment section (version 3) follows the last of the others; returns their end.
std::uint64_t checkEnvironmentSection(const FileHeader& h, std::uint64_t sectionsEnd,
                                      std::uint64_t actualSize, const std::string& name) {
    if (h.environmentWidth == 0) {
        if (h.environmentEncoding != kEnvironmentNone || h.environmentHeight != 0 ||
            h.environmentSize != 0 || h.environmentOffset != 0) {
            fail(name, "environment section given without an environment width");
        }
        return sectionsEnd;
    }
    if (h.environmentEncoding != kEnvironmentRgbHalf) {
        fail(name, "unknown environment encoding " + str(h.environmentEncoding));
    }
    failIfProblem(name, environmentSizeProblem(h.environmentWidth, h.environmentHeight));
    if (h.environmentSize != std::uint64_t(h.environmentWidth) * h.environmentHeight * 6) {
        fail(name, "environment size " + str(h.environmentSize) + " is not width x height x 6");
    }
    checkSectionPlace(name, "environment offset", "the environment map", "the other sections",
                      h.environmentOffset, h.environmentSize, sectionsEnd, actualSize);
    return h.environmentOffset + h.environmentSize;
}

// The baked view section (version 8) is the last; its own fields are checked when it is read.
void checkBakedViewSection(const FileHeader& h, std::uint64_t sectionsEnd, std::uint64_t actualSize,
                           const std::string& name) {
    const BakedViewPlace& b = h.bakedView;
    if (b.size == 0) {
        if (b.offset != 0 || b.crc != 0) fail(name, "baked view section given without a size");
        return;
    }
    if (b.size < kBakedViewFieldsSize || b.size > bakedViewSectionSize(kMaxBakedEdge)) {
        fail(name, "baked view section size " + str(b.size) + " is not " +
                       str(kBakedViewFieldsSize) + ".." + str(bakedViewSectionSize(kMaxBakedEdge)) +
                       " bytes");
    }
    checkSectionPlace(name, "baked view offset", "the baked view section", "the other sections",
                      b.offset, b.size, sectionsEnd, actualSize);
}

}  // namespace

void validateHeader(FileHeader& h, std::uint64_t actualSize, const std::string& name) {
    if (actualSize < h.fileSize) {
        fail(name, "truncated: " + str(actualSize) + " bytes, the header says " + str(h.fileSize));
    }
    if (actualSize > h.fileSize) {
        fail(name, "file is " + str(actualSize) + " bytes, the header says " + str(h.fileSize) +
                       " (trailing data)");
    }
    checkBox(h, name);
    if (h.codec < 1 || h.codec > 3) fail(name, "unknown codec " + str(h.codec));
    const Codec codec = static_cast<Codec>(h.codec);
    failIfProblem(name, log2CodecProblem(h.extension.colourEncoding, codec));
    if (h.layout != kLayoutAtlas) fail(name, "unknown layout " + str(h.layout));
    failIfProblem(name, angularProblem(h.angular));
    failIfProblem(name, spatialProblem(h.spatial));
    failIfProblem(name, blockCodecSpatialProblem(codec, h.spatial));
    const std::uint64_t views = std::uint64_t(viewCount(headerResolution(h, name)));
    if (h.version == 1) h.storedViews = std::uint32_t(views);
    if (h.storedViews > views) {
        fail(name, "stored view count " + str(h.storedViews) + " is more than the " + str(views) +
                       " views of the light field");
    }
    for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(h.background[k]) || h.background[k] < 0.0f) {
            fail(name, "bad background colour (must be finite and >= 0)");
        }
    }
    checkAtlas(h, codec, actualSize, name);
    // The section before the depth section: the payload (version 1) or the view table.
    std::uint64_t sectionsEnd = h.payloadOffset + h.payloadSize;
    if (h.version >= 2) {
        if (h.tableSize != views * 4) {
            fail(name, "view table size " + str(h.tableSize) + " is not 4 bytes x " + str(views) +
                           " views");
        }
        checkSectionPlace(name, "view table offset", "the view table", "the payload", h.tableOffset,
                          h.tableSize, sectionsEnd, actualSize);
        sectionsEnd = h.tableOffset + h.tableSize;
    }
    checkDepthFields(h, name);
    if (h.depthResolution > 0) {
        checkSectionPlace(name, "depth offset", "the depth section",
                          h.version >= 2 ? "the view table" : "the payload", h.depthOffset,
                          h.depthSize, sectionsEnd, actualSize);
        sectionsEnd = h.depthOffset + h.depthSize;
    }
    sectionsEnd = checkEnvironmentSection(h, sectionsEnd, actualSize, name);
    checkBakedViewSection(h, sectionsEnd, actualSize, name);
}

void checkConsistent(const LightFieldFile& lf) {
    const std::string what = "light field file: ";
    if (lf.viewSlots.size() != std::size_t(lf.views())) {
        throw Error(what + "the view table has " + std::to_string(lf.viewSlots.size()) +
                    " entries for " + std::to_string(lf.views()) + " views");
    }
    const int stored = lf.storedViews();
    if (const std::string p = viewTableProblem(lf.viewSlots, std::uint64_t(stored)); !p.empty()) {
        throw Error(what + p);
    }
    const long long perLayer = (long long)lf.tilesPerSide * lf.tilesPerSide;
    if (lf.tilesPerSide < 1 || lf.layers < 1 || perLayer * lf.layers < std::max(stored, 1) ||
        lf.layerBytes != layerByteSize(lf.codec, std::uint64_t(lf.layerSize())) ||
        lf.payload.size() != lf.layerBytes * std::size_t(lf.layers)) {
        throw Error(what + "inconsistent layout or payload size");
    }
    const std::size_t d = std::size_t(lf.depthResolution);
    const bool bc4 = lf.depthCodec == DepthCodec::Bc4 && d > 0;
    if ((bc4 && (d % 4 != 0 || !lf.depth.empty() ||
                 lf.depthBlocks.size() != std::size_t(stored) * (d / 4) * (d / 4) * 8)) ||
        (!bc4 && (!lf.depthBlocks.empty() || lf.depth.size() != std::size_t(stored) * d * d))) {
        throw Error(what + "depth size does not match its resolution");
    }
    if (bc4) {
        if (const std::string p = depthRangeProblem(lf.depthRange[0], lf.depthRange[1]);
            !p.empty()) {
            throw Error(what + p);
        }
    }
    const std::size_t ew = std::size_t(lf.environmentWidth);
    if (lf.environmentWidth < 0 ||
        (lf.environmentWidth > 0 &&
         !environmentSizeProblem(lf.environmentWidth, lf.environmentWidth / 2).empty()) ||
        lf.environment.size() != ew * (ew / 2) * 3) {
        throw Error(what + "environment size does not match its width");
    }
    if (const std::string p = log2CodecProblem(lf.colourEncoding, lf.codec); !p.empty()) {
        throw Error(what + p);
    }
    if (lf.bakedView) {
        if (!lf.colour || !lf.bakedView->shows(*lf.colour)) {
            throw Error(what + "the baked view '" + lf.bakedView->settings.view +
                        "' is not the recorded view transform");
        }
        throwIfProblem(bakedViewProblem(*lf.bakedView));
    }
}

}  // namespace cslf
