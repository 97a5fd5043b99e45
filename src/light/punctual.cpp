// KHR_lights_punctual evaluation: inverse square law with the spec's range window,
// the spec's spot cone falloff, directional lights in lux.
#include "light/punctual.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/color.h"

namespace glint {

PunctualLight make_punctual_light(const Light& light, const vec3& position,
                                  const vec3& direction) {
    PunctualLight p;
    p.type = light.type;
    p.position = is_finite(position) ? position : vec3(0.0f);
    const float dl = glm::length(direction);
    p.direction = (is_finite(direction) && dl > 0.0f) ? direction / dl : vec3(0, 0, -1);
    const vec3 color = is_finite(light.color) ? glm::max(light.color, vec3(0.0f)) : vec3(1);
    const float intensity =
        is_finite(light.intensity) ? std::max(light.intensity, 0.0f) : 1.0f;
    p.intensity = color * intensity;
    p.range = (is_finite(light.range) && light.range > 0.0f) ? light.range : 0.0f;
    // Defaults of the spec: inner 0, outer pi/4; outer is at most pi/2.
    float outer = is_finite(light.outer_cone_angle) ? light.outer_cone_angle : kPi / 4.0f;
    outer = std::clamp(outer, 0.0f, kPi / 2.0f);
    float inner = is_finite(light.inner_cone_angle) ? light.inner_cone_angle : 0.0f;
    inner = std::clamp(inner, 0.0f, outer);
    p.cos_outer = std::cos(outer);
    // 0.001: the spec's reference code guards the division the same way.
    p.angle_scale = 1.0f / std::max(0.001f, std::cos(inner) - p.cos_outer);
    p.angle_offset = -p.cos_outer * p.angle_scale;
    return p;
}

float range_window(float distance, float range) {
    if (!(range > 0.0f)) return 1.0f;
    const float r = distance / range;
    const float r2 = r * r;
    return std::clamp(1.0f - r2 * r2, 0.0f, 1.0f);
}

float spot_falloff(const PunctualLight& light, const vec3& light_to_point) {
    const float cd = glm::dot(light.direction, light_to_point);
    const float a = std::clamp(cd * light.angle_scale + light.angle_offset, 0.0f, 1.0f);
    return a * a;
}

PunctualSample sample_punctual(const PunctualLight& light, const vec3& p) {
    PunctualSample s;
    if (light.type == LightType::Directional) {
        s.wi = -light.direction;
        s.distance = std::numeric_limits<float>::infinity();
        s.li = light.intensity;
        return s;
    }
    const vec3 d = light.position - p;
    const float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.0f) || !is_finite(dist2)) return s;
    const float dist = std::sqrt(dist2);
    s.wi = d / dist;
    s.distance = dist;
    float scale = range_window(dist, light.range) / dist2;
    if (light.type == LightType::Spot) scale *= spot_falloff(light, -s.wi);
    s.li = light.intensity * scale;
    return s;
}

float punctual_power(const PunctualLight& light, float scene_radius) {
    const float i = luminance(light.intensity);
    switch (light.type) {
        case LightType::Directional:
            return kPi * scene_radius * scene_radius * i;
        case LightType::Spot: {
            // Full intensity inside the inner cone, the falloff integrated approximately
            // as half intensity between inner and outer (the solid angle of the cone
            // between cos_outer and the full-intensity cosine).
            const float cos_inner = std::min(1.0f, (1.0f - light.angle_offset) /
                                                       light.angle_scale);
            return i * 2.0f * kPi *
                   ((1.0f - cos_inner) + 0.5f * (cos_inner - light.cos_outer));
        }
        case LightType::Point:
        default:
            return 4.0f * kPi * i;
    }
}

}  // namespace glint
