// Scaling of glint's cost (issue #7): flatten, BVH build and render time against triangle
// count (generated bumpy spheres, 1k..1M), then against resolution and spp, on 2 threads.
// A plain main() printing tables, not Google Benchmark: the figures are ratios across
// rows (vs the first row, per n log2 n) of RenderStats phases, which gbench cannot show.
// Usage: glint_scaling_bench [--reps N] [--max-triangles N]   (medians of N runs)
#include <sys/resource.h>
#include <tbb/global_control.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "accel/embree_scene.h"
#include "geom/render_mesh.h"
#include "glint/gltf_import.h"
#include "glint/image_io.h"
#include "glint/pose.h"
#include "glint/process_memory.h"
#include "glint/render.h"

namespace glint {
namespace {

constexpr int kThreads = 2;

// A closed sphere of radius about 1 displaced by a smooth bump field, with exactly
// 4 n^2 triangles (n + 1 latitude bands of 2 n quads; the two polar bands are fans).
// The bumps are low-frequency (about 4 across the sphere), so a 1k-triangle mesh
// already has their shape: finer meshes only refine it, the silhouette and the image
// coverage stay the same, and the concave parts give paths of several bounces.
Scene make_bumpy_sphere(uint32_t n) {
    const uint32_t lat = n + 1, lon = 2 * n;
    auto displaced = [](float theta, float phi) {
        const vec3 d(std::sin(theta) * std::cos(phi), std::cos(theta),
                     std::sin(theta) * std::sin(phi));
        // Amplitude 0.15 and frequency 4: deep enough for inter-reflection, smooth enough
        // that the surface never folds over itself.
        return d * (1.0f + 0.15f * std::sin(4.0f * d.x + 1.0f) *
                               std::sin(4.0f * d.y + 2.0f) * std::sin(4.0f * d.z + 3.0f));
    };
    Primitive prim;
    prim.positions.push_back(displaced(0.0f, 0.0f));  // north pole: vertex 0
    for (uint32_t i = 1; i < lat; ++i)
        for (uint32_t j = 0; j < lon; ++j)
            prim.positions.push_back(
                displaced(kPi * static_cast<float>(i) / static_cast<float>(lat),
                          2.0f * kPi * static_cast<float>(j) / static_cast<float>(lon)));
    prim.positions.push_back(displaced(kPi, 0.0f));  // south pole: last vertex
    const auto south = static_cast<uint32_t>(prim.positions.size() - 1);
    auto ring = [lon](uint32_t i, uint32_t j) { return 1 + (i - 1) * lon + j % lon; };
    // Counter-clockwise seen from outside (glTF 2.0, Meshes: with a positive-determinant
    // node transform, front faces wind counter-clockwise).
    for (uint32_t j = 0; j < lon; ++j)
        prim.indices.insert(prim.indices.end(), {0, ring(1, j + 1), ring(1, j)});
    for (uint32_t i = 1; i + 1 < lat; ++i)
        for (uint32_t j = 0; j < lon; ++j) {
            const uint32_t a = ring(i, j), b = ring(i, j + 1), c = ring(i + 1, j),
                           d = ring(i + 1, j + 1);
            prim.indices.insert(prim.indices.end(), {a, b, d, a, d, c});
        }
    for (uint32_t j = 0; j < lon; ++j)
        prim.indices.insert(prim.indices.end(),
                            {ring(lat - 1, j), ring(lat - 1, j + 1), south});
    // Smooth vertex normals: area-weighted sums of the face normals.
    prim.normals.assign(prim.positions.size(), vec3(0.0f));
    for (size_t t = 0; t < prim.indices.size(); t += 3) {
        const uint32_t i0 = prim.indices[t], i1 = prim.indices[t + 1],
                       i2 = prim.indices[t + 2];
        const vec3 face = glm::cross(prim.positions[i1] - prim.positions[i0],
                                     prim.positions[i2] - prim.positions[i0]);
        for (uint32_t i : {i0, i1, i2}) prim.normals[i] += face;
    }
    for (vec3& nrm : prim.normals) nrm = glm::normalize(nrm);
    prim.material = 0;

    Scene scene;
    scene.source_path = "bumpy_sphere_" + std::to_string(prim.triangle_count());
    // A grey dielectric (diffuse + GGX lobes) like most assets; the spec's default
    // material (white rough metal) would make paths unusually long.
    Material grey;
    grey.base_color_factor = vec4(0.8f, 0.8f, 0.8f, 1.0f);
    grey.metallic_factor = 0.0f;
    grey.roughness_factor = 0.5f;
    scene.materials.push_back(grey);
    Mesh mesh;
    mesh.primitives.push_back(std::move(prim));
    scene.meshes.push_back(std::move(mesh));
    Node node;
    node.mesh = 0;
    scene.nodes.push_back(node);
    scene.scenes.push_back(SceneRoot{"", {0}});
    scene.default_scene = 0;
    return scene;
}

struct Asset {
    std::string name;
    Scene scene;
    Pose pose;
    uint64_t triangles = 0;
};

Asset make_asset(std::string name, Scene scene) {
    Asset a;
    a.name = std::move(name);
    a.scene = std::move(scene);
    Diagnostics d;
    PoseOptions rest;
    rest.animation = kRestPose;
    a.pose = evaluate_pose(a.scene, rest, d);
    for (const Mesh& m : a.scene.meshes)
        for (const Primitive& p : m.primitives) a.triangles += p.triangle_count();
    return a;
}

bool load_helmet(Asset& out) {
    Diagnostics d;
    Result<Scene> s = import_gltf(
        std::string(GLINT_SHARED_ASSETS) + "/DamagedHelmet/glTF-Binary/DamagedHelmet.glb",
        ImportOptions{}, d);
    if (!s) return false;
    decode_images(*s, ImageDecodeOptions{}, d);
    out = make_asset("DamagedHelmet", std::move(*s));
    return true;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// CPU seconds (user, system) and minor page faults of this process so far. System time
// here is mostly the kernel zeroing freshly faulted pages.
struct CpuClock {
    double user_s = 0, sys_s = 0;
    long faults = 0;
};
CpuClock cpu_clock() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    auto sec = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    };
    return {sec(u.ru_utime), sec(u.ru_stime), u.ru_minflt};
}

// Medians of wall, CPU (user + system) and system seconds and of page faults over runs
// of `step`: at least `reps` runs, and for short steps more, until `min_cpu_s` is spent
// (at most 200 runs), so a median is not one scheduler tick on a shared machine.
struct Timing {
    double wall_s = 0, cpu_s = 0, sys_s = 0, faults = 0;
};
template <typename Step>
Timing time_runs(int reps, double min_cpu_s, Step step) {
    std::vector<double> wall, cpu, sys, faults;
    double spent = 0.0;
    for (int r = 0; r < reps || (spent < min_cpu_s && r < 200); ++r) {
        const CpuClock c0 = cpu_clock();
        const auto t0 = std::chrono::steady_clock::now();
        step();
        const auto t1 = std::chrono::steady_clock::now();
        const CpuClock c1 = cpu_clock();
        wall.push_back(std::chrono::duration<double>(t1 - t0).count());
        sys.push_back(c1.sys_s - c0.sys_s);
        cpu.push_back(c1.user_s - c0.user_s + sys.back());
        faults.push_back(static_cast<double>(c1.faults - c0.faults));
        spent += cpu.back();
    }
    return {median(wall), median(cpu), median(sys), median(faults)};
}

// One render measurement: medians over repetitions of the RenderStats figures.
struct RenderRow {
    double render_s = 0, render_cpu_s = 0, build_s = 0, flatten_s = 0, first_tile_s = 0;
    uint64_t segments = 0, samples = 0;
    double coverage = 0;  // mean alpha: the fraction of the image the object covers
    std::string quality;
    bool ok = false;
};

RenderRow measure_render(const Asset& a, int size, uint32_t spp, int reps) {
    RenderSettings settings;
    settings.width = settings.height = size;
    settings.spp = spp;
    settings.threads = kThreads;
    // Uniform white, the reference lighting (as render_bench).
    settings.environment.mode = EnvironmentMode::Uniform;
    settings.environment.color = vec3(1.0f);
    std::vector<double> wall, cpu, build, flatten, first;
    RenderRow row;
    for (int r = 0; r < reps; ++r) {
        Diagnostics d;
        Result<RenderResult> res = render_frame(a.scene, a.pose, settings, d);
        if (!res) {
            std::fprintf(stderr, "%s: render failed: %s\n", a.name.c_str(),
                         res.error().message.c_str());
            return row;
        }
        const RenderStats& st = res->stats;
        wall.push_back(st.render_s);
        cpu.push_back(st.render_cpu_s);
        build.push_back(st.build_bvh_s);
        flatten.push_back(st.flatten_s);
        first.push_back(st.first_tile_s);
        row.segments = st.path_segments;  // deterministic: the same every repetition
        row.samples = st.camera_samples;
        row.quality = st.bvh_quality;
        const FloatImage& img = res->image;
        const int alpha = img.find_channel("A");
        double sum = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                sum += static_cast<double>(img.at(x, y, alpha));
        row.coverage = sum / (static_cast<double>(img.width) * img.height);
    }
    row.render_s = median(wall);
    row.render_cpu_s = median(cpu);
    row.build_s = median(build);
    row.flatten_s = median(flatten);
    row.first_tile_s = median(first);
    row.ok = true;
    return row;
}

// Resident set size of this process in MB (Linux /proc/self/statm; 0 elsewhere).
double resident_mb() {
    std::FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0.0;
    unsigned long long size = 0, resident = 0;
    const int read = std::fscanf(f, "%llu %llu", &size, &resident);
    std::fclose(f);
    if (read != 2) return 0.0;
    return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) /
           1e6;
}

