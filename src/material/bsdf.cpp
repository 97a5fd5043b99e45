// glTF 2.0 metallic-roughness BRDF: Appendix B's formulas, importance sampled with a
// cosine lobe and Heitz's visible-normal GGX sampling, combined by one-sample MIS.
#include "material/bsdf.h"

#include <algorithm>
#include <cmath>

#include "core/color.h"
#include "core/frame.h"
#include "core/fast_math.h"
#include "core/sampling.h"
#include "material/sheen_albedo_table.inc"

namespace glint {

namespace {

constexpr double kPiD = 3.14159265358979323846;

float clamp01(float v, float fallback) {
    return is_finite(v) ? std::clamp(v, 0.0f, 1.0f) : fallback;
}

float pow5(float x) {
    const float x2 = x * x;
    return x2 * x2 * x;
}

float max_component(const vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

// The dielectric's Schlick Fresnel for w = (1 - cos)^5.
vec3 dielectric_fresnel(const MetalRoughBsdf& b, float w) {
    return b.dielectric_f0 + (vec3(b.dielectric_f90) - b.dielectric_f0) * w;
}

}  // namespace

MetalRoughBsdf make_metal_rough_bsdf(const vec3& base_color, float metallic,
                                     float roughness) {
    MetalRoughBsdf b;
    b.base_color = vec3(clamp01(base_color.x, 0.0f), clamp01(base_color.y, 0.0f),
                        clamp01(base_color.z, 0.0f));
    b.metallic = clamp01(metallic, 0.0f);
    b.roughness = clamp01(roughness, 1.0f);
    b.alpha = std::max(b.roughness * b.roughness, kMinGgxAlpha);
    return b;
}

void set_dielectric_specular(MetalRoughBsdf& b, float ior, const vec3& specular_color,
                             float specular) {
    // ((ior - 1) / (ior + 1))^2, written as the constant for the default ior so that the
    // core material keeps f0 = 0.04 to the bit (0.2f * 0.2f rounds to 0.040000003f).
    float f0 = kDielectricF0;
    if (std::isfinite(ior) && ior != 1.5f && ior >= 0.0f) {
        const float r = (ior - 1.0f) / (ior + 1.0f);
        f0 = r * r;
    }
    vec3 color = specular_color;
    for (int c = 0; c < 3; ++c)
        if (!(color[c] >= 0.0f) || !std::isfinite(color[c])) color[c] = 0.0f;
    const float weight = clamp01(specular, 1.0f);
    b.dielectric_f0 = glm::min(f0 * color, vec3(1.0f)) * weight;
    b.dielectric_f90 = weight;
}

void set_clearcoat(MetalRoughBsdf& b, float coat, float roughness, const vec3& coat_normal) {
    b.coat = clamp01(coat, 0.0f);
    const float r = clamp01(roughness, 0.0f);
    b.coat_alpha = std::max(r * r, kMinGgxAlpha);
    const float len2 = glm::dot(coat_normal, coat_normal);
    b.coat_normal = is_finite(coat_normal) && len2 > 1e-20f ? coat_normal / std::sqrt(len2)
                                                            : vec3(0.0f, 0.0f, 1.0f);
}

void set_transmission(MetalRoughBsdf& b, float transmission, bool lobe) {
    const float t = clamp01(transmission, 0.0f);
    b.diffuse_weight = 1.0f - t;
    b.transmission = lobe ? t : 0.0f;
}

void set_diffuse_transmission(MetalRoughBsdf& b, float diffuse_transmission,
                              const vec3& color) {
    const float dt = clamp01(diffuse_transmission, 0.0f);
    vec3 c = color;
    for (int k = 0; k < 3; ++k) c[k] = clamp01(c[k], 1.0f);
    b.diffuse_transmission = dt;
    b.diffuse_transmission_color = b.diffuse_weight * dt * c;
    b.diffuse_weight *= 1.0f - dt;
}

void set_refraction(MetalRoughBsdf& b, float eta) {
    b.eta = std::isfinite(eta) && eta > 0.0f && std::fabs(eta - 1.0f) > 1e-3f ? eta : 0.0f;
}

void set_anisotropy(MetalRoughBsdf& b, float strength) {
    const float s = clamp01(strength, 0.0f);
    // KHR_materials_anisotropy: directionAlphaRoughness = mix(alpha, 1, strength^2).
    const float s2 = s * s;
    b.alpha_t = b.alpha * (1.0f - s2) + s2;
    b.anisotropic = b.alpha_t > b.alpha;
}

void set_iridescence(MetalRoughBsdf& b, float strength, float film_ior, float thickness_nm) {
    b.iridescence = clamp01(strength, 0.0f);
    b.iridescence_ior = std::isfinite(film_ior) ? std::max(film_ior, 1.0f) : 1.3f;
    b.iridescence_thickness = std::isfinite(thickness_nm) ? std::max(thickness_nm, 0.0f) : 400.0f;
}

namespace {

// The extension's evalSensitivity: the Fourier transform of the CIE XYZ matching
// functions (fitted Gaussians) at the optical path difference opd_nm with phase shifts
// `shift`, in Rec. 709 RGB. Double precision: the constants span 20 orders of magnitude.
dvec3 film_sensitivity(double opd_nm, const dvec3& shift) {
    const double phase = 2.0 * kPiD * opd_nm * 1.0e-9;
    const dvec3 val(5.4856e-13, 4.4201e-13, 5.2481e-13);
    const dvec3 pos(1.6810e+06, 1.7953e+06, 2.2084e+06);
    const dvec3 var(4.3278e+09, 9.3046e+09, 6.6121e+09);
    dvec3 xyz;
    for (int c = 0; c < 3; ++c)
        xyz[c] = val[c] * std::sqrt(2.0 * kPiD * var[c]) * std::cos(pos[c] * phase + shift[c]) *
                 std::exp(-phase * phase * var[c]);
    xyz.x += 9.7470e-14 * std::sqrt(2.0 * kPiD * 4.5282e+09) *
             std::cos(2.2399e+06 * phase + shift.x) * std::exp(-4.5282e+09 * phase * phase);
    xyz /= 1.0685e-7;
    // XYZ to linear Rec. 709 (D65).
    return dvec3(3.2404542 * xyz.x - 1.5371385 * xyz.y - 0.4985314 * xyz.z,
                 -0.9692660 * xyz.x + 1.8760108 * xyz.y + 0.0415560 * xyz.z,
                 0.0556434 * xyz.x - 0.2040259 * xyz.y + 1.0572252 * xyz.z);
}

double schlick(double f0, double cos_theta) {
    const double x = 1.0 - cos_theta, x2 = x * x;
    return f0 + (1.0 - f0) * x2 * x2 * x;
}

}  // namespace

vec3 iridescent_fresnel(float outside_ior, float film_ior, const vec3& base_f0,
                        float thickness_nm, float cos_theta1) {
    const double eta1 = outside_ior, eta2 = film_ior;
    const double cos1 = std::clamp(static_cast<double>(cos_theta1), 0.0, 1.0);
    // First interface (outside to film), Schlick at theta1.
    const double r0 = ((eta2 - eta1) / (eta2 + eta1)) * ((eta2 - eta1) / (eta2 + eta1));
    const double r12 = schlick(r0, cos1);
    const double t121 = 1.0 - r12;
    // Snell's law into the film; total internal reflection reflects everything.
    const double sin2_sq = (eta1 / eta2) * (eta1 / eta2) * (1.0 - cos1 * cos1);
    const double cos2_sq = 1.0 - sin2_sq;
    if (!(cos2_sq >= 0.0)) return vec3(1.0f);
    const double cos2 = std::sqrt(cos2_sq);
    // Second interface (film to base): the base's IOR from its f0 (a real IOR, also for
    // metals), guarded against f0 = 1 (the extension adds 1e-4; glint also keeps the
    // root below 1, where that sum alone would divide by zero).
    dvec3 r23, phi23;
    for (int c = 0; c < 3; ++c) {
        const double f0 = std::clamp(static_cast<double>(base_f0[c]), 0.0, 1.0);
        const double root = std::min(std::sqrt(f0 + 1e-4), 0.9999);
        const double base_ior = (1.0 + root) / (1.0 - root);
        const double r1 = ((base_ior - eta2) / (base_ior + eta2)) * ((base_ior - eta2) / (base_ior + eta2));
        r23[c] = schlick(r1, cos2);
        phi23[c] = base_ior < eta2 ? kPiD : 0.0;
    }
    // Phase shifts at the interfaces (0 into a denser medium, pi otherwise) and the
    // first-order optical path difference.
    const double phi12 = eta2 < eta1 ? kPiD : 0.0;
    const dvec3 phi = dvec3(kPiD - phi12) + phi23;
    const double opd = 2.0 * eta2 * static_cast<double>(std::max(thickness_nm, 0.0f)) * cos2;
    // The incoherent sum (m = 0) plus the interference orders m = 1, 2.
    dvec3 out, cm, root123;
    for (int c = 0; c < 3; ++c) {
        const double r123 = std::clamp(r12 * r23[c], 1e-5, 0.9999);
        const double rs = t121 * t121 * r23[c] / (1.0 - r123);
        out[c] = r12 + rs;
        cm[c] = rs - t121;
        root123[c] = std::sqrt(r123);
    }
    for (int m = 1; m <= 2; ++m) {
        cm *= root123;
        out += cm * (2.0 * film_sensitivity(m * opd, static_cast<double>(m) * phi));
    }
    // The extension clamps at 0 only; the two interference orders can overshoot 1 near
    // grazing incidence (up to 1.28 for f0 0.7 under a film of IOR 1.1-1.3), which would
    // make 1 - max(F), the weight of the light that enters, negative and a metal reflect
    // more than it receives. A reflectance is at most 1.
    out = glm::clamp(out, dvec3(0.0), dvec3(1.0));
    return vec3(out);
}

namespace {

// The dielectric's Fresnel for w = (1 - cos)^5 under a KHR_materials_iridescence film:
// mix(F, F_film(dielectric_f0), strength) (the film's outside is air).
vec3 filmed_dielectric_fresnel(const MetalRoughBsdf& b, float w, float cos_theta) {
    return glm::mix(dielectric_fresnel(b, w),
                    iridescent_fresnel(1.0f, b.iridescence_ior, b.dielectric_f0,
                                       b.iridescence_thickness, cos_theta),
                    b.iridescence);
}

// The dielectric's Fresnel at cos_theta (w its Schlick weight), with the film if any.
// For the layers' cold paths; the core material's code calls dielectric_fresnel.
vec3 any_dielectric_fresnel(const MetalRoughBsdf& b, float w, float cos_theta) {
    return b.iridescence > 0.0f ? filmed_dielectric_fresnel(b, w, cos_theta)
                                : dielectric_fresnel(b, w);
}

}  // namespace

void set_sheen(MetalRoughBsdf& b, const vec3& color, float roughness) {
    for (int c = 0; c < 3; ++c) b.sheen_color[c] = clamp01(color[c], 0.0f);
    b.sheen = max_component(b.sheen_color);
    b.sheen_roughness = clamp01(roughness, 0.0f);
    b.sheen_alpha = std::max(b.sheen_roughness * b.sheen_roughness, kMinSheenAlpha);
}

// KHR_materials_sheen, "Sheen distribution": Conty and Kulla's "Charlie" distribution,
// D = (2 + 1 / alpha) (sin^2 theta_h)^(1 / (2 alpha)) / (2 pi).
float charlie_d(float cos_theta_h, float alpha) {
    const float inv = 1.0f / alpha;
    const float sin2 = std::max(0.0f, 1.0f - cos_theta_h * cos_theta_h);
    return (2.0f + inv) * std::pow(sin2, 0.5f * inv) * (0.5f * kInvPi);
}

namespace {

// "Sheen visibility": the fitted exponent l(x) of the Charlie Lambda, its five
// coefficients interpolated between alpha = 1 and alpha = 0 by (1 - alpha)^2.
float charlie_l(float x, float alpha) {
    const float t = (1.0f - alpha) * (1.0f - alpha);
    const float a = glm::mix(21.5473f, 25.3245f, t);
    const float b = glm::mix(3.82987f, 3.32435f, t);
    const float c = glm::mix(0.19823f, 0.16801f, t);
    const float d = glm::mix(-1.97760f, -1.27393f, t);
    const float e = glm::mix(-4.32054f, -4.85967f, t);
    return a / (1.0f + b * std::pow(x, c)) + d * x + e;
}

// Lambda(cos theta): exp(l) below cos 0.5, mirrored about 0.5 above it.
float charlie_lambda(float cos_theta, float alpha) {
    // A unit vector's z can round to 1 + 1 ulp: 1 - c must not go negative (pow of a
    // negative base is NaN).
    const float c = std::min(std::fabs(cos_theta), 1.0f);
    return c < 0.5f ? std::exp(charlie_l(c, alpha))
                    : std::exp(2.0f * charlie_l(0.5f, alpha) - charlie_l(1.0f - c, alpha));
}

}  // namespace

float charlie_visibility(float n_dot_v, float n_dot_l, float alpha) {
    const float denom = (1.0f + charlie_lambda(n_dot_v, alpha) + charlie_lambda(n_dot_l, alpha)) *
                        (4.0f * std::fabs(n_dot_v) * std::fabs(n_dot_l));
    // Clamped to 1 where the denominator falls below it (grazing angles); a NaN input
    // gives no visibility rather than full.
    if (denom > 1.0f) return 1.0f / denom;
    return denom >= 0.0f ? 1.0f : 0.0f;
}

float sheen_albedo(float mu, float roughness) {
    constexpr int n = kSheenAlbedoTableSize;
    static_assert(sizeof(kSheenAlbedoTable) == sizeof(float) * n * n, "table size");
    const float x = clamp01(mu, 0.0f) * static_cast<float>(n - 1);
    const float y = clamp01(roughness, 0.0f) * static_cast<float>(n - 1);
    const int x0 = std::min(static_cast<int>(x), n - 2);
    const int y0 = std::min(static_cast<int>(y), n - 2);
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const float* r0 = kSheenAlbedoTable[y0];
    const float* r1 = kSheenAlbedoTable[y0 + 1];
    return glm::mix(glm::mix(r0[x0], r0[x0 + 1], fx), glm::mix(r1[x0], r1[x0 + 1], fx), fy);
}

float sheen_albedo_scaling(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi) {
    if (!(b.sheen > 0.0f)) return 1.0f;
    // min(1 - s E(N.V), 1 - s E(N.L)) = 1 - s max(E(N.V), E(N.L)).
    const float e = std::max(sheen_albedo(std::fabs(wo.z), b.sheen_roughness),
                             sheen_albedo(std::fabs(wi.z), b.sheen_roughness));
    return std::clamp(1.0f - b.sheen * e, 0.0f, 1.0f);
}

vec3 smooth_transmittance(const MetalRoughBsdf& b, float transmission, const vec3& wo) {
    const float t = clamp01(transmission, 0.0f);
    const float c = std::clamp(wo.z, 0.0f, 1.0f);
    const float w = pow5(1.0f - c);
    return (1.0f - b.metallic) * t * (1.0f - max_component(any_dielectric_fresnel(b, w, c))) *
           b.base_color;
}

float clearcoat_weight(const MetalRoughBsdf& b, const vec3& wo) {
    const float c = std::min(1.0f, std::fabs(glm::dot(wo, b.coat_normal)));
    return b.coat * (kDielectricF0 + (1.0f - kDielectricF0) * pow5(1.0f - c));
}

// glTF 2.0, Appendix B.3.2 "Specular BRDF": D = a^2 / (pi ((n.h)^2 (a^2 - 1) + 1)^2).
// The denominator is written as sin^2 + cos^2 a^2, which is the same value without the
// cancellation of (n.h)^2 (a^2 - 1) + 1 for tiny alpha.
float ggx_d(float cos_theta_h, float sin2_theta_h, float alpha) {
    if (cos_theta_h <= 0.0f) return 0.0f;
    const float a2 = alpha * alpha;
    const float t = sin2_theta_h + cos_theta_h * cos_theta_h * a2;
    return a2 / (kPi * t * t);
}

// glTF 2.0, Appendix B.3.2: V = G / (4 |n.l| |n.v|) for the height-correlated Smith G,
// V = 0.5 / (n.l sqrt((n.v)^2 (1 - a^2) + a^2) + n.v sqrt((n.l)^2 (1 - a^2) + a^2)).
float smith_visibility_height_correlated(float n_dot_v, float n_dot_l, float alpha) {
    const float a2 = alpha * alpha;
    const float gv = n_dot_l * std::sqrt(n_dot_v * n_dot_v * (1.0f - a2) + a2);
    const float gl = n_dot_v * std::sqrt(n_dot_l * n_dot_l * (1.0f - a2) + a2);
    const float d = gv + gl;
    return d > 0.0f ? 0.5f / d : 0.0f;
}

// Smith G1 for GGX: 2 n.v / (n.v + sqrt((n.v)^2 (1 - a^2) + a^2)), the masking term whose
// Lambda also builds the height-correlated G2 above (so the VNDF pdf matches).
float smith_g1(float n_dot_v, float alpha) {
    if (n_dot_v <= 0.0f) return 0.0f;
    const float a2 = alpha * alpha;
    return 2.0f * n_dot_v / (n_dot_v + std::sqrt(n_dot_v * n_dot_v * (1.0f - a2) + a2));
}

namespace {

// |(ax w.x, ay w.y, w.z)|: the root in Smith's Lambda for direction w. Isotropic (ax = ay
// = a) it is sqrt(a^2 (1 - w.z^2) + w.z^2), the form Appendix B writes.
float ggx_root(const vec3& w, float ax, float ay) {
    const float x = ax * w.x, y = ay * w.y;
    return std::sqrt(x * x + y * y + w.z * w.z);
}

}  // namespace

// KHR_materials_anisotropy, "Implementation": D_GGX_anisotropic, written as
// 1 / (pi ax ay S^2) with S = (h.x / ax)^2 + (h.y / ay)^2 + h.z^2.
float ggx_d_anisotropic(const vec3& h, float ax, float ay) {
    if (h.z <= 0.0f) return 0.0f;
    const float x = h.x / ax, y = h.y / ay;
    const float t = x * x + y * y + h.z * h.z;
    return 1.0f / (kPi * ax * ay * t * t);
}

// V_GGX_anisotropic: 0.5 / (n.l L(wo) + n.v L(wi)), unclamped.
float smith_visibility_anisotropic(const vec3& wo, const vec3& wi, float ax, float ay) {
    const float d = wi.z * ggx_root(wo, ax, ay) + wo.z * ggx_root(wi, ax, ay);
    return d > 0.0f ? 0.5f / d : 0.0f;
}

// G1 = 2 n.v / (n.v + L(v)), the masking term of the visibility above.
float smith_g1_anisotropic(const vec3& w, float ax, float ay) {
    if (w.z <= 0.0f) return 0.0f;
    return 2.0f * w.z / (w.z + ggx_root(w, ax, ay));
}

// Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4): stretch the
// view vector to the alpha = 1 configuration, sample the projected hemisphere, unstretch.
// ax along x, ay along y; the isotropic callers pass alpha twice (the same operations as
// a single alpha).
namespace {

// sample_ggx_vndf's body, forced inline into the base lobe's sampling (the coat's
// sampler calls the out-of-line copy): with two callers GCC would outline it, 3% of a
// render.
[[gnu::always_inline]] inline vec3 vndf_sample(const vec3& wo, float ax, float ay,
                                               const vec2& u) {
    const vec3 vh = glm::normalize(vec3(ax * wo.x, ay * wo.y, wo.z));
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const vec3 t1 = lensq > 0.0f ? vec3(-vh.y, vh.x, 0.0f) / std::sqrt(lensq)
                                 : vec3(1.0f, 0.0f, 0.0f);
    const vec3 t2 = glm::cross(vh, t1);
    const float r = std::sqrt(u.x);
    float sin_p = 0.0f, cos_p = 0.0f;
    fast_sincos(2.0f * kPi * u.y, &sin_p, &cos_p);
    const float p1 = r * cos_p;
    float p2 = r * sin_p;
    const float s = 0.5f * (1.0f + vh.z);
    p2 = (1.0f - s) * std::sqrt(std::max(0.0f, 1.0f - p1 * p1)) + s * p2;
    const vec3 nh =
        p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(vec3(ax * nh.x, ay * nh.y, std::max(0.0f, nh.z)));
}

}  // namespace

vec3 sample_ggx_vndf(const vec3& wo, float alpha, const vec2& u) {
    return vndf_sample(wo, alpha, alpha, u);
}

vec3 sample_ggx_vndf_anisotropic(const vec3& wo, float ax, float ay, const vec2& u) {
    return vndf_sample(wo, ax, ay, u);
}

// Density of wi = reflect(wo, h) with h from the VNDF: D_wo(h) / (4 wo.h) with
// D_wo(h) = G1(wo) max(0, wo.h) D(h) / wo.z, i.e. G1(wo) D(h) / (4 wo.z).
float pdf_ggx_reflection(const vec3& wo, const vec3& wi, float alpha) {
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const vec3 hs = wo + wi;
    const float len2 = glm::dot(hs, hs);
    if (!(len2 > 0.0f)) return 0.0f;
    const vec3 h = hs / std::sqrt(len2);
    const float d = ggx_d(h.z, h.x * h.x + h.y * h.y, alpha);
    return smith_g1(wo.z, alpha) * d / (4.0f * wo.z);
}

namespace {

// The light mirrored through the surface plane, L' = L - 2 (N.L) N: the thin-walled
// BTDF's reflection-side partner of a transmitted direction (and back).
vec3 mirror_z(const vec3& w) { return vec3(w.x, w.y, -w.z); }

// Schlick's weight (1 - cos)^5 for a microfacet at cosine `cos_v` to the view. Seen from
// inside a rough volume boundary (0 < eta < 1) Fresnel belongs to the outer angle,
// cos_t = sqrt(1 - (1 - cos_v^2) / eta^2), and past the critical angle the facet
// reflects all (weight 1), so that its reflection and refraction (refracted_eval_and_pdf,
// which takes the outer angle too) sum to 1.
[[gnu::always_inline]] inline float facet_schlick_weight(const MetalRoughBsdf& b, float cos_v) {
    if (!(b.eta > 0.0f && b.eta < 1.0f)) return pow5(1.0f - cos_v);
    const float sin2_t = (1.0f - cos_v * cos_v) / (b.eta * b.eta);
    if (!(sin2_t < 1.0f)) return 1.0f;
    return pow5(1.0f - std::sqrt(1.0f - sin2_t));
}

// KHR_materials_volume's rough boundary (set_refraction): Walter et al.'s BTDF and, when
// `pdf` is given, its share of the mixture, (1 - ps) transmission times the density of
// refracting wo about a visible normal: D_wo(H) eta^2 |L.H| / (V.H + eta L.H)^2 with
// D_wo(H) = G1(V) D(H) V.H / N.V.
vec3 refracted_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi, float ps,
                            float* pdf) {
    const float eta = b.eta;
    vec3 h = wo + eta * wi;
    const float len2 = glm::dot(h, h);
    if (!(len2 > 0.0f)) return vec3(0.0f);
    h /= std::sqrt(len2);
    if (h.z < 0.0f) h = -h;
    const float oh = glm::dot(wo, h), ih = glm::dot(wi, h);
    // wo above the microfacet, wi below it: a refraction through it.
    if (!(oh > 0.0f) || !(ih < 0.0f)) return vec3(0.0f);
    const float denom = oh + eta * ih;
    const float denom2 = denom * denom;
    if (!(denom2 > 0.0f)) return vec3(0.0f);
    const float nv = wo.z, nl = -wi.z;
    const vec3 wi_up = mirror_z(wi);  // Smith's Lambda depends on |N.L| and the azimuth
    // G2 / (|N.L| N.V) = 4 V, taken as such (the product of the cosines can underflow).
    float d = 0.0f, g1 = 0.0f, g2_over_cosines = 0.0f;
    if (b.anisotropic) {
        d = ggx_d_anisotropic(h, b.alpha_t, b.alpha);
        g1 = smith_g1_anisotropic(wo, b.alpha_t, b.alpha);
        g2_over_cosines = 4.0f * smith_visibility_anisotropic(wo, wi_up, b.alpha_t, b.alpha);
    } else {
        d = ggx_d(h.z, h.x * h.x + h.y * h.y, b.alpha);
        g1 = smith_g1(nv, b.alpha);
        g2_over_cosines = 4.0f * smith_visibility_height_correlated(nv, nl, b.alpha);
    }
    const float jacobian = eta * eta * -ih / denom2;  // d omega_h / d omega_i
    if (pdf) *pdf = (1.0f - ps) * b.transmission * (g1 * d * oh / nv) * jacobian;
    // Schlick's Fresnel with the cosine on the less dense side (the same either way).
    const float c = std::clamp(eta > 1.0f ? oh : -ih, 0.0f, 1.0f);
    const vec3 fd = any_dielectric_fresnel(b, pow5(1.0f - c), c);
    return (1.0f - b.metallic) * (1.0f - max_component(fd)) * b.transmission *
           (oh * g2_over_cosines * d * jacobian) * b.base_color;
}

// KHR_materials_transmission's thin-walled BTDF (or, with
// KHR_materials_volume, the refracting one) for wi below the surface (wi.z < 0, wo
// above), weighted like the diffuse base: (1 - metallic) (1 - max(F(V.H_T)))
// transmission baseColor V_T D_T, and, when `pdf` is given, its share of the one-sample
// mixture: (1 - ps) transmission times the VNDF density of mirror(wi). The extension's
// chi+ terms (the micro-surface visible from each direction) are read for V and for the
// mirrored light L' that H_T is built from: both hold wherever H_T exists, so the lobe
// is the specular lobe's mirror image. Read for L itself, chi+(H_T.L / N.L) would zero
// the lobe wherever H_T is more than 30 degrees from N at normal view (H_T.L =
// H.z (3 - 4 H.z^2) there), removing three quarters of a rough pane's transmission.
vec3 specular_transmitted_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo,
                                        const vec3& wi, float ps, float* pdf) {
    if (b.eta > 0.0f) return refracted_eval_and_pdf(b, wo, wi, ps, pdf);
    const vec3 wr = mirror_z(wi);
    const vec3 hs = wo + wr;
    const float len2 = glm::dot(hs, hs);
    if (!(len2 > 0.0f)) return vec3(0.0f);
    const vec3 h = hs / std::sqrt(len2);
    const float nl = -wi.z, nv = wo.z;
    float d = 0.0f, g1 = 0.0f, vt = 0.0f;
    if (b.anisotropic) {  // KHR_materials_anisotropy: the same terms with L(w)
        d = ggx_d_anisotropic(h, b.alpha_t, b.alpha);
        g1 = smith_g1_anisotropic(wo, b.alpha_t, b.alpha);
        vt = 1.0f / ((nl + ggx_root(wi, b.alpha_t, b.alpha)) *
                     (nv + ggx_root(wo, b.alpha_t, b.alpha)));
    } else {
        d = ggx_d(h.z, h.x * h.x + h.y * h.y, b.alpha);
        g1 = smith_g1(wo.z, b.alpha);
        const float a2 = b.alpha * b.alpha;
        vt = 1.0f / ((nl + std::sqrt(a2 + (1.0f - a2) * nl * nl)) *
                     (nv + std::sqrt(a2 + (1.0f - a2) * nv * nv)));
    }
    if (pdf) *pdf = (1.0f - ps) * b.transmission * (g1 * d / (4.0f * wo.z));
    const float v_dot_h = std::clamp(glm::dot(wo, h), 0.0f, 1.0f);
    const vec3 fd = any_dielectric_fresnel(b, pow5(1.0f - v_dot_h), v_dot_h);
    return (1.0f - b.metallic) * (1.0f - max_component(fd)) * b.transmission * vt * d *
           b.base_color;
}

// KHR_materials_diffuse_transmission's Lambertian BTDF for wi below the surface (wo
// above): (1 - metallic) (1 - max(F(V.H_T))) diffuse_transmission_color / pi, H_T the
// half vector of wo and the mirrored light, and, when `pdf` is given, its share of the
// mixture, (1 - ps) (1 - transmission) diffuse_transmission |N.L| / pi. F is the
// diffuse reflection's (facet_schlick_weight: inside a rough volume boundary at the
// outer angle), so that the lobe is that reflection's mirror image and moves light
// without making any.
vec3 diffuse_transmitted_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi,
                                      float ps, float* pdf) {
    if (pdf)
        *pdf = (1.0f - ps) * (1.0f - b.transmission) * b.diffuse_transmission * -wi.z * kInvPi;
    const vec3 hs = wo + mirror_z(wi);
    const float len2 = glm::dot(hs, hs);
    const float v_dot_h =
        len2 > 0.0f ? std::clamp(glm::dot(wo, hs) / std::sqrt(len2), 0.0f, 1.0f) : 1.0f;
    const vec3 fd = any_dielectric_fresnel(b, facet_schlick_weight(b, v_dot_h), v_dot_h);
    return (1.0f - b.metallic) * (1.0f - max_component(fd)) * kInvPi *
           b.diffuse_transmission_color;
}

