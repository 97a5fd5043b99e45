// render_frame: the pipeline in one function. Posed scene -> flatten (morph, skin,
// normals, tangents) -> Embree build -> lights -> integrate per tile -> film.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "accel/embree_scene.h"
#include "accel/hit.h"
#include "camera/camera.h"
#include "geom/render_mesh.h"
#include "glint/film.h"
#include "glint/render.h"
#include "light/emissive.h"
#include "light/environment.h"
#include "light/light_sampler.h"
#include "light/punctual.h"
#include "material/shading_point.h"
#include "render/integrator.h"

namespace glint {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// 16 x 16 pixel tiles: 256 paths share cache-warm BVH nodes and textures, and a
// 512 x 512 image gives 1024 tiles, plenty for TBB to balance two to many cores.
constexpr int kTileSize = 16;

// --- alpha test hook for the Embree filter (MASK and BLEND, glTF 2.0 3.9.4) -----------

bool alpha_needs_test(const void* user, const RenderMesh& mesh) {
    const Scene& scene = *static_cast<const Scene*>(user);
    return material_or_default(scene, mesh.material).alpha_mode != AlphaMode::Opaque;
}

float alpha_coverage(const void* user, const RenderMesh& mesh, uint32_t triangle, float u,
                     float v) {
    const Scene& scene = *static_cast<const Scene*>(user);
    const Material& material = material_or_default(scene, mesh.material);
    SurfaceAttributes a;
    const uint32_t i0 = mesh.indices[3 * triangle + 0];
    const uint32_t i1 = mesh.indices[3 * triangle + 1];
    const uint32_t i2 = mesh.indices[3 * triangle + 2];
    const float w = 1.0f - u - v;
    a.uv_count = static_cast<int>(std::min<size_t>(mesh.texcoords.size(), kMaxUvSets));
    for (int s = 0; s < a.uv_count; ++s) {
        const auto& set = mesh.texcoords[static_cast<size_t>(s)];
        if (!set.empty()) a.uv[static_cast<size_t>(s)] = w * set[i0] + u * set[i1] + v * set[i2];
    }
    if (!mesh.colors.empty())
        a.color = w * mesh.colors[i0] + u * mesh.colors[i1] + v * mesh.colors[i2];
    return eval_coverage(scene, material, a);
}

// --- camera ------------------------------------------------------------------------

std::vector<vec3> world_points(const FlatScene& flat) {
    std::vector<vec3> points;
    for (const RenderInstance& inst : flat.instances) {
        if (inst.prototype < 0) continue;
        for (const RenderMesh& m : flat.prototypes[static_cast<size_t>(inst.prototype)].primitives)
            for (const vec3& p : m.positions) points.push_back(transform_point(inst.world_from_object, p));
    }
    for (const RenderMesh& m : flat.baked) points.insert(points.end(), m.positions.begin(), m.positions.end());
    return points;
}

Result<RenderCamera> make_camera(const Scene& scene, const FlatScene& flat,
                                 const RenderSettings& s, Diagnostics& diagnostics,
                                 std::string* description) {
    const CameraSpec& c = s.camera;
    switch (c.mode) {
        case CameraMode::Gltf: {
            for (const PlacedCamera& pc : flat.cameras) {
                if (pc.camera != c.gltf_index) continue;
                *description = fmt::format("glTF camera {} (node {})", c.gltf_index, pc.node);
                return make_gltf_camera(scene.cameras[static_cast<size_t>(pc.camera)], pc.camera,
                                        pc.world_from_camera, s.width, s.height, diagnostics);
            }
            if (c.gltf_index < 0 || c.gltf_index >= static_cast<int32_t>(scene.cameras.size()))
                return Error{fmt::format("camera {} does not exist (the asset has {})",
                                         c.gltf_index, scene.cameras.size())};
            return Error{fmt::format("camera {} is not placed by any node of the scene",
                                     c.gltf_index)};
        }
        case CameraMode::LookAt:
            *description = fmt::format("look-at from ({:.4g},{:.4g},{:.4g}) to ({:.4g},{:.4g},{:.4g}), "
                                       "fov {:.4g}", c.position.x, c.position.y, c.position.z,
                                       c.target.x, c.target.y, c.target.z, c.yfov_deg);
            return make_look_at_camera(c.position, c.target, c.up, c.yfov_deg, s.width, s.height);
        case CameraMode::Orbit: {
            OrbitFraming f;
            f.target = c.orbit_target;
            f.distance = c.orbit_distance;
            f.znear = c.orbit_znear;
            f.zfar = c.orbit_zfar;
            AutoFrameOptions o;
            o.elevation_deg = c.elevation_deg;
            o.fill = c.fill;
            o.yfov_deg = c.yfov_deg;
            *description = fmt::format("orbit azimuth {:.4g} elevation {:.4g} distance {:.4g}",
                                       c.azimuth_deg, c.elevation_deg, c.orbit_distance);
            return make_orbit_camera(f, c.azimuth_deg, o, s.width, s.height);
        }
        case CameraMode::Auto:
        default: {
            const std::vector<vec3> points = world_points(flat);
            FramingTarget target;
            target.bounds = flat.bounds;
            target.points = points.data();
            target.point_count = points.size();
            AutoFrameOptions o;
            o.azimuth_deg = c.azimuth_deg;
            o.elevation_deg = c.elevation_deg;
            o.fill = c.fill;
            o.yfov_deg = c.yfov_deg;
            *description = fmt::format("auto azimuth {:.4g} elevation {:.4g} fill {:.3g}",
                                       c.azimuth_deg, c.elevation_deg, c.fill);
            return make_auto_camera(target, o, s.width, s.height);
        }
    }
}

// --- lights --------------------------------------------------------------------------

struct FrameLights {
    std::vector<PunctualLight> punctual;
    std::vector<EmissiveTriangle> triangles;
    EmitterSurfaces surfaces;
    EmitterIndex index;
};

// Appends the emissive triangles of one mesh placed by `world_from_object`; returns the
// index of its first triangle, or -1 when its material does not emit.
int32_t add_emitters(const Scene& scene, const RenderMesh& mesh, const mat4& world_from_object,
                     FrameLights& out) {
    const int32_t base = static_cast<int32_t>(out.triangles.size());
    return append_emissive_triangles(scene, mesh, world_from_object, out.triangles, out.surfaces)
               ? base
               : -1;
}

FrameLights collect_lights(const Scene& scene, const FlatScene& flat) {
    FrameLights out;
    for (const PlacedLight& pl : flat.lights)
        if (pl.light >= 0)
            out.punctual.push_back(make_punctual_light(scene.lights[static_cast<size_t>(pl.light)],
                                                       pl.position, pl.direction));
    out.index.instance_base.resize(flat.instances.size());
    for (size_t i = 0; i < flat.instances.size(); ++i) {
        const RenderInstance& inst = flat.instances[i];
        if (inst.prototype < 0) continue;
        const RenderPrototype& proto = flat.prototypes[static_cast<size_t>(inst.prototype)];
        out.index.instance_base[i].assign(proto.primitives.size(), -1);
        for (size_t p = 0; p < proto.primitives.size(); ++p)
            out.index.instance_base[i][p] =
                add_emitters(scene, proto.primitives[p], inst.world_from_object, out);
    }
    out.index.baked_base.assign(flat.baked.size(), -1);
    for (size_t b = 0; b < flat.baked.size(); ++b)
        out.index.baked_base[b] = add_emitters(scene, flat.baked[b], mat4(1.0f), out);
    return out;
}

std::optional<Environment> make_environment(const EnvironmentSpec& e, Diagnostics& diagnostics,
                                            Error* error) {
    const float rotation = glm::radians(e.rotation_deg);
    switch (e.mode) {
        case EnvironmentMode::None: return std::nullopt;
        case EnvironmentMode::Uniform: return Environment::make_uniform(e.color * e.intensity);
        case EnvironmentMode::Map: {
            if (!e.map) {
                *error = Error{"environment map mode without an image"};
                return std::nullopt;
            }
            Result<Environment> env = Environment::make_from_image(*e.map, rotation, e.intensity,
                                                                   diagnostics);
            if (!env) {
                *error = env.error();
                return std::nullopt;
            }
            return std::move(*env);
        }
        case EnvironmentMode::Studio:
        default: return Environment::make_studio(rotation, e.intensity);
    }
}

}  // namespace

