// Tests of the glTF metallic-roughness BRDF (src/material/bsdf.h) in the pbrt-v4 /
// mitsuba3 style: closed forms, an independent double-precision transcription of glTF 2.0
// Appendix B, chi-square tests of sample() against pdf(), pdf normalisation, white
// furnace (energy <= 1), reciprocity and robustness (no NaN, roughness 0, back faces).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <iterator>
#include <cmath>
#include <vector>

#include "core/color.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "material/bsdf.h"

namespace glint {
namespace {

vec3 spherical(float theta, float phi) {
    return vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                std::cos(theta));
}

// ---------------------------------------------------------------------------------------
// Chi-square machinery (pbrt-v4 bsdfs_test.cpp idea; own implementation)

// Regularised upper incomplete gamma Q(a, x): series for x < a + 1, Lentz's continued
// fraction otherwise.
double gamma_q(double a, double x) {
    if (x <= 0.0) return 1.0;
    const double log_prefix = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1.0) {
        double ap = a, sum = 1.0 / a, del = sum;
        for (int i = 0; i < 100000; ++i) {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if (std::abs(del) < std::abs(sum) * 1e-15) break;
        }
        return 1.0 - sum * std::exp(log_prefix);
    }
    const double tiny = 1e-300;
    double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        const double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1.0 / d;
        const double del = d * c;
        h *= del;
        if (std::abs(del - 1.0) < 1e-15) break;
    }
    return std::exp(log_prefix) * h;
}

TEST(ChiSquare, GammaQReference) {
    // Q(1, x) = exp(-x); chi-square with 2 dof at 5.991 has p = 0.05.
    EXPECT_NEAR(gamma_q(1.0, 2.0), std::exp(-2.0), 1e-12);
    EXPECT_NEAR(gamma_q(1.0, 5.991 / 2.0), 0.05, 1e-4);
    // chi-square with 10 dof: 18.307 is the 0.95 quantile.
    EXPECT_NEAR(gamma_q(5.0, 18.307 / 2.0), 0.05, 1e-4);
}

constexpr int kThetaBins = 16;
constexpr int kPhiBins = 32;

struct ChiSquareResult {
    double p_value = 0.0;
    double chi2 = 0.0;
    int dof = 0;
};

// Histogram of sample() over (theta, phi) bins of the upper hemisphere (the whole
// sphere with `sphere`, for transmission: twice the theta bins) plus one bin for
// "no sample", against the pdf integrated over each bin with 2D Simpson quadrature.
// `b` is sampled, `judge` provides the pdf (the same BSDF except in the self-test).
ChiSquareResult chi_square_bsdf(const MetalRoughBsdf& b, const MetalRoughBsdf& judge,
                                const vec3& wo, int n_samples, uint64_t seed,
                                bool sphere = false) {
    const int theta_bins = sphere ? 2 * kThetaBins : kThetaBins;
    const double theta_range = sphere ? kPi : 0.5 * kPi;
    const int bins = theta_bins * kPhiBins;
    std::vector<double> observed(static_cast<size_t>(bins) + 1, 0.0);
    Pcg32 rng(seed);
    for (int i = 0; i < n_samples; ++i) {
        const float ul = rng.next_float();
        const vec2 u(rng.next_float(), rng.next_float());
        const BsdfSample s = sample_bsdf(b, wo, ul, u);
        if (!s.valid) {
            observed[static_cast<size_t>(bins)] += 1.0;
            continue;
        }
        const float theta = std::acos(std::clamp(s.wi.z, -1.0f, 1.0f));
        float phi = std::atan2(s.wi.y, s.wi.x);
        if (phi < 0.0f) phi += 2.0f * kPi;
        const int it = std::min(
            static_cast<int>(theta / static_cast<float>(theta_range) * static_cast<float>(theta_bins)),
            theta_bins - 1);
        const int ip = std::min(static_cast<int>(phi / (2.0f * kPi) * kPhiBins), kPhiBins - 1);
        observed[static_cast<size_t>(it * kPhiBins + ip)] += 1.0;
    }
    std::vector<double> expected(static_cast<size_t>(bins) + 1, 0.0);
    // Midpoint rule with 16 x 16 points per bin: unlike Simpson it never evaluates the
    // pdf exactly on the horizon, where it drops to 0 discontinuously.
    constexpr int kSub = 16;
    const double dtheta = theta_range / theta_bins, dphi = 2.0 * kPi / kPhiBins;
    double total = 0.0;
    for (int it = 0; it < theta_bins; ++it)
        for (int ip = 0; ip < kPhiBins; ++ip) {
            double sum = 0.0;
            for (int i = 0; i < kSub; ++i) {
                const double th = (it + (i + 0.5) / kSub) * dtheta;
                for (int j = 0; j < kSub; ++j) {
                    const double ph = (ip + (j + 0.5) / kSub) * dphi;
                    const vec3 wi = spherical(static_cast<float>(th), static_cast<float>(ph));
                    sum += pdf_bsdf(judge, wo, wi) * std::sin(th);
                }
            }
            const double integral = sum * (dtheta / kSub) * (dphi / kSub);
            expected[static_cast<size_t>(it * kPhiBins + ip)] = integral * n_samples;
            total += integral;
        }
    expected[static_cast<size_t>(bins)] = std::max(0.0, 1.0 - total) * n_samples;

    // Pool cells with small expectations (the chi-square approximation needs >= 5).
    ChiSquareResult r;
    double pooled_e = 0.0, pooled_o = 0.0;
    int cells = 0;
    for (size_t i = 0; i < expected.size(); ++i) {
        if (expected[i] < 5.0) {
            pooled_e += expected[i];
            pooled_o += observed[i];
            continue;
        }
        const double d = observed[i] - expected[i];
        r.chi2 += d * d / expected[i];
        ++cells;
    }
    if (pooled_e >= 5.0) {
        const double d = pooled_o - pooled_e;
        r.chi2 += d * d / pooled_e;
        ++cells;
    } else if (pooled_o > 0.0) {
        r.chi2 += pooled_o;  // samples where the pdf says there should be (almost) none
    }
    r.dof = cells - 1;
    r.p_value = gamma_q(0.5 * r.dof, 0.5 * r.chi2);
    return r;
}

struct Config {
    vec3 base_color;
    float metallic;
    float roughness;
};

const Config kConfigs[] = {
    {vec3(1.0f), 0.0f, 1.0f},          {vec3(0.8f, 0.2f, 0.1f), 0.0f, 0.6f},
    {vec3(0.5f), 0.0f, 0.35f},         {vec3(1.0f, 0.8f, 0.3f), 1.0f, 0.35f},
    {vec3(0.9f), 1.0f, 0.7f},          {vec3(0.6f, 0.6f, 0.9f), 0.5f, 0.5f},
};
const float kViewThetaDeg[] = {5.0f, 45.0f, 80.0f};

TEST(Bsdf, ChiSquareSamplingMatchesPdf) {
    const int tests = static_cast<int>(std::size(kConfigs) * std::size(kViewThetaDeg));
    // Significance 1% for the whole family (Sidak correction).
    const double alpha = 1.0 - std::pow(1.0 - 0.01, 1.0 / tests);
    uint64_t seed = 1;
    for (const Config& c : kConfigs)
        for (float deg : kViewThetaDeg) {
            const MetalRoughBsdf b = make_metal_rough_bsdf(c.base_color, c.metallic,
                                                           c.roughness);
            const vec3 wo = spherical(deg * kPi / 180.0f, 0.3f);
            const ChiSquareResult r = chi_square_bsdf(b, b, wo, 300000, seed++);
            EXPECT_GT(r.p_value, alpha)
                << "metallic " << c.metallic << " roughness " << c.roughness << " view "
                << deg << " deg: chi2 " << r.chi2 << " dof " << r.dof;
        }
}

TEST(Bsdf, ChiSquareDetectsAWrongPdf) {
    // The test must be able to fail: samples of alpha 0.25 judged by the pdf of alpha
    // 0.3 are rejected, while the right pdf passes.
    const MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.9f), 1.0f, 0.5f);
    MetalRoughBsdf wrong = b;
    wrong.alpha = 0.3f;
    const vec3 wo = spherical(0.6f, 0.0f);
    EXPECT_GT(chi_square_bsdf(b, b, wo, 300000, 99).p_value, 1e-3);
    EXPECT_LT(chi_square_bsdf(b, wrong, wo, 300000, 99).p_value, 1e-6);
}

TEST(Bsdf, SampleReturnsConsistentValues) {
    Pcg32 rng(3);
    for (const Config& c : kConfigs) {
        const MetalRoughBsdf b = make_metal_rough_bsdf(c.base_color, c.metallic, c.roughness);
        for (int i = 0; i < 2000; ++i) {
            const vec3 wo = sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float()));
            const BsdfSample s =
                sample_bsdf(b, wo, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
            if (!s.valid) continue;
            ASSERT_NEAR(glm::length(s.wi), 1.0f, 1e-5f);
            ASSERT_GT(s.wi.z, 0.0f);
            ASSERT_NEAR(s.pdf, pdf_bsdf(b, wo, s.wi), 1e-4f * s.pdf);
            const vec3 f = eval_bsdf(b, wo, s.wi);
            ASSERT_NEAR(s.f.x, f.x, 1e-5f * f.x + 1e-12f);
            const vec3 w = f * s.wi.z / s.pdf;
            ASSERT_NEAR(s.weight.y, w.y, 1e-4f * w.y + 1e-12f);
        }
    }
}

// The fused evaluation the integrator uses for light samples gives exactly the values of
// eval_bsdf and pdf_bsdf, on and off the hemisphere.
TEST(Bsdf, FusedEvalAndPdfEqualTheSeparateCalls) {
    Pcg32 rng(11);
    for (const Config& c : kConfigs) {
        const MetalRoughBsdf b = make_metal_rough_bsdf(c.base_color, c.metallic, c.roughness);
        for (int i = 0; i < 2000; ++i) {
            const vec3 wo = sample_uniform_sphere(vec2(rng.next_float(), rng.next_float()));
            const vec3 wi = sample_uniform_sphere(vec2(rng.next_float(), rng.next_float()));
            float pdf = -1.0f;
            const vec3 f = eval_bsdf_pdf(b, wo, wi, &pdf);
            const vec3 f_ref = eval_bsdf(b, wo, wi);
            ASSERT_EQ(f.x, f_ref.x);
            ASSERT_EQ(f.y, f_ref.y);
            ASSERT_EQ(f.z, f_ref.z);
            ASSERT_EQ(pdf, pdf_bsdf(b, wo, wi));
        }
    }
}

// ---------------------------------------------------------------------------------------
// Closed forms and an independent transcription of Appendix B

TEST(Bsdf, ClosedFormsAtNormalIncidence) {
    const vec3 z(0.0f, 0.0f, 1.0f);
    // At wo = wi = n: h = n, V.H = 1 so Fresnel = f0; D = 1 / (pi a^2);
    // V = 0.5 / (2 a) ... with n.l = n.v = 1: 0.5 / (1 + 1) = 0.25.
    for (float r : {0.3f, 0.7f, 1.0f}) {
        const float a = r * r;
        const float spec = 0.25f / (kPi * a * a);
        const vec3 c(0.7f, 0.5f, 0.2f);
        const vec3 fd = eval_bsdf(make_metal_rough_bsdf(c, 0.0f, r), z, z);
        const vec3 fd_expected = 0.96f * c * kInvPi + vec3(0.04f * spec);
        EXPECT_NEAR(fd.x, fd_expected.x, 1e-5f * fd_expected.x);
        EXPECT_NEAR(fd.z, fd_expected.z, 1e-5f * fd_expected.z);
        const vec3 fm = eval_bsdf(make_metal_rough_bsdf(c, 1.0f, r), z, z);
        EXPECT_NEAR(fm.y, c.y * spec, 1e-5f * c.y * spec);
    }
    // Lambert pieces: the cosine warp's pdf is cos/pi.
    EXPECT_FLOAT_EQ(cosine_hemisphere_pdf(0.5f), 0.5f / kPi);
}

// Appendix B.3.2's specular_brdf D V for the normal n (unit), in double precision.
double reference_specular_term(const dvec3& n, double roughness, const dvec3& v,
                               const dvec3& l) {
    const dvec3 h = glm::normalize(v + l);
    const double a = roughness * roughness;
    const double nh = glm::dot(n, h), nl = glm::dot(n, l), nv = glm::dot(n, v);
    const double d = a * a / (kPi * std::pow(nh * nh * (a * a - 1.0) + 1.0, 2.0));
    const double vis = 0.5 / (nl * std::sqrt(nv * nv * (1 - a * a) + a * a) +
                              nv * std::sqrt(nl * nl * (1 - a * a) + a * a));
    return vis * d;
}

