// Posing benchmarks: evaluate_pose + flatten_scene (morph, skin, normals) for CesiumMan
// and for a generated skinned grid of 501,264 vertices with 8 influences each (two
// JOINTS/WEIGHTS sets). Reports time per pose, vertices per second, and the peak heap
// growth during a pose relative to the size of the output buffers.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <new>
#include <string>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "geom/render_mesh.h"
#include "glint/gltf_import.h"

// --- Heap accounting: every operator new in this program goes through here -------------
namespace {
std::atomic<int64_t> g_live{0};
std::atomic<int64_t> g_peak{0};

void note_alloc(size_t n) {
    const int64_t live = g_live.fetch_add(static_cast<int64_t>(n)) + static_cast<int64_t>(n);
    int64_t peak = g_peak.load();
    while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
    }
}
}  // namespace

// The size is stored in a 16-byte header so delete can subtract it.
void* operator new(size_t n) {
    void* p = std::malloc(n + 16);
    if (!p) throw std::bad_alloc();
    *static_cast<size_t*>(p) = n;
    note_alloc(n);
    return static_cast<char*>(p) + 16;
}
void operator delete(void* p) noexcept {
    if (!p) return;
    char* base = static_cast<char*>(p) - 16;
    g_live.fetch_sub(static_cast<int64_t>(*reinterpret_cast<size_t*>(base)));
    std::free(base);
}
void operator delete(void* p, size_t) noexcept { operator delete(p); }

namespace glint {
namespace {

// Bytes held by the flattened output's per-vertex and index arrays.
size_t output_bytes(const FlatScene& f) {
    size_t bytes = 0;
    auto mesh_bytes = [](const RenderMesh& m) {
        size_t b = m.positions.capacity() * sizeof(vec3) + m.normals.capacity() * sizeof(vec3) +
                   m.tangents.capacity() * sizeof(vec4) + m.colors.capacity() * sizeof(vec4) +
                   m.indices.capacity() * sizeof(uint32_t);
        for (const auto& t : m.texcoords) b += t.capacity() * sizeof(vec2);
        return b;
    };
    for (const RenderMesh& m : f.baked) bytes += mesh_bytes(m);
    for (const RenderPrototype& p : f.prototypes)
        for (const RenderMesh& m : p.primitives) bytes += mesh_bytes(m);
    return bytes;
}

void run_pose(benchmark::State& state, const Scene& scene, float time_s) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism,
                                static_cast<size_t>(state.range(0)));
    size_t vertices = 0;
    for (const Mesh& m : scene.meshes)
        for (const Primitive& p : m.primitives) vertices += p.vertex_count();
    PoseOptions options;
    options.time_s = time_s;
    options.policy = TimePolicy::Loop;
    size_t out_bytes = 0;
    int64_t peak_growth = 0;
    for (auto _ : state) {
        const int64_t before = g_live.load();
        g_peak.store(before);
        Diagnostics d;
        const Pose pose = evaluate_pose(scene, options, d);
        FlatScene flat = flatten_scene(scene, pose, FlattenOptions{}, d);
        benchmark::DoNotOptimize(flat.bounds);
        peak_growth = std::max(peak_growth, g_peak.load() - before);
        out_bytes = output_bytes(flat);
        options.time_s += 0.01f;  // a new pose each time
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * vertices));
    state.counters["vertices"] = static_cast<double>(vertices);
    state.counters["output_MB"] = static_cast<double>(out_bytes) / 1e6;
    state.counters["peak_heap_MB"] = static_cast<double>(peak_growth) / 1e6;
    state.counters["peak_over_output"] =
        out_bytes ? static_cast<double>(peak_growth) / static_cast<double>(out_bytes) : 0.0;
}

void BM_PoseCesiumMan(benchmark::State& state) {
    static const std::string path =
        std::string(GLINT_SHARED_ASSETS) + "/CesiumMan/glTF-Binary/CesiumMan.glb";
    static Result<Scene> scene = [] {
        Diagnostics d;
        ImportOptions o;
        o.load_images = false;
        return import_gltf(path, o, d);
    }();
    if (!scene.ok()) {
        state.SkipWithError(("CesiumMan not loadable: " + scene.error().message).c_str());
        return;
    }
    run_pose(state, *scene, 0.8f);
}