// Everything below the surface (wi.z < 0, wo above): the specular BTDF of
// KHR_materials_transmission and the diffuse one of KHR_materials_diffuse_transmission,
// each where it has weight. Out of line, like the coat.
[[gnu::noinline]] vec3 transmitted_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo,
                                                const vec3& wi, float ps, float* pdf) {
    vec3 f(0.0f);
    float p = 0.0f;
    if (b.transmission > 0.0f) f = specular_transmitted_eval_and_pdf(b, wo, wi, ps, pdf ? &p : nullptr);
    if (b.diffuse_transmission > 0.0f) {
        float pd = 0.0f;
        f += diffuse_transmitted_eval_and_pdf(b, wo, wi, ps, pdf ? &pd : nullptr);
        p += pd;
    }
    if (pdf) *pdf = p;
    return f;
}

// f(wo, wi) and, when `pdf` is given, pdf_bsdf(wo, wi) for a known lobe probability
// `ps`: both need the half vector and D, so sampling and light sampling compute them
// once. The expressions are exactly those of the separate functions, which call this.
// kAniso: the anisotropic GGX of KHR_materials_anisotropy (b.anisotropic); kFilm: the
// Fresnel terms of a KHR_materials_iridescence film (b.iridescence > 0). The instance
// with neither is the core material's code.
template <bool kAniso, bool kFilm>
vec3 base_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi, float ps,
                       float* pdf) {
    if (pdf) *pdf = 0.0f;
    if (wo.z <= 0.0f) return vec3(0.0f);
    if (wi.z <= 0.0f) {
        if (wi.z < 0.0f && (b.transmission > 0.0f || b.diffuse_transmission > 0.0f))
            return transmitted_eval_and_pdf(b, wo, wi, ps, pdf);
        return vec3(0.0f);
    }
    const vec3 hs = wo + wi;
    const float len2 = glm::dot(hs, hs);
    if (!(len2 > 0.0f)) {  // wi = -wo: no half vector, only the diffuse lobe's density
        if (pdf && ps < 1.0f)
            *pdf = (1.0f - ps) * (1.0f - b.transmission) * (1.0f - b.diffuse_transmission) *
                   wi.z * kInvPi;
        return vec3(0.0f);
    }
    const vec3 h = hs / std::sqrt(len2);
    const float v_dot_h = std::clamp(glm::dot(wo, h), 0.0f, 1.0f);
    float d = 0.0f, specular = 0.0f;
    if constexpr (kAniso) {
        d = ggx_d_anisotropic(h, b.alpha_t, b.alpha);
        specular = d * smith_visibility_anisotropic(wo, wi, b.alpha_t, b.alpha);
    } else {
        d = ggx_d(h.z, h.x * h.x + h.y * h.y, b.alpha);
        specular = d * smith_visibility_height_correlated(wo.z, wi.z, b.alpha);
    }

    // glTF 2.0, Appendix B.3.5 "Fresnel" (Schlick) with (1 - |V.H|)^5.
    const float w = facet_schlick_weight(b, v_dot_h);

    // Appendix B.3.4: metal_brdf = specular * (baseColor + (1 - baseColor) w);
    // dielectric_brdf = mix(diffuse, specular, 0.04 + 0.96 w) with diffuse = c / pi;
    // material = mix(dielectric_brdf, metal_brdf, metallic). With KHR_materials_specular
    // the dielectric's Fresnel is the RGB F = f0 + (f90 - f0) w, which weights the
    // specular lobe, and the diffuse keeps 1 - max(F) (its fresnel_mix).
    vec3 fm = b.base_color + (vec3(1.0f) - b.base_color) * w;
    vec3 fd;
    if constexpr (kFilm) {
        // Each film only where its lobe has weight (a film costs eight cos and exp).
        if (b.metallic > 0.0f)
            fm = glm::mix(fm, iridescent_fresnel(1.0f, b.iridescence_ior, b.base_color,
                                                 b.iridescence_thickness, v_dot_h),
                          b.iridescence);
        fd = b.metallic < 1.0f ? filmed_dielectric_fresnel(b, w, v_dot_h) : dielectric_fresnel(b, w);
    } else {
        fd = dielectric_fresnel(b, w);
    }
    const vec3 metal = specular * fm;
    // KHR_materials_transmission keeps the diffuse share 1 - transmission
    // (diffuse_weight, exactly 1 without the extension).
    const vec3 dielectric =
        (1.0f - max_component(fd)) * b.diffuse_weight * kInvPi * b.base_color + fd * specular;
    if (pdf) {
        // pdf_ggx_reflection's value, D_wo(h) / (4 wo.h), with this D.
        const float g1 = kAniso ? smith_g1_anisotropic(wo, b.alpha_t, b.alpha)
                                : smith_g1(wo.z, b.alpha);
        float p = ps * (g1 * d / (4.0f * wo.z));
        if (ps < 1.0f)
            p += (1.0f - ps) * (1.0f - b.transmission) * (1.0f - b.diffuse_transmission) *
                 wi.z * kInvPi;
        *pdf = p;
    }
    return (1.0f - b.metallic) * dielectric + b.metallic * metal;
}

