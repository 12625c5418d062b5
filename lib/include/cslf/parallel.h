// Runs body(k) for k in [0, count) on all hardware threads.
#pragma once

#include <functional>

namespace cslf {

void parallelFor(int count, const std::function<void(int)>& body);

}  // namespace cslf
