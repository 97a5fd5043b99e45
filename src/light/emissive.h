// Emissive triangles as area lights: world-space vertices plus the material's emission
// (constant factor x strength, optionally x an sRGB emissive texture evaluated at the
// sampled point), uniform area sampling and solid-angle pdfs for MIS.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "glint/math.h"
#include "geom/render_mesh.h"
#include "glint/scene.h"
#include "material/shading_point.h"

namespace glint {

struct EmissiveTriangle {
    vec3 p0{0.0f}, p1{0.0f}, p2{0.0f};  // world space; front face counter-clockwise
    int32_t material = kInvalidIndex;   // Scene material (for emission and its texture)
    vec2 uv0{0.0f}, uv1{0.0f}, uv2{0.0f};  // the UV set the emissive texture reads
                                           // (material.emissive_texture.tex_coord)
};

// An emissive triangle's vertex attributes in world space, in the order of p0, p1, p2
// (geometric_normal unused: the triangle's own normal is). Materials with a clearcoat
// need them: KHR_materials_clearcoat dims emission by the coat's strength and normal
// (textures, normal map) at the point, so a light sample shades its point as a ray
// hit there is shaded.
struct EmitterSurface {
    std::array<SurfaceAttributes, 3> vertex;
};

// The EmitterSurfaces of the triangles that need one, and which triangle has which.
struct EmitterSurfaces {
    std::vector<int32_t> index;  // empty (none has one), or per triangle its entry or -1
    std::vector<EmitterSurface> surfaces;

    const EmitterSurface* find(size_t triangle) const {
        if (triangle >= index.size() || index[triangle] < 0) return nullptr;
        return &surfaces[static_cast<size_t>(index[triangle])];
    }
};

// Derived per-triangle data, computed once by the light sampler.
struct EmissiveTriangleInfo {
    vec3 normal{0.0f, 0.0f, 1.0f};  // unit, front side (right-hand rule on p0 p1 p2)
    float area = 0.0f;
    bool two_sided = false;         // material.doubleSided: emits from both faces
    vec3 average_emission{0.0f};    // for the power estimate only
};

EmissiveTriangleInfo compute_emissive_info(const Scene& scene, const EmissiveTriangle& t);

// Appends the triangles of `mesh`, placed by `world_from_object` (identity for a mesh
// already in world space), to `triangles` when its material emits, each as the path loop
// sees it at a hit: glTF 2.0, 3.7.4, a mirroring placement reverses the winding, so its
// second and third vertices trade places to keep the front on the normal's side. Those
// of a material with emission_needs_surface() get their EmitterSurface (and
// `surfaces.index` stays parallel to `triangles` from then on). False (nothing
// appended) when the material does not emit.
bool append_emissive_triangles(const Scene& scene, const RenderMesh& mesh,
                               const mat4& world_from_object,
                               std::vector<EmissiveTriangle>& triangles,
                               EmitterSurfaces& surfaces);

// Radiance leaving the triangle at barycentrics (b0, b1) (b2 = 1 - b0 - b1) in
// direction `toward` (unit, world), the value compute_shading_point() gives a ray hit
// there as emission: zero on the back of a single-sided material, and dimmed by a
// clearcoat, for which `surface` (may be null: no coat is applied) carries the
// vertices' attributes. `textures`: the material's bound textures (may be null: they
// are resolved here).
vec3 eval_triangle_emission(const Scene& scene, const EmissiveTriangle& t,
                            const EmissiveTriangleInfo& info, const EmitterSurface* surface,
                            const MaterialTextures* textures, const vec2& bary,
                            const vec3& toward);

// Whether eval_triangle_emission needs an EmitterSurface for a triangle of `material`.
bool emission_needs_surface(const Material& material);

// Whether a material emits at all (a non-zero emissive factor x strength).
bool material_is_emissive(const Material& material);

}  // namespace glint
