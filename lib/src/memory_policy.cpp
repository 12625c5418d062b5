#include "memory_policy.h"

#include <string>

#include <unistd.h>

#include "cslf/error.h"

namespace cslf {

void checkPayloadFitsMemory(std::uint64_t payloadBytes) {
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || pageSize <= 0) return;
    if (payloadBytes > std::uint64_t(pages) / 10 * 9 * std::uint64_t(pageSize)) {
        throw Error("the packed light field needs " + std::to_string(payloadBytes >> 20) +
                    " MiB of memory, more than 90% of this machine's " +
                    std::to_string((std::uint64_t(pages) * std::uint64_t(pageSize)) >> 20) +
                    " MiB; use a smaller N or W, or bc1");
    }
}

}  // namespace cslf