// glTF 2.0, Appendix B, transcribed in double precision straight from the text.
dvec3 reference_brdf(const dvec3& c, double metallic, double roughness, const dvec3& v,
                     const dvec3& l) {
    const dvec3 h = glm::normalize(v + l);
    const double vh = glm::dot(v, h);
    const double spec = reference_specular_term(dvec3(0.0, 0.0, 1.0), roughness, v, l);
    const dvec3 metal = spec * (c + (dvec3(1.0) - c) * std::pow(1.0 - std::abs(vh), 5.0));
    const double f = 0.04 + 0.96 * std::pow(1.0 - std::abs(vh), 5.0);
    const dvec3 dielectric = glm::mix(c / static_cast<double>(kPi), dvec3(spec), f);
    return glm::mix(dielectric, metal, metallic);
}

TEST(Bsdf, MatchesAppendixBTranscription) {
    Pcg32 rng(11);
    for (int i = 0; i < 5000; ++i) {
        const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
        const float m = rng.next_float();
        const float r = 0.05f + 0.95f * rng.next_float();  // alpha above the clamp
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-3f || wi.z < 1e-3f) continue;
        const vec3 f = eval_bsdf(make_metal_rough_bsdf(c, m, r), wo, wi);
        const dvec3 e = reference_brdf(dvec3(c), m, r, dvec3(wo), dvec3(wi));
        for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(f[k], e[k], 2e-4 * e[k] + 1e-7) << i;
    }
}

// KHR_materials_ior and KHR_materials_specular, transcribed in double precision from the
// specular extension's "Implementation" section (with the ior extension's f0):
// dielectric_f0 = min(f0_ior specularColor, 1) specular, f90 = specular,
// F = mix(f0, f90, (1 - |V.H|)^5), dielectric = F specular_brdf + (1 - max(F)) c / pi.
dvec3 reference_specular_brdf(const dvec3& c, double metallic, double roughness,
                              double ior, const dvec3& specular_color, double specular,
                              const dvec3& v, const dvec3& l) {
    const dvec3 h = glm::normalize(v + l);
    const double vh = glm::dot(v, h);
    const double spec = reference_specular_term(dvec3(0.0, 0.0, 1.0), roughness, v, l);
    const double w = std::pow(1.0 - std::abs(vh), 5.0);
    const dvec3 metal = spec * (c + (dvec3(1.0) - c) * w);
    const double f0_ior = std::pow((ior - 1.0) / (ior + 1.0), 2.0);
    const dvec3 f0 = glm::min(f0_ior * specular_color, dvec3(1.0)) * specular;
    const dvec3 f = glm::mix(f0, dvec3(specular), w);
    const double f_max = std::max(f.x, std::max(f.y, f.z));
    const dvec3 dielectric = f * spec + (1.0 - f_max) * c / static_cast<double>(kPi);
    return glm::mix(dielectric, metal, metallic);
}

TEST(Bsdf, IorAndSpecularMatchTheExtensionsTranscription) {
    Pcg32 rng(12);
    for (int i = 0; i < 5000; ++i) {
        const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
        const float m = rng.next_float();
        const float r = 0.05f + 0.95f * rng.next_float();
        // ior 0 (the specular-glossiness conversion: f0 = 1) or in [1, 3].
        const float ior = i % 7 == 0 ? 0.0f : 1.0f + 2.0f * rng.next_float();
        const vec3 color(2.0f * rng.next_float(), 2.0f * rng.next_float(),
                         2.0f * rng.next_float());  // factors may exceed 1
        const float weight = rng.next_float();
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-3f || wi.z < 1e-3f) continue;
        MetalRoughBsdf b = make_metal_rough_bsdf(c, m, r);
        set_dielectric_specular(b, ior, color, weight);
        const vec3 f = eval_bsdf(b, wo, wi);
        const dvec3 e = reference_specular_brdf(dvec3(c), m, r, ior, dvec3(color), weight,
                                                dvec3(wo), dvec3(wi));
        for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(f[k], e[k], 2e-4 * e[k] + 1e-7) << i << " ior " << ior;
    }
}

// The defaults of both extensions leave the core material unchanged to the bit, so
// assets without them render exactly as before.
TEST(Bsdf, DefaultIorAndSpecularAreTheCoreMaterial) {
    Pcg32 rng(13);
    for (const Config& c : kConfigs) {
        const MetalRoughBsdf core = make_metal_rough_bsdf(c.base_color, c.metallic, c.roughness);
        MetalRoughBsdf b = core;
        set_dielectric_specular(b, 1.5f, vec3(1.0f), 1.0f);
        EXPECT_EQ(b.dielectric_f0, vec3(kDielectricF0));
        EXPECT_EQ(b.dielectric_f90, 1.0f);
        for (int i = 0; i < 500; ++i) {
            const vec3 wo = sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float()));
            const vec3 wi = sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float()));
            float p = 0.0f, p_core = 0.0f;
            const vec3 f = eval_bsdf_pdf(b, wo, wi, &p);
            const vec3 f_core = eval_bsdf_pdf(core, wo, wi, &p_core);
            ASSERT_EQ(f, f_core);
            ASSERT_EQ(p, p_core);
        }
    }
}

// Closed forms: specular 0 leaves a pure Lambert dielectric; at normal incidence the
// specular lobe scales with f0 = ((ior - 1) / (ior + 1))^2 x specularColor.
TEST(Bsdf, SpecularStrengthAndColourClosedForms) {
    const vec3 z(0.0f, 0.0f, 1.0f);
    const vec3 c(0.7f, 0.5f, 0.2f);
    MetalRoughBsdf lambert = make_metal_rough_bsdf(c, 0.0f, 0.4f);
    set_dielectric_specular(lambert, 1.5f, vec3(1.0f), 0.0f);
    for (const vec3& wi : {z, glm::normalize(vec3(0.3f, -0.2f, 0.9f))}) {
        const vec3 f = eval_bsdf(lambert, glm::normalize(vec3(-0.5f, 0.1f, 0.6f)), wi);
        EXPECT_FLOAT_EQ(f.x, c.x * kInvPi);
        EXPECT_FLOAT_EQ(f.z, c.z * kInvPi);
    }
    const float r = 0.5f, a = r * r, spec = 0.25f / (kPi * a * a);
    for (float ior : {0.0f, 1.0f, 1.33f, 2.42f}) {
        MetalRoughBsdf black = make_metal_rough_bsdf(vec3(0.0f), 0.0f, r);
        set_dielectric_specular(black, ior, vec3(1.0f, 0.5f, 0.0f), 1.0f);
        const float f0 = std::pow((ior - 1.0f) / (ior + 1.0f), 2.0f);
        const vec3 f = eval_bsdf(black, z, z);
        EXPECT_NEAR(f.x, f0 * spec, 1e-5f * spec) << ior;
        EXPECT_NEAR(f.y, 0.5f * f0 * spec, 1e-5f * spec) << ior;
        EXPECT_EQ(f.z, 0.0f) << ior;
    }
    // The product is clamped to 1 before the strength scales it.
    MetalRoughBsdf bright = make_metal_rough_bsdf(vec3(0.5f), 0.0f, r);
    set_dielectric_specular(bright, 0.0f, vec3(3.0f), 0.5f);
    EXPECT_EQ(bright.dielectric_f0, vec3(0.5f));
    EXPECT_EQ(bright.dielectric_f90, 0.5f);
}

TEST(Bsdf, ChiSquareSamplingMatchesPdfWithIorAndSpecular) {
    uint64_t seed = 40;
    const vec3 colors[] = {vec3(1.0f, 0.2f, 0.0f), vec3(2.0f), vec3(0.0f)};
    for (const vec3& color : colors)
        for (float deg : kViewThetaDeg) {
            MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.6f, 0.5f, 0.4f), 0.2f, 0.35f);
            set_dielectric_specular(b, 1.8f, color, 0.7f);
            const vec3 wo = spherical(deg * kPi / 180.0f, 0.3f);
            const ChiSquareResult res = chi_square_bsdf(b, b, wo, 300000, seed++);
            EXPECT_GT(res.p_value, 1e-3) << "view " << deg << ": chi2 " << res.chi2;
        }
}

// KHR_materials_clearcoat's "Layering", transcribed in double precision: the coated
// BRDF is mix(material, clearcoat_brdf, coat Fc) with Fc = 0.04 + 0.96 (1 - |V.Nc|)^5 and
// clearcoat_brdf = D V of Appendix B around the coat normal Nc.
dvec3 reference_coated_brdf(const dvec3& base, double coat, double coat_roughness,
                            const dvec3& nc, const dvec3& v, const dvec3& l) {
    const double nl = glm::dot(nc, l), nv = glm::dot(nc, v);
    const double brdf =
        nl > 0.0 && nv > 0.0 ? reference_specular_term(nc, coat_roughness, v, l) : 0.0;
    const double fc = 0.04 + 0.96 * std::pow(1.0 - std::abs(nv), 5.0);
    return glm::mix(base, dvec3(brdf), coat * fc);
}

TEST(Bsdf, ClearcoatMatchesTheExtensionsTranscription) {
    Pcg32 rng(21);
    for (int i = 0; i < 5000; ++i) {
        const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
        const float m = rng.next_float();
        const float r = 0.05f + 0.95f * rng.next_float();
        const float coat = rng.next_float();
        const float coat_r = 0.05f + 0.95f * rng.next_float();
        // Half the cases with a coat normal tilted away from the shading normal.
        const vec3 nc = i % 2 ? vec3(0.0f, 0.0f, 1.0f)
                              : glm::normalize(vec3(0.4f * rng.next_float() - 0.2f,
                                                    0.4f * rng.next_float() - 0.2f, 1.0f));
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-3f || wi.z < 1e-3f) continue;
        MetalRoughBsdf b = make_metal_rough_bsdf(c, m, r);
        set_clearcoat(b, coat, coat_r, nc);
        const vec3 f = eval_bsdf(b, wo, wi);
        const dvec3 base = reference_brdf(dvec3(c), m, r, dvec3(wo), dvec3(wi));
        const dvec3 e = reference_coated_brdf(base, coat, coat_r, dvec3(nc), dvec3(wo), dvec3(wi));
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[k], e[k], 2e-4 * e[k] + 1e-7) << i;
        EXPECT_NEAR(clearcoat_weight(b, wo),
                    coat * (0.04 + 0.96 * std::pow(1.0 - std::abs(glm::dot(wo, nc)), 5.0)), 1e-6);
    }
}

// For every kConfigs material, `extend` (an extension set to its neutral value) must
// leave the core material's values, pdfs and samples bit for bit, for light directions
// in the hemisphere (the whole sphere with `sphere`, for transmission).
void expect_core_material_bits(uint64_t seed, const std::function<void(MetalRoughBsdf&)>& extend,
                               bool sphere) {
    Pcg32 rng(seed);
    for (const Config& c : kConfigs) {
        const MetalRoughBsdf core = make_metal_rough_bsdf(c.base_color, c.metallic, c.roughness);
        MetalRoughBsdf b = core;
        extend(b);
        for (int i = 0; i < 500; ++i) {
            const vec3 wo = sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float()));
            const vec2 uw(rng.next_float(), rng.next_float());
            const vec3 wi = sphere ? sample_uniform_sphere(uw) : sample_cosine_hemisphere(uw);
            float p = 0.0f, p_core = 0.0f;
            ASSERT_EQ(eval_bsdf_pdf(b, wo, wi, &p), eval_bsdf_pdf(core, wo, wi, &p_core));
            ASSERT_EQ(p, p_core);
            ASSERT_EQ(pdf_bsdf(b, wo, wi), pdf_bsdf(core, wo, wi));
            const float u = rng.next_float();
            const vec2 ud(rng.next_float(), rng.next_float());
            const BsdfSample s = sample_bsdf(b, wo, u, ud), t = sample_bsdf(core, wo, u, ud);
            ASSERT_EQ(s.valid, t.valid);
            ASSERT_EQ(s.wi, t.wi);
            ASSERT_EQ(s.pdf, t.pdf);
            ASSERT_EQ(s.weight, t.weight);
        }
    }
}

// clearcoatFactor 0 (the default) is the uncoated material to the bit.
TEST(Bsdf, ZeroClearcoatIsTheCoreMaterial) {
    expect_core_material_bits(
        22, [](MetalRoughBsdf& b) { set_clearcoat(b, 0.0f, 0.3f, glm::normalize(vec3(0.1f, 0.0f, 1.0f))); },
        false);
}

