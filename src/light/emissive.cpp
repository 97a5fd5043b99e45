// Emissive triangle data: area, orientation, texture-aware emission and its average.
#include "light/emissive.h"

#include <algorithm>
#include <cmath>
#include <utility>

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

// Vertex `i` of `mesh` in world space as the path loop interpolates it at a hit
// (integrator.cpp): normals by the inverse transpose, tangents by the placement itself
// with the handedness reversed by a mirroring one. The geometric normal is left unset.
SurfaceAttributes world_vertex(const RenderMesh& mesh, uint32_t i, const mat4& world_from_object,
                               const mat3& normal_from_object, float handedness) {
    SurfaceAttributes a;
    if (!mesh.normals.empty()) a.shading_normal = normal_from_object * mesh.normals[i];
    if (!mesh.tangents.empty()) {
        const vec4& t = mesh.tangents[i];
        a.tangent = vec4(mat3(world_from_object) * vec3(t),
                         (t.w < 0.0f ? -1.0f : 1.0f) * handedness);
    }
    a.uv_count = static_cast<int>(std::min<size_t>(mesh.texcoords.size(), kMaxUvSets));
    for (int s = 0; s < a.uv_count; ++s) {
        const auto& set = mesh.texcoords[static_cast<size_t>(s)];
        if (!set.empty()) a.uv[static_cast<size_t>(s)] = set[i];
    }
    if (!mesh.colors.empty()) a.color = mesh.colors[i];
    return a;
}

}  // namespace

bool append_emissive_triangles(const Scene& scene, const RenderMesh& mesh,
                               const mat4& world_from_object,
                               std::vector<EmissiveTriangle>& triangles,
                               EmitterSurfaces& surfaces) {
    const Material& material = material_or_default(scene, mesh.material);
    if (!material_is_emissive(material) || material.unlit) return false;
    const int set = material.emissive_texture.tex_coord;
    const bool has_uv = set >= 0 && static_cast<size_t>(set) < mesh.texcoords.size() &&
                        !mesh.texcoords[static_cast<size_t>(set)].empty();
    const bool mirrors = glm::determinant(mat3(world_from_object)) < 0.0f;
    mat3 normal_from_object(1.0f);
    const bool with_surface =
        emission_needs_surface(material) && normal_matrix(world_from_object, normal_from_object);
    // The index is parallel to the triangles once any emitter has a surface.
    if (with_surface) surfaces.index.resize(triangles.size(), -1);
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
        EmissiveTriangle e;
        const uint32_t i0 = mesh.indices[3 * t], i1 = mesh.indices[3 * t + 1],
                       i2 = mesh.indices[3 * t + 2];
        e.p0 = transform_point(world_from_object, mesh.positions[i0]);
        e.p1 = transform_point(world_from_object, mesh.positions[i1]);
        e.p2 = transform_point(world_from_object, mesh.positions[i2]);
        // glTF 2.0, 3.7.4: a mirroring transform flips the winding; keep the emitter's
        // front (normal) on the same side as the shading code sees it.
        if (mirrors) std::swap(e.p1, e.p2);
        e.material = mesh.material;
        if (has_uv) {
            const auto& uv = mesh.texcoords[static_cast<size_t>(set)];
            e.uv0 = uv[i0];
            e.uv1 = uv[i1];
            e.uv2 = uv[i2];
            if (mirrors) std::swap(e.uv1, e.uv2);
        }
        triangles.push_back(e);
        if (with_surface) {
            EmitterSurface surface;
            const float handedness = mirrors ? -1.0f : 1.0f;
            surface.vertex = {
                world_vertex(mesh, i0, world_from_object, normal_from_object, handedness),
                world_vertex(mesh, i1, world_from_object, normal_from_object, handedness),
                world_vertex(mesh, i2, world_from_object, normal_from_object, handedness)};
            if (mirrors) std::swap(surface.vertex[1], surface.vertex[2]);
            surfaces.index.push_back(static_cast<int32_t>(surfaces.surfaces.size()));
            surfaces.surfaces.push_back(surface);
        } else if (!surfaces.index.empty()) {
            surfaces.index.push_back(-1);
        }
    }
    return true;
}

vec3 eval_triangle_emission(const Scene& scene, const EmissiveTriangle& t,
                            const EmissiveTriangleInfo& info, const EmitterSurface* surface,
                            const MaterialTextures* textures, const vec2& bary,
                            const vec3& toward) {
    const bool front = glm::dot(info.normal, toward) > 0.0f;
    if (!front && !info.two_sided) return vec3(0.0f);
    const Material& m = material_or_default(scene, t.material);
    const float b2 = 1.0f - bary.x - bary.y;
    if (surface && emission_needs_surface(m)) {
        const SurfaceAttributes a = interpolate_surface(*surface, info.normal, bary.x, bary.y, b2);
        return textures ? compute_shading_point(scene, m, *textures, a, toward).emission
                        : compute_shading_point(scene, t.material, a, toward).emission;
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
            sum += eval_triangle_emission(scene, t, info, nullptr, nullptr,
                                          sample_uniform_triangle(u), info.normal);
        }
    info.average_emission = sum / static_cast<float>(kStrata * kStrata);
    // A texture that is black at all 16 points still may emit elsewhere: keep 1% of the
    // untextured emission as a floor so the triangle can still be chosen.
    const vec3 floor_value = 0.01f * m.emissive_factor * m.emissive_strength;
    info.average_emission = glm::max(info.average_emission, floor_value);
    return info;
}

}  // namespace glint
