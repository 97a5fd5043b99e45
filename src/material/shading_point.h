// Material evaluation at a ray hit: combines a glTF material's factors, textures and the
// mesh's interpolated vertex data into the BRDF inputs, emission and a shading frame.
// Independent of Embree: the integrator fills SurfaceAttributes from its hit record.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/frame.h"
#include "glint/math.h"
#include "glint/scene.h"
#include "material/bsdf.h"
#include "material/texture.h"

namespace glint {

// UV sets carried per hit. glTF allows any TEXCOORD_n; materials in practice use 0 and 1.
// A texture naming a set beyond this is sampled as "no texture" (factor only).
constexpr int kMaxUvSets = 4;

// Interpolated vertex data at a hit, in world space.
struct SurfaceAttributes {
    vec3 geometric_normal{0.0f, 0.0f, 1.0f};  // unit, from the winding: front face is
                                              // counter-clockwise (glTF 2.0, 3.7.2.1)
    vec3 shading_normal{0.0f};  // interpolated vertex normal (need not be unit); zero or
                                // non-finite: the geometric normal is used
    vec4 tangent{0.0f};         // interpolated xyz (need not be unit) + handedness w;
                                // xyz zero: no tangent, the normal map is skipped
    std::array<vec2, kMaxUvSets> uv{};
    int uv_count = 0;           // number of valid entries in uv
    vec4 color{1.0f};           // COLOR_0, linear RGBA; (1,1,1,1) when absent
};

// Everything the integrator needs at a hit.
struct ShadingPoint {
    vec3 base_color{1.0f};  // factor x sRGB-decoded texture x COLOR_0 (linear RGB)
    float alpha = 1.0f;     // base colour alpha: factor x texture alpha x COLOR_0 alpha
    float metallic = 1.0f;
    float roughness = 1.0f;  // perceptual
    vec3 emission{0.0f};     // radiance leaving the surface toward wo (W / (m^2 sr));
                             // for unlit materials, the base colour
    bool unlit = false;      // KHR_materials_unlit: add `emission` and end the path
                             // (no BSDF); not a light for next-event estimation
    bool back_face = false;  // wo is on the back side of the triangle (the normals below
                             // have been flipped toward wo)
    vec3 geometric_normal{0.0f, 0.0f, 1.0f};  // world, unit, on wo's side
    Frame frame;          // world <-> local shading frame; frame.n is the final shading
                          // normal (normal-mapped, flipped, bent), dot(frame.n, wo) > 0
    MetalRoughBsdf bsdf;  // built from base_color, metallic, roughness
    // KHR_materials_transmission on a smooth surface (GGX alpha at its floor, so the
    // BTDF lobe is a ~0.06 degree beam straight through): the light passing straight
    // through, which the integrator follows as a pass-through event (continuing the
    // ray, and letting shadow rays through with this weight) instead of a BSDF lobe.
    // Zero: the surface blocks (or its transmission is in the BSDF, when rough).
    vec3 transmittance{0.0f};
};

// Evaluates material `material_index` of `scene` (kInvalidIndex or out of range: the
// spec's default material, glTF 2.0, 3.9.6) at a hit seen from direction wo_world (unit,
// pointing from the surface toward the viewer).
//
// Normal policy (in this order):
//  1. glTF 2.0, 3.9.3: the normal texture's RGB is mapped to [-1,1], XY scaled by
//     normalTexture.scale, normalised and taken to world space by the TBN frame built
//     from the interpolated normal and tangent (bitangent = cross(N, T) * tangent.w).
//  2. glTF 2.0, 3.9.5 (doubleSided): seen from the back, both normals are reversed. glint
//     does this for single-sided materials too (whether a back face is hit at all is the
//     integrator's decision), so the frame always faces wo.
//  3. Shading normals that would reflect wo below the geometric surface (including ones
//     facing away from wo) are bent toward the geometric normal just enough that the
//     mirror direction of wo lies 0.01 above the surface (Keller et al. 2017, "The Iray
//     Light Transport Simulation and Rendering System", appendix A.3). This prevents the
//     black pixels of shading normals behind the viewer; it never makes dot(n, wo) <= 0.
ShadingPoint compute_shading_point(const Scene& scene, int32_t material_index,
                                   const SurfaceAttributes& attributes,
                                   const vec3& wo_world);

// The textures compute_shading_point reads, bound once per frame (bind_textures)
// instead of resolved at every hit.
struct MaterialTextures {
    // base colour, metallic-roughness, emissive, normal, specular, specular colour,
    // clearcoat, clearcoat roughness, clearcoat normal, transmission, sheen colour,
    // sheen roughness, anisotropy, iridescence, iridescence thickness, diffuse
    // transmission, diffuse transmission colour
    std::array<BoundTexture, 17> bound;
    const BoundTexture& base_color() const { return bound[0]; }
    const BoundTexture& metallic_roughness() const { return bound[1]; }
    const BoundTexture& emissive() const { return bound[2]; }
    const BoundTexture& normal() const { return bound[3]; }
    const BoundTexture& specular() const { return bound[4]; }
    const BoundTexture& specular_color() const { return bound[5]; }
    const BoundTexture& clearcoat() const { return bound[6]; }
    const BoundTexture& clearcoat_roughness() const { return bound[7]; }
    const BoundTexture& clearcoat_normal() const { return bound[8]; }
    const BoundTexture& transmission() const { return bound[9]; }
    const BoundTexture& sheen_color() const { return bound[10]; }
    const BoundTexture& sheen_roughness() const { return bound[11]; }
    const BoundTexture& anisotropy() const { return bound[12]; }
    const BoundTexture& iridescence() const { return bound[13]; }
    const BoundTexture& iridescence_thickness() const { return bound[14]; }
    const BoundTexture& diffuse_transmission() const { return bound[15]; }
    const BoundTexture& diffuse_transmission_color() const { return bound[16]; }
};
MaterialTextures bind_material_textures(const Scene& scene, const Material& material);
// One entry per scene material, then one for the default material (index
// scene.materials.size()); textures_of() picks the entry material_or_default() would.
std::vector<MaterialTextures> bind_scene_materials(const Scene& scene);
const MaterialTextures& textures_of(const std::vector<MaterialTextures>& bound,
                                    int32_t material_index);

// The same shading point, for `material` with its textures bound (the renderer's path:
// the same result, without resolving the textures at every hit).
ShadingPoint compute_shading_point(const Scene& scene, const Material& material,
                                   const MaterialTextures& textures,
                                   const SurfaceAttributes& attributes,
                                   const vec3& wo_world);

// The geometric normal of `a` turned to face wo (unit; +Z when it is degenerate), as the
// shading point's geometric_normal; *back_face: wo sees the back (glTF 2.0, 3.9.5).
inline vec3 facing_geometric_normal(const SurfaceAttributes& a, const vec3& wo,
                                    bool* back_face) {
    vec3 ng = a.geometric_normal;
    if (!is_finite(ng) || !(glm::dot(ng, ng) > 0.0f)) ng = vec3(0.0f, 0.0f, 1.0f);
    ng = glm::normalize(ng);
    *back_face = glm::dot(ng, wo) < 0.0f;
    return *back_face ? -ng : ng;
}

// The material, or the default material when the index is invalid.
const Material& material_or_default(const Scene& scene, int32_t material_index);

// Base colour alpha only (factor x texture alpha x COLOR_0 alpha): cheap enough for an
// intersection filter.
float eval_base_alpha(const Scene& scene, const Material& material,
                      const SurfaceAttributes& attributes);

// Probability that a ray stops at this surface (glTF 2.0, 3.9.4 "alphaMode"):
// OPAQUE 1 (alpha ignored); MASK 1 if alpha >= alphaCutoff else 0; BLEND alpha, to be
// used for stochastic transparency (continue through the surface with 1 - coverage).
float eval_coverage(const Scene& scene, const Material& material,
                    const SurfaceAttributes& attributes);

// Emitted radiance of a material at a point (emissiveFactor x sRGB emissive texture x
// KHR_materials_emissive_strength), independent of direction. Used by the shading point
// and by the emissive-triangle lights so that both see the same value.
vec3 eval_emission(const Scene& scene, const Material& material, const vec2* uv_sets,
                   int uv_count);

// Step 3 above, exposed for tests: returns a unit normal n' with dot(n', wo) > 0 given a
// unit geometric normal ng with dot(ng, wo) > 0.
vec3 bend_shading_normal(const vec3& shading_normal, const vec3& geometric_normal,
                         const vec3& wo);

}  // namespace glint