// Draws `count` samples for wo and checks that each returns what eval and pdf say, and
// that the fused evaluation the integrator uses agrees exactly; returns how many valid
// samples went below the surface (transmitted).
int expect_samples_match_eval_and_pdf(const MetalRoughBsdf& b, const vec3& wo, uint64_t seed,
                                      int count) {
    Pcg32 rng(seed);
    int transmitted = 0;
    for (int i = 0; i < count; ++i) {
        const BsdfSample s =
            sample_bsdf(b, wo, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
        if (!s.valid) continue;
        transmitted += s.wi.z < 0.0f;
        EXPECT_NEAR(s.pdf, pdf_bsdf(b, wo, s.wi), 1e-4f * s.pdf) << i;
        const vec3 f = eval_bsdf(b, wo, s.wi);
        EXPECT_NEAR(s.f.x, f.x, 1e-5f * s.f.x + 1e-12f) << i;
        EXPECT_NEAR(s.weight.x, s.f.x * std::fabs(s.wi.z) / s.pdf, 1e-4f * s.weight.x + 1e-9f)
            << i;
        float p = 0.0f;
        EXPECT_EQ(eval_bsdf_pdf(b, wo, s.wi, &p), f) << i;
        EXPECT_EQ(p, pdf_bsdf(b, wo, s.wi)) << i;
    }
    return transmitted;
}

// A tilted coat normal reflects part of its lobe below the coat but above the shading
// surface: those samples count, so the pdf must too (this test caught it). Roughness
// from 0.35 up, as kConfigs: the bins' quadrature cannot resolve sharper lobes at grazing
// views (the uncoated material fails there too).
TEST(Bsdf, ChiSquareSamplingMatchesPdfWithClearcoat) {
    uint64_t seed = 60;
    const vec3 normals[] = {vec3(0.0f, 0.0f, 1.0f), glm::normalize(vec3(0.25f, -0.1f, 1.0f))};
    for (const vec3& nc : normals)
        for (float coat_roughness : {0.35f, 0.75f})
            for (float deg : kViewThetaDeg) {
                MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.7f, 0.2f, 0.1f), 0.3f, 0.6f);
                set_clearcoat(b, 0.8f, coat_roughness, nc);
                const vec3 wo = spherical(deg * kPi / 180.0f, 0.3f);
                const ChiSquareResult res = chi_square_bsdf(b, b, wo, 300000, seed++);
                EXPECT_GT(res.p_value, 1e-3) << "coat roughness " << coat_roughness << " view "
                                             << deg << ": chi2 " << res.chi2;
                // Sampling returns what eval and pdf say.
                expect_samples_match_eval_and_pdf(b, wo, seed, 200);
            }
}

TEST(Bsdf, GgxDistributionIsNormalised) {
    // Integral of D(h) cos(theta_h) over the hemisphere is 1 (projected microfacet area).
    for (float a : {0.05f, 0.2f, 0.5f, 1.0f}) {
        const int n = 200000;
        double sum = 0.0;
        const double dt = 0.5 * kPi / n;
        for (int i = 0; i < n; ++i) {
            const double t = (i + 0.5) * dt;
            const auto ct = static_cast<float>(std::cos(t)), st = static_cast<float>(std::sin(t));
            sum += ggx_d(ct, st * st, a) * ct * st * dt * 2.0 * kPi;
        }
        EXPECT_NEAR(sum, 1.0, 2e-3) << a;
    }
}

double integrate_hemisphere(const std::function<double(const vec3&)>& g, int nt, int np) {
    // Midpoint rule in (cos theta, phi): d omega = d cos d phi.
    double sum = 0.0;
    for (int i = 0; i < nt; ++i) {
        const double ct = (i + 0.5) / nt;
        const double st = std::sqrt(1.0 - ct * ct);
        for (int j = 0; j < np; ++j) {
            const double ph = (j + 0.5) * 2.0 * kPi / np;
            sum += g(vec3(static_cast<float>(st * std::cos(ph)), static_cast<float>(st * std::sin(ph)),
                          static_cast<float>(ct)));
        }
    }
    return sum * (1.0 / nt) * (2.0 * kPi / np);
}

TEST(Bsdf, PdfIntegratesToAtMostOne) {
    for (const Config& c : kConfigs) {
        const MetalRoughBsdf b = make_metal_rough_bsdf(c.base_color, c.metallic, c.roughness);
        for (float deg : kViewThetaDeg) {
            const vec3 wo = spherical(deg * kPi / 180.0f, 1.0f);
            const double total = integrate_hemisphere(
                [&](const vec3& wi) { return pdf_bsdf(b, wo, wi); }, 400, 400);
            const double ps = specular_lobe_probability(b, wo);
            // <= 1 (mass reflected below the horizon is lost), >= the cosine lobe's share.
            EXPECT_LE(total, 1.0 + 5e-3) << c.roughness << " " << deg;
            EXPECT_GE(total, (1.0 - ps) - 5e-3);
        }
    }
    // alpha = 1 seen from above: D = 1/pi, so the visible normals are cosine distributed
    // and the reflection stays above the horizon iff theta_h < 45 degrees, probability
    // sin^2(45 deg) = 1/2. The total is (1 - ps) + ps / 2.
    const MetalRoughBsdf diffuse = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 1.0f);
    const vec3 up(0.0f, 0.0f, 1.0f);
    const double t = integrate_hemisphere(
        [&](const vec3& wi) { return pdf_bsdf(diffuse, up, wi); }, 400, 400);
    const double ps_up = specular_lobe_probability(diffuse, up);
    EXPECT_NEAR(t, (1.0 - ps_up) + 0.5 * ps_up, 2e-3);
    // The GGX lobe alone at moderate roughness seen from above: ~1.
    const vec3 wo = spherical(0.1f, 0.0f);
    const double g = integrate_hemisphere(
        [&](const vec3& wi) { return pdf_ggx_reflection(wo, wi, 0.1f); }, 2000, 200);
    EXPECT_NEAR(g, 1.0, 0.01);
}

// ---------------------------------------------------------------------------------------
// Energy, reciprocity, robustness

// Directional albedo: MC mean of the sample weights, with its standard error.
std::pair<double, double> albedo(const MetalRoughBsdf& b, const vec3& wo, int n,
                                 uint64_t seed, int channel) {
    Pcg32 rng(seed);
    double sum = 0.0, sum2 = 0.0;
    for (int i = 0; i < n; ++i) {
        const BsdfSample s =
            sample_bsdf(b, wo, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
        const double w = s.valid ? s.weight[channel] : 0.0;
        sum += w;
        sum2 += w * w;
    }
    const double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / n)};
}

TEST(Bsdf, AlbedoEstimateMatchesQuadratureOfAppendixB) {
    // The sampler's estimate of the directional albedo (mean of f cos / pdf) equals a
    // deterministic quadrature of the independent Appendix B transcription: sampling is
    // unbiased wherever the BRDF is non-zero.
    uint64_t seed = 300;
    for (const Config& c : kConfigs)
        for (float deg : kViewThetaDeg) {
            const MetalRoughBsdf b = make_metal_rough_bsdf(c.base_color, c.metallic,
                                                           c.roughness);
            const vec3 wo = spherical(deg * kPi / 180.0f, 0.0f);
            const auto [mean, err] = albedo(b, wo, 200000, seed++, 0);
            const double q = integrate_hemisphere(
                [&](const vec3& wi) {
                    return reference_brdf(dvec3(c.base_color), c.metallic, c.roughness,
                                          dvec3(wo), dvec3(wi)).x * wi.z;
                },
                1000, 400);
            // 5 sigma of the MC estimate plus 0.5% for the quadrature of peaked lobes.
            EXPECT_NEAR(mean, q, 5.0 * err + 5e-3 * q)
                << "metallic " << c.metallic << " roughness " << c.roughness << " view " << deg;
        }
}

TEST(Bsdf, WhiteFurnaceEnergyAtMostOne) {
    uint64_t seed = 100;
    auto check = [&](float metallic, float roughness, float deg) {
        const MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), metallic, roughness);
        const vec3 wo = spherical(deg * kPi / 180.0f, 0.0f);
        const auto [mean, err] = albedo(b, wo, 100000, seed++, 1);
        EXPECT_LE(mean, 1.0 + 5.0 * err + 1e-3)
            << "metallic " << metallic << " roughness " << roughness << " view " << deg;
        EXPECT_GT(mean, 0.3);  // and it does reflect
    };
    // Metals: single-scattering GGX only loses energy, at every roughness and angle.
    for (float roughness : {0.0f, 0.1f, 0.3f, 0.6f, 1.0f})
        for (float deg : {0.0f, 30.0f, 60.0f, 85.0f}) check(1.0f, roughness, deg);
    // Dielectrics and mixes: views up to 30 degrees at every roughness, and the rough
    // white dielectric (the furnace sphere) at every angle.
    for (float metallic : {0.0f, 0.5f})
        for (float roughness : {0.0f, 0.1f, 0.3f, 0.6f, 1.0f})
            for (float deg : {0.0f, 30.0f}) check(metallic, roughness, deg);
    for (float deg : {45.0f, 60.0f, 75.0f, 85.0f}) check(0.0f, 1.0f, deg);
}

TEST(Bsdf, SpecFresnelMixGainsEnergyAtGrazingForSmoothDielectrics) {
    // A property of glTF 2.0 Appendix B itself, pinned so nobody "fixes" it by accident:
    // the diffuse base is weighted by 1 - F(V.H) per direction, not by the specular
    // layer's directional albedo, so a smooth white dielectric seen at grazing angles
    // reflects its ~65% mirror Fresnel on top of an almost undiminished Lambert term.
    // The independent transcription shows the same gain, so it is the model, not the
    // sampler (see AlbedoEstimateMatchesQuadratureOfAppendixB).
    const MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.0f);
    const auto [mean, err] = albedo(b, spherical(85.0f * kPi / 180.0f, 0.0f), 100000, 1, 0);
    EXPECT_GT(mean, 1.3);
    EXPECT_LT(mean, 1.7);
    (void)err;
}

TEST(Bsdf, WhiteFurnaceCloseToOneForRoughWhiteDielectric) {
    // Lambert's share (1 - F) plus the Fresnel-weighted specular lobe: the glTF model
    // loses only the GGX single-scattering deficit of the 4%-ish specular part.
    const MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 1.0f);
    const auto [mean, err] = albedo(b, vec3(0.0f, 0.0f, 1.0f), 200000, 7, 0);
    EXPECT_NEAR(mean, 1.0, 0.04 + 5.0 * err);
    // Deterministic quadrature of f cos agrees with the sampler's estimate.
    const double q = integrate_hemisphere(
        [&](const vec3& wi) { return eval_bsdf(b, vec3(0, 0, 1), wi).x * wi.z; }, 400, 100);
    EXPECT_NEAR(q, mean, 5.0 * err + 1e-3);
    // A white Lambertian (the diffuse warp on f = 1/pi) has weight exactly 1.
    const vec3 wi = sample_cosine_hemisphere(vec2(0.3f, 0.7f));
    EXPECT_NEAR(kInvPi * wi.z / cosine_hemisphere_pdf(wi.z), 1.0, 1e-6);
}

TEST(Bsdf, MetalEnergyAtMostOneAndColoured) {
    const MetalRoughBsdf gold = make_metal_rough_bsdf(vec3(1.0f, 0.78f, 0.34f), 1.0f, 0.4f);
    const vec3 wo = spherical(0.5f, 0.0f);
    for (int ch = 0; ch < 3; ++ch) {
        const auto [mean, err] = albedo(gold, wo, 100000, 50 + ch, ch);
        EXPECT_LE(mean, 1.0 + 5.0 * err);
    }
    const double r = albedo(gold, wo, 50000, 1, 0).first;
    const double b = albedo(gold, wo, 50000, 1, 2).first;
    EXPECT_GT(r, b);  // tinted by the base colour (metal f0 = base colour)
}

TEST(Bsdf, Reciprocity) {
    Pcg32 rng(21);
    for (int i = 0; i < 5000; ++i) {
        const MetalRoughBsdf b = make_metal_rough_bsdf(
            vec3(rng.next_float(), rng.next_float(), rng.next_float()), rng.next_float(),
            rng.next_float());
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 a = eval_bsdf(b, wo, wi), c = eval_bsdf(b, wi, wo);
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(a[k], c[k], 1e-4f * std::max(a[k], c[k]) + 1e-9f);
    }
}

TEST(Bsdf, RobustBelowHorizonGrazingAndRoughnessZero) {
    const MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.8f), 0.3f, 0.5f);
    const vec3 below(0.3f, 0.0f, -0.95f);
    const vec3 up(0.0f, 0.0f, 1.0f);
    EXPECT_EQ(eval_bsdf(b, below, up), vec3(0.0f));
    EXPECT_EQ(eval_bsdf(b, up, below), vec3(0.0f));
    EXPECT_EQ(pdf_bsdf(b, below, up), 0.0f);
    EXPECT_FALSE(sample_bsdf(b, below, 0.5f, vec2(0.5f)).valid);
    // Opposite directions (h undefined) and grazing directions stay finite.
    EXPECT_EQ(eval_bsdf(b, vec3(1, 0, 0), vec3(-1, 0, 0)), vec3(0.0f));
    Pcg32 rng(5);
    for (float roughness : {0.0f, 0.02f, 0.5f, 1.0f}) {
        const MetalRoughBsdf g = make_metal_rough_bsdf(vec3(0.9f), 0.5f, roughness);
        for (int i = 0; i < 20000; ++i) {
            const float z = std::pow(rng.next_float(), 8.0f);  // many grazing views
            const float phi = 2.0f * kPi * rng.next_float();
            const float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
            const vec3 wo(s * std::cos(phi), s * std::sin(phi), z);
            const BsdfSample smp =
                sample_bsdf(g, wo, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
            if (smp.valid) {
                ASSERT_TRUE(is_finite(smp.weight));
                ASSERT_TRUE(is_finite(smp.pdf));
            }
            ASSERT_TRUE(is_finite(eval_bsdf(g, wo, smp.valid ? smp.wi : up)));
        }
    }
    // Roughness 0 behaves as a mirror: the sampled direction is the reflection of wo and
    // the weight is the Fresnel reflectance (~1 for a white metal).
    const MetalRoughBsdf mirror = make_metal_rough_bsdf(vec3(1.0f), 1.0f, 0.0f);
    EXPECT_FLOAT_EQ(mirror.alpha, kMinGgxAlpha);
    const vec3 wo = glm::normalize(vec3(0.3f, -0.2f, 1.0f));
    const BsdfSample m = sample_bsdf(mirror, wo, 0.5f, vec2(0.37f, 0.81f));
    ASSERT_TRUE(m.valid);
    const vec3 reflected(-wo.x, -wo.y, wo.z);
    EXPECT_GT(glm::dot(m.wi, reflected), std::cos(0.01f));  // within ~0.6 degrees
    EXPECT_NEAR(m.weight.x, 1.0f, 0.02f);
}

