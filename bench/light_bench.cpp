// Micro-benchmarks of the shading and light-sampling building blocks: environment
// importance-map build (1024 x 512 target: well under 50 ms), environment / BRDF / light
// sampler draws, texture lookups and the pixel sampler.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/rng.h"
#include "core/sampling.h"
#include "light/environment.h"
#include "light/light_sampler.h"
#include "material/bsdf.h"
#include "material/texture.h"

namespace glint {
namespace {

std::vector<float> random_map(int w, int h) {
    std::vector<float> rgb(static_cast<size_t>(w) * static_cast<size_t>(h) * 3u);
    Pcg32 rng(1);
    for (float& v : rgb) v = 10.0f * rng.next_float() * rng.next_float();
    return rgb;
}

void BM_EnvironmentBuild1024x512(benchmark::State& state) {
    const std::vector<float> rgb = random_map(1024, 512);
    for (auto _ : state) {
        Environment env = Environment::make_from_rgb(1024, 512, rgb, 0.3f, 1.0f);
        benchmark::DoNotOptimize(env.luminance_integral());
    }
    state.SetLabel("includes copying the 6 MB map");
}
BENCHMARK(BM_EnvironmentBuild1024x512)->Unit(benchmark::kMillisecond);

void BM_StudioEnvironmentBuild(benchmark::State& state) {
    for (auto _ : state) {
        Environment env = Environment::make_studio();
        benchmark::DoNotOptimize(env.luminance_integral());
    }
}
BENCHMARK(BM_StudioEnvironmentBuild)->Unit(benchmark::kMillisecond);

void BM_EnvironmentSample(benchmark::State& state) {
    const Environment env = Environment::make_from_rgb(1024, 512, random_map(1024, 512),
                                                       0.3f, 1.0f);
    Pcg32 rng(2);
    for (auto _ : state) {
        const EnvironmentSample s = env.sample(vec2(rng.next_float(), rng.next_float()));
        benchmark::DoNotOptimize(s.pdf);
    }
}
BENCHMARK(BM_EnvironmentSample);

void BM_EnvironmentPdf(benchmark::State& state) {
    const Environment env = Environment::make_from_rgb(1024, 512, random_map(1024, 512),
                                                       0.3f, 1.0f);
    Pcg32 rng(3);
    for (auto _ : state) {
        const vec3 d = sample_uniform_sphere(vec2(rng.next_float(), rng.next_float()));
        benchmark::DoNotOptimize(env.pdf(d));
    }
}
BENCHMARK(BM_EnvironmentPdf);

void BM_BsdfSample(benchmark::State& state) {
    const MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.8f, 0.6f, 0.4f), 0.3f, 0.5f);
    const vec3 wo = glm::normalize(vec3(0.3f, 0.2f, 0.9f));
    Pcg32 rng(4);
    for (auto _ : state) {
        const BsdfSample s =
            sample_bsdf(b, wo, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
        benchmark::DoNotOptimize(s.weight);
    }
}
BENCHMARK(BM_BsdfSample);

void BM_BsdfEvalAndPdf(benchmark::State& state) {
    const MetalRoughBsdf b = make_metal_rough_bsdf(vec3(0.8f, 0.6f, 0.4f), 0.3f, 0.5f);
    const vec3 wo = glm::normalize(vec3(0.3f, 0.2f, 0.9f));
    Pcg32 rng(5);
    for (auto _ : state) {
        const vec3 wi = sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float()));
        benchmark::DoNotOptimize(eval_bsdf(b, wo, wi));
        benchmark::DoNotOptimize(pdf_bsdf(b, wo, wi));
    }
}
BENCHMARK(BM_BsdfEvalAndPdf);

void BM_PixelSampler2D(benchmark::State& state) {
    uint32_t i = 0;
    for (auto _ : state) {
        PixelSampler s(i & 511u, i >> 9, i & 63u, 7);
        benchmark::DoNotOptimize(s.next_2d());
        ++i;
    }
}
BENCHMARK(BM_PixelSampler2D);

void BM_TextureBilinearSrgb(benchmark::State& state) {
    Image img;
    img.width = img.height = 1024;
    img.pixels.resize(1024u * 1024u * 4u);
    Pcg32 rng(6);
    for (auto& p : img.pixels) p = static_cast<uint8_t>(rng.next_u32());
    for (auto _ : state) {
        const vec2 uv(rng.next_float(), rng.next_float());
        benchmark::DoNotOptimize(sample_image(img, WrapMode::Repeat, WrapMode::Repeat, false,
                                              uv, ColorSpace::Srgb));
    }
}
BENCHMARK(BM_TextureBilinearSrgb);

void BM_LightSamplerSample100kTriangles(benchmark::State& state) {
    Scene scene;
    Material m;
    m.emissive_factor = vec3(1.0f);
    scene.materials.push_back(m);
    std::vector<EmissiveTriangle> tris(100000);
    Pcg32 rng(7);
    for (auto& t : tris) {
        const vec3 o(rng.next_float(), rng.next_float(), rng.next_float());
        t.p0 = o;
        t.p1 = o + vec3(0.01f * rng.next_float(), 0, 0);
        t.p2 = o + vec3(0, 0, 0.01f * rng.next_float());
        t.material = 0;
    }
    const Environment env = Environment::make_studio();
    LightSampler ls;
    Bounds3 b;
    b.extend(vec3(0.0f));
    b.extend(vec3(1.0f));
    ls.build(scene, &env, {}, tris, b);
    for (auto _ : state) {
        const LightSample s = ls.sample(vec3(0.5f, -1.0f, 0.5f), rng.next_float(),
                                        vec2(rng.next_float(), rng.next_float()));
        benchmark::DoNotOptimize(s.pdf);
    }
}
BENCHMARK(BM_LightSamplerSample100kTriangles);

}  // namespace
}  // namespace glint

BENCHMARK_MAIN();
