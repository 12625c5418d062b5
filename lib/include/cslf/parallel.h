// Runs body(k) for k in [0, count) on `threads` threads (0: all hardware threads). The first
// exception a body throws stops the rest and is rethrown here.
#pragma once

#include <functional>

namespace cslf {

void parallelFor(int count, const std::function<void(int)>& body, int threads = 0);

}  // namespace cslf