TEST(Bsdf, InputsAreClamped) {
    const MetalRoughBsdf b = make_metal_rough_bsdf(vec3(2.0f, -1.0f, NAN), 3.0f, NAN);
    EXPECT_EQ(b.base_color, vec3(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(b.metallic, 1.0f);
    EXPECT_EQ(b.roughness, 1.0f);
    EXPECT_EQ(b.alpha, 1.0f);
}

// KHR_materials_transmission, transcribed in double precision from the extension's
// "Transmission BTDF" and "Implementation Notes": base = mix(diffuse, specular_btdf x c,
// t) inside fresnel_mix(ior 1.5, base, specular_brdf), with
// H_T = normalize(V - 2 (N.L) N + L), D_T the GGX D of N.H_T, and the separable
// V_T = chi(H.L / N.L) chi(H.V / N.V) / ((|N.L| + sqrt(a^2 + (1 - a^2) N.L^2))
// (|N.V| + sqrt(a^2 + (1 - a^2) N.V^2))), its chi+ terms read for V and the mirrored
// light L' = L - 2 (N.L) N (see bsdf.cpp). The Fresnel of the transmitted light is
// taken at V.H_T (the micro-surface it passes through), the diffuse's at V.H.
dvec3 reference_transmissive_bsdf(const dvec3& c, double metallic, double roughness,
                                  double t, const dvec3& v, const dvec3& l) {
    const dvec3 n(0.0, 0.0, 1.0);
    const double a = roughness * roughness, a2 = a * a;
    const double nl = glm::dot(n, l), nv = glm::dot(n, v);
    if (nl > 0.0) {
        const dvec3 h = glm::normalize(v + l);
        const double f = 0.04 + 0.96 * std::pow(1.0 - std::abs(glm::dot(v, h)), 5.0);
        const double spec = reference_specular_term(n, roughness, v, l);
        const dvec3 dielectric = (1.0 - f) * (1.0 - t) * c / static_cast<double>(kPi) + f * spec;
        const dvec3 metal = spec * (c + (dvec3(1.0) - c) * std::pow(1.0 - std::abs(glm::dot(v, h)), 5.0));
        return glm::mix(dielectric, metal, metallic);
    }
    const dvec3 ht = glm::normalize(v - 2.0 * nl * n + l);
    const double nh = glm::dot(n, ht);
    if (nh <= 0.0) return dvec3(0.0);
    const double dd = nh * nh * (a2 - 1.0) + 1.0;
    const double d = a2 / (kPi * dd * dd);
    const dvec3 l_mirror = l - 2.0 * nl * n;
    const bool visible = glm::dot(ht, l_mirror) / -nl > 0.0 && glm::dot(ht, v) / nv > 0.0;
    const double vt = visible ? 1.0 / ((std::abs(nl) + std::sqrt(a2 + (1.0 - a2) * nl * nl)) *
                                       (std::abs(nv) + std::sqrt(a2 + (1.0 - a2) * nv * nv)))
                              : 0.0;
    const double f = 0.04 + 0.96 * std::pow(1.0 - std::abs(glm::dot(v, ht)), 5.0);
    return (1.0 - metallic) * (1.0 - f) * t * vt * d * c;
}

TEST(Bsdf, TransmissionMatchesTheExtensionsTranscription) {
    Pcg32 rng(31);
    int below = 0;
    for (int i = 0; i < 5000; ++i) {
        const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
        const float m = rng.next_float();
        const float r = 0.05f + 0.95f * rng.next_float();  // alpha above the clamp
        const float t = rng.next_float();
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_sphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-3f || std::fabs(wi.z) < 1e-3f) continue;
        below += wi.z < 0.0f;
        MetalRoughBsdf b = make_metal_rough_bsdf(c, m, r);
        set_transmission(b, t, true);
        const vec3 f = eval_bsdf(b, wo, wi);
        const dvec3 e = reference_transmissive_bsdf(dvec3(c), m, r, t, dvec3(wo), dvec3(wi));
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[k], e[k], 2e-4 * e[k] + 1e-7) << i;
        // Without the lobe (a smooth surface's transmission is the integrator's), the
        // light below gets nothing and the diffuse keeps its share 1 - t.
        set_transmission(b, t, false);
        const vec3 g = eval_bsdf(b, wo, wi);
        for (int k = 0; k < 3; ++k)
            ASSERT_NEAR(g[k], wi.z < 0.0f ? 0.0 : e[k], 2e-4 * e[k] + 1e-7) << i;
    }
    EXPECT_GT(below, 2000);
}

// transmissionFactor 0 (the default) is the core material to the bit, on the whole
// sphere.
TEST(Bsdf, ZeroTransmissionIsTheCoreMaterial) {
    expect_core_material_bits(32, [](MetalRoughBsdf& b) { set_transmission(b, 0.0f, true); }, true);
}

// Samples below the surface follow the pdf as well as those above (whole-sphere bins),
// and sampling returns what eval and pdf say. Roughness from 0.35 up, as kConfigs.
TEST(Bsdf, ChiSquareSamplingMatchesPdfWithTransmission) {
    uint64_t seed = 80;
    struct TransmissionConfig {
        vec3 c;
        float metallic, roughness, transmission;
    };
    const TransmissionConfig configs[] = {{vec3(1.0f), 0.0f, 0.35f, 1.0f},
                                          {vec3(0.9f, 0.6f, 0.2f), 0.0f, 0.6f, 0.5f},
                                          {vec3(0.5f), 0.3f, 1.0f, 0.8f}};
    for (const TransmissionConfig& tc : configs)
        for (float deg : kViewThetaDeg) {
            MetalRoughBsdf b = make_metal_rough_bsdf(tc.c, tc.metallic, tc.roughness);
            set_transmission(b, tc.transmission, true);
            const vec3 wo = spherical(deg * kPi / 180.0f, 0.3f);
            const ChiSquareResult res = chi_square_bsdf(b, b, wo, 300000, seed++, true);
            EXPECT_GT(res.p_value, 1e-3) << "roughness " << tc.roughness << " view " << deg
                                         << ": chi2 " << res.chi2 << " dof " << res.dof;
            EXPECT_GT(expect_samples_match_eval_and_pdf(b, wo, seed, 400), 40);
        }
}

// A white transmissive dielectric reflects plus transmits at most what it receives; the
// sampler's estimate equals a quadrature of f |cos| over the whole sphere (unbiased
// below the surface too); lobes up to roughness 0.3 lose little (> 0.9), while rougher
// ones lose what single-scattering GGX loses (like the white metal's, about half at
// roughness 1). The transmitted part tends to the smooth surface's straight
// transmittance as roughness goes to 0.
TEST(Bsdf, TransmissionEnergy) {
    uint64_t seed = 120;
    for (float roughness : {0.05f, 0.3f, 0.6f, 1.0f})
        for (float deg : {0.0f, 30.0f, 60.0f}) {
            MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, roughness);
            set_transmission(b, 1.0f, true);
            const vec3 wo = spherical(deg * kPi / 180.0f, 0.0f);
            const auto [mean, err] = albedo(b, wo, 100000, seed++, 1);
            EXPECT_LE(mean, 1.0 + 5.0 * err + 1e-3) << roughness << " " << deg;
            if (roughness <= 0.3f) {
                EXPECT_GT(mean, 0.9) << roughness << " " << deg;
            }
            if (roughness >= 0.3f) {  // lobes the quadrature resolves
                const double q = integrate_hemisphere(
                    [&](const vec3& wi) {
                        const vec3 below(wi.x, wi.y, -wi.z);
                        return (eval_bsdf(b, wo, wi).y + eval_bsdf(b, wo, below).y) * wi.z;
                    },
                    1000, 400);
                EXPECT_NEAR(mean, q, 5.0 * err + 5e-3 * q) << roughness << " " << deg;
            }
        }
    // The transmitted share at roughness 0.05 against smooth_transmittance (its limit).
    for (float deg : {0.0f, 40.0f}) {
        MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.8f, 0.5f, 0.2f), 0.2f, 0.05f);
        set_transmission(b, 0.7f, true);
        const vec3 wo = spherical(deg * kPi / 180.0f, 0.0f);
        Pcg32 rng(7);
        double sum = 0.0;
        const int n = 200000;
        for (int i = 0; i < n; ++i) {
            const BsdfSample s =
                sample_bsdf(b, wo, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
            if (s.valid && s.wi.z < 0.0f) sum += s.weight.x;
        }
        const vec3 straight = smooth_transmittance(b, 0.7f, wo);
        EXPECT_NEAR(sum / n, straight.x, 0.02 * straight.x) << deg;
    }
}

// KHR_materials_volume's rough boundary (set_refraction): sampling follows the pdf over
// the whole sphere, entering a denser medium (eta 1.5) and leaving it (1 / 1.5), where
// part of the visible normals refract past the critical angle, isotropic and anisotropic.
TEST(Bsdf, ChiSquareSamplingMatchesPdfWithRefraction) {
    uint64_t seed = 300;
    for (const float eta : {1.5f, 1.0f / 1.5f})
        for (const float roughness : {0.35f, 0.7f})
            for (const float anisotropy : {0.0f, 0.6f})
                for (const float deg : kViewThetaDeg) {
                    MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.9f, 0.8f, 0.7f), 0.0f, roughness);
                    set_transmission(b, 0.9f, true);
                    set_refraction(b, eta);
                    if (anisotropy > 0.0f) set_anisotropy(b, anisotropy);
                    const vec3 wo = spherical(deg * kPi / 180.0f, 0.3f);
                    const ChiSquareResult res = chi_square_bsdf(b, b, wo, 300000, seed++, true);
                    EXPECT_GT(res.p_value, 1e-4)
                        << "eta " << eta << " roughness " << roughness << " anisotropy "
                        << anisotropy << " view " << deg << ": chi2 " << res.chi2 << " dof " << res.dof;
                    // Leaving the medium at 80 degrees nearly every visible normal is past
                    // the critical angle: few samples refract there.
                    const int transmitted = expect_samples_match_eval_and_pdf(b, wo, seed, 400);
                    if (eta > 1.0f || deg < 50.0f) {
                        EXPECT_GT(transmitted, 40) << eta << " " << roughness << " " << deg;
                    }
                }
}

// Refraction bends the transmitted lobe: entering glass at 60 degrees the mean
// transmitted direction lies near Snell's 35.3 degrees below the surface, not at the
// thin-walled lobe's 60. Energy: reflected plus transmitted at most what arrives, equal
// to a quadrature of f |cos| over the sphere, and above 0.9 at roughness 0.3 like the
// thin-walled lobe, entering the medium and leaving it.
TEST(Bsdf, RefractionBendsTheLobeAndConservesEnergy) {
    for (const float eta : {1.5f, 1.0f / 1.5f})
        for (const float roughness : {0.3f, 0.6f})
            for (const float deg : {0.0f, 30.0f, 60.0f}) {
                MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, roughness);
                set_transmission(b, 1.0f, true);
                set_refraction(b, eta);
                const vec3 wo = spherical(deg * kPi / 180.0f, 0.0f);
                const auto [mean, err] = albedo(b, wo, 100000, 500 + static_cast<uint64_t>(deg), 1);
                const double q = integrate_hemisphere(
                    [&](const vec3& wi) {
                        const vec3 below(wi.x, wi.y, -wi.z);
                        return (eval_bsdf(b, wo, wi).y + eval_bsdf(b, wo, below).y) * wi.z;
                    },
                    1000, 400);
                EXPECT_LE(mean, 1.0 + 5.0 * err + 1e-3) << eta << " " << roughness << " " << deg;
                // Refraction into glass narrows the lobe by 1 / eta: the quadrature's
                // grid resolves it from roughness 0.6.
                if (roughness >= 0.6f) {
                    EXPECT_NEAR(mean, q, 5.0 * err + 5e-3 * q) << eta << " " << roughness << " " << deg;
                }
                // Leaving the medium too: a facet past the critical angle reflects all
                // (facet_schlick_weight), so no light is lost there.
                if (roughness <= 0.3f) {
                    EXPECT_GT(mean, 0.9) << eta << " " << roughness << " " << deg;
                }
            }
    // The transmitted lobe's mean direction at roughness 0.1, entering at 60 degrees.
    MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.1f);
    set_transmission(b, 1.0f, true);
    set_refraction(b, 1.5f);
    const vec3 wo = spherical(60.0f * kPi / 180.0f, 0.0f);
    Pcg32 rng(9);
    vec3 sum(0.0f);
    for (int i = 0; i < 20000; ++i) {
        const BsdfSample s = sample_bsdf(b, wo, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
        if (s.valid && s.wi.z < 0.0f) sum += s.weight.y * s.wi;
    }
    const vec3 mean_dir = glm::normalize(sum);
    const float snell = std::asin(std::sin(60.0f * kPi / 180.0f) / 1.5f) * 180.0f / kPi;
    const float got = std::acos(-mean_dir.z) * 180.0f / kPi;
    std::printf("refracted lobe: %.2f degrees below the surface, Snell %.2f\n", got, snell);
    EXPECT_NEAR(got, snell, 1.5f);
    EXPECT_LT(mean_dir.x, 0.0f);  // on the far side of the normal from wo
    // eta within 1e-3 of 1 keeps the thin-walled lobe.
    MetalRoughBsdf thin = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.3f);
    set_transmission(thin, 1.0f, true);
    MetalRoughBsdf one = thin;
    set_refraction(one, 1.0005f);
    EXPECT_EQ(one.eta, 0.0f);
    const vec3 below = glm::normalize(vec3(0.2f, 0.1f, -1.0f));
    EXPECT_EQ(eval_bsdf(one, wo, below), eval_bsdf(thin, wo, below));
}