struct BuildRow {
    Timing t;
    double rss_growth_mb = 0;  // resident memory added by the first run, BVH alive
    std::string quality;       // the quality build_accel picked
    bool ok = true;
};

// build_accel alone on the FlatScene render_frame builds (one rigid instance), ROBUST
// on as in render_frame; the scene is opaque, so render_frame's alpha filter is inert.
BuildRow measure_build(const FlatScene& flat, BuildQuality quality, int reps,
                       double min_cpu_s = 0.1) {
    BuildRow row;
    AccelOptions options;
    options.quality = quality;
    bool first = true;
    row.t = time_runs(reps, min_cpu_s, [&] {
        Diagnostics d;
        const double rss0 = first ? resident_mb() : 0.0;
        Result<AccelScene> accel = build_accel(flat, options, d);
        if (first) row.rss_growth_mb = resident_mb() - rss0;
        first = false;
        if (!accel) {
            std::fprintf(stderr, "build_accel: %s\n", accel.error().message.c_str());
            row.ok = false;
            return;
        }
        row.quality = to_string(accel->stats().quality);
    });
    return row;
}

// Least-squares line y = a + b x.
struct Line2 {
    double a = 0, b = 0;
};
Line2 fit_line(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
    }
    const double den = n * sxx - sx * sx;
    Line2 l;
    if (x.size() < 2 || den == 0.0) return l;
    l.b = (n * sxy - sx * sy) / den;
    l.a = (sy - l.b * sx) / n;
    return l;
}

