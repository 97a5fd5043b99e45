// Raw Embree throughput of glint's acceleration structure, with no shading: incoherent
// rtcIntersect1 / rtcOccluded1 rays, the same through glint's intersect() wrapper,
// coherent 16-wide camera packets from the auto-framed camera, and BVH build times per
// quality. Scenes: DamagedHelmet (imported, posed, flattened) and generated spheres.
// All tracing runs on 2 TBB threads (tbb::global_control), matching the render figures.
#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "accel/embree_handle.h"
#include "accel/embree_scene.h"
#include "accel/hit.h"
#include "camera/camera.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "glint/gltf_import.h"
#include "glint/pose.h"
#include "glint/process_memory.h"
#include "render/camera_coverage.h"

namespace glint {
namespace {

constexpr int kThreads = 2;
constexpr size_t kRayCount = 1u
                             << 18;  // 262k rays: large enough to defeat caches of hits
constexpr size_t kGrain = 1024;      // rays per TBB task: amortises scheduling
constexpr int kImageSize = 512;

// A UV sphere of radius 1 with about `triangles` triangles (2 per quad, no poles).
FlatScene make_sphere_scene(uint64_t triangles) {
    const auto n =
        static_cast<uint32_t>(std::ceil(std::sqrt(static_cast<double>(triangles) / 2.0)));
    RenderMesh mesh;
    mesh.positions.reserve(static_cast<size_t>(n + 1) * (n + 1) + 1);  // +1: shareable
    for (uint32_t i = 0; i <= n; ++i) {
        const float theta =
            kPi * (static_cast<float>(i) + 0.5f) / static_cast<float>(n + 1);
        for (uint32_t j = 0; j <= n; ++j) {
            const float phi = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(n);
            mesh.positions.emplace_back(std::sin(theta) * std::cos(phi), std::cos(theta),
                                        std::sin(theta) * std::sin(phi));
        }
    }
    mesh.normals = mesh.positions;
    for (uint32_t i = 0; i < n; ++i) {
        for (uint32_t j = 0; j < n; ++j) {
            const uint32_t a = i * (n + 1) + j, b = a + 1, c = a + n + 1, d = c + 1;
            mesh.indices.insert(mesh.indices.end(), {a, c, b, b, c, d});
        }
    }
    FlatScene flat;
    flat.bounds.extend(vec3(-1.0f));
    flat.bounds.extend(vec3(1.0f));
    flat.triangle_count = mesh.triangle_count();
    flat.baked.push_back(std::move(mesh));
    return flat;
}

struct BenchScene {
    FlatScene flat;
    AccelScene accel;
    std::vector<Ray> random_rays;  // origins in the bounds, uniform directions
    std::vector<Ray> camera_rays;  // 512x512, ordered by 4x4 tiles (packet order)
    // Per camera ray: whether glint's coverage mask lets it hit (render/camera_coverage.h);
    // glint resolves the others without tracing.
    std::vector<uint8_t> camera_covered;
    uint64_t triangles = 0;
};

std::unique_ptr<BenchScene> finish(FlatScene flat, bool robust = true) {
    auto scene = std::make_unique<BenchScene>();
    scene->flat = std::move(flat);
    Diagnostics diagnostics;
    AccelOptions options;
    options.robust = robust;
    Result<AccelScene> accel = build_accel(scene->flat, options, diagnostics);
    if (!accel.ok()) {
        std::fprintf(stderr, "build_accel: %s\n", accel.error().message.c_str());
        return nullptr;
    }
    scene->accel = std::move(accel).value();
    scene->triangles = scene->flat.triangle_count;
    const Bounds3 bounds = scene->accel.bounds();

    std::mt19937 rng(12345);  // fixed seed: the same rays every run
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    scene->random_rays.resize(kRayCount);
    for (Ray& ray : scene->random_rays) {
        ray.origin = bounds.min + vec3(unit(rng), unit(rng), unit(rng)) * bounds.extent();
        const float z = 1.0f - 2.0f * unit(rng);
        const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
        const float phi = 2.0f * kPi * unit(rng);
        ray.direction = vec3(r * std::cos(phi), r * std::sin(phi), z);
    }

    // Frame on the posed vertices (tighter than the bounds' corners), as the renderer's
    // --camera auto does.
    std::vector<vec3> points;
    for (const RenderInstance& instance : scene->flat.instances)
        for (const RenderMesh& mesh :
             scene->flat.prototypes[static_cast<size_t>(instance.prototype)].primitives)
            for (const vec3& p : mesh.positions)
                points.push_back(transform_point(instance.world_from_object, p));
    for (const RenderMesh& mesh : scene->flat.baked)
        points.insert(points.end(), mesh.positions.begin(), mesh.positions.end());
    const RenderCamera camera =
        make_auto_camera({bounds, points.data(), points.size()}, AutoFrameOptions{},
                         kImageSize, kImageSize);
    const CameraCoverage coverage(scene->flat, camera);
    scene->camera_rays.reserve(static_cast<size_t>(kImageSize) * kImageSize);
    for (int ty = 0; ty < kImageSize; ty += 4)
        for (int tx = 0; tx < kImageSize; tx += 4)
            for (int k = 0; k < 16; ++k) {
                scene->camera_rays.push_back(
                    generate_ray(camera, static_cast<float>(tx + k % 4) + 0.5f,
                                 static_cast<float>(ty + k / 4) + 0.5f));
                scene->camera_covered.push_back(coverage.may_hit(tx + k % 4, ty + k / 4));
            }
    return scene;
}

std::unique_ptr<BenchScene> load_helmet(bool robust) {
    const std::string path =
        std::string(GLINT_SHARED_ASSETS) + "/DamagedHelmet/glTF-Binary/DamagedHelmet.glb";
    Diagnostics diagnostics;
    ImportOptions import_options;
    import_options.load_images = false;
    Result<Scene> scene = import_gltf(path, import_options, diagnostics);
    if (!scene.ok()) return nullptr;
    PoseOptions pose_options;
    pose_options.animation = kRestPose;
    const Pose pose = evaluate_pose(*scene, pose_options, diagnostics);
    return finish(flatten_scene(*scene, pose, FlattenOptions{}, diagnostics), robust);
}

// Scenes are built once per process and shared by the benchmarks.
BenchScene* get_scene(const std::string& name) {
    static std::map<std::string, std::unique_ptr<BenchScene>> cache;
    auto it = cache.find(name);
    if (it != cache.end()) return it->second.get();
    std::unique_ptr<BenchScene> scene;
    // "-norobust": RTC_SCENE_FLAG_ROBUST off, to measure what the default costs.
    if (name == "helmet") scene = load_helmet(true);
    if (name == "helmet-norobust") scene = load_helmet(false);
    if (name == "sphere15k") scene = finish(make_sphere_scene(15'000));
    if (name == "sphere1M") scene = finish(make_sphere_scene(1'000'000));
    if (name == "sphere1M-norobust") scene = finish(make_sphere_scene(1'000'000), false);
    return (cache[name] = std::move(scene)).get();
}

tbb::global_control& two_threads() {
    static tbb::global_control control(tbb::global_control::max_allowed_parallelism,
                                       kThreads);
    return control;
}

// The named scene with tracing on 2 threads, or null after marking the benchmark skipped.
BenchScene* scene_for(benchmark::State& state, const std::string& name) {
    two_threads();
    BenchScene* scene = get_scene(name);
    if (!scene) state.SkipWithError("scene unavailable (asset missing or import failed)");
    return scene;
}

enum class Query {
    RawIntersect1, RawOccluded1, GlintIntersect, GlintOccluded, Packet16, RawCamera1
};

void trace(benchmark::State& state, const std::string& name, Query query) {
    BenchScene* scene = scene_for(state, name);
    if (!scene) return;
    const RTCScene native = native_scene(scene->accel);
    const std::vector<Ray>& rays =
        (query == Query::Packet16 || query == Query::RawCamera1) ? scene->camera_rays
                                                                   : scene->random_rays;
    std::atomic<uint64_t> hits{0};
    // Process CPU time of all threads: on a shared, loaded machine, rays per CPU-second
    // is the stable figure; times 2 it estimates the uncontended 2-thread rate.
    const std::clock_t cpu_start = std::clock();
    for (auto _ : state) {
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, rays.size(), kGrain),
            [&](const tbb::blocked_range<size_t>& range) {
                uint64_t local = 0;
                RTCIntersectContext context;
                rtcInitIntersectContext(&context);
                switch (query) {
                    case Query::RawCamera1:  // primary rays one at a time, coherent order
                    case Query::RawIntersect1:
                        for (size_t i = range.begin(); i != range.end(); ++i) {
                            RTCRayHit rh;
                            rh.ray = to_embree(rays[i]);
                            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                            rtcIntersect1(native, &context, &rh);
                            local += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
                        }
                        break;
                    case Query::RawOccluded1:
                        for (size_t i = range.begin(); i != range.end(); ++i) {
                            RTCRay r = to_embree(rays[i]);
                            rtcOccluded1(native, &context, &r);
                            local += r.tfar < 0.0f;
                        }
                        break;
                    case Query::GlintIntersect:
                        for (size_t i = range.begin(); i != range.end(); ++i) {
                            Hit hit;
                            local += intersect(scene->accel, rays[i], hit);
                        }
                        break;
                    case Query::GlintOccluded:
                        for (size_t i = range.begin(); i != range.end(); ++i)
                            local += occluded(scene->accel, rays[i]);
                        break;
                    case Query::Packet16: {
                        // kGrain is a multiple of 16 and so is the ray count.
                        Hit packet_hits[kPacketSize];
                        for (size_t i = range.begin(); i < range.end();
                             i += kPacketSize) {
                            const uint32_t mask = intersect_packet16(
                                scene->accel, &rays[i], kPacketSize, packet_hits);
                            local += static_cast<uint64_t>(__builtin_popcount(mask));
                        }
                        break;
                    }
                }
                hits += local;
            });
    }
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(rays.size()) * static_cast<double>(state.iterations()),
        benchmark::Counter::kIsRate);
    const double cpu_s = static_cast<double>(std::clock() - cpu_start) /
                         static_cast<double>(CLOCKS_PER_SEC);
    state.counters["rays/cpu_s"] = static_cast<double>(rays.size()) *
                                   static_cast<double>(state.iterations()) / cpu_s;
    state.counters["hit_fraction"] =
        static_cast<double>(hits.load()) /
        static_cast<double>(rays.size() * state.iterations());
    state.counters["triangles"] = static_cast<double>(scene->triangles);
}

// Lane k of a 16-wide Embree ray (or ray-hit) packet from `ray`, with no hit yet.
void set_lane(RTCRay16& packet, uint32_t k, const Ray& ray) {
    packet.org_x[k] = ray.origin.x;
    packet.org_y[k] = ray.origin.y;
    packet.org_z[k] = ray.origin.z;
    packet.dir_x[k] = ray.direction.x;
    packet.dir_y[k] = ray.direction.y;
    packet.dir_z[k] = ray.direction.z;
    packet.tnear[k] = ray.t_min;
    packet.tfar[k] = ray.t_max;
    packet.time[k] = 0.0f;
    packet.mask[k] = 0xffffffffu;
    packet.id[k] = 0;
    packet.flags[k] = 0;
}

void set_lane(RTCRayHit16& packet, uint32_t k, const Ray& ray) {
    set_lane(packet.ray, k, ray);
    packet.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
}

// The "shading-free Embree path loop": for each of the 512 x 512 camera rays,
// a path of up to kLoopBounces cosine-weighted bounces off the geometric normal, with
// one rtcOccluded1 shadow ray (a cosine-weighted direction, as towards a uniform sky)
// at every hit, and nothing else: no materials, textures, lights or film. Its path
// segments (rtcIntersect1 calls) per second are the limit glint's own segments per
// second compare with, since a glint segment also brings a shadow ray per hit. With
// `cull`, camera rays that glint's coverage mask rules out are skipped as glint skips
// them, so that both count the same kind of traced segments; without it, every camera
// ray is traced (the misses are cheap: they leave the bounds at once). Camera rays go in
// 16-wide packets, the bounces and shadow rays one at a time.
constexpr int kLoopBounces = 4;

void path_loop(benchmark::State& state, const std::string& name, bool cull) {
    BenchScene* scene = scene_for(state, name);
    if (!scene) return;
    const RTCScene native = native_scene(scene->accel);
    // Embree's Ng is in the hit instance's object space; world space here only when
    // every instance was copied to world space (AccelOptions::flatten_single_instances:
    // DamagedHelmet's one placement is).
    const AccelStats& accel_stats = scene->accel.stats();
    if (accel_stats.flattened_instances != accel_stats.instances) {
        state.SkipWithError("the path loop needs a scene without Embree instances");
        return;
    }
    const std::vector<Ray>& rays = scene->camera_rays;
    // Offsets the next ray's origin off the surface (the loop has no robust spawning).
    const float epsilon = 1e-4f * glm::length(scene->accel.bounds().extent());
    std::atomic<uint64_t> segments{0}, shadow_rays{0};
    uint32_t pass = 0;
    const std::clock_t cpu_start = std::clock();
    for (auto _ : state) {
        ++pass;
        // kGrain is a multiple of 16, and so is the ray count: whole packets per task.
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, rays.size(), kGrain),
            [&](const tbb::blocked_range<size_t>& range) {
                uint64_t local_segments = 0, local_shadow = 0;
                RTCIntersectContext context;  // bounces and shadow rays: incoherent
                rtcInitIntersectContext(&context);
                RTCIntersectContext coherent;  // camera packets, flagged as glint flags them
                rtcInitIntersectContext(&coherent);
                coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
                for (size_t base = range.begin(); base < range.end(); base += kPacketSize) {
                    // Camera rays in one 16-wide packet (4 x 4 pixels), as glint traces
                    // them: the strongest raw way to trace them.
                    alignas(64) int valid[kPacketSize];
                    alignas(64) RTCRayHit16 packet;
                    for (uint32_t k = 0; k < kPacketSize; ++k) {
                        const Ray& ray = rays[base + k];
                        valid[k] = (cull && !scene->camera_covered[base + k]) ? 0 : -1;
                        set_lane(packet, k, ray);
                        local_segments += valid[k] != 0;
                    }
                    rtcIntersect16(valid, native, &coherent, &packet);
                    for (uint32_t k = 0; k < kPacketSize; ++k) {
                        if (!valid[k] || packet.hit.geomID[k] == RTC_INVALID_GEOMETRY_ID)
                            continue;
                        const size_t i = base + k;
                        Pcg32 rng(i, pass);  // per path: the same paths whatever the threads
                        vec3 org(packet.ray.org_x[k], packet.ray.org_y[k], packet.ray.org_z[k]);
                        vec3 dir(packet.ray.dir_x[k], packet.ray.dir_y[k], packet.ray.dir_z[k]);
                        float t = packet.ray.tfar[k];
                        vec3 ng(packet.hit.Ng_x[k], packet.hit.Ng_y[k], packet.hit.Ng_z[k]);
                        for (int bounce = 0;; ++bounce) {
                            vec3 n = glm::normalize(ng);
                            if (glm::dot(n, dir) > 0.0f) n = -n;
                            const vec3 p = org + t * dir + epsilon * n;
                            const Frame frame = Frame::from_normal(n);
                            Ray shadow;
                            shadow.origin = p;
                            shadow.direction = frame.to_world(sample_cosine_hemisphere(
                                vec2(rng.next_float(), rng.next_float())));
                            RTCRay sr = to_embree(shadow);
                            rtcOccluded1(native, &context, &sr);
                            ++local_shadow;
                            if (bounce == kLoopBounces) break;
                            Ray next;
                            next.origin = p;
                            next.direction = frame.to_world(sample_cosine_hemisphere(
                                vec2(rng.next_float(), rng.next_float())));
                            RTCRayHit rh;
                            rh.ray = to_embree(next);
                            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                            rtcIntersect1(native, &context, &rh);
                            ++local_segments;
                            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
                            org = next.origin;
                            dir = next.direction;
                            t = rh.ray.tfar;
                            ng = vec3(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
                        }
                    }
                }
                segments += local_segments;
                shadow_rays += local_shadow;
            });
    }
    const double cpu_s = static_cast<double>(std::clock() - cpu_start) /
                         static_cast<double>(CLOCKS_PER_SEC);
    state.counters["segments/s"] = benchmark::Counter(static_cast<double>(segments.load()),
                                                      benchmark::Counter::kIsRate);
    state.counters["rays/s"] = benchmark::Counter(
        static_cast<double>(segments.load() + shadow_rays.load()), benchmark::Counter::kIsRate);
    state.counters["segments/cpu_s"] = static_cast<double>(segments.load()) / cpu_s;
    state.counters["segments/camera_ray"] =
        static_cast<double>(segments.load()) /
        static_cast<double>(rays.size() * static_cast<size_t>(state.iterations()));
}