TEST(Bsdf, SmoothTransmittanceClosedForms) {
    const vec3 up(0.0f, 0.0f, 1.0f);
    MetalRoughBsdf glass = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.0f);
    EXPECT_NEAR(smooth_transmittance(glass, 1.0f, up).x, 0.96f, 1e-6f);  // 1 - f0
    EXPECT_NEAR(smooth_transmittance(glass, 0.5f, up).y, 0.48f, 1e-6f);
    // Tinted by the base colour; metals transmit nothing; grazing views reflect more.
    const MetalRoughBsdf tinted = make_metal_rough_bsdf(vec3(1.0f, 0.5f, 0.0f), 0.0f, 0.0f);
    EXPECT_NEAR(smooth_transmittance(tinted, 1.0f, up).y, 0.48f, 1e-6f);
    EXPECT_EQ(smooth_transmittance(tinted, 1.0f, up).z, 0.0f);
    const MetalRoughBsdf metal = make_metal_rough_bsdf(vec3(1.0f), 1.0f, 0.0f);
    EXPECT_EQ(smooth_transmittance(metal, 1.0f, up), vec3(0.0f));
    const vec3 grazing = spherical(80.0f * kPi / 180.0f, 0.0f);
    EXPECT_LT(smooth_transmittance(glass, 1.0f, grazing).x, 0.8f);
    // A higher ior (KHR_materials_ior) reflects more and transmits less.
    set_dielectric_specular(glass, 2.0f, vec3(1.0f), 1.0f);
    EXPECT_NEAR(smooth_transmittance(glass, 1.0f, up).x, 1.0f - 1.0f / 9.0f, 1e-6f);
    // Out-of-range factors are clamped.
    EXPECT_EQ(smooth_transmittance(tinted, -1.0f, up), vec3(0.0f));
}

// ---------------------------------------------------------------------------------------
// KHR_materials_sheen

// A sheen layer over a base that reflects nothing (black, no specular): the lobe alone.
MetalRoughBsdf sheen_only(const vec3& color, float roughness) {
    MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.0f), 0.0f, 1.0f);
    set_dielectric_specular(b, 1.5f, vec3(1.0f), 0.0f);
    set_sheen(b, color, roughness);
    return b;
}

TEST(Bsdf, CharlieDistributionIsNormalised) {
    // The integral of D(h) cos(theta_h) over the hemisphere is 1, as for any microfacet
    // distribution; the sharpest lobes crowd at theta_h = 90 degrees.
    for (float a : {kMinSheenAlpha, 0.01f, 0.1f, 0.5f, 1.0f}) {
        const int n = 400000;
        double sum = 0.0;
        const double dt = 0.5 * kPi / n;
        for (int i = 0; i < n; ++i) {
            const double t = (i + 0.5) * dt;
            sum += charlie_d(static_cast<float>(std::cos(t)), a) * std::cos(t) * std::sin(t) *
                   dt * 2.0 * kPi;
        }
        EXPECT_NEAR(sum, 1.0, 2e-3) << a;
    }
}

TEST(Bsdf, SheenMatchesTheExtensionsFormulas) {
    // f = sheenColor D V + base * min(1 - max3(sheenColor) E(N.V), 1 - max3(...) E(N.L)),
    // with D, Lambda and V transcribed from the extension in double precision.
    auto l = [](double x, double a) {
        const double t = (1.0 - a) * (1.0 - a);
        const double ca = 21.5473 + (25.3245 - 21.5473) * t, cb = 3.82987 + (3.32435 - 3.82987) * t;
        const double cc = 0.19823 + (0.16801 - 0.19823) * t, cd = -1.97760 + (-1.27393 + 1.97760) * t;
        const double ce = -4.32054 + (-4.85967 + 4.32054) * t;
        return ca / (1.0 + cb * std::pow(x, cc)) + cd * x + ce;
    };
    auto lambda = [&](double c, double a) {
        return c < 0.5 ? std::exp(l(c, a)) : std::exp(2.0 * l(0.5, a) - l(1.0 - c, a));
    };
    Pcg32 rng(31);
    for (int i = 0; i < 3000; ++i) {
        const vec3 base(rng.next_float(), rng.next_float(), rng.next_float());
        const float m = rng.next_float(), r = 0.05f + 0.95f * rng.next_float();
        const vec3 sc(rng.next_float(), rng.next_float(), rng.next_float());
        const float sr = 0.1f + 0.9f * rng.next_float();
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-2f || wi.z < 1e-2f) continue;
        MetalRoughBsdf b = make_metal_rough_bsdf(base, m, r);
        set_sheen(b, sc, sr);
        const double a = static_cast<double>(sr) * sr;
        const dvec3 h = glm::normalize(dvec3(wo) + dvec3(wi));
        const double d = (2.0 + 1.0 / a) * std::pow(1.0 - h.z * h.z, 0.5 / a) / (2.0 * kPi);
        const double v = std::min(
            1.0, 1.0 / ((1.0 + lambda(wo.z, a) + lambda(wi.z, a)) * (4.0 * wo.z * wi.z)));
        const double s = std::max({sc.x, sc.y, sc.z});
        const double scale = std::min(1.0 - s * sheen_albedo(wo.z, sr), 1.0 - s * sheen_albedo(wi.z, sr));
        const dvec3 e = dvec3(sc) * (d * v) +
                        reference_brdf(dvec3(base), m, r, dvec3(wo), dvec3(wi)) * std::max(0.0, scale);
        const vec3 f = eval_bsdf(b, wo, wi);
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[k], e[k], 2e-4 * e[k] + 1e-6) << i;
    }
}

TEST(Bsdf, SheenAlbedoTableMatchesTheLobe) {
    // The table (scripts/sheen_albedo_table.cpp) against an independent quadrature of
    // the lobe glint evaluates, at nodes and between them.
    for (float r : {10.0f / 31.0f, 20.0f / 31.0f, 1.0f, 0.5f, 0.8f})
        for (float mu : {3.0f / 31.0f, 16.0f / 31.0f, 1.0f, 0.3f, 0.75f}) {
            const MetalRoughBsdf b = sheen_only(vec3(1.0f), r);
            const vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
            const double q = integrate_hemisphere(
                [&](const vec3& wi) { return eval_bsdf(b, wo, wi).x * wi.z; }, 600, 600);
            EXPECT_NEAR(sheen_albedo(mu, r), q, 4e-3) << "roughness " << r << " mu " << mu;
        }
    // Toward the horizon, where column 0 holds the limit E(1e-3) (at mu = 0 itself the
    // clamp would set V = 1 everywhere, a value the lobe never takes), and for smooth
    // fibres, whose albedo exceeds 1 there (the clamped visibility).
    for (float r : {0.1f, 0.5f, 1.0f}) {
        const float mu = 1e-3f;
        const MetalRoughBsdf b = sheen_only(vec3(1.0f), r);
        const vec3 wo(std::sqrt(1.0f - mu * mu), 0.0f, mu);
        const double q = integrate_hemisphere(
            [&](const vec3& wi) { return eval_bsdf(b, wo, wi).x * wi.z; }, 2000, 1000);
        EXPECT_NEAR(sheen_albedo(mu, r), q, 0.01 * q) << "roughness " << r;
    }
    EXPECT_LT(sheen_albedo(0.0f, 1.0f), 0.75f);
    EXPECT_GT(sheen_albedo(0.0f, 0.1f), 1.0f);
    // The albedo grows toward grazing views and smooth fibres reflect little head-on.
    EXPECT_LT(sheen_albedo(1.0f, 0.3f), sheen_albedo(0.2f, 0.3f));
    EXPECT_LT(sheen_albedo(1.0f, 0.0f), 0.05f);
}

TEST(Bsdf, CharlieVisibilityAtNormalIncidenceAndBeyond) {
    // A unit vector's z may round to 1 + 1 ulp: the visibility must be the one at 1
    // (1 / (4 (1 + 2 Lambda(1))), about 0.25), not NaN turned into the clamp's 1.
    const float above_one = std::nextafter(1.0f, 2.0f);
    for (float a : {kMinSheenAlpha, 0.09f, 0.5f, 1.0f}) {
        const float v = charlie_visibility(1.0f, 1.0f, a);
        EXPECT_GT(v, 0.0f) << a;
        EXPECT_LT(v, 0.3f) << a;
        EXPECT_NEAR(charlie_visibility(above_one, above_one, a), v, 1e-6f * v) << a;
        const float half = charlie_visibility(1.0f, 0.5f, a);
        EXPECT_NEAR(charlie_visibility(above_one, 0.5f, a), half, 1e-6f * half) << a;
    }
    EXPECT_EQ(charlie_visibility(std::nanf(""), 0.5f, 0.5f), 0.0f);
}

TEST(Bsdf, SheenWhiteFurnaceEnergyAtMostOne) {
    // A white sheen over a white Lambertian base: the albedo scaling removes from the
    // base what the fibres reflect, so the layer reflects at most what it receives.
    uint64_t seed = 700;
    for (float sr : {0.0f, 0.3f, 0.6f, 1.0f})
        for (float deg : {0.0f, 30.0f, 60.0f, 80.0f}) {
            MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 1.0f);
            set_dielectric_specular(b, 1.5f, vec3(1.0f), 0.0f);
            set_sheen(b, vec3(1.0f), sr);
            const vec3 wo = spherical(deg * kPi / 180.0f, 0.0f);
            const auto [mean, err] = albedo(b, wo, 100000, seed++, 1);
            EXPECT_LE(mean, 1.0 + 5.0 * err + 2e-3) << "sheen roughness " << sr << " view " << deg;
            EXPECT_GT(mean, 0.7) << "sheen roughness " << sr << " view " << deg;
        }
}

// sheenColorFactor black (the default) is the material without the layer, to the bit.
TEST(Bsdf, BlackSheenIsTheCoreMaterial) {
    expect_core_material_bits(
        32, [](MetalRoughBsdf& b) { set_sheen(b, vec3(0.0f), 0.5f); }, false);
}

// Sampling the layer (cosine-weighted fibres, then the base; under a coat too) follows
// pdf_bsdf, returns what eval and pdf say, and its albedo estimate is unbiased.
TEST(Bsdf, ChiSquareSamplingMatchesPdfWithSheen) {
    uint64_t seed = 720;
    for (bool coat : {false, true})
        for (float sr : {0.35f, 0.8f})
            for (float deg : kViewThetaDeg) {
                MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.7f, 0.2f, 0.1f), 0.2f, 0.6f);
                set_sheen(b, vec3(0.9f, 0.8f, 1.0f), sr);
                if (coat) set_clearcoat(b, 0.6f, 0.4f, vec3(0.0f, 0.0f, 1.0f));
                const vec3 wo = spherical(deg * kPi / 180.0f, 0.3f);
                const ChiSquareResult res = chi_square_bsdf(b, b, wo, 300000, seed++);
                EXPECT_GT(res.p_value, 1e-3) << "coat " << coat << " sheen roughness " << sr
                                             << " view " << deg << ": chi2 " << res.chi2;
                expect_samples_match_eval_and_pdf(b, wo, seed, 300);
                const auto [mean, err] = albedo(b, wo, 100000, seed++, 1);
                const double q = integrate_hemisphere(
                    [&](const vec3& wi) { return eval_bsdf(b, wo, wi).y * wi.z; }, 800, 400);
                EXPECT_NEAR(mean, q, 5.0 * err + 5e-3 * q) << "coat " << coat << " view " << deg;
            }
}

