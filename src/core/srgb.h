// The piecewise sRGB transfer functions (IEC 61966-2-1), shared by the film's display
// transform and the image diff (FLIP decodes sRGB input). Inline, no state.
#pragma once

#include <algorithm>
#include <cmath>

namespace glint {

// IEC 61966-2-1 sRGB encode (linear -> display-encoded), input clamped to [0, 1].
inline float srgb_encode(float linear) {
    const float x = std::min(std::max(linear, 0.0f), 1.0f);
    // The standard's linear segment ends at 0.0031308 (encoded 0.04045).
    return x <= 0.0031308f ? 12.92f * x : 1.055f * std::pow(x, 1.0f / 2.4f) - 0.055f;
}

// IEC 61966-2-1 sRGB decode (display-encoded -> linear), input clamped to [0, 1].
inline float srgb_decode(float encoded) {
    const float x = std::min(std::max(encoded, 0.0f), 1.0f);
    return x <= 0.04045f ? x / 12.92f : std::pow((x + 0.055f) / 1.055f, 2.4f);
}

}  // namespace glint