// base_eval_and_pdf of any kind, chosen at run time (the layers' cold paths).
vec3 base_any_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi, float ps,
                           float* pdf) {
    if (b.iridescence > 0.0f)
        return b.anisotropic ? base_eval_and_pdf<true, true>(b, wo, wi, ps, pdf)
                             : base_eval_and_pdf<false, true>(b, wo, wi, ps, pdf);
    return b.anisotropic ? base_eval_and_pdf<true, false>(b, wo, wi, ps, pdf)
                         : base_eval_and_pdf<false, false>(b, wo, wi, ps, pdf);
}

// KHR_materials_sheen's layer over the base and, when `pdf` is given, the one-sample
// mixture density for the sheen lobe's probability psh (its directions are
// cosine-weighted) and the base's ps. Out of line, like the coat.
[[gnu::noinline]] vec3 sheen_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo,
                                          const vec3& wi, float psh, float ps, float* pdf) {
    float base_pdf = 0.0f;
    const vec3 base = base_any_eval_and_pdf(b, wo, wi, ps, pdf ? &base_pdf : nullptr);
    const bool above = wo.z > 0.0f && wi.z > 0.0f;
    if (pdf) *pdf = psh * (above ? wi.z * kInvPi : 0.0f) + (1.0f - psh) * base_pdf;
    vec3 f = base * sheen_albedo_scaling(b, wo, wi);
    const vec3 hs = wo + wi;
    const float len2 = glm::dot(hs, hs);
    if (above && len2 > 0.0f)
        f += b.sheen_color * (charlie_d(hs.z / std::sqrt(len2), b.sheen_alpha) *
                              charlie_visibility(wo.z, wi.z, b.sheen_alpha));
    return f;
}