TEST(Bsdf, SheenDimsSmoothTransmissionAndClampsInputs) {
    const vec3 up(0.0f, 0.0f, 1.0f);
    MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.0f);
    set_transmission(b, 1.0f, false);
    const vec3 clear = smooth_transmittance(b, 1.0f, up);
    set_sheen(b, vec3(1.0f), 0.5f);
    EXPECT_NEAR(sheen_albedo_scaling(b, up, up), 1.0f - sheen_albedo(1.0f, 0.5f), 1e-6f);
    EXPECT_LT(sheen_albedo_scaling(b, up, up), 1.0f);
    EXPECT_GT(clear.x, 0.9f);
    MetalRoughBsdf c = make_metal_rough_bsdf(vec3(0.5f), 0.0f, 0.5f);
    set_sheen(c, vec3(2.0f, -1.0f, std::nanf("")), 7.0f);
    EXPECT_EQ(c.sheen_color, vec3(1.0f, 0.0f, 0.0f));
    EXPECT_EQ(c.sheen, 1.0f);
    EXPECT_EQ(c.sheen_roughness, 1.0f);
    set_sheen(c, vec3(0.5f), 0.0f);
    EXPECT_EQ(c.sheen_alpha, kMinSheenAlpha);
    for (int i = 0; i < 100; ++i) {
        const vec3 wo = spherical(1.5707f * static_cast<float>(i) / 100.0f, 0.2f);
        const BsdfSample s = sample_bsdf(c, wo, 0.05f, vec2(0.3f, 0.6f));
        ASSERT_TRUE(!s.valid || is_finite(s.weight)) << i;
        ASSERT_TRUE(is_finite(eval_bsdf(c, wo, spherical(1.5f, 3.0f)))) << i;
    }
}

// ---------------------------------------------------------------------------------------
// KHR_materials_anisotropy

MetalRoughBsdf anisotropic(const vec3& c, float metallic, float roughness, float strength) {
    MetalRoughBsdf b = make_metal_rough_bsdf(c, metallic, roughness);
    set_anisotropy(b, strength);
    return b;
}

TEST(Bsdf, AnisotropicGgxDistributionIsNormalised) {
    // The projected microfacet area, the integral of D(h) h.z over the hemisphere, is 1
    // for any pair of alphas (midpoint rule in cos theta and phi, fine enough for the
    // sharpest axis).
    for (const vec2 a : {vec2(0.5f, 0.1f), vec2(1.0f, 0.25f), vec2(0.3f, 0.06f)}) {
        const int nt = 4000, np = 720;
        double sum = 0.0;
        for (int i = 0; i < nt; ++i) {
            const double ct = (i + 0.5) / nt, st = std::sqrt(1.0 - ct * ct);
            for (int j = 0; j < np; ++j) {
                const double ph = (j + 0.5) * 2.0 * kPi / np;
                const vec3 h(static_cast<float>(st * std::cos(ph)),
                             static_cast<float>(st * std::sin(ph)), static_cast<float>(ct));
                sum += ggx_d_anisotropic(h, a.x, a.y) * ct;
            }
        }
        EXPECT_NEAR(sum * (1.0 / nt) * (2.0 * kPi / np), 1.0, 3e-3) << a.x << " " << a.y;
    }
}

// The extension's "Implementation", transcribed in double precision: at = mix(alpha, 1,
// strength^2) along x, ab = alpha along y, D_GGX_anisotropic and V_GGX_anisotropic
// (without its clamp to 1), Appendix B's Fresnel and mixing.
dvec3 reference_anisotropic_brdf(const dvec3& c, double metallic, double roughness,
                                 double strength, const dvec3& v, const dvec3& l) {
    const double alpha = std::max(roughness * roughness, 1e-3);
    const double at = alpha * (1.0 - strength * strength) + strength * strength, ab = alpha;
    const dvec3 h = glm::normalize(v + l);
    const double a2 = at * ab;
    const dvec3 f(ab * h.x, at * h.y, a2 * h.z);
    const double w2 = a2 / glm::dot(f, f);
    const double d = a2 * w2 * w2 / static_cast<double>(kPi);
    const double ggxv = l.z * glm::length(dvec3(at * v.x, ab * v.y, v.z));
    const double ggxl = v.z * glm::length(dvec3(at * l.x, ab * l.y, l.z));
    const double spec = d * 0.5 / (ggxv + ggxl);
    const double w = std::pow(1.0 - std::abs(glm::dot(v, h)), 5.0);
    const dvec3 metal = spec * (c + (dvec3(1.0) - c) * w);
    const double fd = 0.04 + 0.96 * w;
    const dvec3 dielectric = fd * spec + (1.0 - fd) * c / static_cast<double>(kPi);
    return glm::mix(dielectric, metal, metallic);
}

TEST(Bsdf, AnisotropyMatchesTheExtensionsTranscription) {
    Pcg32 rng(13);
    for (int i = 0; i < 5000; ++i) {
        const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
        const float m = rng.next_float();
        const float r = 0.05f + 0.95f * rng.next_float();
        const float s = 0.05f + 0.95f * rng.next_float();
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-3f || wi.z < 1e-3f) continue;
        const vec3 f = eval_bsdf(anisotropic(c, m, r, s), wo, wi);
        const dvec3 e = reference_anisotropic_brdf(dvec3(c), m, r, s, dvec3(wo), dvec3(wi));
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[k], e[k], 2e-4 * e[k] + 1e-7) << i;
    }
}

// Strength 0 (the default) is the isotropic material to the bit; the anisotropic code
// with equal alphas agrees with the isotropic code to float rounding.
TEST(Bsdf, ZeroAnisotropyIsTheCoreMaterial) {
    expect_core_material_bits(42, [](MetalRoughBsdf& b) { set_anisotropy(b, 0.0f); }, false);
    Pcg32 rng(43);
    for (const Config& c : kConfigs) {
        const MetalRoughBsdf core = make_metal_rough_bsdf(c.base_color, c.metallic, c.roughness);
        MetalRoughBsdf b = core;
        b.anisotropic = true;  // the anisotropic formulas with alpha_t = alpha
        b.alpha_t = b.alpha;
        for (int i = 0; i < 500; ++i) {
            const vec3 wo = sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float()));
            const vec3 wi = sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float()));
            float p = 0.0f, p_core = 0.0f;
            const vec3 f = eval_bsdf_pdf(b, wo, wi, &p), g = eval_bsdf_pdf(core, wo, wi, &p_core);
            for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[k], g[k], 1e-4f * g[k] + 1e-9f) << i;
            ASSERT_NEAR(p, p_core, 1e-4f * p_core + 1e-9f) << i;
        }
    }
}

// The highlight stretches along the anisotropy direction (local x): at normal view, light
// 25 degrees off the mirror direction along x is reflected more than the same angle along
// y, and more than by the isotropic material; along y it matches the isotropic lobe's
// roughness only approximately (the half vector's other component), so only the order is
// checked there.
TEST(Bsdf, AnisotropyStretchesTheHighlightAlongX) {
    const MetalRoughBsdf iso = make_metal_rough_bsdf(vec3(0.9f), 1.0f, 0.3f);
    const MetalRoughBsdf b = anisotropic(vec3(0.9f), 1.0f, 0.3f, 0.8f);
    const vec3 wo(0.0f, 0.0f, 1.0f);
    const float t = 25.0f * kPi / 180.0f;
    const vec3 along_x(std::sin(t), 0.0f, std::cos(t)), along_y(0.0f, std::sin(t), std::cos(t));
    EXPECT_GT(eval_bsdf(b, wo, along_x).x, 3.0f * eval_bsdf(b, wo, along_y).x);
    EXPECT_GT(eval_bsdf(b, wo, along_x).x, 3.0f * eval_bsdf(iso, wo, along_x).x);
    EXPECT_NEAR(eval_bsdf(iso, wo, along_x).x, eval_bsdf(iso, wo, along_y).x, 1e-6f);
    // The peak is lower: the same energy spread over a wider lobe.
    EXPECT_LT(eval_bsdf(b, wo, wo).x, eval_bsdf(iso, wo, wo).x);
}

TEST(Bsdf, AnisotropicReciprocity) {
    Pcg32 rng(44);
    for (int i = 0; i < 5000; ++i) {
        const MetalRoughBsdf b = anisotropic(
            vec3(rng.next_float(), rng.next_float(), rng.next_float()), rng.next_float(),
            rng.next_float(), rng.next_float());
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 a = eval_bsdf(b, wo, wi), c = eval_bsdf(b, wi, wo);
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(a[k], c[k], 1e-4f * std::max(a[k], c[k]) + 1e-9f);
    }
}

// Sampling the stretched visible normals follows pdf_bsdf (with a rotated view azimuth,
// under a coat, and for the thin-walled BTDF), returns what eval and pdf say, and a white
// anisotropic metal reflects at most what it receives.
TEST(Bsdf, ChiSquareSamplingMatchesPdfWithAnisotropy) {
    uint64_t seed = 800;
    struct Case {
        float metallic, roughness, strength, coat, transmission;
    };
    const Case cases[] = {{1.0f, 0.45f, 0.8f, 0.0f, 0.0f},
                          {0.0f, 0.6f, 1.0f, 0.0f, 0.0f},
                          {0.3f, 0.5f, 0.6f, 0.7f, 0.0f},
                          {0.0f, 0.5f, 0.7f, 0.0f, 0.8f}};
    for (const Case& c : cases)
        for (float deg : kViewThetaDeg)
            for (float phi : {0.3f, 1.4f}) {
                MetalRoughBsdf b = anisotropic(vec3(0.8f, 0.5f, 0.3f), c.metallic, c.roughness,
                                               c.strength);
                if (c.coat > 0.0f) set_clearcoat(b, c.coat, 0.4f, vec3(0.0f, 0.0f, 1.0f));
                if (c.transmission > 0.0f) set_transmission(b, c.transmission, true);
                const vec3 wo = spherical(deg * kPi / 180.0f, phi);
                const bool sphere = c.transmission > 0.0f;
                const ChiSquareResult res = chi_square_bsdf(b, b, wo, 300000, seed++, sphere);
                EXPECT_GT(res.p_value, 1e-3)
                    << "metallic " << c.metallic << " strength " << c.strength << " coat "
                    << c.coat << " transmission " << c.transmission << " view " << deg
                    << " phi " << phi << ": chi2 " << res.chi2 << " dof " << res.dof;
                const int below = expect_samples_match_eval_and_pdf(b, wo, seed, 300);
                if (!sphere) {
                    EXPECT_EQ(below, 0);
                }
            }
    // Single-scattering GGX loses more energy the rougher it is, so the stretched lobe's
    // albedo lies between those of the isotropic lobes of its two alphas.
    for (float roughness : {0.1f, 0.4f, 0.8f})
        for (float deg : {0.0f, 45.0f, 80.0f}) {
            const vec3 wo = spherical(deg * kPi / 180.0f, 0.7f);
            const MetalRoughBsdf b = anisotropic(vec3(1.0f), 1.0f, roughness, 0.9f);
            const auto [mean, err] = albedo(b, wo, 100000, seed++, 0);
            const auto [smooth, err_s] =
                albedo(make_metal_rough_bsdf(vec3(1.0f), 1.0f, roughness), wo, 100000, seed++, 0);
            const auto [rough, err_r] = albedo(
                make_metal_rough_bsdf(vec3(1.0f), 1.0f, std::sqrt(b.alpha_t)), wo, 100000, seed++, 0);
            EXPECT_LE(mean, 1.0 + 5.0 * err) << roughness << " " << deg;
            EXPECT_LE(mean, smooth + 5.0 * (err + err_s)) << roughness << " " << deg;
            EXPECT_GE(mean, rough - 5.0 * (err + err_r)) << roughness << " " << deg;
        }
}

TEST(Bsdf, AnisotropyInputsAreClamped) {
    MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.5f), 1.0f, 0.5f);
    set_anisotropy(b, 2.0f);
    EXPECT_TRUE(b.anisotropic);
    EXPECT_FLOAT_EQ(b.alpha_t, 1.0f);
    set_anisotropy(b, std::nanf(""));
    EXPECT_FALSE(b.anisotropic);
    // A fully rough material has nothing to stretch.
    MetalRoughBsdf rough = make_metal_rough_bsdf(vec3(0.5f), 1.0f, 1.0f);
    set_anisotropy(rough, 1.0f);
    EXPECT_FALSE(rough.anisotropic);
}

// ---------------------------------------------------------------------------------------
// KHR_materials_iridescence

// At normal incidence through a film of the outside's own index (no first interface) and
// thicker than the light's coherence length (no interference), the film reflects what the
// base does: the base's IOR is recovered from its f0. (Thin, such a film still shows
// interference of up to ~0.01: the model clamps R12 R23 to at least 1e-5.)
TEST(Bsdf, IridescentFresnelWithoutAFilmInterfaceIsTheBase) {
    for (float f0 : {0.02f, 0.04f, 0.3f, 0.9f}) {
        const vec3 f = iridescent_fresnel(1.0f, 1.0f, vec3(f0), 20000.0f, 1.0f);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], f0, 0.003f * f0 + 1e-4f) << f0;
        const vec3 thin = iridescent_fresnel(1.0f, 1.0f, vec3(f0), 300.0f, 1.0f);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(thin[c], f0, 0.012f) << f0;
    }
}

