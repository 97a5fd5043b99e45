// Colour helpers shared by shading and lights: luminance of linear Rec.709 RGB.
#pragma once

#include "glint/math.h"

namespace glint {

// Relative luminance Y of linear Rec.709 / sRGB primaries (ITU-R BT.709 weights).
inline float luminance(const vec3& rgb) {
    return 0.2126f * rgb.x + 0.7152f * rgb.y + 0.0722f * rgb.z;
}

}  // namespace glint
