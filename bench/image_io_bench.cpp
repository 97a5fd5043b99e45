// Image I/O, display transform and diff costs: decoding DamagedHelmet's five 2048^2
// JPEG textures (part of `glint render` wall time), tone mapping, EXR/PNG writes and
// LDR-FLIP at 512x512. Run: build/bench/glint_image_io_bench.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>
#include <vector>

#include "glint/film.h"
#include "glint/gltf_import.h"
#include "glint/image_diff.h"
#include "glint/image_io.h"
#include "glint/process_memory.h"
#include "core/sha256.h"

namespace glint {
namespace {

// DamagedHelmet with its encoded images, imported once.
const Scene* helmet() {
    static const Scene* scene = [] {
        const std::string path = std::string(GLINT_SHARED_ASSETS) +
                                 "/DamagedHelmet/glTF-Binary/DamagedHelmet.glb";
        Diagnostics diagnostics;
        Result<Scene> imported = import_gltf(path, ImportOptions{}, diagnostics);
        return imported.ok() ? new Scene(std::move(imported).value()) : nullptr;
    }();
    return scene;
}

void BM_DecodeDamagedHelmetTextures(benchmark::State& state) {
    const Scene* source = helmet();
    if (!source) {
        state.SkipWithError("DamagedHelmet not available");
        return;
    }
    size_t pixels = 0;
    for (auto _ : state) {
        state.PauseTiming();
        Scene scene;
        scene.images = source->images;  // encoded bytes only
        state.ResumeTiming();
        Diagnostics diagnostics;
        decode_images(scene, ImageDecodeOptions{}, diagnostics);
        pixels = 0;
        for (const Image& image : scene.images) pixels += image.pixels.size() / 4;
        benchmark::DoNotOptimize(scene.images.data());
    }
    state.counters["images"] = double(source->images.size());
    state.counters["Mpixels"] = double(pixels) * 1e-6;
}
BENCHMARK(BM_DecodeDamagedHelmetTextures)->Unit(benchmark::kMillisecond)->UseRealTime();

// One of DamagedHelmet's five 2048^2 JPEGs at a time (image 1, metallic-roughness, is
// progressive): the per-image costs that bound how well the parallel decode can balance.
void BM_DecodeDamagedHelmetImage(benchmark::State& state) {
    const Scene* source = helmet();
    const auto index = static_cast<size_t>(state.range(0));
    if (!source || index >= source->images.size()) {
        state.SkipWithError("DamagedHelmet not available");
        return;
    }
    for (auto _ : state) {
        state.PauseTiming();
        Scene scene;
        scene.images = {source->images[index]};
        state.ResumeTiming();
        Diagnostics diagnostics;
        decode_images(scene, ImageDecodeOptions{}, diagnostics);
        benchmark::DoNotOptimize(scene.images.data());
    }
    state.counters["KiB_encoded"] = double(source->images[index].encoded.size()) / 1024.0;
}
BENCHMARK(BM_DecodeDamagedHelmetImage)->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime();

// SHA-256 of a DamagedHelmet-sized file (3.7 MB, in memory): what `glint thumb` pays
// before it loads each asset (to skip up-to-date outputs), with the SHA extensions
// (argument 1, where the CPU has them) and with the portable compression (0).
void BM_Sha256HelmetSized(benchmark::State& state) {
    const bool hardware = state.range(0) != 0;
    if (hardware && !Sha256::hardware_available()) {
        state.SkipWithError("this CPU has no SHA extensions");
        return;
    }
    std::vector<uint8_t> data(3773916);
    for (size_t i = 0; i < data.size(); ++i) data[i] = uint8_t(i * 2654435761u >> 24);
    for (auto _ : state) {
        Sha256 hasher(hardware);
        hasher.update(data.data(), data.size());
        benchmark::DoNotOptimize(hasher.finish());
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(data.size()));
}
BENCHMARK(BM_Sha256HelmetSized)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

FloatImage test_beauty(int w, int h, float phase) {
    FloatImage image(w, h, {"R", "G", "B", "A"});
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float v = 2.0f * float((x * 13 + y * 7 + int(phase)) % 64) / 63.0f;
            image.at(x, y, 0) = v;
            image.at(x, y, 1) = 0.5f * v;
            image.at(x, y, 2) = 0.25f * v;
            image.at(x, y, 3) = 1.0f;
        }
    return image;
}

void BM_TonemapNeutral512(benchmark::State& state) {
    const FloatImage beauty = test_beauty(512, 512, 0.0f);
    for (auto _ : state) {
        Result<std::vector<uint8_t>> rgba = tonemap_to_rgba8(beauty, ToneMapOptions{});
        benchmark::DoNotOptimize(rgba.ok());
    }
}
BENCHMARK(BM_TonemapNeutral512)->Unit(benchmark::kMillisecond);

void BM_Flip512(benchmark::State& state) {
    const FloatImage a = test_beauty(512, 512, 0.0f);
    const FloatImage b = test_beauty(512, 512, 3.0f);
    for (auto _ : state) {
        Result<FloatImage> flip = compute_flip(a, b, FlipOptions{});
        benchmark::DoNotOptimize(flip.ok());
    }
}
BENCHMARK(BM_Flip512)->Unit(benchmark::kMillisecond);

void BM_WriteFilmExr512(benchmark::State& state) {
    Film film(512, 512);
    FilmSample sample;
    sample.radiance = vec3(0.5f);
    sample.alpha = 1.0f;
    for (int y = 0; y < 512; ++y)
        for (int x = 0; x < 512; ++x) film.add_sample(x, y, sample);
    const FloatImage image = film.to_float_image();
    const std::string path =
        (std::filesystem::temp_directory_path() / "glint_bench_film.exr").string();
    for (auto _ : state) {
        Status s = write_exr(path, image, ImageMetadata{});
        benchmark::DoNotOptimize(s.ok());
    }
    std::filesystem::remove(path);
}
BENCHMARK(BM_WriteFilmExr512)->Unit(benchmark::kMillisecond);

void BM_WritePng512(benchmark::State& state) {
    const Result<std::vector<uint8_t>> rgba =
        tonemap_to_rgba8(test_beauty(512, 512, 0.0f), ToneMapOptions{});
    const std::string path =
        (std::filesystem::temp_directory_path() / "glint_bench_beauty.png").string();
    for (auto _ : state) {
        Status s = write_png(path, *rgba, 512, 512, ImageMetadata{});
        benchmark::DoNotOptimize(s.ok());
    }
    std::filesystem::remove(path);
}
BENCHMARK(BM_WritePng512)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace glint
int main(int argc, char** argv) {
    glint::configure_process_memory();  // as glint itself does
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