// Builds `flat` (a generated sphere, or DamagedHelmet when triangles == 0).
void build(benchmark::State& state, uint64_t triangles, BuildQuality quality,
           bool robust) {
    two_threads();
    FlatScene sphere;
    const FlatScene* flat = &sphere;
    if (triangles == 0) {
        BenchScene* helmet = get_scene("helmet");
        if (!helmet) {
            state.SkipWithError("DamagedHelmet unavailable");
            return;
        }
        flat = &helmet->flat;
    } else {
        sphere = make_sphere_scene(triangles);
    }
    AccelOptions options;
    options.quality = quality;
    options.robust = robust;
    const std::clock_t cpu_start = std::clock();
    for (auto _ : state) {
        Diagnostics diagnostics;
        Result<AccelScene> accel = build_accel(*flat, options, diagnostics);
        if (!accel.ok()) {
            state.SkipWithError(accel.error().message.c_str());
            return;
        }
        benchmark::DoNotOptimize(accel->stats().built_triangles);
    }
    const double cpu_s = static_cast<double>(std::clock() - cpu_start) /
                         static_cast<double>(CLOCKS_PER_SEC);
    state.counters["cpu_ms/build"] =
        1e3 * cpu_s / static_cast<double>(state.iterations());
    state.counters["triangles"] = static_cast<double>(flat->triangle_count);
}

