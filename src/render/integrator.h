// The path integrator: unidirectional path tracing with next-event estimation and
// multiple importance sampling (power heuristic) over the environment, emissive
// triangles and punctual lights, Russian roulette, and alpha handled inside traversal
// (so transparent surfaces never consume the bounce budget).
#pragma once

#include <cstdint>
#include <vector>

#include "accel/hit.h"
#include "camera/camera.h"
#include "geom/render_mesh.h"
#include "glint/film.h"
#include "glint/scene.h"
#include "light/environment.h"
#include "light/light_sampler.h"
#include "material/shading_point.h"
#include "render/camera_coverage.h"

namespace glint {

// Maps a hit (instance or baked mesh, primitive, triangle) to its emissive-triangle
// index in the LightSampler, for MIS when a BSDF-sampled ray hits an emitter.
struct EmitterIndex {
    std::vector<std::vector<int32_t>> instance_base;  // [instance][primitive] -> base or -1
    std::vector<int32_t> baked_base;                  // [baked mesh] -> base or -1

    int32_t lookup(const Hit& hit) const {
        int32_t base = -1;
        if (hit.instance >= 0) {
            const auto& v = instance_base[static_cast<size_t>(hit.instance)];
            if (hit.primitive >= 0 && static_cast<size_t>(hit.primitive) < v.size())
                base = v[static_cast<size_t>(hit.primitive)];
        } else if (hit.primitive >= 0 &&
                   static_cast<size_t>(hit.primitive) < baked_base.size()) {
            base = baked_base[static_cast<size_t>(hit.primitive)];
        }
        return base < 0 ? -1 : base + static_cast<int32_t>(hit.triangle);
    }
};

// Everything one frame's integration reads. All members borrowed and immutable.
struct IntegratorContext {
    const Scene* scene = nullptr;
    const FlatScene* flat = nullptr;
    const AccelScene* accel = nullptr;
    const LightSampler* lights = nullptr;
    const Environment* environment = nullptr;  // null: black
    const EmitterIndex* emitters = nullptr;
    const RenderCamera* camera = nullptr;
    const CameraCoverage* coverage = nullptr;  // null: every pixel may hit
    // bind_scene_materials(*scene); null: textures are resolved at every hit.
    const std::vector<MaterialTextures>* material_textures = nullptr;
    int32_t max_bounces = 8;
    uint32_t seed = 0;
    bool next_event_estimation = true;
    // Rays carry a seed only for the stochastic alpha test in traversal; without
    // alpha-tested geometry nothing reads it, and the hashes are skipped.
    bool ray_seeds = true;
    // Some material is thin-walled KHR_materials_transmission (volume boundaries block
    // shadow rays: they refract): shadow rays that Embree's any-hit
    // query finds blocked then look for smooth transmissive surfaces to pass through
    // (ShadingPoint::transmittance).
    bool transmissive_materials = false;
};

struct PathCounters {
    uint64_t segments = 0;
    uint64_t shadow_rays = 0;
    uint64_t culled_camera_rays = 0;
};

// Interpolated vertex data at a hit, in world space (normals unit, front side by winding).
SurfaceAttributes interpolate_hit(const AccelScene& accel, const Hit& hit);

// Traces camera samples [first_sample, first_sample + count) of pixel (px, py), count
// at most kCameraBatch: their camera rays are traced together as one coherent 16-wide
// Embree packet (primary rays of one pixel are nearly parallel, which packets trace
// about four times faster than single rays), then each path continues alone. Pixels
// outside ctx.coverage skip the packet: their camera rays are known misses (render_frame
// does not even call this for them unless it records the background). Results
// depend only on the pixel and sample indices, never on the thread. `out` and
// `background` (optional: the environment radiance each camera ray sees when it misses,
// 0 when it hits) hold `count` entries.
constexpr uint32_t kCameraBatch = 16;
void trace_camera_samples(const IntegratorContext& ctx, uint32_t px, uint32_t py,
                          uint32_t first_sample, uint32_t count, PathCounters& counters,
                          FilmSample* out, vec3* background);

}  // namespace glint
