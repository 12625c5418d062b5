// Reading and writing whole .cslf files. Reading from a file and from memory share one
// section reader (decodeSection, in sectionsOf's order); writing to a file and to memory share
// one list of pieces (forEachPiece).
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>

#include "cslf/atomic_file.h"
#include "cslf/error.h"
#include "cslf/light_field_file.h"
#include "file_header.h"
#include "file_sections.h"
#include "file_validation.h"

namespace cslf {

namespace {

// A section's bytes, of a size the header has checked against the file's.
using SectionSource = std::function<std::vector<std::byte>(const Section&)>;

LightFieldFile readSections(const FileHeader& h, const SectionSource& read,
                            const std::string& name) {
    LightFieldFile f = fromHeader(h, name);
    if (h.version == 1) setEveryViewStored(f);
    for (const Section& s : sectionsOf(h)) decodeSection(h, s, read(s), f, name);
    return f;
}

// The header, then every section, each at its offset.
struct FilePieces {
    const LightFieldFile& lf;
    SectionBytes sections;
    FileHeader header;
    std::array<std::byte, kHeaderSize> head;

    explicit FilePieces(const LightFieldFile& file)
        : lf(file), sections(encodeSections(file)), header(makeHeader(file, sections)),
          head(encodeHeader(header)) {}

    template <class Piece>
    void forEachPiece(Piece&& piece) const {
        piece(0, std::span<const std::byte>(head));
        for (const Section& s : sectionsOf(header)) {
            switch (s.kind) {
                case SectionKind::Payload:
                    piece(s.offset, std::span<const std::byte>(lf.payload));
                    break;
                case SectionKind::ViewTable:
                    piece(s.offset, std::span<const std::byte>(sections.table));
                    break;
                case SectionKind::Depth:
                    piece(s.offset, std::span<const std::byte>(sections.depth));
                    break;
                case SectionKind::Environment:
                    piece(s.offset, std::span<const std::byte>(sections.environment));
                    break;
                case SectionKind::BakedView:
                    piece(s.offset, std::span<const std::byte>(sections.bakedView));
                    break;
            }
        }
    }
};

[[noreturn]] void failWriting(const std::filesystem::path& file, int err, std::uint64_t needed) {
    const std::filesystem::path folder = std::filesystem::absolute(file).parent_path();
    std::error_code ec;
    const auto space = std::filesystem::space(folder, ec);
    if (err == ENOSPC || err == EDQUOT || (!ec && space.available < needed)) {
        fail(file.string(),
             "cannot write: no space left on the device: the file system of " + folder.string() +
                 " has " +
                 (ec ? std::string("an unknown number of") : std::to_string(space.available)) +
                 " bytes free, the file needs " + std::to_string(needed) +
                 "; nothing was written (no half-written file is left): free some "
                 "space and pack again");
    }
    fail(file.string(), std::string("cannot write: ") + (err ? std::strerror(err) : "I/O error") +
                            "; nothing was written (no half-written file is left)");
}

}  // namespace

LightFieldFile parseLightFieldFile(std::span<const std::byte> bytes, const std::string& name) {
    const FileHeader h = decodeHeader(bytes, bytes.size(), name);
    return readSections(
        h,
        [&](const Section& s) {
            const auto section = bytes.subspan(s.offset, s.size);
            return std::vector<std::byte>(section.begin(), section.end());
        },
        name);
}

LightFieldFile readLightFieldFile(const std::filesystem::path& file) {
    const std::string name = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) fail(name, "no such file");
    const std::uint64_t size = std::filesystem::file_size(file, ec);
    if (ec) fail(name, "cannot read the file size: " + ec.message());
    std::ifstream in(file, std::ios::binary);
    if (!in) fail(name, "cannot open for reading");
    std::array<std::byte, kHeaderSize> head{};
    const std::size_t headHave =
        static_cast<std::size_t>(std::min<std::uint64_t>(size, kHeaderSize));
    in.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(headHave));
    if (!in) fail(name, "cannot read the header");
    const FileHeader h =
        decodeHeader(std::span<const std::byte>(head.data(), headHave), size, name);
    return readSections(
        h,
        [&](const Section& s) {
            std::vector<std::byte> out(static_cast<std::size_t>(s.size));
            in.seekg(static_cast<std::streamoff>(s.offset));
            in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(s.size));
            if (!in) fail(name, std::string("cannot read the ") + s.name + " (truncated?)");
            return out;
        },
        name);
}

std::vector<std::byte> serializeLightFieldFile(const LightFieldFile& lf) {
    const FilePieces pieces(lf);
    std::vector<std::byte> out(static_cast<std::size_t>(pieces.header.fileSize));
    pieces.forEachPiece([&](std::uint64_t offset, std::span<const std::byte> bytes) {
        std::copy(bytes.begin(), bytes.end(), out.begin() + std::ptrdiff_t(offset));
    });
    return out;
}

void writeLightFieldFile(const std::filesystem::path& file, const LightFieldFile& lf) {
    const FilePieces pieces(lf);
    writeAtomically(file, [&](const std::filesystem::path& temp) {
        std::ofstream out(temp, std::ios::binary | std::ios::trunc);
        if (!out)
            fail(file.string(), std::string("cannot open for writing: ") + std::strerror(errno));
        std::uint64_t at = 0;
        const std::vector<std::byte> zeros(kPayloadAlignment);
        // Zeros up to the piece's offset (less than one alignment), then the piece.
        pieces.forEachPiece([&](std::uint64_t offset, std::span<const std::byte> bytes) {
            out.write(reinterpret_cast<const char*>(zeros.data()),
                      static_cast<std::streamsize>(offset - at));
            out.write(reinterpret_cast<const char*>(bytes.data()),
                      static_cast<std::streamsize>(bytes.size()));
            at = offset + bytes.size();
        });
        out.close();
        if (!out) failWriting(file, errno, at);
    });
}

}  // namespace cslf