// Secondary rays of camera packets: for every 16-wide camera packet, each lane that hits
// spawns one cosine-weighted bounce ray and one cosine-weighted shadow ray from its hit.
// Traced either one by one (rtcIntersect1 + rtcOccluded1, as glint traces them) or as
// 16-wide packets of the lanes of one camera packet (rtcIntersect16 + rtcOccluded16,
// with the default incoherent flag or flagged coherent): what tracing a packet's paths
// in lockstep would gain at their first bounce, where most secondary rays are.
struct SecondaryGroup {
    Ray bounce[kPacketSize];
    Ray shadow[kPacketSize];
    uint32_t mask = 0;
};

void secondary(benchmark::State& state, const std::string& name, int mode) {
    BenchScene* scene = scene_for(state, name);
    if (!scene) return;
    const RTCScene native = native_scene(scene->accel);
    const std::vector<Ray>& rays = scene->camera_rays;
    const float epsilon = 1e-4f * glm::length(scene->accel.bounds().extent());
    std::vector<SecondaryGroup> groups;
    for (size_t base = 0; base < rays.size(); base += kPacketSize) {
        Hit hits[kPacketSize];
        const uint32_t mask = intersect_packet16(scene->accel, &rays[base], kPacketSize, hits);
        if (!mask) continue;
        SecondaryGroup g;
        g.mask = mask;
        for (uint32_t k = 0; k < kPacketSize; ++k) {
            if (!((mask >> k) & 1u)) continue;
            Pcg32 rng(base + k, 7);
            const Ray& r = rays[base + k];
            vec3 n = glm::normalize(hits[k].ng);
            if (glm::dot(n, r.direction) > 0.0f) n = -n;
            const vec3 p = r.origin + hits[k].t * r.direction + epsilon * n;
            const Frame frame = Frame::from_normal(n);
            g.bounce[k].origin = p;
            g.bounce[k].direction = frame.to_world(
                sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float())));
            g.shadow[k].origin = p;
            g.shadow[k].direction = frame.to_world(
                sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float())));
        }
        groups.push_back(g);
    }
    std::atomic<uint64_t> traced{0};
    for (auto _ : state) {
        tbb::parallel_for(
            tbb::blocked_range<size_t>(0, groups.size(), 64),
            [&](const tbb::blocked_range<size_t>& range) {
                uint64_t local = 0;
                RTCIntersectContext context;
                rtcInitIntersectContext(&context);
                if (mode == 2) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
                for (size_t gi = range.begin(); gi != range.end(); ++gi) {
                    const SecondaryGroup& g = groups[gi];
                    if (mode == 0) {
                        for (uint32_t k = 0; k < kPacketSize; ++k) {
                            if (!((g.mask >> k) & 1u)) continue;
                            RTCRayHit rh;
                            rh.ray = to_embree(g.bounce[k]);
                            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                            rtcIntersect1(native, &context, &rh);
                            RTCRay sr = to_embree(g.shadow[k]);
                            rtcOccluded1(native, &context, &sr);
                            local += 2;
                        }
                    } else {
                        alignas(64) int valid[kPacketSize];
                        alignas(64) RTCRayHit16 packet;
                        alignas(64) RTCRay16 shadow;
                        for (uint32_t k = 0; k < kPacketSize; ++k) {
                            valid[k] = ((g.mask >> k) & 1u) ? -1 : 0;
                            set_lane(packet, k, g.bounce[k]);
                            set_lane(shadow, k, g.shadow[k]);
                        }
                        rtcIntersect16(valid, native, &context, &packet);
                        rtcOccluded16(valid, native, &context, &shadow);
                        local += 2u * static_cast<uint64_t>(__builtin_popcount(g.mask));
                    }
                }
                traced += local;
            });
    }
    state.counters["rays/s"] = benchmark::Counter(static_cast<double>(traced.load()),
                                                  benchmark::Counter::kIsRate);
}

