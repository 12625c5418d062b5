#include "cslf/interpolation.h"

#include <algorithm>
#include <cctype>
#include <string>

namespace cslf {

std::string_view interpName(Interp mode) {
    switch (mode) {
        case Interp::NNI: return "NNI";
        case Interp::LI: return "LI";
        case Interp::BLI: return "BLI";
        case Interp::BCI: return "BCI";
        case Interp::CBSI: return "CBSI";
        case Interp::DNNI: return "DNNI";
        case Interp::DLI: return "DLI";
        case Interp::DBLI: return "DBLI";
        case Interp::DBCI: return "DBCI";
        case Interp::DCBSI: return "DCBSI";
        case Interp::EBLI: return "EBLI";
    }
    return "?";
}

std::optional<Interp> parseInterp(std::string_view name) {
    std::string upper(name);
    std::transform(upper.begin(), upper.end(), upper.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::toupper(ch)); });
    for (Interp mode : kEveryInterp) {
        if (interpName(mode) == upper) return mode;
    }
    return std::nullopt;
}

}  // namespace cslf
