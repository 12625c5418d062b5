// How much memory packing may take: the encoder holds the whole payload, so a light field
// that would not fit is refused before any view is read, not after the machine starts to swap.
#pragma once

#include <cstdint>

namespace cslf {

// Throws Error when `payloadBytes` is more than 90% of this machine's physical memory (no
// check where the system does not say how much it has).
void checkPayloadFitsMemory(std::uint64_t payloadBytes);

}  // namespace cslf