// A film much thicker than the light's coherence length no longer interferes: the
// reflectance is the incoherent sum of the film's multiple reflections,
// R12 + T121^2 R23 / (1 - R12 R23), with Schlick at both interfaces.
TEST(Bsdf, ThickIridescentFilmIsTheIncoherentSum) {
    const double eta = 1.4, cos1 = 0.8;
    const double r0 = std::pow((eta - 1.0) / (eta + 1.0), 2.0);
    const double r12 = r0 + (1.0 - r0) * std::pow(1.0 - cos1, 5.0);
    const double cos2 = std::sqrt(1.0 - (1.0 - cos1 * cos1) / (eta * eta));
    const double base_ior = 1.5;  // f0 0.04 (up to the extension's 1e-4 guard)
    const double r1 = std::pow((base_ior - eta) / (base_ior + eta), 2.0);
    const double r23 = r1 + (1.0 - r1) * std::pow(1.0 - cos2, 5.0);
    const double expected = r12 + (1.0 - r12) * (1.0 - r12) * r23 / (1.0 - r12 * r23);
    const vec3 f = iridescent_fresnel(1.0f, static_cast<float>(eta), vec3(0.04f), 20000.0f,
                                      static_cast<float>(cos1));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(f[c], expected, 2e-3) << c;
}

// Quarter-wave coatings of green light (550 nm) at normal incidence on glass (f0 0.04,
// n 1.5): a film of n = sqrt(1.5) is an anti-reflection coating (green reflects almost
// nothing, and the whole film a fraction of bare glass's 4%), one of n = 2 raises the
// reflectance toward the exact thin-film value ((1.5 - 4) / (1.5 + 4))^2 = 0.21, most in
// green, the wavelength on the quarter wave.
TEST(Bsdf, QuarterWaveFilmsCoatAsThinFilmOpticsSays) {
    const float n_ar = std::sqrt(1.5f);
    const vec3 ar = iridescent_fresnel(1.0f, n_ar, vec3(0.04f), 550.0f / (4.0f * n_ar), 1.0f);
    EXPECT_LT(ar.y, 0.004f);
    EXPECT_LT(luminance(ar), 0.25f * 0.04f);
    const vec3 hi = iridescent_fresnel(1.0f, 2.0f, vec3(0.04f), 550.0f / 8.0f, 1.0f);
    EXPECT_GT(hi.y, 0.15f);
    EXPECT_LT(hi.y, 0.25f);
    EXPECT_GT(hi.y, hi.z);
    // The hue turns with the thickness: 100 nm and 400 nm films of n 1.3 differ in which
    // channel they favour.
    const vec3 a = iridescent_fresnel(1.0f, 1.3f, vec3(0.04f), 100.0f, 1.0f);
    const vec3 b = iridescent_fresnel(1.0f, 1.3f, vec3(0.04f), 400.0f, 1.0f);
    EXPECT_GT(glm::length(a / std::max(a.x, 1e-6f) - b / std::max(b.x, 1e-6f)), 0.2f);
    // A film seen from a denser medium beyond its critical angle reflects everything.
    EXPECT_EQ(iridescent_fresnel(1.5f, 1.0f, vec3(0.04f), 300.0f, 0.2f), vec3(1.0f));
    // Never negative, and a perfect mirror base stays finite.
    for (float t = 0.0f; t <= 1200.0f; t += 37.0f)
        for (float c : {0.05f, 0.5f, 1.0f}) {
            const vec3 f = iridescent_fresnel(1.0f, 1.3f, vec3(1.0f, 0.04f, 0.9999f), t, c);
            ASSERT_TRUE(is_finite(f)) << t << " " << c;
            ASSERT_GE(std::min(f.x, std::min(f.y, f.z)), 0.0f) << t << " " << c;
        }
}

// The extension's "Iridescence Fresnel" GLSL, transcribed line by line in float (an
// independent reading of the spec; glint's own code works in double), plus glint's clamp
// to [0, 1].
vec3 spec_eval_sensitivity(float opd, const vec3& shift) {
    const float phase = 2.0f * kPi * opd * 1.0e-9f;
    const vec3 val(5.4856e-13f, 4.4201e-13f, 5.2481e-13f);
    const vec3 pos(1.6810e+06f, 1.7953e+06f, 2.2084e+06f);
    const vec3 var(4.3278e+09f, 9.3046e+09f, 6.6121e+09f);
    vec3 xyz = val * glm::sqrt(2.0f * kPi * var) * glm::cos(pos * phase + shift) *
               glm::exp(-(phase * phase) * var);
    xyz.x += 9.7470e-14f * std::sqrt(2.0f * kPi * 4.5282e+09f) *
             std::cos(2.2399e+06f * phase + shift[0]) * std::exp(-4.5282e+09f * phase * phase);
    xyz /= 1.0685e-7f;
    const glm::mat3 xyz_to_rec709(3.2404542f, -0.9692660f, 0.0556434f, -1.5371385f, 1.8760108f,
                                  -0.2040259f, -0.4985314f, 0.0415560f, 1.0572252f);
    return xyz_to_rec709 * xyz;
}

vec3 spec_iridescent_fresnel(float outside_ior, float iridescence_ior, const vec3& base_f0,
                             float thickness, float cos_theta1) {
    auto ior_to_f0 = [](float transmitted, float incident) {
        return std::pow((transmitted - incident) / (transmitted + incident), 2.0f);
    };
    auto schlick = [](float f0, float c) { return f0 + (1.0f - f0) * std::pow(1.0f - c, 5.0f); };
    const float r0 = ior_to_f0(iridescence_ior, outside_ior);
    const float r12 = schlick(r0, cos_theta1);
    const float t121 = 1.0f - r12;
    const float sin_theta2_sq =
        std::pow(outside_ior / iridescence_ior, 2.0f) * (1.0f - cos_theta1 * cos_theta1);
    const float cos_theta2_sq = 1.0f - sin_theta2_sq;
    if (cos_theta2_sq < 0.0f) return vec3(1.0f);
    const float cos_theta2 = std::sqrt(cos_theta2_sq);
    const vec3 sqrt_f0 = glm::sqrt(base_f0 + vec3(0.0001f));
    const vec3 base_ior = (vec3(1.0f) + sqrt_f0) / (vec3(1.0f) - sqrt_f0);
    vec3 r23, phi23(0.0f);
    for (int c = 0; c < 3; ++c) {
        r23[c] = schlick(ior_to_f0(base_ior[c], iridescence_ior), cos_theta2);
        if (base_ior[c] < iridescence_ior) phi23[c] = kPi;
    }
    const float phi12 = iridescence_ior < outside_ior ? kPi : 0.0f;
    const float phi21 = kPi - phi12;
    const vec3 phi = vec3(phi21) + phi23;
    const float opd = 2.0f * iridescence_ior * thickness * cos_theta2;
    const vec3 r123 = glm::clamp(r12 * r23, vec3(1e-5f), vec3(0.9999f));
    const vec3 root123 = glm::sqrt(r123);
    const vec3 rs = t121 * t121 * r23 / (vec3(1.0f) - r123);
    vec3 i = vec3(r12) + rs;
    vec3 cm = rs - vec3(t121);
    for (int m = 1; m <= 2; ++m) {
        cm *= root123;
        const vec3 sm = 2.0f * spec_eval_sensitivity(static_cast<float>(m) * opd,
                                                     static_cast<float>(m) * phi);
        i += cm * sm;
    }
    return glm::clamp(i, vec3(0.0f), vec3(1.0f));
}

TEST(Bsdf, IridescentFresnelMatchesTheExtensionsCode) {
    Pcg32 rng(15);
    for (int n = 0; n < 20000; ++n) {
        const float film = 1.0f + 1.5f * rng.next_float();
        const vec3 f0(0.998f * rng.next_float(), 0.998f * rng.next_float(), 0.998f * rng.next_float());
        const float thickness = 1200.0f * rng.next_float();
        const float c = rng.next_float();
        const vec3 got = iridescent_fresnel(1.0f, film, f0, thickness, c);
        const vec3 want = spec_iridescent_fresnel(1.0f, film, f0, thickness, c);
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(got[k], want[k], 2e-4f) << n << " channel " << k;
    }
}

MetalRoughBsdf filmed(const vec3& c, float metallic, float roughness, float strength,
                      float thickness) {
    MetalRoughBsdf b = make_metal_rough_bsdf(c, metallic, roughness);
    set_iridescence(b, strength, 1.3f, thickness);
    return b;
}

// The extension's layering, transcribed in double precision with iridescent_fresnel
// (tested above) as F_film: metal = specular_brdf mix(F_schlick(c), F_film(c), s);
// dielectric = rgb_mix(c / pi, specular_brdf, mix(F_schlick(0.04), F_film(0.04), s)).
TEST(Bsdf, IridescenceMatchesTheExtensionsLayering) {
    Pcg32 rng(14);
    for (int i = 0; i < 3000; ++i) {
        const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
        const float m = rng.next_float();
        const float r = 0.05f + 0.95f * rng.next_float();
        const float s = rng.next_float();
        const float t = 1000.0f * rng.next_float();
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-3f || wi.z < 1e-3f) continue;
        const vec3 f = eval_bsdf(filmed(c, m, r, s, t), wo, wi);
        const dvec3 v(wo), l(wi);
        const dvec3 h = glm::normalize(v + l);
        const float vh = static_cast<float>(glm::dot(v, h));
        const double spec = reference_specular_term(dvec3(0.0, 0.0, 1.0), r, v, l);
        const double w = std::pow(1.0 - std::abs(static_cast<double>(vh)), 5.0);
        const dvec3 fm = glm::mix(dvec3(c) + (dvec3(1.0) - dvec3(c)) * w,
                                  dvec3(iridescent_fresnel(1.0f, 1.3f, c, t, vh)), double(s));
        const dvec3 fd = glm::mix(dvec3(0.04 + 0.96 * w),
                                  dvec3(iridescent_fresnel(1.0f, 1.3f, vec3(0.04f), t, vh)),
                                  double(s));
        const double fd_max = std::max(fd.x, std::max(fd.y, fd.z));
        const dvec3 dielectric = (1.0 - fd_max) * dvec3(c) / static_cast<double>(kPi) + fd * spec;
        const dvec3 e = glm::mix(dielectric, spec * fm, double(m));
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[k], e[k], 2e-4 * e[k] + 1e-6) << i;
    }
}

// With KHR_materials_specular (weight 0.6, a coloured f0 and ior 1.6) the film mixes
// with weight x Fr and starts from weight x base_f0, and the thin-walled BTDF below the
// surface keeps 1 - max(F) of the filmed Fresnel at V.H_T.
TEST(Bsdf, IridescenceLayersWithSpecularAndTransmission) {
    Pcg32 rng(16);
    const double f0_ior = std::pow(0.6 / 2.6, 2.0);
    const dvec3 color(1.0, 0.5, 0.2);
    const double weight = 0.6;
    const dvec3 base_f0 = glm::min(f0_ior * color, dvec3(1.0));
    int below = 0;
    for (int i = 0; i < 4000; ++i) {
        const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
        const float r = 0.1f + 0.9f * rng.next_float();
        const float s = rng.next_float(), t = 100.0f + 900.0f * rng.next_float();
        const float tr = rng.next_float();
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_sphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-3f || std::fabs(wi.z) < 1e-3f) continue;
        MetalRoughBsdf b = make_metal_rough_bsdf(c, 0.0f, r);
        set_dielectric_specular(b, 1.6f, vec3(color), static_cast<float>(weight));
        set_iridescence(b, s, 1.3f, t);
        set_transmission(b, tr, true);
        const vec3 f = eval_bsdf(b, wo, wi);
        const dvec3 v(wo), l(wi), n(0.0, 0.0, 1.0);
        auto filmed_f = [&](double cos_vh) {
            const double w = std::pow(1.0 - cos_vh, 5.0);
            const dvec3 fr = base_f0 + (dvec3(1.0) - base_f0) * w;
            const dvec3 film(iridescent_fresnel(1.0f, 1.3f, vec3(weight * base_f0), t,
                                                static_cast<float>(cos_vh)));
            return glm::mix(weight * fr, film, double(s));
        };
        auto max3 = [](const dvec3& x) { return std::max(x.x, std::max(x.y, x.z)); };
        dvec3 e;
        if (wi.z > 0.0f) {
            const dvec3 h = glm::normalize(v + l);
            const dvec3 fd = filmed_f(std::clamp(glm::dot(v, h), 0.0, 1.0));
            const double spec = reference_specular_term(n, r, v, l);
            e = (1.0 - max3(fd)) * (1.0 - tr) * dvec3(c) / static_cast<double>(kPi) + fd * spec;
        } else {
            ++below;
            const double nl = l.z, nv = v.z, a = double(r) * r, a2 = a * a;
            const dvec3 ht = glm::normalize(v - 2.0 * nl * n + l);
            const double dd = ht.z * ht.z * (a2 - 1.0) + 1.0;
            const double d = a2 / (kPi * dd * dd);
            const double vt = 1.0 / ((std::abs(nl) + std::sqrt(a2 + (1.0 - a2) * nl * nl)) *
                                     (nv + std::sqrt(a2 + (1.0 - a2) * nv * nv)));
            const dvec3 fd = filmed_f(std::clamp(glm::dot(v, ht), 0.0, 1.0));
            e = ht.z > 0.0 ? (1.0 - max3(fd)) * double(tr) * vt * d * dvec3(c) : dvec3(0.0);
        }
        for (int k = 0; k < 3; ++k) ASSERT_NEAR(f[k], e[k], 5e-4 * e[k] + 1e-6) << i;
    }
    EXPECT_GT(below, 1500);
}

