// What Blender's Color Management panel says about how a render is shown: the capture records
// it (manifest render.colour_management) and the player applies it (display_transform.h).
#pragma once

#include <string>

namespace cslf {

struct ColourSettings {
    std::string display = "sRGB";   // display device
    std::string view = "Standard";  // view transform: Standard, Filmic, AgX, False Color, ...
    std::string look = "None";      // "None": no look
    float exposure = 0.0f;          // stops, applied in scene-linear before the view transform
    float gamma = 1.0f;             // display-referred power 1 / gamma after it

    bool operator==(const ColourSettings&) const = default;
};

}  // namespace cslf
