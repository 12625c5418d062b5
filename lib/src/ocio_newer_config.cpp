#include "ocio_newer_config.h"

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace OCIO = OCIO_NAMESPACE;

namespace cslf {

namespace {

std::set<std::string> knownBuiltins() {
    std::set<std::string> styles;
    const auto registry = OCIO::BuiltinTransformRegistry::Get();
    for (std::size_t k = 0; k < registry->getNumBuiltins(); ++k) {
        styles.insert(registry->getBuiltinStyle(k));
    }
    return styles;
}

// The major.minor this library reads ("2.1").
std::string libraryProfile() {
    return std::to_string(OCIO::GetVersionHex() >> 24) + "." +
           std::to_string((OCIO::GetVersionHex() >> 16) & 0xff);
}

}  // namespace

OCIO::ConstConfigRcPtr loadOcioConfig(const std::filesystem::path& path,
                                      std::vector<std::string>& notes) {
    try {
        return OCIO::Config::CreateFromFile(path.c_str());
    } catch (const OCIO::Exception& e) {
        if (std::string(e.what()).find("is not able to load that config version") ==
            std::string::npos) {
            throw;
        }
    }
    std::ifstream in(path, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::regex version(R"(^ocio_profile_version:[ \t]*[0-9.]+)", std::regex::multiline);
    std::smatch found;
    const std::string was = std::regex_search(yaml, found, version) ? found.str() : "";
    yaml = std::regex_replace(yaml, version, "ocio_profile_version: " + libraryProfile(),
                              std::regex_constants::format_first_only);
    // !<BuiltinTransform> {style: NAME, ...}, NAME bare or quoted
    const std::regex builtin(R"re(!<BuiltinTransform>[ \t]*\{[ \t]*style:[ \t]*)re"
                             R"re(("([^"]*)"|([^,}]*?))[ \t]*[,}][^}\n]*\}?)re");
    const std::set<std::string> known = knownBuiltins();
    std::set<std::string> missing;
    std::string out;
    auto from = yaml.cbegin();
    for (std::sregex_iterator it(yaml.begin(), yaml.end(), builtin), end; it != end; ++it) {
        const std::smatch& m = *it;
        const std::string style = m[2].matched ? m[2].str() : m[3].str();
        out.append(from, m[0].first);
        if (known.count(style)) {
            out.append(m[0].first, m[0].second);
        } else {
            missing.insert(style);
            out += "!<FileTransform> {src: \"OpenColorIO " + libraryProfile() +
                   " lacks the built-in transform '" + style + "'\"}";
        }
        from = m[0].second;
    }
    out.append(from, yaml.cend());
    std::istringstream stream(out);
    OCIO::ConfigRcPtr config = OCIO::Config::CreateFromStream(stream)->createEditableCopy();
    config->setWorkingDir(path.parent_path().c_str());  // its search_path is relative to it
    std::string list;
    for (const std::string& s : missing) list += (list.empty() ? "" : ", ") + s;
    notes.push_back(path.string() + ": " + was + " read as " + libraryProfile() +
                    " by OpenColorIO " + OCIO::GetVersion() + "; " +
                    std::to_string(missing.size()) +
                    " built-in transforms it lacks are left out (views that need them cannot "
                    "be shown): " +
                    list);
    return config;
}

}  // namespace cslf
