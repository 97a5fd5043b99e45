// Power-proportional light selection over environment, punctual and emissive-triangle
// lights, and the matching pdfs for multiple importance sampling.
#include "light/light_sampler.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/color.h"

namespace glint {

void LightSampler::build(const Scene& scene, const Environment* environment,
                         std::vector<PunctualLight> punctual,
                         std::vector<EmissiveTriangle> triangles,
                         const Bounds3& scene_bounds, EmitterSurfaces surfaces,
                         const std::vector<MaterialTextures>* material_textures) {
    scene_ = &scene;
    environment_ = environment;
    punctual_ = std::move(punctual);
    triangles_ = std::move(triangles);
    surfaces_ = std::move(surfaces);
    material_textures_ = material_textures;
    info_.resize(triangles_.size());
    // A textured emitter's average emission takes 16 texture lookups per triangle (most
    // of the light set-up time); each task writes its own entries only.
    constexpr size_t kGrain = 256;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, triangles_.size(), kGrain),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i != r.end(); ++i)
                              info_[i] = compute_emissive_info(scene, triangles_[i]);
                      });

    // An empty or point-like scene still needs a radius for the power estimates of
    // infinitely distant lights; 1 m is the scale of a typical glTF asset.
    float radius = scene_bounds.empty() ? 1.0f : 0.5f * scene_bounds.diagonal();
    if (!(radius > 0.0f) || !is_finite(radius)) radius = 1.0f;

    const bool has_env = environment_ != nullptr;
    punctual_offset_ = has_env ? 1u : 0u;
    triangle_offset_ = punctual_offset_ + static_cast<uint32_t>(punctual_.size());
    std::vector<float> power(triangle_offset_ + triangles_.size(), 0.0f);
    // Environment: the power through a disk of the scene's radius, pi r^2 x the
    // integral of the radiance over the sphere.
    const float env_power =
        has_env ? kPi * radius * radius * environment_->luminance_integral() : 0.0f;
    if (has_env && environment_->kind() != Environment::Kind::Uniform) power[0] = env_power;
    for (size_t i = 0; i < punctual_.size(); ++i)
        power[punctual_offset_ + i] = punctual_power(punctual_[i], radius);
    // Lambertian emitter: pi x area x radiance per emitting face.
    for (size_t i = 0; i < triangles_.size(); ++i)
        power[triangle_offset_ + i] = kPi * info_[i].area *
                                      luminance(info_[i].average_emission) *
                                      (info_[i].two_sided ? 2.0f : 1.0f);
    // A uniform environment is left to the BSDF's own samples (escaped rays take MIS
    // weight 1): for a constant radiance they already sample f |cos| in proportion,
    // which a light sample (uniform on the sphere, half of them below the surface) can
    // only match, so its shadow ray bought nothing. Measured on DamagedHelmet, 256 x 256
    // x 64 spp, uniform white, 3 seeds against a 2048-spp reference: RMSE 0.00574
    // without against 0.00576 with, for 8% less render CPU time.
    // Emissive triangles, when together they carry less than a tenth (1 / kMinorShare) of
    // such an environment's power, get a light sample at only kMinorShare x (their power
    // / its power) of the vertices: the environment's slot takes the rest of the
    // choices, which give no light sample (beside a map of that power it would take
    // them with samples of its own). Measured on 2026-12-24, 12 seeds at 256 x 256 x 64
    // spp against a 4096-spp reference: DamagedHelmet's emissive texture makes every
    // triangle a faint emitter (0.6% of the white environment's power), and 99.7% of
    // their samples were wasted on the back of the emitter or below the surface;
    // sampling them at 6% of the vertices left the RMSE where it was (0.005636) for
    // 6.3% less render CPU time. scenes/emissive_quad.gltf in a grey 5 environment
    // (its lamp sampled at 48% of the vertices): RMSE 0.0386 against 0.0399, 9% less
    // time. Stronger lights keep a sample at every vertex: by power alone (kMinorShare
    // 1), the sphere under that lamp in a grey 0.2 environment got 35% more RMSE for 8%
    // less time. Not with punctual lights, which BSDF samples never reach: a minor one
    // (a narrow spot) may still light its spot alone.
    double others = 0.0;
    for (size_t i = punctual_offset_; i < power.size(); ++i) others += power[i];
    constexpr double kMinorShare = 10.0;
    if (has_env && environment_->kind() == Environment::Kind::Uniform && punctual_.empty() &&
        others > 0.0)
        power[0] = static_cast<float>(std::max(0.0, env_power / kMinorShare - others));
    select_.build(power.data(), power.size());
}