// The material beneath a clearcoat: the base, or the sheen layer over it.
vec3 material_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi, float psh,
                           float ps, float* pdf) {
    if (b.sheen > 0.0f) return sheen_eval_and_pdf(b, wo, wi, psh, ps, pdf);
    return base_any_eval_and_pdf(b, wo, wi, ps, pdf);
}

// The clearcoat layer's specular_brdf (D V around the coat normal, no Fresnel) and, when
// `pdf` is given, the density of its VNDF sample. Like the base, it reflects only into
// the shading hemisphere (wi.z > 0), so every lobe shares one domain. A tilted coat
// normal can reflect into wi.z > 0 but below the coat (n.l <= 0): the BRDF is 0 there,
// the sampling density is not.
float coat_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi, float* pdf) {
    if (pdf) *pdf = 0.0f;
    const vec3& n = b.coat_normal;
    const float nv = glm::dot(wo, n), nl = glm::dot(wi, n);
    if (wo.z <= 0.0f || wi.z <= 0.0f || nv <= 0.0f) return 0.0f;
    const vec3 hs = wo + wi;
    const float len2 = glm::dot(hs, hs);
    if (!(len2 > 0.0f)) return 0.0f;
    const vec3 h = hs / std::sqrt(len2);
    const vec3 hn = glm::cross(h, n);  // |h x n|^2 = sin^2 without 1 - cos^2 cancelling
    const float d = ggx_d(glm::dot(h, n), glm::dot(hn, hn), b.coat_alpha);
    if (pdf) *pdf = smith_g1(nv, b.coat_alpha) * d / (4.0f * nv);
    if (nl <= 0.0f) return 0.0f;
    return d * smith_visibility_height_correlated(nv, nl, b.coat_alpha);
}

