// Outputs are written to a temporary name beside the target and renamed into place, so a
// failure never leaves a half-written file or destroys the previous one.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace cslf {

// Calls write(tempPath), then renames tempPath to `target`; removes tempPath if write throws.
void writeAtomically(const std::filesystem::path& target,
                     const std::function<void(const std::filesystem::path&)>& write);
void writeFileAtomically(const std::filesystem::path& target, std::string_view contents);

}  // namespace cslf
