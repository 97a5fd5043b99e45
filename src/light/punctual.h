// KHR_lights_punctual point, spot and directional lights placed in world space:
// incident radiance-like terms for next-event estimation, the spec's cone falloff and
// range window, and a power estimate for light selection.
#pragma once

#include "glint/math.h"
#include "glint/scene.h"

namespace glint {

struct PunctualLight {
    LightType type = LightType::Point;
    vec3 position{0.0f};
    vec3 direction{0.0f, 0.0f, -1.0f};  // the direction the light shines (unit)
    vec3 intensity{1.0f};               // color x intensity: candela (point, spot) or
                                        // lux (directional)
    float range = 0.0f;                 // <= 0: infinite
    float cos_outer = 0.0f;
    float angle_scale = 1.0f;   // spot: 1 / max(0.001, cos(inner) - cos(outer))
    float angle_offset = 0.0f;  // spot: -cos(outer) * angle_scale
};

// From a scene light and its placement (position and shining direction in world space,
// e.g. PlacedLight). Non-finite or negative values are replaced by the spec defaults.
PunctualLight make_punctual_light(const Light& light, const vec3& position,
                                  const vec3& direction);

// KHR_lights_punctual, "Range Property": the recommended window
// clamp(1 - (d / range)^4, 0, 1) (the 1 / d^2 is applied separately). 1 when range <= 0.
float range_window(float distance, float range);

// KHR_lights_punctual, "Inner and Outer Cone Angles": saturate(cd * scale + offset)^2 with
// cd the cosine between the spot direction and the direction from the light to the point.
float spot_falloff(const PunctualLight& light, const vec3& light_to_point_unit);

struct PunctualSample {
    vec3 wi{0.0f};         // unit, from the shaded point toward the light
    float distance = 0.0f; // to the light; +infinity for directional lights
    vec3 li{0.0f};         // incident "radiance x solid angle" term: the surface receives
                           // f * li * |cos(wi)| (no pdf: a delta light)
};

// Point/spot: li = intensity / d^2 x range window (x spot falloff); directional:
// li = intensity (lux), wi = -direction. li is zero beyond the range or outside the cone.
PunctualSample sample_punctual(const PunctualLight& light, const vec3& p);

// Emitted power estimate (luminance-weighted) for light selection. Directional lights
// illuminate a disk of the scene's bounding radius: pi r^2 E.
float punctual_power(const PunctualLight& light, float scene_radius);

}  // namespace glint