// KHR_materials_clearcoat's mix of the material and the coat and, when `pdf` is given,
// the one-sample mixture density for lobe probabilities pc (coat), psh (sheen, of the
// material's share) and ps (specular, of the base's share). Out of line, like
// everything of the coat: the uncoated BSDF is the hot path.
[[gnu::noinline]] vec3 coated_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo,
                                           const vec3& wi, float pc, float psh, float ps,
                                           float* pdf) {
    float base_pdf = 0.0f, coat_pdf = 0.0f;
    const vec3 base = material_eval_and_pdf(b, wo, wi, psh, ps, pdf ? &base_pdf : nullptr);
    const float coat = coat_eval_and_pdf(b, wo, wi, pdf ? &coat_pdf : nullptr);
    if (pdf) *pdf = pc * coat_pdf + (1.0f - pc) * base_pdf;
    const float w = clearcoat_weight(b, wo);
    return (1.0f - w) * base + vec3(w * coat);
}

// Whether the material has a sheen layer, anisotropic lobes or an iridescent film: the
// public functions pick the template instance by this, so that materials with none run
// exactly the code they ran before those existed (one more test in it cost 2% of a
// render).
bool extended(const MetalRoughBsdf& b) {
    return b.sheen > 0.0f || b.anisotropic || b.iridescence > 0.0f;
}