void print_triangle_scaling(int reps, uint64_t max_triangles) {
    std::printf(
        "\n## Scaling with triangle count (bumpy sphere, 256x256, 16 spp, %d threads, "
        "median of %d)\n\n",
        kThreads, reps);
    // Warm-up (untimed): TBB's worker threads, Embree's first device, page faults of
    // the allocator's first arenas would otherwise land on the first row.
    Asset warm = make_asset("warm-up", make_bumpy_sphere(16));
    (void)measure_render(warm, 64, 4, 1);
    // The fixed cost of build_accel (Embree device, scenes, commit) on 16 triangles.
    Asset tiny = make_asset("tiny", make_bumpy_sphere(2));
    Diagnostics fd;
    const FlatScene tiny_flat =
        flatten_scene(tiny.scene, tiny.pose, FlattenOptions{}, fd);
    const Timing fixed = measure_build(tiny_flat, BuildQuality::Medium, reps).t;
    std::printf(
        "### BVH build (build_accel on the flattened scene, ROBUST as in "
        "render_frame)\n\n"
        "Fixed cost (16 triangles: Embree device + two scenes + commits): %.2f ms wall, "
        "%.2f ms CPU. Cold: the first build at that size in this process (what one "
        "`glint render` pays: fresh pages); warm: medians of the builds after it. "
        "ns/(n log2 n) = (warm Medium CPU - fixed) / (n log2 n).\n\n",
        1e3 * fixed.wall_s, 1e3 * fixed.cpu_s);
    std::printf(
        "| triangles | auto picks | cold wall ms | cold CPU ms | cold sys ms | "
        "BVH MB (RSS growth) | Auto CPU ms | Medium CPU ms | High CPU ms | High/Medium | "
        "Medium ns/(n log2 n) |\n");
    std::printf("|---:|:---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    struct Row {
        uint64_t n;
        Timing flatten;
        RenderRow r;
    };
    std::vector<Row> rows;
    std::vector<double> nlogn_x, build_y;
    for (uint32_t n : {16u, 32u, 64u, 128u, 256u, 512u}) {
        if (4ull * n * n > max_triangles) break;
        Row row;
        Asset a = make_asset("bumpy sphere", make_bumpy_sphere(n));
        row.n = a.triangles;
        // Flatten (the step before the build in render_frame): copies and checks the
        // mesh, so it should be linear in n.
        row.flatten = time_runs(reps, 0.1, [&] {
            Diagnostics d;
            const FlatScene f = flatten_scene(a.scene, a.pose, FlattenOptions{}, d);
            if (f.triangle_count != a.triangles)
                std::fprintf(stderr, "flatten dropped\n");
        });
        Diagnostics d;
        const FlatScene flat = flatten_scene(a.scene, a.pose, FlattenOptions{}, d);
        const BuildRow cold = measure_build(flat, BuildQuality::Auto, 1, 0.0);
        // Two untimed builds: glibc's heap keeps growing (and faulting) for the first
        // few builds at a new size, which would land on whichever column comes first.
        (void)measure_build(flat, BuildQuality::Auto, 2, 0.0);
        const BuildRow au = measure_build(flat, BuildQuality::Auto, reps);
        const BuildRow me = measure_build(flat, BuildQuality::Medium, reps);
        const BuildRow hi = measure_build(flat, BuildQuality::High, reps);
        if (!cold.ok || !au.ok || !me.ok || !hi.ok) return;
        const double nlogn = static_cast<double>(a.triangles) *
                             std::log2(static_cast<double>(a.triangles));
        nlogn_x.push_back(nlogn);
        build_y.push_back(me.t.cpu_s);
        std::printf(
            "| %llu | %s | %.1f | %.1f | %.1f | %.0f | %.1f | %.1f | %.1f | %.2f | %.2f "
            "|\n",
            static_cast<unsigned long long>(a.triangles), au.quality.c_str(),
            1e3 * cold.t.wall_s, 1e3 * cold.t.cpu_s, 1e3 * cold.t.sys_s,
            cold.rss_growth_mb, 1e3 * au.t.cpu_s, 1e3 * me.t.cpu_s, 1e3 * hi.t.cpu_s,
            hi.t.cpu_s / me.t.cpu_s, 1e9 * (me.t.cpu_s - fixed.cpu_s) / nlogn);
        std::fflush(stdout);
        row.r = measure_render(a, 256, 16, reps);
        rows.push_back(row);
    }
    if (rows.size() >= 2) {
        const Line2 f = fit_line(nlogn_x, build_y);
        std::printf("\nFit: Medium CPU s = %.2f ms + %.2f ns x n log2 n.\n", 1e3 * f.a,
                    1e9 * f.b);
    }
    std::printf(
        "\n### Flatten (flatten_scene, the step before the build; medians)\n\n"
        "| triangles | wall ms | CPU ms | CPU ns/triangle | sys ms | minor page faults "
        "|\n|---:|---:|---:|---:|---:|---:|\n");
    for (const Row& l : rows)
        std::printf("| %llu | %.2f | %.2f | %.1f | %.2f | %.0f |\n",
                    static_cast<unsigned long long>(l.n), 1e3 * l.flatten.wall_s,
                    1e3 * l.flatten.cpu_s,
                    1e9 * l.flatten.cpu_s / static_cast<double>(l.n),
                    1e3 * l.flatten.sys_s, l.flatten.faults);
    if (rows.empty() || !rows[0].r.ok) return;
    std::printf(
        "\n### Render (render_frame; render phase only; ratios vs the first row)\n\n");
    std::printf(
        "| triangles | coverage | seg/sample | wall s | CPU s | CPU ratio | "
        "log2 n ratio | M seg/CPU-s | flatten ms | build ms | first tile s |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    const Row& base = rows[0];
    std::vector<double> logn_x, render_y;
    for (const Row& l : rows) {
        if (!l.r.ok) continue;
        logn_x.push_back(std::log2(static_cast<double>(l.n)));
        render_y.push_back(l.r.render_cpu_s);
        std::printf(
            "| %llu | %.3f | %.2f | %.3f | %.3f | %.2f | %.2f | %.2f | %.0f | %.0f | "
            "%.3f |\n",
            static_cast<unsigned long long>(l.n), l.r.coverage,
            static_cast<double>(l.r.segments) / static_cast<double>(l.r.samples),
            l.r.render_s, l.r.render_cpu_s, l.r.render_cpu_s / base.r.render_cpu_s,
            std::log2(static_cast<double>(l.n)) / std::log2(static_cast<double>(base.n)),
            1e-6 * static_cast<double>(l.r.segments) / l.r.render_cpu_s,
            1e3 * l.r.flatten_s, 1e3 * l.r.build_s, l.r.first_tile_s);
    }
    if (logn_x.size() >= 2) {
        // Shading, sampling and film cost the same per sample at every n; only the
        // traversal part should grow, with the depth of the BVH (log2 n).
        const Line2 f = fit_line(logn_x, render_y);
        auto share = [&](double x) { return 100.0 * f.b * x / (f.a + f.b * x); };
        std::printf(
            "\nFit: render CPU s = %.3f + %.4f x log2 n; the log2 n term is %.0f%% of "
            "the "
            "first row's render and %.0f%% of the last row's.\n",
            f.a, f.b, share(logn_x.front()), share(logn_x.back()));
    }
}

// Render time against resolution (16 spp) and spp (256x256): the cost per pixel-sample
// should be flat, since every sample traces the same distribution of paths.
void print_sample_scaling(const Asset& a, int reps) {
    std::printf(
        "\n## %s (%llu triangles): render time vs resolution and spp "
        "(%d threads, median of %d)\n\n",
        a.name.c_str(), static_cast<unsigned long long>(a.triangles), kThreads, reps);
    std::printf(
        "| size | spp | samples | seg/sample | wall s | CPU s | wall ns/sample | "
        "CPU ns/sample | CPU ns/sample vs 256x256x16 |\n");
    std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    struct Config {
        int size;
        uint32_t spp;
    };
    // 256x256 at 1 spp is beyond the list. It shows a per-pixel cost: camera
    // rays go in one 16-wide Embree packet per pixel (integrator.h, kCameraBatch), so
    // below 16 spp fewer samples share one packet traversal and the per-pixel setup.
    const Config configs[] = {{128, 16}, {256, 16}, {512, 16},
                              {256, 1},  {256, 4},  {256, 64}};
    std::vector<RenderRow> rows;
    for (const Config& c : configs)
        rows.push_back(measure_render(a, c.size, c.spp, reps));
    if (!rows[1].ok) return;
    // Per pixel x sample, not per camera sample: every pixel takes spp samples.
    auto per_sample = [](const Config& c, double s) {
        return 1e9 * s / (static_cast<double>(c.size) * c.size * c.spp);
    };
    const double ref = per_sample(configs[1], rows[1].render_cpu_s);
    for (size_t i = 0; i < rows.size(); ++i) {
        const Config& c = configs[i];
        const RenderRow& r = rows[i];
        if (!r.ok) continue;
        std::printf("| %dx%d | %u | %llu | %.2f | %.3f | %.3f | %.0f | %.0f | %.2f |\n",
                    c.size, c.size, c.spp, static_cast<unsigned long long>(r.samples),
                    static_cast<double>(r.segments) / static_cast<double>(r.samples),
                    r.render_s, r.render_cpu_s, per_sample(c, r.render_s),
                    per_sample(c, r.render_cpu_s), per_sample(c, r.render_cpu_s) / ref);
    }
}

}  // namespace
}  // namespace glint

int main(int argc, char** argv) {
    glint::configure_process_memory();  // as glint itself does: "cold" is what it pays
    int reps = 3;
    uint64_t max_triangles = 1ull << 20;
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--reps") == 0 && i + 1 < argc) {
            reps = std::max(1, std::atoi(argv[++i]));
        } else if (std::strcmp(argv[i], "--max-triangles") == 0 && i + 1 < argc) {
            max_triangles = std::strtoull(argv[++i], nullptr, 10);
        } else {
            std::fprintf(
                stderr,
                "usage: %s [--reps N] [--max-triangles N]\nunknown argument: %s\n",
                argv[0], argv[i]);
            return 2;
        }
    }
    // Embree's BVH builder runs on TBB's default arena; this caps it (and the render
    // arena) at the 2 threads of the reference setting.
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                glint::kThreads);
    glint::print_triangle_scaling(reps, max_triangles);
    glint::print_sample_scaling(
        glint::make_asset("bumpy sphere", glint::make_bumpy_sphere(128)), reps);
    glint::Asset helmet;
    if (glint::load_helmet(helmet))
        glint::print_sample_scaling(helmet, reps);
    else
        std::printf("\n(DamagedHelmet not found beside the source tree: skipped)\n");
    return 0;
}