FramingInfo compute_framing_info(const Scene& scene, const Pose& pose, Diagnostics& diagnostics) {
    FlattenOptions options;
    options.generate_tangents = false;
    const FlatScene flat = flatten_scene(scene, pose, options, diagnostics);
    FramingInfo info;
    info.bounds = flat.bounds;
    info.points = world_points(flat);
    return info;
}

OrbitFramingInfo compute_orbit(const std::vector<FramingInfo>& frames,
                               const std::vector<float>& azimuths_deg,
                               const CameraSpec& camera, int32_t width, int32_t height) {
    std::vector<FramingTarget> targets(frames.size());
    for (size_t i = 0; i < frames.size(); ++i) {
        targets[i].bounds = frames[i].bounds;
        targets[i].points = frames[i].points.empty() ? nullptr : frames[i].points.data();
        targets[i].point_count = frames[i].points.size();
    }
    AutoFrameOptions o;
    o.elevation_deg = camera.elevation_deg;
    o.fill = camera.fill;
    o.yfov_deg = camera.yfov_deg;
    const OrbitFraming f = compute_orbit_framing(targets, azimuths_deg, o, width, height);
    OrbitFramingInfo out;
    out.target = f.target;
    out.distance = f.distance;
    out.znear = f.znear;
    out.zfar = f.zfar;
    return out;
}

