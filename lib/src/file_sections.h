// The sections after the header (payload, view table, depth, environment map, baked view): where
// they lie, their bytes, and how a LightFieldFile maps to a header and back.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cslf/light_field_file.h"
#include "file_header.h"

namespace cslf {

enum class SectionKind { Payload, ViewTable, Depth, Environment, BakedView };
struct Section {
    SectionKind kind;
    const char* name;          // in "cannot read the ..."
    const char* checksumName;  // in "... checksum mismatch"
    std::uint64_t offset = 0, size = 0;
    std::uint32_t crc = 0;
};
// The sections a header has, in file order (a version-1 file has no view table).
std::vector<Section> sectionsOf(const FileHeader& h);

// A file's section bytes as written, in sectionsOf's order (empty ones left out the same way).
struct SectionBytes {
    std::vector<std::byte> table, depth, environment, bakedView;
};
SectionBytes encodeSections(const LightFieldFile& lf);
// The header of lf with its sections laid out: payload, view table, depth, environment, baked
// view, each at
// a multiple of 4096. Throws Error when lf is inconsistent.
FileHeader makeHeader(const LightFieldFile& lf, const SectionBytes& sections);

// A LightFieldFile with the header's fields and no section data yet.
LightFieldFile fromHeader(const FileHeader& h, const std::string& name);
// One section's bytes (their CRC checked) into f; sections come in sectionsOf's order.
void decodeSection(const FileHeader& h, const Section& s, std::vector<std::byte> bytes,
                   LightFieldFile& f, const std::string& name);
// Version 1 has no view table: every view is stored, in view order.
void setEveryViewStored(LightFieldFile& f);

}  // namespace cslf
