// One light-selection structure over every light of a frame: the environment, the
// KHR_lights_punctual lights and the emissive triangles, chosen in proportion to their
// estimated power (CDF binary search, O(log n)), with the pdfs MIS needs when a
// BSDF-sampled ray hits an emissive triangle or escapes to the environment. A uniform
// environment is never light-sampled: BSDF sampling alone is its importance sampling.
// Its slot stays empty, or, beside emissive triangles that together emit less than a
// tenth of its power, takes the share of the choices those do not get, which then give
// no light sample (see build()).
#pragma once

#include <cstdint>
#include <vector>

#include "core/sampling.h"
#include "glint/math.h"
#include "glint/scene.h"
#include "light/emissive.h"
#include "light/environment.h"
#include "light/punctual.h"

namespace glint {

enum class LightKind { Environment, Punctual, Triangle };

struct LightSample {
    vec3 wi{0.0f};          // unit, world, from the shaded point toward the light
    float distance = 0.0f;  // to the sampled light point; +infinity for the environment
                            // and directional lights (shorten shadow rays by an epsilon)
    vec3 li{0.0f};          // incident radiance (environment, triangles) or the delta
                            // light's radiance x solid angle term (punctual)
    float pdf = 0.0f;       // selection probability x solid-angle density (environment,
                            // triangles); for delta lights the selection probability only
    bool delta = false;     // punctual light: no MIS, contribution f li |cos| / pdf
    bool valid = false;     // false: nothing to add (no lights, back of a single-sided
                            // emitter, outside a spot cone, ...)
    LightKind kind = LightKind::Environment;
    uint32_t index = 0;     // punctual or triangle index as given to build()
    // sample_geometry() of a triangle leaves li for radiance() to compute from the point's
    // barycentrics, toward -wi; `front`: the side of the triangle it is seen from.
    bool radiance_deferred = false;
    vec2 bary{0.0f};
    bool front = true;
};

// The first step of LightSampler::sample: the light chosen (its slot and selection
// probability; pmf 0: none) and the numbers for a point on it; for the environment, the
// map cell too, whose read choose() has started. It does not depend on the shaded point.
struct LightChoice {
    uint32_t slot = 0;
    float pmf = 0.0f;
    vec2 u{0.0f};
    EnvironmentCell cell;
};

class LightSampler {
public:
    // `scene` (for emissive materials and textures) and `environment` (may be null: no
    // environment light) must outlive the sampler. Triangles are indexed in the order
    // given: the integrator keeps its own map from a hit (geometry, primitive) to that
    // index for pdf_triangle(). Emissive triangles with zero area or no emission are
    // kept (so indices stay valid) but never chosen. scene_bounds sizes the power
    // estimate of the environment and directional lights. `surfaces` holds the vertex
    // attributes of the triangles whose materials need them (emission_needs_surface();
    // without one their emission is not dimmed by the coat). `material_textures`
    // (optional, bind_scene_materials(scene), must outlive the sampler) saves resolving
    // their textures at every sample.
    void build(const Scene& scene, const Environment* environment,
               std::vector<PunctualLight> punctual, std::vector<EmissiveTriangle> triangles,
               const Bounds3& scene_bounds, EmitterSurfaces surfaces = {},
               const std::vector<MaterialTextures>* material_textures = nullptr);

    bool empty() const { return !(select_.integral() > 0.0f); }
    size_t triangle_count() const { return triangles_.size(); }
    size_t punctual_count() const { return punctual_.size(); }

    // Next-event estimation from point p: one light chosen with u_select, a point or
    // direction on it with u. The caller traces a shadow ray toward wi up to distance.
    LightSample sample(const vec3& p, float u_select, const vec2& u) const;
    // The same in two steps: choose() can run before the shaded point is known (the
    // integrator calls it before shading, so that an environment cell is read from
    // memory meanwhile); sample(p, choose(u_select, u)) is sample(p, u_select, u).
    LightChoice choose(float u_select, const vec2& u) const;
    // choose(u_select, u) for a caller that discards every direction d with dot(d, above)
    // <= 0 (above: unit, or 0 for none): an environment cell wholly there is dropped
    // (Environment::choose_cell), so that sample() gives nothing for it and its records
    // are not read. The same samples count as with choose(u_select, u).
    LightChoice choose(float u_select, const vec2& u, const vec3& above) const;
    // choose(u_select, u, above) in two steps, for a caller that draws u only when a
    // light was selected: select() picks the light (pmf 0: no light sample, and
    // choose_point() has nothing to do), choose_point() the numbers for a point on it.
    LightChoice select(float u_select) const;
    void choose_point(LightChoice& choice, const vec2& u, const vec3& above) const;
    LightSample sample(const vec3& p, const LightChoice& choice) const;
    // sample(p, choice) without a triangle's emitted radiance (li stays 0 and `valid`
    // does not yet know whether it is black), which radiance() then gives: the
    // integrator asks for it only once the BSDF and the sides say the sample can count
    // (before its shadow ray), since most light samples of an emitter fall below the
    // surface, and the emission (a texture lookup) is the dearest part of a triangle
    // sample.
    LightSample sample_geometry(const vec3& p, const LightChoice& choice) const;
    // The sample's li: sample()'s value also for a deferred triangle sample.
    vec3 radiance(const LightSample& s) const;

    // Probability of choosing each light (for tests and diagnostics). A uniform
    // environment is never light-sampled (0); unsampled_probability() is the share of
    // choose() calls that its slot takes when the other lights are minor (see build()),
    // which give no light sample.
    float environment_selection_probability() const;
    float unsampled_probability() const;
    float punctual_selection_probability(uint32_t index) const;
    float triangle_selection_probability(uint32_t index) const;

    // MIS: density (solid angle at the shaded point, selection included) with which
    // sample() would have produced a ray escaping in direction dir / hitting triangle
    // `index` at p_light from p_ref. 0 when the light cannot be chosen.
    float pdf_environment(const vec3& dir) const;
    // The probability of choosing the environment: pdf_environment(dir) is this times
    // Environment::pdf(dir).
    float environment_pmf() const;
    float pdf_triangle(uint32_t index, const vec3& p_ref, const vec3& p_light) const;

    // Emitted radiance of triangle `index` at barycentrics bary toward p_ref, the same
    // value sample() returns (and compute_shading_point() gives as emission).
    vec3 eval_triangle(uint32_t index, const vec2& bary, const vec3& p_ref) const;

    const Environment* environment() const { return environment_; }
    const std::vector<PunctualLight>& punctual_lights() const { return punctual_; }

private:
    LightSample sample(const vec3& p, const LightChoice& choice, bool with_radiance) const;
    // An environment other than a uniform one: its samples are directions.
    bool environment_sampled() const;
    // eval_triangle_emission of triangle i toward `toward`.
    vec3 emission(uint32_t i, const vec2& bary, const vec3& toward) const;

    const Scene* scene_ = nullptr;
    const Environment* environment_ = nullptr;
    std::vector<PunctualLight> punctual_;
    std::vector<EmissiveTriangle> triangles_;
    std::vector<EmissiveTriangleInfo> info_;
    EmitterSurfaces surfaces_;
    const std::vector<MaterialTextures>* material_textures_ = nullptr;
    Distribution1D select_;  // slots: [environment?] [punctual...] [triangles...]
    uint32_t punctual_offset_ = 0;
    uint32_t triangle_offset_ = 0;
};

}  // namespace glint