// The whole BRDF and, when asked, its density (see coated_eval_and_pdf); without a coat,
// the base unchanged. kExtended: extended(b) (else the core material's instance).
template <bool kExtended>
[[gnu::always_inline]] inline vec3 eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo,
                                                const vec3& wi, float pc, float psh, float ps,
                                                float* pdf) {
    if (b.coat > 0.0f) return coated_eval_and_pdf(b, wo, wi, pc, psh, ps, pdf);
    if constexpr (kExtended) return material_eval_and_pdf(b, wo, wi, psh, ps, pdf);
    return base_eval_and_pdf<false, false>(b, wo, wi, ps, pdf);
}

// A direction from the coat's visible normals, sampled in a frame around its normal;
// false when wo is below the coat.
[[gnu::noinline]] bool sample_coat(const MetalRoughBsdf& b, const vec3& wo, const vec2& u,
                                   vec3* wi) {
    const Frame coat = Frame::from_normal(b.coat_normal);
    const vec3 wo_coat = coat.to_local(wo);
    if (!(wo_coat.z > 0.0f)) return false;
    const vec3 h = coat.to_world(sample_ggx_vndf(wo_coat, b.coat_alpha, u));
    *wi = 2.0f * glm::dot(wo, h) * h - wo;
    return true;
}