bool LightSampler::environment_sampled() const {
    return environment_ && environment_->kind() != Environment::Kind::Uniform;
}

float LightSampler::environment_selection_probability() const {
    return environment_sampled() ? select_.pmf(0) : 0.0f;
}

float LightSampler::unsampled_probability() const {
    return environment_ && !environment_sampled() ? select_.pmf(0) : 0.0f;
}

float LightSampler::punctual_selection_probability(uint32_t index) const {
    return index < punctual_.size() ? select_.pmf(punctual_offset_ + index) : 0.0f;
}

float LightSampler::triangle_selection_probability(uint32_t index) const {
    return index < triangles_.size() ? select_.pmf(triangle_offset_ + index) : 0.0f;
}

LightSample LightSampler::sample(const vec3& p, float u_select, const vec2& u) const {
    return sample(p, choose(u_select, u));
}

LightChoice LightSampler::choose(float u_select, const vec2& u) const {
    return choose(u_select, u, vec3(0.0f));
}

LightChoice LightSampler::choose(float u_select, const vec2& u, const vec3& above) const {
    LightChoice c = select(u_select);
    choose_point(c, u, above);
    return c;
}

LightChoice LightSampler::select(float u_select) const {
    LightChoice c;
    if (empty()) return c;
    c.slot = select_.sample_discrete(u_select, &c.pmf);
    // The uniform environment's share: no light sample.
    if (environment_ && c.slot == 0 && !environment_sampled()) c.pmf = 0.0f;
    return c;
}

void LightSampler::choose_point(LightChoice& c, const vec2& u, const vec3& above) const {
    c.u = u;
    if (!(c.pmf > 0.0f)) return;
    if (environment_ && c.slot == 0) {
        c.cell = environment_->choose_cell(u, above);
    } else if (c.slot >= triangle_offset_) {
#if defined(__GNUC__)
        // The triangle's vertices and derived data, read by sample(): as for the
        // environment's cell, the integrator shades the surface meanwhile.
        const size_t i = c.slot - triangle_offset_;
        __builtin_prefetch(&triangles_[i]);
        __builtin_prefetch(&info_[i]);
#endif
    }
}

LightSample LightSampler::sample(const vec3& p, const LightChoice& choice) const {
    return sample(p, choice, true);
}

LightSample LightSampler::sample_geometry(const vec3& p, const LightChoice& choice) const {
    return sample(p, choice, false);
}

vec3 LightSampler::emission(uint32_t i, const vec2& bary, const vec3& toward) const {
    const EmissiveTriangle& t = triangles_[i];
    const EmitterSurface* surface = surfaces_.find(i);
    return eval_triangle_emission(
        *scene_, t, info_[i], surface,
        surface && material_textures_ ? &textures_of(*material_textures_, t.material) : nullptr,
        bary, toward);
}

vec3 LightSampler::radiance(const LightSample& s) const {
    if (!s.radiance_deferred) return s.li;
    return emission(s.index, s.bary, -s.wi);
}