namespace {

// Bytes of vertex and index data the renderer holds for `flat` (the memory figure
// --stats compares peak RSS against).
uint64_t render_geometry_bytes(const FlatScene& flat) {
    auto mesh_bytes = [](const RenderMesh& m) {
        uint64_t bytes = m.positions.size() * sizeof(vec3) + m.normals.size() * sizeof(vec3) +
                         m.tangents.size() * sizeof(vec4) + m.colors.size() * sizeof(vec4) +
                         m.indices.size() * sizeof(uint32_t);
        for (const auto& set : m.texcoords) bytes += set.size() * sizeof(vec2);
        return bytes;
    };
    uint64_t total = 0;
    for (const RenderPrototype& p : flat.prototypes)
        for (const RenderMesh& m : p.primitives) total += mesh_bytes(m);
    for (const RenderMesh& m : flat.baked) total += mesh_bytes(m);
    return total;
}

}  // namespace

Result<RenderResult> render_frame(const Scene& scene, const Pose& pose,
                                  const RenderSettings& settings, Diagnostics& diagnostics) {
    if (settings.width < 1 || settings.height < 1 || settings.width > 32768 ||
        settings.height > 32768)
        return Error{fmt::format("image size {}x{} is outside 1..32768", settings.width,
                                 settings.height)};
    if (settings.spp < 1) return Error{"spp must be at least 1"};
    RenderResult result;
    RenderStats& stats = result.stats;
    const auto frame_start = Clock::now();

    // Flatten: morph, skin, normals, tangents -> render meshes.
    auto t0 = Clock::now();
    const FlatScene flat = flatten_scene(scene, pose, FlattenOptions{}, diagnostics);
    stats.flatten_s = seconds_since(t0);
    stats.triangles = flat.triangle_count;
    stats.geometry_bytes = render_geometry_bytes(flat);

    // Embree build, with the alpha test as an intersection filter.
    t0 = Clock::now();
    AccelOptions accel_options;
    accel_options.alpha.user = &scene;
    accel_options.alpha.needs_test = alpha_needs_test;
    accel_options.alpha.coverage = alpha_coverage;
    Result<AccelScene> accel = build_accel(flat, accel_options, diagnostics);
    if (!accel) return accel.error();
    stats.build_bvh_s = seconds_since(t0);
    stats.bvh_quality = to_string(accel->stats().quality);

    // Camera.
    Result<RenderCamera> camera = make_camera(scene, flat, settings, diagnostics, &stats.camera);
    if (!camera) return camera.error();
    t0 = Clock::now();
    const CameraCoverage coverage =
        settings.camera_ray_culling ? CameraCoverage(flat, *camera) : CameraCoverage();
    stats.coverage_s = seconds_since(t0);

    // Lights: environment, punctual lights, emissive triangles.
    t0 = Clock::now();
    Error env_error;
    std::optional<Environment> environment =
        make_environment(settings.environment, diagnostics, &env_error);
    if (!env_error.message.empty()) return env_error;
    FrameLights frame_lights = collect_lights(scene, flat);
    const std::vector<MaterialTextures> material_textures = bind_scene_materials(scene);
    LightSampler lights;
    lights.build(scene, environment ? &*environment : nullptr, std::move(frame_lights.punctual),
                 std::move(frame_lights.triangles), flat.bounds,
                 std::move(frame_lights.surfaces), &material_textures);
    stats.light_setup_s = seconds_since(t0);

    // Integrate, tile by tile.
    IntegratorContext ctx;
    ctx.scene = &scene;
    ctx.flat = &flat;
    ctx.accel = &*accel;
    ctx.lights = &lights;
    ctx.environment = environment ? &*environment : nullptr;
    ctx.emitters = &frame_lights.index;
    ctx.camera = &*camera;
    ctx.coverage = &coverage;
    ctx.material_textures = &material_textures;
    ctx.max_bounces = std::max(0, settings.max_bounces);
    ctx.seed = settings.seed;
    ctx.next_event_estimation = settings.next_event_estimation;
    ctx.ray_seeds = accel->stats().alpha_tested_geometries > 0;
    ctx.transmissive_materials =
        std::any_of(scene.materials.begin(), scene.materials.end(), [](const Material& m) {
            return m.transmission_factor > 0.0f && !m.unlit && !m.is_volume_boundary();
        });

    const int w = settings.width, h = settings.height;
    Film film(w, h);
    FloatImage background;
    if (settings.record_background) background = FloatImage(w, h, {"R", "G", "B"});
    const int tiles_x = (w + kTileSize - 1) / kTileSize;
    const int tiles_y = (h + kTileSize - 1) / kTileSize;
    std::atomic<uint64_t> segments{0}, shadow_rays{0}, culled{0}, dropped{0}, samples{0};
    std::atomic<bool> first_tile_done{false};

    t0 = Clock::now();
    const std::clock_t cpu0 = std::clock();
    // Per-pixel state that lives across sample passes: samples traced, adaptive stop.
    std::vector<uint32_t> traced(static_cast<size_t>(w) * static_cast<size_t>(h), 0);
    std::vector<uint8_t> converged(traced.size(), 0);
    // Adaptive sampling: at power-of-two counts n from 16 on, a pixel stops when the
    // relative standard error of its luminance is below the threshold. Only the pixel's
    // own samples decide, so the result does not depend on scheduling.
    auto check_converged = [&](int x, int y, size_t pixel, uint32_t n) {
        if (settings.noise_threshold > 0.0f && n >= 16 && (n & (n - 1)) == 0) {
            const float mean = film.mean_luminance(x, y);
            const float err = std::sqrt(film.variance_of_mean(x, y));
            // 1e-3: below this luminance a pixel is black for any display.
            if (err <= settings.noise_threshold * std::max(mean, 1e-3f)) converged[pixel] = 1;
        }
    };
    auto render_tile = [&](int tile, uint32_t s_begin, uint32_t s_end) {
        PathCounters counters;
        uint64_t tile_dropped = 0, tile_samples = 0;
        const int x0 = (tile % tiles_x) * kTileSize, y0 = (tile / tiles_x) * kTileSize;
        const int x1 = std::min(w, x0 + kTileSize), y1 = std::min(h, y0 + kTileSize);
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const size_t pixel = static_cast<size_t>(y) * static_cast<size_t>(w) +
                                     static_cast<size_t>(x);
                // A pixel outside every triangle's projection gets the empty samples of
                // escaped camera rays (when the background is recorded, the rays are
                // still made, for the environment they see).
                const bool outside = !settings.record_background && !coverage.may_hit(x, y);
                // Samples go in aligned batches of kCameraBatch (one Embree packet of
                // camera rays). Adaptive stops happen at power-of-two counts >= 16,
                // which always end a batch, so batching never changes which samples a
                // pixel gets.
                for (uint32_t s = s_begin; s < s_end && !converged[pixel];) {
                    const uint32_t batch_end =
                        std::min(s_end, (s / kCameraBatch + 1) * kCameraBatch);
                    const uint32_t count = batch_end - s;
                    if (outside) {
                        film.add_empty_samples(x, y, count);
                        counters.culled_camera_rays += count;
                        tile_samples += count;
                        traced[pixel] += count;
                        s = batch_end;
                        check_converged(x, y, pixel, s);
                        continue;
                    }
                    FilmSample batch[kCameraBatch];
                    vec3 bg[kCameraBatch];
                    trace_camera_samples(ctx, static_cast<uint32_t>(x),
                                         static_cast<uint32_t>(y), s, count, counters, batch,
                                         settings.record_background ? bg : nullptr);
                    for (uint32_t i = 0; i < count; ++i, ++s) {
                        const FilmSample& sample = batch[i];
                        if (settings.record_background)
                            for (int c = 0; c < 3; ++c) background.at(x, y, c) += bg[i][c];
                        ++tile_samples;
                        ++traced[pixel];
                        if (!film.add_sample(x, y, sample)) ++tile_dropped;
                        check_converged(x, y, pixel, s + 1);
                    }
                }
            }
        segments += counters.segments;
        shadow_rays += counters.shadow_rays;
        culled += counters.culled_camera_rays;
        dropped += tile_dropped;
        samples += tile_samples;
        if (!first_tile_done.exchange(true)) stats.first_tile_s = seconds_since(frame_start);
    };
    const int threads = settings.threads > 0 ? settings.threads : tbb::this_task_arena::max_concurrency();
    tbb::task_arena arena(threads);
    auto run_pass = [&](uint32_t s_begin, uint32_t s_end) {
        arena.execute([&] {
            tbb::parallel_for(tbb::blocked_range<int>(0, tiles_x * tiles_y, 1),
                              [&](const tbb::blocked_range<int>& r) {
                                  for (int t = r.begin(); t != r.end(); ++t)
                                      render_tile(t, s_begin, s_end);
                              });
        });
    };
    // Time budget: timed passes decide how many samples per pixel fit; the image then
    // depends only on that count (reported as spp_used), never on how the passes
    // happen to be scheduled. A 1-spp pass costs about twice as much per sample as
    // full 16-sample packets (scaling_bench), so it only sizes a second pass of up to
    // 16 spp, whose rate then sizes the rest.
    uint32_t spp_used = settings.spp;
    if (settings.time_budget_s > 0.0f) {
        const double budget = static_cast<double>(settings.time_budget_s);
        const auto start = Clock::now();
        uint32_t done = 0;
        auto timed_pass = [&](uint32_t end) {
            const auto pass_start = Clock::now();
            run_pass(done, end);
            const double per_spp =
                std::max(1e-9, seconds_since(pass_start)) / static_cast<double>(end - done);
            done = end;
            return per_spp;
        };
        auto affordable = [&](double per_spp, uint32_t cap) {
            const double left = budget - seconds_since(start);
            const double more = left > 0.0 ? std::floor(left / per_spp) : 0.0;
            return static_cast<uint32_t>(std::clamp(static_cast<double>(done) + more,
                                                    static_cast<double>(done),
                                                    static_cast<double>(cap)));
        };
        double per_spp = timed_pass(1);
        const uint32_t second = affordable(per_spp, std::min<uint32_t>(settings.spp, 16));
        if (second > done) per_spp = timed_pass(second);
        const uint32_t total = affordable(per_spp, settings.spp);
        if (total > done) run_pass(done, total);
        spp_used = std::max<uint32_t>(1, std::max(done, total));
    } else {
        run_pass(0, settings.spp);
    }
    if (settings.record_background)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float n = static_cast<float>(std::max<uint32_t>(
                    1, traced[static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)]));
                for (int c = 0; c < 3; ++c) background.at(x, y, c) /= n;
            }
    stats.render_s = seconds_since(t0);
    stats.render_cpu_s = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    stats.path_segments = segments;
    stats.shadow_rays = shadow_rays;
    stats.culled_camera_rays = culled;
    stats.dropped_samples = dropped;
    stats.camera_samples = samples;
    stats.spp_used = spp_used;
    if (stats.dropped_samples > 0)
        diagnostics.warn(fmt::format("render: {} non-finite samples were dropped (NaN/Inf guard)",
                                     stats.dropped_samples));

    FilmOutputOptions film_options;
    film_options.include_variance = true;
    result.image = film.to_float_image(film_options);
    result.background = std::move(background);
    return result;
}

}  // namespace glint
