// The glTF 2.0 metallic-roughness BRDF (glTF 2.0, Appendix B "BRDF Implementation"):
// Lambert diffuse + GGX specular with height-correlated Smith visibility, mixed by
// Schlick Fresnel (f0 = 0.04 for the dielectric, base colour for the metal). Evaluation,
// importance sampling (cosine + GGX visible normals) and pdfs in the local shading frame.
#pragma once

#include "glint/math.h"

namespace glint {

// Smallest GGX alpha used. glint clamps instead of switching to a delta mirror, so one
// code path (eval/sample/pdf, NEE and MIS) covers roughness 0: alpha = max(roughness^2,
// 1e-3). At 1e-3 the lobe is a ~0.06 degree wide highlight, indistinguishable from a
// mirror in an image, while D, its pdf and the Smith terms stay finite in float (peak
// D = 1 / (pi alpha^2) ~ 3e5).
constexpr float kMinGgxAlpha = 1e-3f;

// Dielectric reflectance at normal incidence for ior 1.5 (glTF 2.0, Appendix B.3.2).
constexpr float kDielectricF0 = 0.04f;

// Energy: the spec's fresnel_mix weights the diffuse base by 1 - F(V.H) per direction,
// so the model is not energy conserving everywhere: metals and rough dielectrics reflect
// at most what they receive, but a smooth white dielectric seen at grazing angles
// reflects up to ~1.6x (mirror Fresnel on top of an undiminished Lambert term). glint
// follows the spec rather than correcting this (bsdf_test pins the behaviour).

// Parameters of one BRDF instance, all linear. Build with make_metal_rough_bsdf().
struct MetalRoughBsdf {
    vec3 base_color{1.0f};   // linear RGB in [0,1]
    float metallic = 1.0f;   // [0,1]
    float roughness = 1.0f;  // perceptual roughness in [0,1]
    float alpha = 1.0f;      // GGX alpha = max(roughness^2, kMinGgxAlpha)
    // The dielectric's Schlick Fresnel end points, F = f0 + (f90 - f0) (1 - V.H)^5:
    // 0.04 and 1 in the core material; KHR_materials_ior and KHR_materials_specular
    // change them (set_dielectric_specular). The metal's are base_color and 1.
    vec3 dielectric_f0{kDielectricF0};
    float dielectric_f90 = 1.0f;
    // KHR_materials_clearcoat (set_clearcoat): a GGX layer of weight `coat` on top,
    // around its own unit normal `coat_normal` (local frame; z when the coat follows the
    // shading normal). coat = 0: no layer, the core material exactly.
    float coat = 0.0f;
    float coat_alpha = kMinGgxAlpha;  // max(clearcoatRoughness^2, kMinGgxAlpha)
    vec3 coat_normal{0.0f, 0.0f, 1.0f};
    // KHR_materials_transmission (set_transmission): the dielectric's base is
    // mix(diffuse, specular_btdf x base_color, transmission). diffuse_weight is the
    // diffuse share 1 - transmission; `transmission` is the weight of the rough BTDF
    // lobe, which the shading point sets to 0 (keeping diffuse_weight) when it takes a
    // smooth surface's transmission out of the BSDF as a straight pass-through.
    float transmission = 0.0f;
    float diffuse_weight = 1.0f;
    // KHR_materials_diffuse_transmission (set_diffuse_transmission): the share
    // `diffuse_transmission` of the diffuse base transmits, as a Lambertian BTDF to the
    // other side of the surface, with the colour diffuse_transmission_color times the
    // diffuse share it was given (diffuse_weight keeps the reflected rest). 0: none,
    // the material exactly.
    float diffuse_transmission = 0.0f;
    vec3 diffuse_transmission_color{0.0f};
    // KHR_materials_volume (set_refraction): the rough BTDF lobe refracts, for the
    // relative index eta = n(below the surface) / n(above, wo's side). 0: thin-walled.
    float eta = 0.0f;
    // KHR_materials_sheen (set_sheen): a layer of fibres of colour sheen_color over the
    // material (beneath the coat). `sheen` is the colour's largest component (0: no
    // layer, the material exactly); sheen_roughness is the perceptual roughness the
    // albedo table is indexed by, sheen_alpha its square (at least kMinSheenAlpha).
    vec3 sheen_color{0.0f};
    float sheen = 0.0f;
    float sheen_roughness = 0.0f;
    float sheen_alpha = 1.0f;
    // KHR_materials_anisotropy (set_anisotropy): when `anisotropic`, the base's GGX lobes
    // (specular reflection and the thin-walled BTDF) have alpha_t along the local x axis
    // (the anisotropy direction, which the shading point puts there) and `alpha` along y.
    // false: isotropic, alpha_t unused, the core material exactly.
    float alpha_t = 1.0f;
    bool anisotropic = false;
    // KHR_materials_iridescence (set_iridescence): a thin film of strength `iridescence`
    // (0: none, the material exactly), index of refraction iridescence_ior and thickness
    // in nanometres over the base, whose Fresnel terms become
    // mix(F, iridescent_fresnel(...), iridescence).
    float iridescence = 0.0f;
    float iridescence_ior = 1.3f;
    float iridescence_thickness = 400.0f;
};

// Smallest Charlie alpha used: sheenRoughness 0 (the extension's default) would make the
// distribution a line at grazing angles. At 1e-3 (sheenRoughness ~0.03) the fibres'
// highlight is a sliver at the silhouette, and D's exponent 1 / (2 alpha) = 500 stays
// finite in float.
constexpr float kMinSheenAlpha = 1e-3f;

// Clamps the inputs to their valid ranges (non-finite values become the glTF defaults'
// neutral 0 / 1) and derives alpha.
MetalRoughBsdf make_metal_rough_bsdf(const vec3& base_color, float metallic,
                                     float roughness);

// KHR_materials_specular ("Implementation", with KHR_materials_ior's f0 in place of
// 0.04): f0 = min(((ior - 1) / (ior + 1))^2 specular_color, 1) specular and
// f90 = specular. Its fresnel_mix then weights the specular lobe by F (RGB) and the
// diffuse base by 1 - max(F). ior 1.5, colour (1, 1, 1) and specular 1 leave the core
// material's 0.04 and 1 exactly. Non-finite or negative inputs count as the defaults /
// 0; specular is clamped to [0, 1].
void set_dielectric_specular(MetalRoughBsdf& bsdf, float ior, const vec3& specular_color,
                             float specular);

// KHR_materials_clearcoat ("Layering"): the coated BRDF is
//   mix(material, clearcoat_brdf, coat * Fc),  Fc = 0.04 + 0.96 (1 - |V.Nc|)^5,
// with clearcoat_brdf Appendix B's specular_brdf (D V, no Fresnel) for the normal Nc
// (`coat_normal`, unit, local frame) and alpha = roughness^2. `coat` is clamped to [0, 1],
// roughness to [0, 1]; a non-finite or zero normal keeps z.
void set_clearcoat(MetalRoughBsdf& bsdf, float coat, float roughness, const vec3& coat_normal);

// KHR_materials_transmission ("Transmission BTDF"): the dielectric's base becomes
// mix(diffuse_brdf(baseColor), specular_btdf(alpha) * baseColor, transmission). The
// surface is thin-walled (no KHR_materials_volume): specular_btdf is the extension's
// V_T D_T around the half vector H_T = normalize(V + L') of the view and the light
// mirrored through the surface, L' = L - 2 (N.L) N, with the separable Smith
// V_T = 1 / ((|N.L| + sqrt(a^2 + (1 - a^2) (N.L)^2)) (|N.V| + sqrt(...(N.V)^2))).
// Like the specular lobe's diffuse base, the transmitted light is weighted by
// 1 - max(F(V.H_T)) (KHR_materials_specular's fresnel_mix). `transmission` is clamped
// to [0, 1]; `lobe` false keeps only the diffuse share 1 - transmission (the caller
// handles the transmitted light itself, see ShadingPoint::transmittance).
void set_transmission(MetalRoughBsdf& bsdf, float transmission, bool lobe);

// KHR_materials_diffuse_transmission ("Material Structure Updates"): the diffuse base
// becomes mix(diffuse_brdf(baseColor), diffuse_btdf(color), diffuse_transmission), with
// diffuse_btdf = color / pi for wi on the other side of the surface than wo. It lies
// inside the dielectric's fresnel_mix like the diffuse it replaces, so it is weighted
// by 1 - max(F(V.H_T)) at the half vector of the view and the light mirrored through
// the surface (as the thin-walled BTDF is). Call after set_transmission: with
// KHR_materials_transmission the diffuse base is itself the 1 - transmission share.
// diffuse_transmission is clamped to [0, 1], the colour's components too (non-finite:
// 0 and 1).
void set_diffuse_transmission(MetalRoughBsdf& bsdf, float diffuse_transmission,
                              const vec3& color);

// KHR_materials_volume: the BTDF lobe of set_transmission becomes the boundary of a
// medium, Walter et al. 2007 ("Microfacet Models for Refraction through Rough
// Surfaces", EGSR), with eta = n(below) / n(above): the generalised half vector
// H = normalize(V + eta L) (turned to N.H > 0), and
//   f = (1 - metallic) transmission baseColor (1 - max(F)) |L.H| |V.H| eta^2 G2 D
//       / (|N.L| N.V (V.H + eta L.H)^2),
// F at the half vector's angle on the less dense side. Like a smooth boundary, it
// leaves out the radiance scaling 1 / eta^2, which cancels for light that enters and
// leaves a medium. Sampled by refracting V about a visible normal. Seen from inside
// (eta < 1) every facet's Fresnel, the reflection lobe's too, is taken at its outer
// angle, and a facet past the critical angle reflects all (no refracted direction).
// eta within 1e-3 of 1 (no bending) or not finite keeps the thin-walled lobe.
void set_refraction(MetalRoughBsdf& bsdf, float eta);

// KHR_materials_sheen ("Sheen layering", albedo-scaling technique): the BRDF becomes
//   f = sheenColor D_charlie V_charlie + material * sheenAlbedoScaling,
//   sheenAlbedoScaling = min(1 - max3(sheenColor) E(N.V), 1 - max3(sheenColor) E(N.L)),
// with the "Charlie" distribution and visibility of Conty and Kulla (2017) for
// alpha = sheenRoughness^2 and E the layer's directional albedo (sheen_albedo). The
// clearcoat, when present, lies on top of this. Colour components are clamped to
// [0, 1] (non-finite: 0), roughness to [0, 1].
void set_sheen(MetalRoughBsdf& bsdf, const vec3& color, float roughness);

// KHR_materials_anisotropy ("Anisotropy"): the roughness along the anisotropy direction
// grows to alpha_t = mix(alpha, 1, strength^2), the perpendicular keeps alpha. The lobes
// are the extension's D_GGX_anisotropic and V_GGX_anisotropic (without its clamp of V to
// 1, so that the lobe stays normalised like the isotropic one), sampled by the visible
// normals of the stretched distribution. The clearcoat stays isotropic. `strength` is
// clamped to [0, 1] (non-finite: 0); 0 leaves the material isotropic.
void set_anisotropy(MetalRoughBsdf& bsdf, float strength);

// KHR_materials_iridescence ("Iridescence BRDF"): the metal's Schlick Fresnel F(baseColor)
// becomes mix(F, F_film(baseColor), strength) and the dielectric's (KHR_materials_specular
// form) mix(F, F_film(specular dielectric_f0), strength), where F_film is
// iridescent_fresnel with the outside IOR 1 at the microfacet's angle V.H; the diffuse
// base (and the thin-walled BTDF) keep 1 - max(F), the extension's rgb_mix. The clearcoat
// is unaffected. strength is clamped to [0, 1], ior to at least 1, thickness to at least
// 0 nm (non-finite: 0, 1.3, 400).
void set_iridescence(MetalRoughBsdf& bsdf, float strength, float film_ior, float thickness_nm);

// The thin-film reflectance of the extension's "Iridescence Fresnel" section (Belcour and
// Barla 2017, with Schlick's approximation at both interfaces and their analytic
// spectral integration of the first two interference orders, in linear Rec. 709 RGB):
// a film of index film_ior and thickness thickness_nm between a medium of outside_ior
// and a base of normal-incidence reflectance base_f0, seen at cos_theta1. 1 under
// total internal reflection in the film; clamped to [0, 1] (the extension clamps at 0
// only, but its two interference orders can overshoot 1 near grazing incidence).
vec3 iridescent_fresnel(float outside_ior, float film_ior, const vec3& base_f0,
                        float thickness_nm, float cos_theta1);

// The sheen layer's albedo scaling of the material beneath it for wo and wi (local;
// |N.L| for transmitted light), in [0, 1]; 1 without a layer.
float sheen_albedo_scaling(const MetalRoughBsdf& bsdf, const vec3& wo, const vec3& wi);

// Straight-through transmittance of a smooth thin transmissive surface seen from wo
// (local): (1 - metallic) transmission baseColor (1 - max(F(wo.z))), the limit of the
// BTDF lobe's albedo for roughness 0 (its Smith terms tend to 1).
vec3 smooth_transmittance(const MetalRoughBsdf& bsdf, float transmission, const vec3& wo);

// Estimated reflectance of the whole BRDF for wo (the lobe-selection weights: specular
// plus diffuse), for choosing between reflection and a straight pass-through.
float reflectance_estimate(const MetalRoughBsdf& bsdf, const vec3& wo);

// The coat's blend weight coat * Fc for the view direction wo (local).
float clearcoat_weight(const MetalRoughBsdf& bsdf, const vec3& wo);

// Conventions for everything below:
//  - Directions are unit vectors in the local shading frame, z = shading normal.
//  - wo points from the surface toward the viewer (the previous path vertex), wi from
//    the surface toward the light (the next vertex). Both leave the surface.
//  - The BRDF reflects only, unless `transmission` > 0: when wo.z <= 0, or wi.z <= 0
//    without transmission, the value and pdf are 0. The shading point bends the
//    shading normal so that the integrator's wo is always above it (see
//    shading_point.h); the integrator must still reject a wi whose side of the
//    geometric surface differs from its side of the shading one (light leaks).
//  - pdfs are with respect to solid angle around wi.

// BRDF value f(wo, wi) in 1/sr, WITHOUT the cosine factor.
vec3 eval_bsdf(const MetalRoughBsdf& bsdf, const vec3& wo, const vec3& wi);

// Density with which sample_bsdf() returns wi: the one-sample MIS mixture
// p_spec(wo) * pdf_ggx_vndf(wo, wi) + (1 - p_spec(wo)) * cos(wi) / pi (with
// transmission: the cosine share times 1 - transmission, and below the surface
// (1 - p_spec) transmission pdf_ggx_vndf(wo, mirror(wi)); with diffuse transmission the
// cosine share is split, 1 - diffuse_transmission above and diffuse_transmission below).
float pdf_bsdf(const MetalRoughBsdf& bsdf, const vec3& wo, const vec3& wi);

// eval_bsdf(wo, wi), and pdf_bsdf(wo, wi) in *pdf, the same values for less work than
// the two calls (next-event estimation needs both for every light sample).
vec3 eval_bsdf_pdf(const MetalRoughBsdf& bsdf, const vec3& wo, const vec3& wi, float* pdf);

struct BsdfSample {
    vec3 wi{0.0f};      // sampled direction (local frame), unit; wi.z < 0: transmitted
    vec3 f{0.0f};       // eval_bsdf(wo, wi), no cosine
    float pdf = 0.0f;   // pdf_bsdf(wo, wi), solid angle
    vec3 weight{0.0f};  // f * |wi.z| / pdf: the path throughput multiplier
    bool valid = false; // false: no direction (wo below the surface, or the sample fell
                        // below the hemisphere); the path should stop
};

// Draws wi: u_lobe picks the lobe (specular with probability p_spec(wo), else diffuse or,
// with probability `transmission` of the rest, the BTDF; of the diffuse share the part
// diffuse_transmission transmits), u_dir the direction within it (GGX visible normals,
// Heitz 2018, mirrored through the surface for the BTDF, or cosine-weighted, below the
// surface for the diffuse transmission). The returned pdf accounts for all lobes, so
// pdf_bsdf(wo, s.wi) == s.pdf.
BsdfSample sample_bsdf(const MetalRoughBsdf& bsdf, const vec3& wo, float u_lobe,
                       const vec2& u_dir);

// Probability of choosing the clearcoat lobe for this wo (0 without a coat or with wo
// below the coat's normal), from its weight against the base's estimated reflectance,
// in [0.1, 0.9] when both are non-zero.
float clearcoat_lobe_probability(const MetalRoughBsdf& bsdf, const vec3& wo);

// Probability of choosing the specular lobe for this wo, from the Schlick Fresnel
// weights at the macro-normal: in [0.1, 0.9] when both lobes are non-zero, 1 when the
// diffuse lobe vanishes (metal, black base colour).
float specular_lobe_probability(const MetalRoughBsdf& bsdf, const vec3& wo);

// The sheen pieces (KHR_materials_sheen, "Sheen distribution" and "Sheen visibility"):
// D = (2 + 1 / alpha) sin(theta_h)^(1 / alpha) / (2 pi), and the visibility with the
// 1 / (4 N.V N.L) of the microfacet form folded in,
// V = 1 / ((1 + lambda(N.V) + lambda(N.L)) 4 N.V N.L), clamped to [0, 1] as the Khronos
// sample viewer does (it grows without bound at grazing angles otherwise).
float charlie_d(float cos_theta_h, float alpha);
float charlie_visibility(float n_dot_v, float n_dot_l, float alpha);
// E(mu, sheenRoughness): the directional albedo of the sheen lobe (colour 1) seen at
// cos(theta) = mu, interpolated in a 32 x 32 table that scripts/sheen_albedo_table.cpp
// integrates from charlie_d and charlie_visibility.
float sheen_albedo(float mu, float roughness);
// The table's nodes, for that script: mu_k = k / (n - 1) (node 0 holds the limit at the
// horizon, E(1e-3), since at mu = 0 the clamped visibility is 1 everywhere),
// roughness_j = j / (n - 1).
constexpr int kSheenAlbedoTableSize = 32;

// The pieces, exposed for tests and for other lobes later.
float ggx_d(float cos_theta_h, float sin2_theta_h, float alpha);  // normal distribution
float smith_visibility_height_correlated(float n_dot_v, float n_dot_l, float alpha);
float smith_g1(float n_dot_v, float alpha);
vec3 sample_ggx_vndf(const vec3& wo, float alpha, const vec2& u);  // micro-normal
float pdf_ggx_reflection(const vec3& wo, const vec3& wi, float alpha);
// The anisotropic GGX with alpha ax along x and ay along y (local frame):
// D = 1 / (pi ax ay ((h.x / ax)^2 + (h.y / ay)^2 + h.z^2)^2), and the height-correlated
// visibility 0.5 / (n.l L(wo) + n.v L(wi)) with L(w) = |(ax w.x, ay w.y, w.z)|.
float ggx_d_anisotropic(const vec3& h, float ax, float ay);
float smith_visibility_anisotropic(const vec3& wo, const vec3& wi, float ax, float ay);
float smith_g1_anisotropic(const vec3& w, float ax, float ay);
vec3 sample_ggx_vndf_anisotropic(const vec3& wo, float ax, float ay, const vec2& u);

}  // namespace glint