void register_all() {
    for (int mode : {0, 1, 2})
        benchmark::RegisterBenchmark(
            (std::string("secondary/helmet/") +
             (mode == 0 ? "single" : mode == 1 ? "packet16" : "packet16_coherent"))
                .c_str(),
            [mode](benchmark::State& s) { secondary(s, "helmet", mode); })
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    for (const char* name :
         {"helmet", "helmet-norobust", "sphere15k", "sphere1M", "sphere1M-norobust"}) {
        const std::string n = name;
        const std::pair<const char*, Query> queries[] = {
            {"raw_rtcIntersect1", Query::RawIntersect1},
            {"raw_rtcOccluded1", Query::RawOccluded1},
            {"glint_intersect", Query::GlintIntersect},
            {"glint_occluded", Query::GlintOccluded},
            {"glint_packet16_camera", Query::Packet16},
            {"raw_rtcIntersect1_camera", Query::RawCamera1}};
        for (const auto& [label, query] : queries) {
            benchmark::RegisterBenchmark(
                (std::string("trace/") + n + "/" + label).c_str(),
                [n, q = query](benchmark::State& s) { trace(s, n, q); })
                ->UseRealTime()
                ->Unit(benchmark::kMillisecond);
        }
    }
    for (bool cull : {false, true})
        benchmark::RegisterBenchmark(cull ? "trace/helmet/raw_path_loop_culled"
                                          : "trace/helmet/raw_path_loop",
                                     [cull](benchmark::State& s) { path_loop(s, "helmet", cull); })
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond);
    const std::pair<const char*, uint64_t> build_scenes[] = {
        {"helmet", 0}, {"sphere15k", 15'000}, {"sphere1M", 1'000'000}};
    for (const auto& [scene_name, tris] : build_scenes) {
        for (BuildQuality q :
             {BuildQuality::Low, BuildQuality::Medium, BuildQuality::High}) {
            for (bool robust : {true, false}) {
                const std::string label = std::string("build/") + scene_name + "/" +
                                          to_string(q) + (robust ? "" : "-norobust");
                benchmark::RegisterBenchmark(
                    label.c_str(),
                    [tris = tris, q, robust](benchmark::State& s) {
                        build(s, tris, q, robust);
                    })
                    ->UseRealTime()
                    ->Unit(benchmark::kMillisecond);
            }
        }
    }
}

}  // namespace
}  // namespace glint

int main(int argc, char** argv) {
    glint::configure_process_memory();  // as glint itself does
    glint::register_all();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