TEST(Bsdf, ZeroIridescenceIsTheCoreMaterial) {
    expect_core_material_bits(52, [](MetalRoughBsdf& b) { set_iridescence(b, 0.0f, 1.6f, 250.0f); },
                              false);
}

// The film changes only values: sampling still returns what eval and pdf say (with a
// coat, anisotropy and the thin-walled BTDF too), a white filmed metal reflects at most
// what it receives, and a smooth pane's straight transmittance loses the film's
// reflectance.
TEST(Bsdf, IridescenceSamplingAndEnergy) {
    uint64_t seed = 900;
    for (float deg : kViewThetaDeg) {
        const vec3 wo = spherical(deg * kPi / 180.0f, 0.4f);
        MetalRoughBsdf b = filmed(vec3(0.9f, 0.6f, 0.2f), 0.4f, 0.5f, 0.8f, 350.0f);
        expect_samples_match_eval_and_pdf(b, wo, seed++, 300);
        set_anisotropy(b, 0.6f);
        set_clearcoat(b, 0.5f, 0.3f, vec3(0.0f, 0.0f, 1.0f));
        expect_samples_match_eval_and_pdf(b, wo, seed++, 300);
        MetalRoughBsdf glass = filmed(vec3(1.0f), 0.0f, 0.5f, 1.0f, 500.0f);
        set_transmission(glass, 0.9f, true);
        EXPECT_GT(expect_samples_match_eval_and_pdf(glass, wo, seed++, 300), 0);
        for (float t : {150.0f, 300.0f, 600.0f}) {
            const MetalRoughBsdf white = filmed(vec3(1.0f), 1.0f, 0.3f, 1.0f, t);
            for (int ch = 0; ch < 3; ++ch) {
                const auto [mean, err] = albedo(white, wo, 50000, seed++, ch);
                EXPECT_LE(mean, 1.0 + 5.0 * err) << t << " " << deg << " " << ch;
            }
        }
    }
    // A white base barely interferes (its film reflectance stays near 1); a grey one at
    // grazing views is where the model's two interference orders overshoot 1 (1.11 red
    // albedo before glint clamped F_film): it still reflects at most what it receives.
    for (float deg : {80.0f, 84.0f})
        for (float t : {440.0f, 600.0f, 800.0f}) {
            const MetalRoughBsdf grey = filmed(vec3(0.7f), 1.0f, 0.2f, 1.0f, t);
            for (int ch = 0; ch < 3; ++ch) {
                const auto [mean, err] =
                    albedo(grey, spherical(deg * kPi / 180.0f, 0.4f), 50000, seed++, ch);
                EXPECT_LE(mean, 1.0 + 5.0 * err) << t << " " << deg << " " << ch;
            }
        }
    // The light that enters is never negative: a film of IOR 1 over glass, and the
    // default film over a base of IOR 3, on the rough BTDF and a smooth pane.
    Pcg32 rng(17);
    for (const vec2 iors : {vec2(1.0f, 1.5f), vec2(1.3f, 3.0f)})
        for (int i = 0; i < 20000; ++i) {
            MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.3f);
            set_dielectric_specular(b, iors.y, vec3(1.0f), 1.0f);
            set_iridescence(b, 1.0f, iors.x, 1000.0f * rng.next_float());
            set_transmission(b, 1.0f, true);
            const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
            const vec3 wi = sample_uniform_sphere(vec2(rng.next_float(), rng.next_float()));
            const vec3 f = eval_bsdf(b, wo, wi);
            ASSERT_GE(std::min(f.x, std::min(f.y, f.z)), 0.0f) << i;
            const vec3 tt = smooth_transmittance(b, 1.0f, wo);
            ASSERT_GE(std::min(tt.x, std::min(tt.y, tt.z)), 0.0f) << i;
        }
    MetalRoughBsdf pane = filmed(vec3(1.0f), 0.0f, 0.0f, 1.0f, 300.0f);
    const vec3 up(0.0f, 0.0f, 1.0f);
    const vec3 film = iridescent_fresnel(1.0f, 1.3f, vec3(0.04f), 300.0f, 1.0f);
    const float f_max = std::max(film.x, std::max(film.y, film.z));
    EXPECT_NEAR(smooth_transmittance(pane, 1.0f, up).y, 1.0f - f_max, 1e-5f);
}


// ---------------------------------------------------------------------------------------
// KHR_materials_diffuse_transmission

// The extension's "Material Structure Updates", transcribed in double: the diffuse base
// mix(diffuse_brdf(c), diffuse_btdf(dtc), dt) inside the dielectric's fresnel_mix, whose
// weight for a transmitted light is 1 - F at the half vector of the view and the light
// mirrored through the surface; with KHR_materials_transmission the diffuse base is its
// 1 - t share. So against the same material without the extension, light above loses
// dt (1 - t) (1 - m) (1 - F(V.H)) c / pi and light below gains
// dt (1 - t) (1 - m) (1 - F(V.H_T)) dtc / pi (f0 0.04, f90 1: the core Fresnel).
TEST(Bsdf, DiffuseTransmissionMatchesTheExtensionsTranscription) {
    Pcg32 rng(41);
    int below = 0;
    for (int i = 0; i < 5000; ++i) {
        const vec3 c(rng.next_float(), rng.next_float(), rng.next_float());
        const vec3 dtc(rng.next_float(), rng.next_float(), rng.next_float());
        const float m = rng.next_float(), dt = rng.next_float();
        const float r = 0.05f + 0.95f * rng.next_float();
        const float t = i % 2 ? rng.next_float() : 0.0f;
        const vec3 wo = sample_uniform_hemisphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 wi = sample_uniform_sphere(vec2(rng.next_float(), rng.next_float()));
        if (wo.z < 1e-3f || std::fabs(wi.z) < 1e-3f) continue;
        below += wi.z < 0.0f;
        MetalRoughBsdf without = make_metal_rough_bsdf(c, m, r);
        set_transmission(without, t, true);
        MetalRoughBsdf b = without;
        set_diffuse_transmission(b, dt, dtc);
        const dvec3 o(wo), l(wi);
        const dvec3 l_up(l.x, l.y, std::fabs(l.z));  // the mirrored light, when below
        const dvec3 h = glm::normalize(o + l_up);
        const double w = std::pow(1.0 - std::clamp(glm::dot(o, h), 0.0, 1.0), 5.0);
        const double f = 0.04 + 0.96 * w;
        const double share = dt * (1.0 - t) * (1.0 - m) * (1.0 - f) / kPi;
        const vec3 got = eval_bsdf(b, wo, wi), before = eval_bsdf(without, wo, wi);
        for (int k = 0; k < 3; ++k) {
            const double expected = wi.z > 0.0f ? before[k] - share * c[k] : before[k] + share * dtc[k];
            ASSERT_NEAR(got[k], expected, 2e-4 * std::fabs(expected) + 2e-6) << i << " " << k;
        }
    }
    EXPECT_GT(below, 2000);
}

// diffuseTransmissionFactor 0 (the default) is the core material to the bit, whatever
// the colour.
TEST(Bsdf, ZeroDiffuseTransmissionIsTheCoreMaterial) {
    expect_core_material_bits(
        42, [](MetalRoughBsdf& b) { set_diffuse_transmission(b, 0.0f, vec3(0.3f, 1.0f, 0.5f)); },
        true);
}

// Samples on both sides follow the pdf (whole-sphere bins), alone and with the rough
// BTDF of KHR_materials_transmission, also for a black base that transmits white (the
// lobe choice must still find the transmitted light) and for dt = 1.
TEST(Bsdf, ChiSquareSamplingMatchesPdfWithDiffuseTransmission) {
    uint64_t seed = 400;
    struct Case {
        vec3 c, dtc;
        float metallic, roughness, transmission, dt;
    };
    const Case cases[] = {{vec3(0.8f, 0.9f, 0.3f), vec3(1.0f, 0.2f, 0.1f), 0.0f, 0.5f, 0.0f, 0.5f},
                          {vec3(0.0f), vec3(1.0f), 0.0f, 0.35f, 0.0f, 1.0f},
                          {vec3(0.7f), vec3(0.5f, 0.6f, 0.9f), 0.2f, 0.6f, 0.5f, 0.7f}};
    for (const Case& k : cases)
        for (float deg : kViewThetaDeg) {
            MetalRoughBsdf b = make_metal_rough_bsdf(k.c, k.metallic, k.roughness);
            set_transmission(b, k.transmission, true);
            set_diffuse_transmission(b, k.dt, k.dtc);
            const vec3 wo = spherical(deg * kPi / 180.0f, 0.3f);
            const ChiSquareResult res = chi_square_bsdf(b, b, wo, 300000, seed++, true);
            EXPECT_GT(res.p_value, 1e-3) << "dt " << k.dt << " view " << deg << ": chi2 "
                                         << res.chi2 << " dof " << res.dof;
            EXPECT_GT(expect_samples_match_eval_and_pdf(b, wo, seed, 400), 40);
        }
}

// Diffuse transmission moves light from the diffuse reflection to the other side and
// creates none: for a white base and a white transmission colour the albedo over the
// whole sphere is the opaque material's at every dt (the BTDF is the mirror image of
// the diffuse lobe it takes from), and the transmitted part is dt times the diffuse
// reflection the opaque material has. The sampler's estimate agrees with a quadrature.
TEST(Bsdf, DiffuseTransmissionEnergy) {
    uint64_t seed = 500;
    for (float deg : {0.0f, 45.0f, 75.0f}) {
        const vec3 wo = spherical(deg * kPi / 180.0f, 0.0f);
        const MetalRoughBsdf opaque = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.5f);
        const auto [opaque_mean, opaque_err] = albedo(opaque, wo, 200000, seed++, 1);
        for (float dt : {0.3f, 1.0f}) {
            MetalRoughBsdf b = opaque;
            set_diffuse_transmission(b, dt, vec3(1.0f));
            const auto [mean, err] = albedo(b, wo, 200000, seed++, 1);
            EXPECT_NEAR(mean, opaque_mean, 5.0 * std::hypot(err, opaque_err)) << dt << " " << deg;
            const double below = integrate_hemisphere(
                [&](const vec3& wi) { return eval_bsdf(b, wo, vec3(wi.x, wi.y, -wi.z)).y * wi.z; },
                400, 200);
            const double diffuse_up = integrate_hemisphere(
                [&](const vec3& wi) {
                    // The opaque diffuse share, (1 - F(V.H)) / pi: f minus the specular.
                    MetalRoughBsdf spec_only = opaque;
                    spec_only.base_color = vec3(0.0f);
                    return (eval_bsdf(opaque, wo, wi).y - eval_bsdf(spec_only, wo, wi).y) * wi.z;
                },
                400, 200);
            EXPECT_NEAR(below, dt * diffuse_up, 2e-3 * diffuse_up) << dt << " " << deg;
        }
    }
    // The same on a rough volume boundary seen from inside (eta 1 / 1.5, with the
    // refracting BTDF of half the light): moving all of the diffuse light to the other
    // side changes the albedo over the whole sphere by nothing, although Fresnel there
    // is taken at the outer angle (and is 1 past the critical angle).
    for (float deg : {20.0f, 50.0f, 75.0f}) {
        const vec3 wo = spherical(deg * kPi / 180.0f, 0.0f);
        auto sphere_albedo = [&](float dt) {
            MetalRoughBsdf b = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.5f);
            set_transmission(b, 0.5f, true);
            set_refraction(b, 1.0f / 1.5f);
            set_diffuse_transmission(b, dt, vec3(1.0f));
            return integrate_hemisphere(
                [&](const vec3& wi) {
                    const vec3 below(wi.x, wi.y, -wi.z);
                    return (eval_bsdf(b, wo, wi).y + eval_bsdf(b, wo, below).y) * wi.z;
                },
                800, 400);
        };
        const double opaque = sphere_albedo(0.0f), all = sphere_albedo(1.0f);
        EXPECT_NEAR(all, opaque, 1e-3 * opaque) << deg;
    }
}

}  // namespace
}  // namespace glint
