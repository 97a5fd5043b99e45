// Material evaluation at a hit: glTF 2.0 section 3.9 factors x textures x vertex colour,
// normal mapping, back-face handling and shading-normal bending, then the BRDF inputs.
#include "material/shading_point.h"

#include <algorithm>
#include <cmath>

#include "material/texture.h"

namespace glint {

const Material& material_or_default(const Scene& scene, int32_t material_index) {
    if (material_index >= 0 && material_index < static_cast<int32_t>(scene.materials.size()))
        return scene.materials[static_cast<size_t>(material_index)];
    return default_material();
}

float eval_base_alpha(const Scene& scene, const Material& m, const SurfaceAttributes& a) {
    float alpha = m.base_color_factor.w * a.color.w;
    if (m.base_color_texture.valid())
        alpha *= eval_texture(scene, m.base_color_texture, a.uv.data(), a.uv_count,
                              ColorSpace::Linear).w;
    return std::clamp(is_finite(alpha) ? alpha : 1.0f, 0.0f, 1.0f);
}

float eval_coverage(const Scene& scene, const Material& m, const SurfaceAttributes& a) {
    switch (m.alpha_mode) {
        case AlphaMode::Mask:
            return eval_base_alpha(scene, m, a) >= m.alpha_cutoff ? 1.0f : 0.0f;
        case AlphaMode::Blend:
            return eval_base_alpha(scene, m, a);
        case AlphaMode::Opaque:
        default:
            return 1.0f;
    }
}

namespace {

// `emissive` is m.emissive_texture or its binding.
template <typename Texture>
vec3 emission_at(const Material& m, TextureLookup& textures, const Texture& emissive) {
    vec3 e = m.emissive_factor * m.emissive_strength;
    if (m.emissive_texture.valid() && (e.x > 0.0f || e.y > 0.0f || e.z > 0.0f))
        e *= vec3(textures.eval(emissive, ColorSpace::Srgb));
    return is_finite(e) ? glm::max(e, vec3(0.0f)) : vec3(0.0f);
}

}  // namespace

vec3 eval_emission(const Scene& scene, const Material& m, const vec2* uv_sets,
                   int uv_count) {
    TextureLookup textures(scene, uv_sets, uv_count);
    return emission_at(m, textures, m.emissive_texture);
}

namespace {

// bend_shading_normal's body, forced inline into the shading point (the clearcoat's
// normal calls the out-of-line copy).
[[gnu::always_inline]] inline vec3 bend_normal(const vec3& ns, const vec3& ng,
                                               const vec3& wo) {
    // 0.01: the mirror direction is kept at least ~0.6 degrees above the geometric
    // surface, so a glossy lobe around it is not cut in half by the surface.
    constexpr float kMinReflectedCos = 0.01f;
    const vec3 r = 2.0f * glm::dot(wo, ns) * ns - wo;
    const float r_dot_ng = glm::dot(r, ng);
    if (r_dot_ng >= kMinReflectedCos && glm::dot(ns, wo) > 0.0f) return ns;
    // Lift r to exactly the threshold elevation (keeping its azimuth), then take the
    // half vector with wo: a normal that mirrors wo onto the corrected direction.
    vec3 r_t = r - r_dot_ng * ng;
    float t_len2 = glm::dot(r_t, r_t);
    if (!(t_len2 > 1e-12f)) {  // r along -ng: use wo's azimuth instead (1e-12: zero)
        r_t = -(wo - glm::dot(wo, ng) * ng);
        t_len2 = glm::dot(r_t, r_t);
        if (!(t_len2 > 1e-12f)) return ng;  // wo along ng: ng itself mirrors wo upward
    }
    const vec3 r_fixed = r_t * (std::sqrt(1.0f - kMinReflectedCos * kMinReflectedCos) /
                                std::sqrt(t_len2)) +
                         kMinReflectedCos * ng;
    const vec3 h = wo + r_fixed;
    const float len2 = glm::dot(h, h);
    // Degenerate only if wo == -r_fixed, impossible while both are above the surface;
    // the geometric normal is the safe answer anyway.
    if (!(len2 > 0.0f)) return ng;
    return h / std::sqrt(len2);
}

}  // namespace

vec3 bend_shading_normal(const vec3& ns, const vec3& ng, const vec3& wo) {
    return bend_normal(ns, ng, wo);
}

MaterialTextures bind_material_textures(const Scene& scene, const Material& m) {
    const TextureRef* refs[17] = {&m.base_color_texture,       &m.metallic_roughness_texture,
                                  &m.emissive_texture,         &m.normal_texture,
                                  &m.specular_texture,         &m.specular_color_texture,
                                  &m.clearcoat_texture,        &m.clearcoat_roughness_texture,
                                  &m.clearcoat_normal_texture, &m.transmission_texture,
                                  &m.sheen_color_texture,      &m.sheen_roughness_texture,
                                  &m.anisotropy_texture,       &m.iridescence_texture,
                                  &m.iridescence_thickness_texture,
                                  &m.diffuse_transmission_texture,
                                  &m.diffuse_transmission_color_texture};
    MaterialTextures out;
    static_assert(std::tuple_size<decltype(out.bound)>::value == 17);
    bind_textures(scene, refs, out.bound.data(), 17);
    return out;
}

std::vector<MaterialTextures> bind_scene_materials(const Scene& scene) {
    std::vector<MaterialTextures> out;
    out.reserve(scene.materials.size() + 1);
    for (const Material& m : scene.materials) out.push_back(bind_material_textures(scene, m));
    out.push_back(bind_material_textures(scene, default_material()));
    return out;
}

const MaterialTextures& textures_of(const std::vector<MaterialTextures>& bound,
                                    int32_t material_index) {
    if (material_index >= 0 && static_cast<size_t>(material_index) + 1 < bound.size())
        return bound[static_cast<size_t>(material_index)];
    return bound.back();
}

namespace {

// glTF 2.0, 3.9.3: the unit normal that the normal-map texel `texel` (RGB in [0, 1],
// XY scaled by `scale`) gives in the TBN frame, or `n` when the texel has no direction.
[[gnu::always_inline]] inline vec3 normal_mapped(const vec3& n, const Frame& tbn,
                                                 const vec4& texel, float scale) {
    vec3 t = vec3(texel) * 2.0f - vec3(1.0f);
    t.x *= scale;
    t.y *= scale;
    const float len2 = glm::dot(t, t);
    if (!(len2 > 1e-20f) || !is_finite(t)) return n;  // 1e-20: a zero vector
    const vec3 mapped = tbn.to_world(t / std::sqrt(len2));
    const float l2 = glm::dot(mapped, mapped);
    return l2 > 1e-20f ? mapped / std::sqrt(l2) : n;
}

// KHR_materials_clearcoat: strength factor x texture R, roughness factor x texture G
// (linear), and the layer's normal: the interpolated normal `interpolated` through the
// layer's own normal map when it has one (and a tangent frame), else unmapped; turned
// toward wo (`side`) and bent like the shading normal, then given to the BSDF in the
// shading frame. Out of line: coated materials are rare, and the uncoated shading point
// should not carry this code (it cost 7% of a DamagedHelmet render inlined).
[[gnu::noinline]] void add_clearcoat(const Material& m, const MaterialTextures& bound,
                                     TextureLookup& textures, const Frame& tbn,
                                     bool has_tangent, const vec3& interpolated, float side,
                                     const vec3& wo, ShadingPoint& sp) {
    float coat = m.clearcoat_factor;
    if (m.clearcoat_texture.valid())
        coat *= textures.eval(bound.clearcoat(), ColorSpace::Linear).x;
    float roughness = m.clearcoat_roughness_factor;
    if (m.clearcoat_roughness_texture.valid())
        roughness *= textures.eval(bound.clearcoat_roughness(), ColorSpace::Linear).y;
    vec3 nc = interpolated;
    if (m.clearcoat_normal_texture.valid() && has_tangent)
        nc = normal_mapped(nc, tbn, textures.eval(bound.clearcoat_normal(), ColorSpace::Linear),
                           m.clearcoat_normal_texture.scale);
    nc = bend_shading_normal(nc * side, sp.geometric_normal, wo);
    set_clearcoat(sp.bsdf, coat, roughness, sp.frame.to_local(nc));
}

// KHR_materials_sheen: colour factor x sRGB texture RGB, roughness factor x texture A
// (linear). Out of line, like the coat.
[[gnu::noinline]] void add_sheen(const Material& m, const MaterialTextures& bound,
                                 TextureLookup& textures, ShadingPoint& sp) {
    vec3 color = m.sheen_color_factor;
    if (m.sheen_color_texture.valid())
        color *= vec3(textures.eval(bound.sheen_color(), ColorSpace::Srgb));
    float roughness = m.sheen_roughness_factor;
    if (m.sheen_roughness_texture.valid())
        roughness *= textures.eval(bound.sheen_roughness(), ColorSpace::Linear).w;
    set_sheen(sp.bsdf, color, roughness);
}

// KHR_materials_anisotropy ("Implementation"): the direction (cos, sin) of the rotation,
// or the texture's RG mapped to [-1, 1], normalised and rotated by it; the strength
// factor x texture B. The direction lies in the interpolated normal's tangent frame
// `tbn`; the shading frame's x axis becomes its projection onto the shading plane (the
// BSDF's anisotropic lobes are aligned with x). Out of line, like the coat.
[[gnu::noinline]] void add_anisotropy(const Material& m, const MaterialTextures& bound,
                                      TextureLookup& textures, const Frame& tbn,
                                      ShadingPoint& sp) {
    const float c = std::cos(m.anisotropy_rotation), s = std::sin(m.anisotropy_rotation);
    vec2 direction(c, s);
    float strength = m.anisotropy_strength;
    if (m.anisotropy_texture.valid()) {
        const vec4 texel = textures.eval(bound.anisotropy(), ColorSpace::Linear);
        vec2 d(2.0f * texel.x - 1.0f, 2.0f * texel.y - 1.0f);
        const float len2 = glm::dot(d, d);
        // A texel without a direction keeps the tangent's (1e-20: zero; 8-bit RG of
        // 128 is 1/255 off zero and normalises to a diagonal, as the extension's GLSL
        // does).
        d = len2 > 1e-20f && std::isfinite(len2) ? d / std::sqrt(len2) : vec2(1.0f, 0.0f);
        direction = vec2(c * d.x - s * d.y, s * d.x + c * d.y);
        strength *= texel.z;
    }
    const vec3 t = tbn.t * direction.x + tbn.b * direction.y;
    sp.frame = Frame::from_normal_tangent(sp.frame.n, t, 1.0f);
    set_anisotropy(sp.bsdf, strength);
}

// KHR_materials_iridescence: strength factor x texture R; thickness the maximum, or
// mix(minimum, maximum, texture G) with a thickness texture (both linear). Out of line,
// like the coat.
[[gnu::noinline]] void add_iridescence(const Material& m, const MaterialTextures& bound,
                                       TextureLookup& textures, ShadingPoint& sp) {
    float strength = m.iridescence_factor;
    if (m.iridescence_texture.valid())
        strength *= textures.eval(bound.iridescence(), ColorSpace::Linear).x;
    float thickness = m.iridescence_thickness_max;
    if (m.iridescence_thickness_texture.valid())
        thickness = glm::mix(m.iridescence_thickness_min, m.iridescence_thickness_max,
                             textures.eval(bound.iridescence_thickness(), ColorSpace::Linear).y);
    set_iridescence(sp.bsdf, strength, m.iridescence_ior, thickness);
}

// KHR_materials_transmission: factor x texture R (linear). A smooth surface (GGX alpha
// at its floor: the BTDF lobe is a beam straight through) keeps its transmitted light
// out of the BSDF as `transmittance`, which the integrator follows without scattering;
// a rough one gets the BTDF lobe. Out of line, like the coat.
[[gnu::noinline]] void add_transmission(const Material& m, const MaterialTextures& bound,
                                        TextureLookup& textures, const vec3& wo,
                                        ShadingPoint& sp) {
    float t = m.transmission_factor;
    if (m.transmission_texture.valid())
        t *= textures.eval(bound.transmission(), ColorSpace::Linear).x;
    const bool smooth = !(sp.bsdf.alpha > kMinGgxAlpha) && !sp.bsdf.anisotropic;
    set_transmission(sp.bsdf, t, !smooth);
    if (!smooth) {
        // KHR_materials_volume: a rough boundary refracts, by n(beyond) / n(wo's side);
        // the frame faces wo, so seen from inside (a back face) that is 1 / ior.
        if (m.is_volume_boundary()) {
            const float ior = std::max(m.ior, 1.0f);
            set_refraction(sp.bsdf, sp.back_face ? 1.0f / ior : ior);
        }
        return;
    }
    const vec3 wo_local = sp.frame.to_local(wo);
    sp.transmittance = smooth_transmittance(sp.bsdf, t, wo_local);
    // KHR_materials_sheen's albedo scaling dims the material beneath the fibres, its
    // straight transmission too (for which |N.L| = |N.V|).
    if (sp.bsdf.sheen > 0.0f) sp.transmittance *= sheen_albedo_scaling(sp.bsdf, wo_local, wo_local);
    // KHR_materials_clearcoat's mix(material, coat, coat Fc) dims all of the material,
    // its transmitted light too (the rough BTDF lobe gets this from the BSDF's mix).
    if (sp.bsdf.coat > 0.0f) sp.transmittance *= 1.0f - clearcoat_weight(sp.bsdf, wo_local);
}

// KHR_materials_diffuse_transmission: factor x texture A (linear), colour factor x sRGB
// texture RGB. After the transmission, whose diffuse share it splits. Out of line, like
// the coat.
[[gnu::noinline]] void add_diffuse_transmission(const Material& m, const MaterialTextures& bound,
                                                TextureLookup& textures, ShadingPoint& sp) {
    float dt = m.diffuse_transmission_factor;
    if (m.diffuse_transmission_texture.valid())
        dt *= textures.eval(bound.diffuse_transmission(), ColorSpace::Linear).w;
    vec3 color = m.diffuse_transmission_color_factor;
    if (m.diffuse_transmission_color_texture.valid())
        color *= vec3(textures.eval(bound.diffuse_transmission_color(), ColorSpace::Srgb));
    set_diffuse_transmission(sp.bsdf, dt, color);
}

}  // namespace

ShadingPoint compute_shading_point(const Scene& scene, int32_t material_index,
                                   const SurfaceAttributes& a, const vec3& wo) {
    const Material& m = material_or_default(scene, material_index);
    return compute_shading_point(scene, m, bind_material_textures(scene, m), a, wo);
}

ShadingPoint compute_shading_point(const Scene& scene, const Material& m,
                                   const MaterialTextures& bound, const SurfaceAttributes& a,
                                   const vec3& wo) {
    ShadingPoint sp;
    const vec2* uvs = a.uv.data();
    const int uv_count = std::min(a.uv_count, kMaxUvSets);
    TextureLookup textures(scene, uvs, uv_count);

    // Base colour and alpha (glTF 2.0, 3.9.2): factor x sRGB texture x COLOR_0.
    vec4 base = m.base_color_factor * a.color;
    if (m.base_color_texture.valid())
        base *= textures.eval(bound.base_color(), ColorSpace::Srgb);
    sp.base_color = glm::clamp(vec3(base), vec3(0.0f), vec3(1.0f));
    sp.alpha = std::clamp(base.w, 0.0f, 1.0f);

    if (m.unlit) {
        // KHR_materials_unlit: the surface shows its base colour; no lighting.
        sp.unlit = true;
        sp.emission = sp.base_color;
    }

    // Metallic and roughness (glTF 2.0, 3.9.2): B = metalness, G = roughness, linear.
    float metallic = m.metallic_factor;
    float roughness = m.roughness_factor;
    if (m.metallic_roughness_texture.valid()) {
        const vec4 mr = textures.eval(bound.metallic_roughness(), ColorSpace::Linear);
        metallic *= mr.z;
        roughness *= mr.y;
    }
    if (!m.unlit) sp.emission = emission_at(m, textures, bound.emissive());

    // Geometric normal facing wo (glTF 2.0, 3.9.5: back faces see reversed normals).
    const vec3 ng = facing_geometric_normal(a, wo, &sp.back_face);
    const float side = sp.back_face ? -1.0f : 1.0f;
    // A single-sided material seen from the back does not emit: glint treats emission as
    // leaving the front face only unless the material is double-sided.
    if (sp.back_face && !m.double_sided && !m.unlit) sp.emission = vec3(0.0f);

    // Interpolated shading normal, then the normal map in its TBN frame (3.9.3).
    vec3 ns = a.shading_normal;
    if (!is_finite(ns) || !(glm::dot(ns, ns) > 1e-20f))  // 1e-20: a zero normal
        ns = side * ng;  // the winding's normal, like the interpolated one
    ns = glm::normalize(ns);
    const vec3 tangent = vec3(a.tangent);
    Frame tbn = Frame::from_normal_tangent(ns, is_finite(tangent) ? tangent : vec3(0.0f),
                                           a.tangent.w);
    const bool has_tangent = is_finite(tangent) && glm::dot(tangent, tangent) > 1e-20f;
    const vec3 interpolated = ns;  // the clearcoat's normal without its own map
    if (m.normal_texture.valid() && has_tangent)
        ns = normal_mapped(ns, tbn, textures.eval(bound.normal(), ColorSpace::Linear),
                           m.normal_texture.scale);
    ns *= side;
    sp.geometric_normal = ng;
    ns = bend_normal(ns, ng, wo);

    // The shading frame keeps the tangent direction when there is one; the isotropic
    // BRDF does not depend on it, KHR_materials_anisotropy turns it (add_anisotropy).
    sp.frame = Frame::from_normal_tangent(ns, tangent, 1.0f);

    sp.metallic = std::clamp(is_finite(metallic) ? metallic : 1.0f, 0.0f, 1.0f);
    sp.roughness = std::clamp(is_finite(roughness) ? roughness : 1.0f, 0.0f, 1.0f);
    sp.bsdf = make_metal_rough_bsdf(sp.base_color, sp.metallic, sp.roughness);

    // KHR_materials_ior and KHR_materials_specular: the dielectric's Fresnel. Strength
    // is factor x texture A (linear), colour factor x texture RGB (sRGB).
    float specular = m.specular_factor;
    if (m.specular_texture.valid())
        specular *= textures.eval(bound.specular(), ColorSpace::Linear).w;
    vec3 specular_color = m.specular_color_factor;
    if (m.specular_color_texture.valid())
        specular_color *= vec3(textures.eval(bound.specular_color(), ColorSpace::Srgb));
    set_dielectric_specular(sp.bsdf, m.ior, specular_color, specular);

    // KHR_materials_anisotropy, before the layers: the coat's normal is handed to the
    // BSDF in the final shading frame.
    if (m.anisotropy_strength > 0.0f && !m.unlit) add_anisotropy(m, bound, textures, tbn, sp);
    // KHR_materials_iridescence must not be used with KHR_materials_unlit (its exclusions);
    // before the transmission, whose straight transmittance the film dims.
    if (m.iridescence_factor > 0.0f && !m.unlit) add_iridescence(m, bound, textures, sp);

    // KHR_materials_sheen must not be used with KHR_materials_unlit (its exclusions).
    if (!m.unlit && (m.sheen_color_factor.x > 0.0f || m.sheen_color_factor.y > 0.0f ||
                     m.sheen_color_factor.z > 0.0f))
        add_sheen(m, bound, textures, sp);
    if (m.clearcoat_factor > 0.0f) {
        add_clearcoat(m, bound, textures, tbn, has_tangent, interpolated, side, wo, sp);
        // KHR_materials_clearcoat, "Emission": the coat lies over the emission too, which
        // it dims by 1 - clearcoat x Fc(V.Nc). Emissive triangles sampled as lights get
        // this same value (eval_triangle_emission shades the light point).
        if (!m.unlit && sp.bsdf.coat > 0.0f)
            sp.emission *= 1.0f - clearcoat_weight(sp.bsdf, sp.frame.to_local(wo));
    }
    // KHR_materials_transmission must not be used with KHR_materials_unlit (the
    // extension's exclusions); an unlit surface stays unlit.
    if (m.transmission_factor > 0.0f && !m.unlit) add_transmission(m, bound, textures, wo, sp);
    // KHR_materials_diffuse_transmission must not be used with KHR_materials_unlit either.
    if (m.diffuse_transmission_factor > 0.0f && !m.unlit)
        add_diffuse_transmission(m, bound, textures, sp);
    return sp;
}

}  // namespace glint
