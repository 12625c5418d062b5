// Reading a config written for a newer OpenColorIO than this one (Blender 5.0's: profile
// version 2.4, read by Debian's 2.1). Such a config is refused as a whole for its version
// line, although only a few of its transforms need the newer library: the built-in ACES 2.0
// output transforms and ACES utility matrices that 2.1's registry lacks. Its text is read
// again as profile 2.1 with each of those built-ins replaced by a reference to a file that
// does not exist and is named after it, so that the config loads, every view that needs
// none of them (Standard, Filmic, AgX, False Color, ... with the same LUT files and
// operators as in Blender) gives the same processor, and one that needs one fails when its
// processor is built, with that built-in's name in OpenColorIO's message.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <OpenColorIO/OpenColorIO.h>

namespace cslf {

// The config at `path`: as it is when this OpenColorIO reads it; else, when it is refused for
// a newer profile version, the text as above, with one line in `notes` saying what was left
// out. Throws OCIO's Exception when neither loads.
OCIO_NAMESPACE::ConstConfigRcPtr loadOcioConfig(const std::filesystem::path& path,
                                                std::vector<std::string>& notes);

}  // namespace cslf
