// Unidirectional path tracing with next-event estimation and MIS; see integrator.h.
#include "render/integrator.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"
#include "core/color.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "material/bsdf.h"

namespace glint {

namespace {

// A camera or indirect ray may pass through this many culled back faces (single-sided
// materials, glTF 2.0 3.9.5) before the path is ended; bounds the work on degenerate
// stacks of coplanar faces.
constexpr int kMaxPassThrough = 64;

// Russian roulette starts after this many bounces and never kills with probability
// above 95% (a path that survives then carries at most 20x its throughput).
constexpr int kRouletteStart = 3;
constexpr float kRouletteMinSurvival = 0.05f;

// Sampler dimensions consumed per bounce (light select, light point, lobe, direction,
// roulette), fixed so that pass-through surfaces never shift later numbers.
constexpr uint32_t kDimensionsPerBounce = 8;

float max_abs_component(const vec3& p) {
    return std::max(std::fabs(p.x), std::max(std::fabs(p.y), std::fabs(p.z)));
}

// Moves a ray origin off the surface along the geometric normal, on the side the new
// ray leaves toward. The offset is relative to the coordinate magnitude: float keeps
// about 7 significant digits, and 1e-5 relative clears the rounding of hit_position()
// for any scene scale while staying far below visible detail.
vec3 offset_origin(const vec3& p, const vec3& ng, const vec3& dir) {
    const float eps = 1e-5f * (1.0f + max_abs_component(p));
    return glm::dot(ng, dir) >= 0.0f ? p + eps * ng : p - eps * ng;
}

// Moves `ray` past the surface it hit at parameter t (point p, geometric normal ng),
// keeping its direction: through culled back faces and straight transmission.
void step_through(Ray& ray, const vec3& p, const vec3& ng, float t) {
    ray.origin = offset_origin(p, ng, ray.direction);
    if (std::isfinite(ray.t_max)) ray.t_max = std::max(0.0f, ray.t_max - t);
    ray.t_min = 0.0f;
}

float max_component(const vec3& v) { return std::max(v.x, std::max(v.y, v.z)); }

// glTF 2.0, 3.9.5: single-sided materials are invisible from behind (back-face
// culling); `ng` is the geometric normal by winding, `wo` points back along the ray.
// KHR_materials_volume: doubleSided has no effect on volume boundaries, which rays
// leave from inside.
bool culled(const Material& material, const vec3& ng, const vec3& wo) {
    return !material.double_sided && glm::dot(ng, wo) < 0.0f && !material.is_volume_boundary();
}

// KHR_materials_volume: the absorption coefficient of the medium behind a volume
// boundary, sigma = -ln(attenuationColor) / attenuationDistance per channel (0 for the
// default infinite distance; +inf for a black channel).
vec3 medium_sigma(const Material& material) {
    vec3 sigma(0.0f);
    if (!std::isfinite(material.attenuation_distance)) return sigma;
    for (int c = 0; c < 3; ++c) {
        const float color = material.attenuation_color[c];
        sigma[c] = color < 1.0f ? -std::log(color) / material.attenuation_distance : 0.0f;
    }
    return sigma;
}

// Beer-Lambert: what passes `distance` (>= 0, may be +inf) through a medium of
// absorption `sigma`.
vec3 medium_transmittance(const vec3& sigma, float distance) {
    vec3 t(1.0f);
    for (int c = 0; c < 3; ++c)
        if (sigma[c] > 0.0f && distance > 0.0f) t[c] = std::exp(-sigma[c] * distance);
    return t;
}

// KHR_materials_volume: the direction in which a ray of direction d (unit) leaves a
// smooth volume boundary it passes: refracted by Snell's law about the shading normal n
// (unit, on the incoming side: dot(d, n) < 0) for eta = n_incident / n_transmitted, or
// with total internal reflection mirrored (*refracted false).
vec3 refract_through(const vec3& d, const vec3& n, float eta, bool* refracted) {
    const float cos_i = std::min(1.0f, -glm::dot(d, n));
    const float k = 1.0f - eta * eta * std::max(0.0f, 1.0f - cos_i * cos_i);
    *refracted = k >= 0.0f;
    if (!*refracted) return d + 2.0f * cos_i * n;
    return glm::normalize(eta * d + (eta * cos_i - std::sqrt(k)) * n);
}

template <typename T>
T barycentric(const T& a, const T& b, const T& c, float u, float v) {
    return (1.0f - u - v) * a + u * b + v * c;
}

}  // namespace

namespace {

// interpolate_hit's body, forced inline into the path loop: with the shadow rays'
// transmissive layers as a second caller GCC would outline it (3% of a render).
[[gnu::always_inline]] inline SurfaceAttributes interpolate(const AccelScene& accel,
                                                           const Hit& hit) {
    SurfaceAttributes a;
    const RenderMesh& mesh = *hit.mesh;
    const uint32_t i0 = mesh.indices[3 * hit.triangle + 0];
    const uint32_t i1 = mesh.indices[3 * hit.triangle + 1];
    const uint32_t i2 = mesh.indices[3 * hit.triangle + 2];
    const float u = hit.u, v = hit.v;

    const float ng_len = glm::length(hit.ng);
    a.geometric_normal = ng_len > 0.0f ? hit.ng / ng_len : vec3(0.0f, 0.0f, 1.0f);
    const mat3& nm = normal_world_from_object(accel, hit);
    if (!mesh.normals.empty()) {
        const vec3 n = barycentric(mesh.normals[i0], mesh.normals[i1], mesh.normals[i2], u, v);
        a.shading_normal = nm * n;
    }
    if (!mesh.tangents.empty()) {
        const vec4& t0 = mesh.tangents[i0];
        const vec3 t = barycentric(vec3(t0), vec3(mesh.tangents[i1]), vec3(mesh.tangents[i2]),
                                   u, v);
        // Tangents lie in the surface: they transform with the object-to-world matrix
        // itself, not its inverse transpose. A mirroring placement reverses the
        // handedness (glTF 2.0 3.7.2.1: bitangent = cross(normal, tangent.xyz) w), as
        // geom/deform.cpp does for baked meshes.
        a.tangent = vec4(mat3(world_from_object(accel, hit)) * t,
                         (t0.w < 0.0f ? -1.0f : 1.0f) * tangent_handedness(accel, hit));
    }
    a.uv_count = static_cast<int>(std::min<size_t>(mesh.texcoords.size(), kMaxUvSets));
    for (int s = 0; s < a.uv_count; ++s) {
        const auto& set = mesh.texcoords[static_cast<size_t>(s)];
        if (set.empty()) continue;
        a.uv[static_cast<size_t>(s)] = barycentric(set[i0], set[i1], set[i2], u, v);
    }
    if (!mesh.colors.empty())
        a.color = barycentric(mesh.colors[i0], mesh.colors[i1], mesh.colors[i2], u, v);
    return a;
}

}  // namespace

SurfaceAttributes interpolate_hit(const AccelScene& accel, const Hit& hit) {
    return interpolate(accel, hit);
}

namespace {

// The shading point of `hit` seen from wo, through the frame's bound textures when
// render_frame bound them.
ShadingPoint shade(const IntegratorContext& ctx, const Material& material, const Hit& hit,
                   const SurfaceAttributes& attributes, const vec3& wo) {
    return ctx.material_textures
               ? compute_shading_point(*ctx.scene, material,
                                       textures_of(*ctx.material_textures, hit.mesh->material),
                                       attributes, wo)
               : compute_shading_point(*ctx.scene, hit.mesh->material, attributes, wo);
}

// shadow_transmittance's search through transmissive layers, out of line: scenes
// without transmission never run it.
[[gnu::noinline]] vec3 transmissive_shadow(const IntegratorContext& ctx, Ray shadow,
                                           PathCounters& counters) {
    const AccelScene& accel = *ctx.accel;
    // Most shadow rays meet nothing: Embree's any-hit query settles them.
    if (!occluded(accel, shadow)) return vec3(1.0f);
    vec3 throughput(1.0f);
    const vec3 wo = -glm::normalize(shadow.direction);
    for (int layer = 0; layer <= kMaxPassThrough; ++layer) {
        Hit hit;
        if (!intersect(accel, shadow, hit)) return throughput;
        const Material& material = material_or_default(*ctx.scene, hit.mesh->material);
        // A volume boundary refracts: no straight line passes it.
        if (!(material.transmission_factor > 0.0f) || material.unlit ||
            material.is_volume_boundary())
            return vec3(0.0f);
        const SurfaceAttributes attributes = interpolate_hit(accel, hit);
        // The back face of single-sided glass lets light through as it lets paths
        // through (glTF 2.0, 3.9.5 culling), so that light sampling and the path loop
        // see the same surface; opaque single-sided faces block shadow rays from both
        // sides (see the README).
        if (!culled(material, attributes.geometric_normal, wo)) {
            throughput *= shade(ctx, material, hit, attributes, wo).transmittance;
            if (!(max_component(throughput) > 0.0f)) return vec3(0.0f);
        }
        step_through(shadow, hit_position(accel, hit), attributes.geometric_normal, hit.t);
        ++counters.shadow_rays;
    }
    return vec3(0.0f);
}

// What arrives along `shadow` (its t_max stops short of the light point) per unit of
// light: 0 when something opaque blocks it, else the product of the straight
// transmittances of the smooth KHR_materials_transmission surfaces it crosses (each
// shaded where it is crossed, seen from the shadow ray's origin side). Without
// transmissive materials this is Embree's any-hit query alone.
vec3 shadow_transmittance(const IntegratorContext& ctx, const Ray& shadow,
                          PathCounters& counters) {
    if (!ctx.transmissive_materials)
        return occluded(*ctx.accel, shadow) ? vec3(0.0f) : vec3(1.0f);
    return transmissive_shadow(ctx, shadow, counters);
}

// At a smooth transmissive surface: whether the path passes straight through
// (probability p_pass from the transmittance against the BSDF's reflectance, drawn
// from the hash `bits`), with beta weighted for the choice either way. Out of line: the
// path loop without transmission should not carry it.
[[gnu::noinline]] bool choose_pass_through(const ShadingPoint& sp, const vec3& wo,
                                           uint32_t bits, vec3& beta) {
    const float through = luminance(sp.transmittance);
    const float reflect = reflectance_estimate(sp.bsdf, sp.frame.to_local(wo));
    const float p_pass =
        reflect > 0.0f ? std::clamp(through / (through + reflect), 0.05f, 0.95f) : 1.0f;
    if (bits_to_unit_float(bits) < p_pass) {
        beta *= sp.transmittance / p_pass;
        return true;
    }
    beta /= 1.0f - p_pass;
    return false;
}

// The camera ray of one sample; consumes the sampler's first (pixel jitter) dimension.
Ray camera_ray(const IntegratorContext& ctx, uint32_t px, uint32_t py, uint32_t sample_index,
               PixelSampler& sampler) {
    const vec2 jitter = sampler.next_2d();
    Ray ray = generate_ray(*ctx.camera, static_cast<float>(px) + jitter.x,
                           static_cast<float>(py) + jitter.y);
    if (ctx.ray_seeds) ray.seed = hash_u32(px, py, sample_index, ctx.seed);
    return ray;
}

// The path of one camera sample from its camera ray. `first` (optional) is the already
// traced first intersection of `ray` (nullptr: trace it here); `first_hit` says whether
// there was one.
FilmSample trace_path(const IntegratorContext& ctx, uint32_t px, uint32_t py,
                      uint32_t sample_index, PixelSampler& sampler, Ray ray,
                      const Hit* first, bool first_hit, PathCounters& counters,
                      vec3* background) {
    const Scene& scene = *ctx.scene;
    const AccelScene& accel = *ctx.accel;
    const LightSampler& lights = *ctx.lights;

    FilmSample out;
    if (background) *background = vec3(0.0f);

    vec3 radiance(0.0f);
    vec3 beta(1.0f);
    float prev_bsdf_pdf = 0.0f;
    vec3 prev_point(0.0f);
    bool camera_ray = true;
    // A scattering vertex (BSDF sample) precedes this ray, so emitters and the
    // environment it reaches are MIS-weighted against light sampling. Differs from
    // !camera_ray only after a camera ray passed straight through transmissive surfaces.
    bool scattered = false;
    int passes = 0;
    // The environment texel of the current bounce ray's direction, located (and its
    // record prefetched) when the ray was set up, so that an escape does not wait for
    // memory. Only maps locate; a uniform environment's eval ignores the texel.
    EnvironmentTexel escape_texel;
    // KHR_materials_volume: the absorption of the medium the ray travels in (0 outside
    // every volume; nested volumes are not tracked: leaving one means being outside).
    vec3 sigma(0.0f);
    bool in_medium = false;
    // KHR_materials_dispersion: the colour channel the path carries alone since it met
    // a dispersive volume boundary (-1: all three).
    int channel = -1;

    for (int bounce = 0;;) {
        Hit hit;
        bool found = false;
        if (first) {  // traced (and counted) by the caller
            found = first_hit;
            if (found) hit = *first;
            first = nullptr;
        } else {
            ++counters.segments;
            found = intersect(accel, ray, hit);
        }
        if (in_medium)
            beta *= medium_transmittance(
                sigma, found ? hit.t * glm::length(ray.direction)
                             : std::numeric_limits<float>::infinity());
        if (!found) {
            // Escaped: the environment. Seen directly it is background, not part of the
            // beauty (transparent background; the caller composites it if asked).
            // A camera ray's miss only matters when the caller records the background.
            if (ctx.environment && (!camera_ray || background)) {
                if (camera_ray) {
                    if (background)
                        *background = ctx.environment->eval(glm::normalize(ray.direction));
                } else {
                    float env_pdf = 0.0f;
                    const vec3 le = ctx.environment->eval(escape_texel, &env_pdf);
                    // lights.pdf_environment(dir), without a second lookup.
                    const float light_pdf = ctx.next_event_estimation && scattered
                                                ? lights.environment_pmf() * env_pdf
                                                : 0.0f;
                    const float w = light_pdf > 0.0f
                                        ? power_heuristic(1.0f, prev_bsdf_pdf, 1.0f, light_pdf)
                                        : 1.0f;
                    radiance += beta * le * w;
                }
            }
            break;
        }

        const SurfaceAttributes attributes = interpolate(accel, hit);
        const vec3 wo = -glm::normalize(ray.direction);
        const Material& material = material_or_default(scene, hit.mesh->material);
        const vec3 p = hit_position(accel, hit);

        // Culled back faces: the ray continues through without spending a bounce.
        if (culled(material, attributes.geometric_normal, wo)) {
            if (++passes > kMaxPassThrough) break;
            step_through(ray, p, attributes.geometric_normal, hit.t);
            continue;
        }

        sampler.set_dimension(2 + static_cast<uint32_t>(bounce) * kDimensionsPerBounce);
        // The light for next-event estimation is chosen before shading, in the same
        // sampler order: an environment map's cell is then read from memory while the
        // surface is shaded. The last bounce samples no light.
        // An opaque surface keeps only light above its geometric surface (the test
        // before the shadow ray below), so environment cells wholly beneath it are
        // dropped unread; a transmitting one (which shading cannot make of an opaque
        // material) keeps both sides.
        // The point's numbers are drawn only for a selected light: beside a uniform
        // environment most vertices select none (LightSampler::build).
        LightChoice light_choice;
        if (bounce < ctx.max_bounces) {
            light_choice = lights.select(sampler.next_1d());
            if (light_choice.pmf > 0.0f) {
                const vec2 u_point = sampler.next_2d();
                vec3 above(0.0f);
                if (!(material.transmission_factor > 0.0f) &&
                    !(material.diffuse_transmission_factor > 0.0f)) {
                    bool back_face = false;
                    above = facing_geometric_normal(attributes, wo, &back_face);
                }
                lights.choose_point(light_choice, u_point, above);
            } else {
                sampler.skip();
            }
        }
        ShadingPoint sp = shade(ctx, material, hit, attributes, wo);

        if (camera_ray) {
            out.hit = true;
            out.alpha = 1.0f;
            out.albedo = sp.base_color;
            out.normal = sp.frame.n;
            out.depth = std::max(1e-6f, glm::dot(p - ctx.camera->position(),
                                                 ctx.camera->forward()));
        }

        // Emission, MIS-weighted against next-event estimation of the same triangle.
        if (sp.emission.x > 0.0f || sp.emission.y > 0.0f || sp.emission.z > 0.0f) {
            float w = 1.0f;
            if (scattered && !sp.unlit && ctx.next_event_estimation) {
                const int32_t light = ctx.emitters->lookup(hit);
                if (light >= 0) {
                    const float light_pdf =
                        lights.pdf_triangle(static_cast<uint32_t>(light), prev_point, p);
                    if (light_pdf > 0.0f)
                        w = power_heuristic(1.0f, prev_bsdf_pdf, 1.0f, light_pdf);
                }
            }
            radiance += beta * sp.emission * w;
        }
        // KHR_materials_unlit: the surface shows its colour and scatters nothing.
        if (sp.unlit) break;

        // KHR_materials_dispersion: each channel refracts by its own IOR, so when the
        // path first refracts through a dispersive volume boundary it goes on in one
        // channel, chosen uniformly by a hash of the sample (weight 3: the expectation
        // is unchanged). A rough boundary's BSDF needs the IOR before it is sampled, so
        // there the channel is chosen at the hit; a smooth one chooses only when the
        // path passes (reflections keep all three channels).
        const bool dispersive = material.dispersion > 0.0f && material.is_volume_boundary();
        const auto dispersed_ior = [&] {
            if (channel < 0) {
                const float u = bits_to_unit_float(
                    hash_u32(px, py, sample_index, ctx.seed ^ 0x1b873593u));
                channel = std::min(2, static_cast<int>(3.0f * u));
                vec3 only(0.0f);
                only[channel] = 3.0f;
                beta *= only;
            }
            return material.dispersed_ior(channel);
        };
        if (dispersive && sp.bsdf.eta > 0.0f) {
            const float n = std::max(dispersed_ior(), 1.0f);
            set_refraction(sp.bsdf, sp.back_face ? 1.0f / n : n);
        }

        // A smooth transmissive surface (KHR_materials_transmission) lets part of the
        // light through unchanged in direction: the path either passes straight through
        // (probability p_pass, weight transmittance / p_pass; no bounce is spent and no
        // light is sampled here, since shadow rays cross such surfaces with the same
        // weight) or scatters off the rest of the BSDF (weight 1 / (1 - p_pass)). The
        // choice uses a hash of the sample and the crossing, not a sampler dimension,
        // so that any number of layers gets independent numbers.
        if (sp.transmittance.x > 0.0f || sp.transmittance.y > 0.0f ||
            sp.transmittance.z > 0.0f) {
            const uint32_t crossing = static_cast<uint32_t>(bounce) * 1024u +
                                      static_cast<uint32_t>(passes) + 1u;
            if (choose_pass_through(sp, wo, hash_u32(px, py, sample_index,
                                                          ctx.seed ^ (0x7feb352du * crossing)),
                                    beta)) {
                if (++passes > kMaxPassThrough) break;
                if (material.is_volume_boundary()) {
                    // KHR_materials_volume: the boundary refracts (or, past the critical
                    // angle, reflects): a delta event, so what the new ray reaches is not
                    // weighted against light sampling, which cannot pass a boundary.
                    const bool entering = glm::dot(attributes.geometric_normal, wo) > 0.0f;
                    const float n = std::max(dispersive ? dispersed_ior() : material.ior, 1.0f);
                    const vec3 d = glm::normalize(ray.direction);
                    bool refracted = false;
                    vec3 dir = refract_through(d, sp.frame.n, entering ? 1.0f / n : n,
                                               &refracted);
                    // Leaving the denser medium, Schlick's Fresnel belongs to the angle
                    // outside (cos_t), not the inner one the BSDF's reflection used: of
                    // the passing share 1 - F(cos_i), the part F(cos_t) - F(cos_i)
                    // reflects too, so that in all F(cos_t) reflects (rising to 1 at the
                    // critical angle, past which all of it does).
                    if (refracted && !entering) {
                        const float cos_i = std::clamp(-glm::dot(d, sp.frame.n), 0.0f, 1.0f);
                        const float cos_t = std::clamp(-glm::dot(dir, sp.frame.n), 0.0f, 1.0f);
                        const float f0 = max_component(sp.bsdf.dielectric_f0);
                        const float f90 = sp.bsdf.dielectric_f90;
                        const auto schlick = [&](float c) {
                            const float m = 1.0f - c, m2 = m * m;
                            return f0 + (f90 - f0) * (m2 * m2 * m);
                        };
                        const float fi = schlick(cos_i), ft = schlick(cos_t);
                        const float p_reflect =
                            fi < 1.0f ? std::clamp((ft - fi) / (1.0f - fi), 0.0f, 1.0f) : 0.0f;
                        if (p_reflect > 0.0f &&
                            bits_to_unit_float(hash_u32(px, py, sample_index,
                                                        ctx.seed ^ (0x85ebca6bu * crossing))) <
                                p_reflect) {
                            dir = d + 2.0f * cos_i * sp.frame.n;
                            refracted = false;
                        }
                    }
                    // The new direction must be on the geometric side it should be on
                    // (the shading normal can tilt it across); else the ray goes straight.
                    const float side = glm::dot(dir, attributes.geometric_normal);
                    const float through = glm::dot(d, attributes.geometric_normal);
                    if (refracted ? !(side * through > 0.0f) : !(side * through < 0.0f)) {
                        dir = d;
                        refracted = true;
                    }
                    if (refracted) {
                        in_medium = entering;
                        sigma = entering ? medium_sigma(material) : vec3(0.0f);
                    }
                    ray = Ray{};
                    ray.origin = offset_origin(p, attributes.geometric_normal, dir);
                    ray.direction = dir;
                    if (ctx.ray_seeds)
                        ray.seed = hash_u32(px, py, sample_index,
                                            ctx.seed ^ (0x2c1b3c6du * crossing));
                    scattered = false;
                } else {
                    step_through(ray, p, attributes.geometric_normal, hit.t);
                }
                // What lies behind is seen through the surface: part of the image, not
                // the background.
                camera_ray = false;
                if (ctx.environment && ctx.environment->kind() == Environment::Kind::Map)
                    escape_texel = ctx.environment->locate(glm::normalize(ray.direction));
                continue;
            }
        }
        if (bounce >= ctx.max_bounces) break;

        const vec3& ng = sp.geometric_normal;  // on wo's side
        const vec3 wo_local = sp.frame.to_local(wo);

        // Next-event estimation: one light sample, one shadow ray. The light must be on
        // the same side of the geometric and the shading surface: above both, or below
        // both for a transmitting BSDF (a rough BTDF or a diffuse transmission).
        const LightSample ls = lights.sample_geometry(p, light_choice);
        const float light_side = glm::dot(ls.wi, ng);
        const bool transmits = sp.bsdf.transmission > 0.0f || sp.bsdf.diffuse_transmission > 0.0f;
        if (ctx.next_event_estimation && ls.valid && ls.pdf > 0.0f &&
            (light_side > 0.0f || (light_side < 0.0f && transmits))) {
            const vec3 wi_local = sp.frame.to_local(ls.wi);
            const bool same_side = (wi_local.z > 0.0f) == (light_side > 0.0f);
            // A triangle sample's emission is looked up only once the BSDF says it can
            // count (sample_geometry): most samples of an emitter fall below the surface
            // or where the BSDF is 0. A radiance that comes with the sample (a map, a
            // punctual light) lets the shadow ray go first instead, and the BSDF is
            // evaluated only for light that arrives.
            const bool ray_first = !ls.radiance_deferred;
            float bsdf_pdf = 0.0f;
            vec3 f(0.0f);
            if (same_side && !ray_first) f = eval_bsdf_pdf(sp.bsdf, wo_local, wi_local, &bsdf_pdf);
            const vec3 li = ray_first ? (same_side ? ls.li : vec3(0.0f))
                            : f.x > 0.0f || f.y > 0.0f || f.z > 0.0f ? lights.radiance(ls)
                                                                     : vec3(0.0f);
            if (li.x > 0.0f || li.y > 0.0f || li.z > 0.0f) {
                Ray shadow;
                shadow.origin = offset_origin(p, ng, ls.wi);
                shadow.direction = ls.wi;
                // Stop just short of the sampled light point so that the emitter's own
                // triangle does not occlude it (relative: distances vary with scale).
                shadow.t_max = std::isfinite(ls.distance) ? ls.distance * (1.0f - 1e-4f)
                                                          : std::numeric_limits<float>::infinity();
                if (ctx.ray_seeds)
                    shadow.seed =
                        hash_u32(px, py, sample_index,
                                 ctx.seed ^ (0x9e3779b9u + static_cast<uint32_t>(bounce)));
                ++counters.shadow_rays;
                vec3 arriving = shadow_transmittance(ctx, shadow, counters);
                // Absorbed by the medium the shadow ray crosses: the path's, or behind
                // a rough volume boundary the light is sampled through.
                if (material.is_volume_boundary() && light_side < 0.0f) {
                    if (glm::dot(attributes.geometric_normal, wo) > 0.0f)
                        arriving *= medium_transmittance(medium_sigma(material), ls.distance);
                } else if (in_medium) {
                    arriving *= medium_transmittance(sigma, ls.distance);
                }
                if (ray_first && (arriving.x > 0.0f || arriving.y > 0.0f || arriving.z > 0.0f))
                    f = eval_bsdf_pdf(sp.bsdf, wo_local, wi_local, &bsdf_pdf);
                if ((arriving.x > 0.0f || arriving.y > 0.0f || arriving.z > 0.0f) &&
                    (f.x > 0.0f || f.y > 0.0f || f.z > 0.0f)) {
                    const float w =
                        ls.delta ? 1.0f : power_heuristic(1.0f, ls.pdf, 1.0f, bsdf_pdf);
                    radiance += beta * f * li * arriving * std::fabs(wi_local.z) * (w / ls.pdf);
                }
            }
        }

        // BSDF sampling for the next segment.
        const float u_lobe = sampler.next_1d();
        const vec2 u_dir = sampler.next_2d();
        const BsdfSample bs = sample_bsdf(sp.bsdf, wo_local, u_lobe, u_dir);
        if (!bs.valid || !(bs.pdf > 0.0f)) break;
        const vec3 wi = sp.frame.to_world(bs.wi);
        // A direction on the other side of the geometric surface than of the shading one
        // would leak light through it (or block transmitted light).
        const float wi_side = glm::dot(wi, ng);
        if (bs.wi.z > 0.0f ? !(wi_side > 0.0f) : !(wi_side < 0.0f)) break;
        // A rough volume boundary's transmission lobe (refracted, see set_refraction)
        // crosses into or out of the medium.
        if (bs.wi.z < 0.0f && material.is_volume_boundary()) {
            const bool entering = glm::dot(attributes.geometric_normal, wo) > 0.0f;
            in_medium = entering;
            sigma = entering ? medium_sigma(material) : vec3(0.0f);
        }
        beta *= bs.weight;
        prev_bsdf_pdf = bs.pdf;
        prev_point = p;
        ++bounce;

        if (bounce >= kRouletteStart) {
            const float survive = std::clamp(max_component(beta), kRouletteMinSurvival, 1.0f);
            if (sampler.next_1d() >= survive) break;
            beta /= survive;
        }
        ray = Ray{};
        ray.origin = offset_origin(p, ng, wi);
        ray.direction = wi;
        // Most bounce rays of an object lit by a map escape to it (DamagedHelmet: 6 in
        // 7): start reading their texel now, while the ray is traced. The direction is
        // normalised exactly as the escape branch does it.
        if (ctx.environment && ctx.environment->kind() == Environment::Kind::Map) {
            escape_texel = ctx.environment->locate(glm::normalize(ray.direction));
            ctx.environment->prefetch(escape_texel);
        }
        if (ctx.ray_seeds)
            ray.seed = hash_u32(px, py, sample_index,
                                ctx.seed + 0x632be5abu * static_cast<uint32_t>(bounce));
        camera_ray = false;
        scattered = true;
        passes = 0;
    }
    out.radiance = radiance;
    return out;
}

}  // namespace

void trace_camera_samples(const IntegratorContext& ctx, uint32_t px, uint32_t py,
                          uint32_t first_sample, uint32_t count, PathCounters& counters,
                          FilmSample* out, vec3* background) {
    GLINT_CHECK_LE(count, kCameraBatch);
    static_assert(kCameraBatch == kPacketSize, "one camera batch is one Embree packet");
    const bool may_hit = !ctx.coverage || ctx.coverage->may_hit(static_cast<int>(px),
                                                                static_cast<int>(py));
    PixelSeeds seeds(px, py, ctx.seed);
    PixelSampler samplers[kCameraBatch];
    Ray rays[kCameraBatch];
    Hit hits[kCameraBatch];
    for (uint32_t i = 0; i < count; ++i) {
        samplers[i] = PixelSampler(seeds, first_sample + i);
        rays[i] = camera_ray(ctx, px, py, first_sample + i, samplers[i]);
    }
    // A culled pixel's rays only give the background (trace_path traces nothing more).
    uint32_t mask = 0;
    if (may_hit) {
        mask = intersect_packet16(*ctx.accel, rays, count, hits);
        counters.segments += count;
    } else {
        counters.culled_camera_rays += count;
    }
    for (uint32_t i = 0; i < count; ++i) {
        // A camera ray that escapes adds nothing to the beauty (transparent background);
        // unless the background is recorded, its sample is the empty one trace_path
        // would return, without the call (most samples of a thumbnail miss).
        if (!((mask >> i) & 1u) && !background) {
            out[i] = FilmSample{};
            continue;
        }
        out[i] = trace_path(ctx, px, py, first_sample + i, samplers[i], rays[i], &hits[i],
                            (mask >> i) & 1u, counters, background ? &background[i] : nullptr);
    }
}

}  // namespace glint