// A 708 x 708 grid (501,264 vertices, 1,000,000+ triangles) in the XY plane bound to a
// chain of 32 joints along +Y; each vertex blends the 8 joints nearest its height.
Scene make_large_skinned_scene() {
    constexpr int kSide = 708;
    constexpr int kJoints = 32;
    Scene s;
    Primitive p;
    const size_t n = static_cast<size_t>(kSide) * kSide;
    p.positions.reserve(n);
    p.normals.assign(n, vec3(0, 0, 1));
    p.texcoords.assign(1, std::vector<vec2>());
    p.joints.assign(2, std::vector<uvec4>(n));
    p.weights.assign(2, std::vector<vec4>(n));
    for (int y = 0; y < kSide; ++y)
        for (int x = 0; x < kSide; ++x) {
            const float fx = static_cast<float>(x) / (kSide - 1);
            const float fy = static_cast<float>(y) / (kSide - 1);
            const size_t v = p.positions.size();
            p.positions.push_back(vec3(fx, 4.0f * fy, 0.0f));
            p.texcoords[0].push_back(vec2(fx, fy));
            const int j0 = std::min(static_cast<int>(fy * (kJoints - 8)), kJoints - 8);
            for (int s2 = 0; s2 < 2; ++s2) {
                p.joints[s2][v] = uvec4(j0 + 4 * s2, j0 + 4 * s2 + 1, j0 + 4 * s2 + 2,
                                        j0 + 4 * s2 + 3);
                p.weights[s2][v] = vec4(0.125f);
            }
        }
    for (int y = 0; y + 1 < kSide; ++y)
        for (int x = 0; x + 1 < kSide; ++x) {
            const uint32_t i = static_cast<uint32_t>(y * kSide + x);
            p.indices.insert(p.indices.end(),
                             {i, i + 1, i + kSide, i + 1, i + kSide + 1, i + kSide});
        }
    Mesh mesh;
    mesh.primitives.push_back(std::move(p));
    s.meshes.push_back(std::move(mesh));
    s.nodes.resize(1 + kJoints);
    s.nodes[0].mesh = 0;
    s.nodes[0].skin = 0;
    Skin skin;
    Animation anim;
    for (int j = 0; j < kJoints; ++j) {
        Node& node = s.nodes[1 + j];
        node.translation = vec3(0.0f, j == 0 ? 0.0f : 4.0f / kJoints, 0.0f);
        if (j + 1 < kJoints) node.children.push_back(2 + j);
        if (j > 0) node.parent = j;
        skin.joints.push_back(1 + j);
        mat4 inverse_bind(1.0f);
        inverse_bind[3] = vec4(0.0f, -4.0f * static_cast<float>(j) / kJoints, 0.0f, 1.0f);
        skin.inverse_bind_matrices.push_back(inverse_bind);
        // Each joint bends about Z, a little more over the clip.
        AnimationSampler sampler;
        sampler.components = 4;
        sampler.times = {0.0f, 1.0f};
        const float h = 0.05f;
        sampler.values = {0, 0, 0, 1, 0, 0, std::sin(h), std::cos(h)};
        anim.samplers.push_back(sampler);
        anim.channels.push_back({j, 1 + j, AnimationPath::Rotation});
    }
    anim.duration_s = 1.0f;
    s.skins.push_back(skin);
    s.animations.push_back(anim);
    s.scenes.push_back({"", {0, 1}});
    return s;
}

void BM_PoseLargeSkinned(benchmark::State& state) {
    static const Scene scene = make_large_skinned_scene();
    run_pose(state, scene, 0.3f);
}

BENCHMARK(BM_PoseCesiumMan)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PoseLargeSkinned)->Arg(1)->Arg(2)->ArgName("threads")->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace glint

BENCHMARK_MAIN();
