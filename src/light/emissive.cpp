// Emissive triangle data: area, orientation, texture-aware emission and its average.
#include "light/emissive.h"

#include <cmath>

#include "core/color.h"
#include "core/sampling.h"
#include "material/shading_point.h"

namespace glint {

bool material_is_emissive(const Material& m) {
    const vec3 e = m.emissive_factor * m.emissive_strength;
    return !m.unlit && is_finite(e) && (e.x > 0.0f || e.y > 0.0f || e.z > 0.0f);
}

bool emission_needs_surface(const Material& m) { return m.clearcoat_factor > 0.0f; }

namespace {

// The attributes at barycentrics (b0, b1, b2) of the vertices, as the path loop
// interpolates a hit's (the tangent's handedness is the first vertex's).
SurfaceAttributes interpolate_surface(const EmitterSurface& s, const vec3& normal, float b0,
                                      float b1, float b2) {
    const auto& v = s.vertex;
    SurfaceAttributes a;
    a.geometric_normal = normal;
    a.shading_normal = b0 * v[0].shading_normal + b1 * v[1].shading_normal +
                       b2 * v[2].shading_normal;
    a.tangent = vec4(b0 * vec3(v[0].tangent) + b1 * vec3(v[1].tangent) +
                         b2 * vec3(v[2].tangent),
                     v[0].tangent.w);
    a.uv_count = v[0].uv_count;
    for (int k = 0; k < a.uv_count; ++k) {
        const auto i = static_cast<size_t>(k);
        a.uv[i] = b0 * v[0].uv[i] + b1 * v[1].uv[i] + b2 * v[2].uv[i];
    }
    a.color = b0 * v[0].color + b1 * v[1].color + b2 * v[2].color;
    return a;
}

}  // namespace

vec3 eval_triangle_emission(const Scene& scene, const EmissiveTriangle& t,
                            const EmissiveTriangleInfo& info, const EmitterSurface* surface,
                            const vec2& bary, const vec3& toward) {
    const bool front = glm::dot(info.normal, toward) > 0.0f;
    if (!front && !info.two_sided) return vec3(0.0f);
    const Material& m = material_or_default(scene, t.material);
    const float b2 = 1.0f - bary.x - bary.y;
    if (surface && emission_needs_surface(m)) {
        const SurfaceAttributes a = interpolate_surface(*surface, info.normal, bary.x, bary.y, b2);
        return compute_shading_point(scene, t.material, a, toward).emission;
    }
    const vec2 uv = bary.x * t.uv0 + bary.y * t.uv1 + b2 * t.uv2;
    // eval_emission reads uv_sets[tex_coord]: present the one stored set at that index.
    vec2 sets[4] = {uv, uv, uv, uv};
    return eval_emission(scene, m, sets, 4);
}

EmissiveTriangleInfo compute_emissive_info(const Scene& scene, const EmissiveTriangle& t) {
    EmissiveTriangleInfo info;
    const vec3 c = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
    const float len = glm::length(c);
    info.area = is_finite(len) ? 0.5f * len : 0.0f;
    if (len > 0.0f && is_finite(len)) info.normal = c / len;
    const Material& m = material_or_default(scene, t.material);
    info.two_sided = m.double_sided;
    if (!material_is_emissive(m) || !(info.area > 0.0f)) return info;
    if (!m.emissive_texture.valid()) {
        info.average_emission = m.emissive_factor * m.emissive_strength;
        return info;
    }
    // Textured emission: the average over a 4 x 4 stratified set of points on the
    // triangle, seen from the front and without a coat's dimming. Only light selection
    // uses it, so an estimate is enough (a poor one costs variance, never bias: every
    // triangle keeps a non-zero probability when it emits).
    constexpr int kStrata = 4;
    vec3 sum(0.0f);
    for (int i = 0; i < kStrata; ++i)
        for (int j = 0; j < kStrata; ++j) {
            const vec2 u((static_cast<float>(i) + 0.5f) / kStrata,
                         (static_cast<float>(j) + 0.5f) / kStrata);
            sum += eval_triangle_emission(scene, t, info, nullptr, sample_uniform_triangle(u),
                                          info.normal);
        }
    info.average_emission = sum / static_cast<float>(kStrata * kStrata);
    // A texture that is black at all 16 points still may emit elsewhere: keep 1% of the
    // untextured emission as a floor so the triangle can still be chosen.
    const vec3 floor_value = 0.01f * m.emissive_factor * m.emissive_strength;
    info.average_emission = glm::max(info.average_emission, floor_value);
    return info;
}

}  // namespace glint