// A transmitted direction: the VNDF reflection of wo mirrored through the surface.
[[gnu::noinline]] vec3 sample_transmitted(const MetalRoughBsdf& b, const vec3& wo,
                                          const vec2& u) {
    const vec3 h = sample_ggx_vndf_anisotropic(wo, b.anisotropic ? b.alpha_t : b.alpha,
                                               b.alpha, u);
    if (b.eta > 0.0f) {
        // KHR_materials_volume: wo refracted about h, Snell's law for 1 / eta; past the
        // critical angle there is no transmitted direction (the caller rejects z >= 0).
        const float inv = 1.0f / b.eta;
        const float cos_o = glm::dot(wo, h);
        const float k = 1.0f - inv * inv * std::max(0.0f, 1.0f - cos_o * cos_o);
        if (!(k > 0.0f)) return vec3(0.0f);
        return (inv * cos_o - std::sqrt(k)) * h - inv * wo;
    }
    return mirror_z(2.0f * glm::dot(wo, h) * h - wo);
}

// Reflectance estimates of the base's specular and diffuse lobes for wo, from the
// Schlick Fresnel weights at the macro-normal.
[[gnu::always_inline]] inline void base_lobe_weights(const MetalRoughBsdf& b, const vec3& wo,
                                                     float* spec, float* diff) {
    const float w = pow5(1.0f - std::clamp(wo.z, 0.0f, 1.0f));
    const float fd = max_component(dielectric_fresnel(b, w));
    *spec = (1.0f - b.metallic) * fd +
            b.metallic * luminance(b.base_color + (vec3(1.0f) - b.base_color) * w);
    // The non-specular share that is sampled: the diffuse lobe and the BTDF (a smooth
    // surface's straight transmission is not a lobe), and the diffuse transmission.
    float non_specular = luminance(b.base_color) * (b.diffuse_weight + b.transmission);
    if (b.diffuse_transmission > 0.0f) non_specular += luminance(b.diffuse_transmission_color);
    *diff = (1.0f - b.metallic) * (1.0f - fd) * non_specular;
}

// Reflectance estimate of the material beneath the coat for wo: the base's lobes, or the
// sheen layer's albedo plus the base it scales; *sheen_part (optional) gets the layer's.
float material_reflectance(const MetalRoughBsdf& b, const vec3& wo, float* sheen_part) {
    float spec = 0.0f, diff = 0.0f;
    base_lobe_weights(b, wo, &spec, &diff);
    float r = spec + diff, e = 0.0f;
    if (b.sheen > 0.0f) {
        e = b.sheen * sheen_albedo(std::clamp(wo.z, 0.0f, 1.0f), b.sheen_roughness);
        r = e + (1.0f - e) * r;
    }
    if (sheen_part) *sheen_part = e;
    return r;
}

// Probability of sampling the sheen lobe (of the material's share) for wo: its albedo
// against the scaled base's estimate, in [0.1, 0.9] when both are non-zero; 0 without
// a layer.
[[gnu::noinline]] float sheen_lobe_probability(const MetalRoughBsdf& b, const vec3& wo) {
    if (!(b.sheen > 0.0f)) return 0.0f;
    float e = 0.0f;
    const float base = material_reflectance(b, wo, &e) - e;
    if (!(base > 0.0f)) return 1.0f;
    return std::clamp(e / (e + base), 0.1f, 0.9f);
}

// specular_lobe_probability's body, forced inline into the hot callers (eval_bsdf_pdf,
// sample_bsdf): base_lobe_weights has cold callers too (the coat's probability,
// reflectance_estimate), and GCC outlined what they share (2% of a render).
[[gnu::always_inline]] inline float spec_probability(const MetalRoughBsdf& b, const vec3& wo) {
    float spec = 0.0f, diff = 0.0f;
    base_lobe_weights(b, wo, &spec, &diff);
    if (!(diff > 0.0f)) return 1.0f;
    // 0.1 / 0.9: neither lobe is ever starved, since the macro-normal Fresnel estimate
    // can misjudge the lobe energies at grazing angles and for rough surfaces.
    return std::clamp(spec / (spec + diff), 0.1f, 0.9f);
}

// clearcoat_lobe_probability for the hot callers: 0 without a coat, inline.
[[gnu::always_inline]] inline float coat_probability(const MetalRoughBsdf& b, const vec3& wo) {
    return b.coat > 0.0f ? clearcoat_lobe_probability(b, wo) : 0.0f;
}

}  // namespace

float reflectance_estimate(const MetalRoughBsdf& b, const vec3& wo) {
    float r = material_reflectance(b, wo, nullptr);
    if (b.coat > 0.0f) {
        const float w = clearcoat_weight(b, wo);
        r = (1.0f - w) * r + w;
    }
    return r;
}

