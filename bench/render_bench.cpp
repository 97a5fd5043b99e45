// glint's own throughput on DamagedHelmet: path segments and samples per second of
// render_frame at 512 x 512 on 2 threads under a uniform white environment (the
// issue's reference setting). Compare with raytrace_bench's raw Embree figures on the
// same scene (scripts/bench.sh runs both and prints the ratio).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <string>

#include "glint/gltf_import.h"
#include "glint/image_io.h"
#include "glint/pose.h"
#include "glint/process_memory.h"
#include "glint/render.h"

namespace glint {
namespace {

constexpr int kThreads = 2;

struct Asset {
    Scene scene;
    Pose pose;
    bool ok = false;
};

const Asset& helmet() {
    static Asset asset = [] {
        Asset a;
        Diagnostics d;
        Result<Scene> s = import_gltf(
            std::string(GLINT_SHARED_ASSETS) + "/DamagedHelmet/glTF-Binary/DamagedHelmet.glb",
            ImportOptions{}, d);
        if (!s) return a;
        a.scene = std::move(*s);
        decode_images(a.scene, ImageDecodeOptions{}, d);
        PoseOptions rest;
        rest.animation = kRestPose;
        a.pose = evaluate_pose(a.scene, rest, d);
        a.ok = true;
        return a;
    }();
    return asset;
}

void render(benchmark::State& state, uint32_t spp, int size) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, kThreads);
    const Asset& a = helmet();
    if (!a.ok) {
        state.SkipWithError("DamagedHelmet not found beside the source tree");
        return;
    }
    RenderSettings settings;
    settings.width = settings.height = size;
    settings.spp = spp;
    settings.threads = kThreads;
    settings.environment.mode = EnvironmentMode::Uniform;
    settings.environment.color = vec3(1.0f);
    uint64_t segments = 0, culled = 0, shadow = 0, samples = 0;
    double render_s = 0.0;
    for (auto _ : state) {
        Diagnostics d;
        Result<RenderResult> r = render_frame(a.scene, a.pose, settings, d);
        if (!r) {
            state.SkipWithError(r.error().message.c_str());
            return;
        }
        segments += r->stats.path_segments;
        culled += r->stats.culled_camera_rays;
        shadow += r->stats.shadow_rays;
        samples += r->stats.camera_samples;
        render_s += r->stats.render_s;
    }
    // Traced segments only; camera rays of pixels outside every triangle's projection
    // are resolved without tracing (render/camera_coverage.h) and counted apart.
    state.counters["segments/s"] = static_cast<double>(segments) / render_s;
    state.counters["culled/s"] = static_cast<double>(culled) / render_s;
    state.counters["rays/s"] = static_cast<double>(segments + shadow) / render_s;
    state.counters["samples/s"] = static_cast<double>(samples) / render_s;
    state.counters["render_s"] = render_s / static_cast<double>(state.iterations());
}

}  // namespace
}  // namespace glint

int main(int argc, char** argv) {
    glint::configure_process_memory();  // as glint itself does
    benchmark::RegisterBenchmark("render/helmet_512_64spp",
                                 [](benchmark::State& s) { glint::render(s, 64, 512); })
        ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
    benchmark::RegisterBenchmark("render/helmet_256_16spp",
                                 [](benchmark::State& s) { glint::render(s, 16, 256); })
        ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
