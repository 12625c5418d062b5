// Where the OpenColorIO config comes from at play time: Blender's own config.ocio, the one the
// capture recorded, else one of a Blender found on this machine (cslf bundles none).
#pragma once

#include <filesystem>
#include <vector>

namespace cslf {

// The configs to try, best first: `recorded` (the capture's, may be empty), $OCIO, Debian's
// Blender, then the official builds in $CSLF_BPY_HOME/bpy-X.Y (default: the checkout's .venv),
// newest first. Only existing files are listed, each once.
std::vector<std::filesystem::path> blenderConfigCandidates(const std::filesystem::path& recorded);

}  // namespace cslf