vec3 eval_bsdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi) {
    if (extended(b)) return eval_and_pdf<true>(b, wo, wi, 0.0f, 0.0f, 0.0f, nullptr);
    return eval_and_pdf<false>(b, wo, wi, 0.0f, 0.0f, 0.0f, nullptr);
}

namespace {

// eval_bsdf_pdf of a material with a sheen layer, anisotropy or a film (extended()), out
// of line.
[[gnu::noinline]] vec3 extended_eval_bsdf_pdf(const MetalRoughBsdf& b, const vec3& wo,
                                           const vec3& wi, float* pdf) {
    return eval_and_pdf<true>(b, wo, wi, coat_probability(b, wo), sheen_lobe_probability(b, wo),
                              spec_probability(b, wo), pdf);
}

}  // namespace

vec3 eval_bsdf_pdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi, float* pdf) {
    if (extended(b)) return extended_eval_bsdf_pdf(b, wo, wi, pdf);
    return eval_and_pdf<false>(b, wo, wi, coat_probability(b, wo), 0.0f,
                               spec_probability(b, wo), pdf);
}

float specular_lobe_probability(const MetalRoughBsdf& b, const vec3& wo) {
    return spec_probability(b, wo);
}

[[gnu::noinline]] float clearcoat_lobe_probability(const MetalRoughBsdf& b, const vec3& wo) {
    // Seen from below the coat's normal, the coat reflects nothing: never sample it.
    if (!(b.coat > 0.0f) || !(glm::dot(wo, b.coat_normal) > 0.0f)) return 0.0f;
    const float w = clearcoat_weight(b, wo);
    const float base = (1.0f - w) * material_reflectance(b, wo, nullptr);
    if (!(base > 0.0f)) return 1.0f;
    return std::clamp(w / (w + base), 0.1f, 0.9f);
}

float pdf_bsdf(const MetalRoughBsdf& b, const vec3& wo, const vec3& wi) {
    if (b.transmission > 0.0f || b.diffuse_transmission > 0.0f || extended(b)) {
        float pdf = 0.0f;
        eval_bsdf_pdf(b, wo, wi, &pdf);
        return pdf;
    }
    if (wo.z <= 0.0f || wi.z <= 0.0f) return 0.0f;
    const float ps = spec_probability(b, wo);
    float pdf = 0.0f;
    if (b.coat > 0.0f) {
        coated_eval_and_pdf(b, wo, wi, clearcoat_lobe_probability(b, wo), 0.0f, ps, &pdf);
        return pdf;
    }
    pdf = ps * pdf_ggx_reflection(wo, wi, b.alpha);
    if (ps < 1.0f) pdf += (1.0f - ps) * (1.0f - b.transmission) * wi.z * kInvPi;
    return pdf;
}

namespace {

// sample_bsdf for a material with (kExtended) or without a sheen layer or anisotropy;
// see eval_and_pdf.
template <bool kExtended>
[[gnu::always_inline]] inline BsdfSample sample(const MetalRoughBsdf& b, const vec3& wo,
                                                float u_lobe, const vec2& u_dir) {
    BsdfSample s;
    if (!(wo.z > 0.0f)) return s;
    const float pc = coat_probability(b, wo);                       // 0 without a coat
    const float psh = kExtended ? sheen_lobe_probability(b, wo) : 0.0f;  // 0 without a sheen
    const float ps = spec_probability(b, wo);
    vec3 wi;
    bool transmitted = false;  // the BTDF's sample: it must land below the surface
    if (u_lobe < pc) {
        if (!sample_coat(b, wo, u_dir, &wi)) return s;
    } else {
        // The base's share of u_lobe, rescaled to [0, 1) (unchanged without a coat).
        float u = pc > 0.0f ? std::min((u_lobe - pc) / (1.0f - pc), kOneMinusEpsilon)
                            : u_lobe;
        // The sheen lobe's share, then the base's, rescaled again.
        bool sheen_sampled = false;
        if constexpr (kExtended) {
            sheen_sampled = u < psh;
            if (!sheen_sampled) u = std::min((u - psh) / (1.0f - psh), kOneMinusEpsilon);
        }
        if (sheen_sampled) {
            wi = sample_cosine_hemisphere(u_dir);
        } else if (u < ps) {
            const float ax = kExtended && b.anisotropic ? b.alpha_t : b.alpha;
            const vec3 h = vndf_sample(wo, ax, b.alpha, u_dir);
            wi = 2.0f * glm::dot(wo, h) * h - wo;
        } else if (b.transmission > 0.0f &&
                   std::min((u - ps) / (1.0f - ps), kOneMinusEpsilon) < b.transmission) {
            wi = sample_transmitted(b, wo, u_dir);
            transmitted = true;
        } else {
            wi = sample_cosine_hemisphere(u_dir);
            // KHR_materials_diffuse_transmission: the diffuse share of u is
            // [transmission, 1); its top part (1 - transmission) diffuse_transmission
            // transmits, to the mirror image below the surface.
            if (b.diffuse_transmission > 0.0f &&
                std::min((u - ps) / (1.0f - ps), kOneMinusEpsilon) >=
                    1.0f - (1.0f - b.transmission) * b.diffuse_transmission) {
                wi.z = -wi.z;
                transmitted = true;
            }
        }
    }
    if (transmitted ? !(wi.z < 0.0f) : !(wi.z > 0.0f)) return s;
    wi = glm::normalize(wi);
    float pdf = 0.0f;
    const vec3 f = eval_and_pdf<kExtended>(b, wo, wi, pc, psh, ps, &pdf);
    s.pdf = pdf;
    if (!(s.pdf > 0.0f) || !is_finite(s.pdf)) return s;
    s.wi = wi;
    s.f = f;
    s.weight = s.f * (std::fabs(wi.z) / s.pdf);
    s.valid = is_finite(s.weight);
    return s;
}

[[gnu::noinline]] BsdfSample sample_extended_bsdf(const MetalRoughBsdf& b, const vec3& wo,
                                               float u_lobe, const vec2& u_dir) {
    return sample<true>(b, wo, u_lobe, u_dir);
}

}  // namespace

BsdfSample sample_bsdf(const MetalRoughBsdf& b, const vec3& wo, float u_lobe,
                       const vec2& u_dir) {
    if (extended(b)) return sample_extended_bsdf(b, wo, u_lobe, u_dir);
    return sample<false>(b, wo, u_lobe, u_dir);
}

}  // namespace glint
