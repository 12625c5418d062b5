#include "cslf/ocio_config.h"

#include <algorithm>
#include <cstdlib>
#include <system_error>

namespace cslf {

namespace {

const std::filesystem::path kBlenderConfig =
    std::filesystem::path("datafiles") / "colormanagement" / "config.ocio";

// The bpy modules' configs: .venv/bpy-X.Y/lib/pythonP/site-packages/bpy/X.Y/datafiles/...
std::vector<std::filesystem::path> venvConfigs(const std::filesystem::path& venv) {
    std::vector<std::filesystem::path> found;
    std::error_code ec;
    for (const auto& build : std::filesystem::directory_iterator(venv, ec)) {
        const std::filesystem::path lib = build.path() / "lib";
        for (const auto& python : std::filesystem::directory_iterator(lib, ec)) {
            const std::filesystem::path bpy = python.path() / "site-packages" / "bpy";
            for (const auto& version : std::filesystem::directory_iterator(bpy, ec)) {
                if (std::filesystem::is_regular_file(version.path() / kBlenderConfig, ec)) {
                    found.push_back(version.path() / kBlenderConfig);
                }
            }
        }
    }
    // newest first: "5.0" after "4.5" in name order
    std::sort(found.begin(), found.end(), std::greater<>());
    return found;
}

}  // namespace

std::vector<std::filesystem::path> blenderConfigCandidates(const std::filesystem::path& recorded) {
    std::vector<std::filesystem::path> all;
    if (!recorded.empty()) all.push_back(recorded);
    if (const char* env = std::getenv("OCIO"); env && *env) all.emplace_back(env);
    all.push_back(std::filesystem::path("/usr/share/blender") / kBlenderConfig);
    // the official builds where ./cslf installs them: $CSLF_BPY_HOME, else the checkout's .venv
    const char* bpyHome = std::getenv("CSLF_BPY_HOME");
    const std::filesystem::path venv = bpyHome && *bpyHome
                                           ? std::filesystem::path(bpyHome)
                                           : std::filesystem::path(CSLF_SOURCE_DIR) / ".venv";
    for (const auto& p : venvConfigs(venv)) all.push_back(p);
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    for (const auto& p : all) {
        if (std::filesystem::is_regular_file(p, ec) &&
            std::find(out.begin(), out.end(), p) == out.end()) {
            out.push_back(p);
        }
    }
    return out;
}

}  // namespace cslf
