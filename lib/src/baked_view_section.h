// The baked view section of version 8 (docs/format.md, "Baked view section"): a versioned
// block of fixed fields, then the table's edge^3 RGB float32 values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cslf/baked_view.h"

namespace cslf {

inline constexpr std::uint32_t kBakedViewSectionVersion = 1;
inline constexpr std::size_t kBakedViewFieldsSize = 288;  // then the values
// The section's size for a lattice edge; the largest is its size at kMaxBakedEdge.
constexpr std::uint64_t bakedViewSectionSize(std::uint64_t edge) {
    return kBakedViewFieldsSize + edge * edge * edge * 12;
}

// Throws Error when the baked view has a problem (bakedViewProblem).
std::vector<std::byte> encodeBakedView(const BakedView& baked);
// Checks the section's version, its size against its edge, reserved bytes, names and every
// bakedViewProblem; throws Error naming `name`.
BakedView decodeBakedView(std::span<const std::byte> bytes, const std::string& name);

}  // namespace cslf