LightSample LightSampler::sample(const vec3& p, const LightChoice& choice,
                                 bool with_radiance) const {
    LightSample s;
    const float pmf = choice.pmf;
    if (!(pmf > 0.0f)) return s;
    const uint32_t slot = choice.slot;
    const vec2& u = choice.u;

    if (environment_ && slot == 0) {
        const EnvironmentSample es = environment_->sample_cell(choice.cell);
        s.kind = LightKind::Environment;
        s.wi = es.wi;
        s.distance = std::numeric_limits<float>::infinity();
        s.li = es.radiance;
        s.pdf = pmf * es.pdf;
        s.valid = es.pdf > 0.0f;
        return s;
    }
    if (slot < triangle_offset_) {
        const uint32_t i = slot - punctual_offset_;
        const PunctualSample ps = sample_punctual(punctual_[i], p);
        s.kind = LightKind::Punctual;
        s.index = i;
        s.wi = ps.wi;
        s.distance = ps.distance;
        s.li = ps.li;
        s.pdf = pmf;
        s.delta = true;
        s.valid = ps.li.x > 0.0f || ps.li.y > 0.0f || ps.li.z > 0.0f;
        return s;
    }

    // Emissive triangle: uniform in area, converted to solid angle at p.
    const uint32_t i = slot - triangle_offset_;
    const EmissiveTriangle& t = triangles_[i];
    const EmissiveTriangleInfo& info = info_[i];
    const vec2 b = sample_uniform_triangle(u);
    const vec3 q = b.x * t.p0 + b.y * t.p1 + (1.0f - b.x - b.y) * t.p2;
    const vec3 d = q - p;
    const float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.0f) || !is_finite(dist2)) return s;
    const float dist = std::sqrt(dist2);
    s.kind = LightKind::Triangle;
    s.index = i;
    s.wi = d / dist;
    s.distance = dist;
    const float cos_light = glm::dot(info.normal, -s.wi);
    if (!(std::abs(cos_light) > 0.0f) || !(info.area > 0.0f)) return s;
    s.bary = b;
    s.front = cos_light > 0.0f;
    s.pdf = pmf * dist2 / (info.area * std::abs(cos_light));
    if (!with_radiance) {
        // A single-sided emitter seen from behind gives nothing, known without the
        // emission itself.
        s.radiance_deferred = true;
        s.valid = is_finite(s.pdf) && (s.front || info.two_sided);
        return s;
    }
    s.li = emission(i, b, -s.wi);
    s.valid = is_finite(s.pdf) && (s.li.x > 0.0f || s.li.y > 0.0f || s.li.z > 0.0f);
    return s;
}

float LightSampler::pdf_environment(const vec3& dir) const {
    if (!environment_sampled() || empty()) return 0.0f;
    return select_.pmf(0) * environment_->pdf(dir);
}

float LightSampler::environment_pmf() const {
    return environment_sampled() && !empty() ? select_.pmf(0) : 0.0f;
}

float LightSampler::pdf_triangle(uint32_t index, const vec3& p_ref,
                                 const vec3& p_light) const {
    if (index >= triangles_.size() || empty()) return 0.0f;
    const EmissiveTriangleInfo& info = info_[index];
    const vec3 d = p_light - p_ref;
    const float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.0f) || !(info.area > 0.0f)) return 0.0f;
    const float cos_light = std::abs(glm::dot(info.normal, d)) / std::sqrt(dist2);
    if (!(cos_light > 0.0f)) return 0.0f;
    return select_.pmf(triangle_offset_ + index) * dist2 / (info.area * cos_light);
}

vec3 LightSampler::eval_triangle(uint32_t index, const vec2& bary, const vec3& p_ref) const {
    if (index >= triangles_.size()) return vec3(0.0f);
    const EmissiveTriangle& t = triangles_[index];
    const vec3 q = bary.x * t.p0 + bary.y * t.p1 + (1.0f - bary.x - bary.y) * t.p2;
    const vec3 d = p_ref - q;
    const float len = glm::length(d);
    return len > 0.0f ? emission(index, bary, d / len) : vec3(0.0f);
}

}  // namespace glint
