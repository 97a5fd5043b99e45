// Render tests with answers known in closed form or by symmetry: the white furnace,
// NEE+MIS against BSDF-only sampling, determinism across thread counts and seeds, alpha
// MASK/BLEND coverage and shadows, and the documented equirectangular mapping. Every
// tolerance is derived from the film's own per-pixel variance (variance.Y, samples.N).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <vector>

#include "glint/pose.h"
#include "glint/render.h"
#include "material/bsdf.h"
#include "render/test_scenes.h"

namespace glint {
namespace {

using test::make_material;
using test::make_quad;
using test::make_uv_sphere;
using test::SceneBuilder;

// Rec. 709 luminance, the quantity whose per-sample variance the film records.
double luminance(double r, double g, double b) {
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

// The film's channels of one pixel, looked up by name.
struct Channels {
    int r, g, b, a, nx, ny, nz, var, n;
    explicit Channels(const FloatImage& im)
        : r(im.find_channel("R")), g(im.find_channel("G")), b(im.find_channel("B")),
          a(im.find_channel("A")), nx(im.find_channel("normal.X")),
          ny(im.find_channel("normal.Y")), nz(im.find_channel("normal.Z")),
          var(im.find_channel("variance.Y")), n(im.find_channel("samples.N")) {}
    bool complete() const {
        return r >= 0 && g >= 0 && b >= 0 && a >= 0 && nx >= 0 && ny >= 0 && nz >= 0 &&
               var >= 0 && n >= 0;
    }
};

RenderResult render_or_die(const Scene& scene, const RenderSettings& settings) {
    Diagnostics diagnostics;
    PoseOptions pose_options;
    pose_options.animation = kRestPose;
    const Pose pose = evaluate_pose(scene, pose_options, diagnostics);
    Result<RenderResult> r = render_frame(scene, pose, settings, diagnostics);
    if (!r) {
        ADD_FAILURE() << "render_frame failed: " << r.error().message;
        return {};
    }
    EXPECT_EQ(r->stats.dropped_samples, 0u);
    return std::move(*r);
}

RenderSettings look_at(int size, uint32_t spp, const vec3& from, const vec3& to, float fov_deg,
                       const vec3& up = vec3(0.0f, 1.0f, 0.0f)) {
    RenderSettings s;
    s.width = size;
    s.height = size;
    s.spp = spp;
    s.seed = 7;
    s.threads = 2;
    s.camera.mode = CameraMode::LookAt;
    s.camera.position = from;
    s.camera.target = to;
    s.camera.up = up;
    s.camera.yfov_deg = fov_deg;
    return s;
}

// A mean over a set of pixels and its standard error. Pixels are independent estimates
// (seeded per pixel), so the variance of the mean is sum(var_i / n_i) / K^2.
struct Estimate {
    double mean = 0.0;
    double stderr_ = 0.0;
    size_t pixels = 0;
};

template <typename Select, typename Value>
Estimate region_mean(const FloatImage& im, Select select, Value value) {
    const Channels c(im);
    double sum = 0.0, var_sum = 0.0;
    size_t k = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            if (!select(x, y)) continue;
            sum += value(x, y);
            var_sum += static_cast<double>(im.at(x, y, c.var)) / im.at(x, y, c.n);
            ++k;
        }
    Estimate e;
    e.pixels = k;
    if (k == 0) return e;
    e.mean = sum / static_cast<double>(k);
    e.stderr_ = std::sqrt(var_sum) / static_cast<double>(k);
    return e;
}

double pixel_luminance(const FloatImage& im, const Channels& c, int x, int y) {
    return luminance(im.at(x, y, c.r), im.at(x, y, c.g), im.at(x, y, c.b));
}

// ---------------------------------------------------------------------------------------
// White furnace

// Directional albedo E(mu) = integral of f(wo, wi) cos(theta_i) over the hemisphere, by a
// midpoint rule in (theta_i, phi_i), for wo at cos(theta_o) = mu. This is what a convex
// object under a uniform unit environment must show: every reflected ray escapes (a
// convex surface cannot see itself), so one bounce carries all of it. eval_bsdf itself is
// checked against an independent transcription of glTF 2.0 Appendix B in bsdf_test; here
// it only supplies the target for the integrator, environment sampling and MIS.
// With `sphere`, over the whole sphere with |cos(theta_i)| (reflected plus transmitted).
double directional_albedo(const MetalRoughBsdf& b, double mu, bool sphere = false) {
    const double sin_o = std::sqrt(std::max(0.0, 1.0 - mu * mu));
    const vec3 wo(static_cast<float>(sin_o), 0.0f, static_cast<float>(mu));
    // 400 x 400 cells per hemisphere: the narrowest lobe used (roughness 0.5, GGX alpha
    // 0.25) spans tens of cells, so the midpoint rule is accurate to well below 1e-4
    // (doubling the grid changes the result by less than that).
    const int kTheta = sphere ? 800 : 400;
    constexpr int kPhi = 400;
    const double dt = (sphere ? kPi : 0.5 * kPi) / kTheta, dp = 2.0 * kPi / kPhi;
    double sum = 0.0;
    for (int i = 0; i < kTheta; ++i) {
        const double t = (i + 0.5) * dt;
        for (int j = 0; j < kPhi; ++j) {
            const double p = (j + 0.5) * dp;
            const vec3 wi(static_cast<float>(std::sin(t) * std::cos(p)),
                          static_cast<float>(std::sin(t) * std::sin(p)),
                          static_cast<float>(std::cos(t)));
            sum += static_cast<double>(eval_bsdf(b, wo, wi).x) * std::fabs(std::cos(t)) *
                   std::sin(t);
        }
    }
    return sum * dt * dp;
}

struct FurnaceResult {
    Estimate excess;    // mean of (pixel luminance - E(mu)) over the tested pixels
    Estimate value;     // mean pixel luminance over the same pixels
    double e_min = 0.0, e_max = 0.0;  // range of E(mu) over those pixels
    size_t pixels_over = 0;           // pixels above 1 by more than 4 of their sigma
};

// A unit sphere seen from (0, 0, 4) under a uniform white environment. Tested pixels:
// fully covered (A = 1, no silhouette) and with the view within `max_view_deg` of the
// normal. The view angle comes from the first-hit normal AOV: on a unit sphere at the
// origin the hit point is the normal.
FurnaceResult run_furnace(float metallic, float roughness, float max_view_deg,
                          const FloatImage* map = nullptr) {
    SceneBuilder b;
    // 128 x 64 segments: faces span 2.8 degrees, so shading and geometric normals differ
    // by at most ~2 degrees (0.035 rad) at face corners.
    b.add_mesh(make_uv_sphere(1.0f, 128, 64,
                              b.add_material(make_material(vec4(1.0f), metallic, roughness))));
    const vec3 eye(0.0f, 0.0f, 4.0f);
    RenderSettings s = look_at(64, 64, eye, vec3(0.0f), 32.0f);
    s.environment.mode = EnvironmentMode::Uniform;
    s.environment.color = vec3(1.0f);
    if (map) {
        s.environment.mode = EnvironmentMode::Map;
        s.environment.map = map;
    }
    s.max_bounces = 64;  // Russian roulette stays on (after 3 bounces)
    const RenderResult r = render_or_die(b.scene, s);
    FurnaceResult out;
    const FloatImage& im = r.image;
    const Channels c(im);
    if (im.empty() || !c.complete()) {
        ADD_FAILURE() << "film channels missing";
        return out;
    }

    // E(mu) on a table over [cos(max_view), 1], linearly interpolated (E is smooth in mu;
    // 65 nodes keep the interpolation error below 1e-5).
    const MetalRoughBsdf bsdf = make_metal_rough_bsdf(vec3(1.0f), metallic, roughness);
    const double mu0 = std::cos(max_view_deg * kPi / 180.0);
    constexpr int kNodes = 65;
    std::vector<double> table(kNodes);
    for (int i = 0; i < kNodes; ++i)
        table[static_cast<size_t>(i)] = directional_albedo(bsdf, mu0 + (1.0 - mu0) * i / (kNodes - 1));
    auto albedo_at = [&](double mu) {
        const double f = std::clamp((mu - mu0) / (1.0 - mu0), 0.0, 1.0) * (kNodes - 1);
        const int i = std::min(kNodes - 2, static_cast<int>(f));
        const double t = f - i;
        return (1.0 - t) * table[static_cast<size_t>(i)] + t * table[static_cast<size_t>(i) + 1];
    };
    auto view_cos = [&](int x, int y) {
        const vec3 n = glm::normalize(vec3(im.at(x, y, c.nx), im.at(x, y, c.ny), im.at(x, y, c.nz)));
        return static_cast<double>(glm::dot(n, glm::normalize(eye - n)));
    };
    auto selected = [&](int x, int y) { return im.at(x, y, c.a) == 1.0f && view_cos(x, y) >= mu0; };

    out.value = region_mean(im, selected, [&](int x, int y) { return pixel_luminance(im, c, x, y); });
    out.excess = region_mean(im, selected, [&](int x, int y) {
        return pixel_luminance(im, c, x, y) - albedo_at(view_cos(x, y));
    });
    out.e_min = *std::min_element(table.begin(), table.end());
    out.e_max = *std::max_element(table.begin(), table.end());
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            if (im.at(x, y, c.a) != 1.0f) continue;
            const double sigma = std::sqrt(static_cast<double>(im.at(x, y, c.var)) / im.at(x, y, c.n));
            if (pixel_luminance(im, c, x, y) > 1.0 + 4.0 * sigma + 1e-3) ++out.pixels_over;
        }
    // White in, white out: the channels agree (up to float summation order).
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            EXPECT_NEAR(im.at(x, y, c.r), im.at(x, y, c.g), 1e-5f) << x << "," << y;
            EXPECT_NEAR(im.at(x, y, c.r), im.at(x, y, c.b), 1e-5f) << x << "," << y;
        }
    std::printf("furnace metallic %.1f roughness %.2f: %zu pixels, mean %.5f +- %.5f, "
                "E in [%.5f, %.5f], mean - E = %.5f +- %.5f, pixels over 1: %zu\n",
                metallic, roughness, out.value.pixels, out.value.mean, out.value.stderr_,
                out.e_min, out.e_max, out.excess.mean, out.excess.stderr_, out.pixels_over);
    return out;
}

// Systematic allowance for the furnace, beyond the statistical 4 sigma:
//  - smooth normals on a tessellated sphere: directions inside the shading hemisphere
//    but below the face are dropped (no light leaks); for a tilt theta that loses a
//    cosine-weighted share of theta^2 / 4, i.e. 3e-4 at the 0.035 rad corner tilt;
//  - E(mu) is evaluated at the pixel-centre view angle while pixels average over their
//    footprint (second order in the ~1 degree pixel size: < 1e-5).
// 1e-3 covers both with a factor of ~3.
constexpr double kFurnaceBias = 1e-3;

TEST(WhiteFurnace, RoughWhiteDielectricMatchesAppendixBAlbedo) {
    // glTF 2.0 has no pure Lambertian: metallic 0, roughness 1, base colour 1 is the
    // closest, a Lambert base under a 4% (f0 = 0.04) Fresnel-weighted GGX layer (Appendix
    // B, fresnel_mix). Its albedo E(mu) is not exactly 1: expected value = E(mu) from the
    // quadrature (0.98-1.0 over the tested views), within 4 sigma + kFurnaceBias; and the
    // sphere converges to the environment value 1 within the model's own deficit 1 - E.
    const FurnaceResult f = run_furnace(0.0f, 1.0f, 60.0f);
    ASSERT_GT(f.value.pixels, 500u);
    EXPECT_LT(std::fabs(f.excess.mean), 4.0 * f.excess.stderr_ + kFurnaceBias);
    EXPECT_LE(f.value.mean, 1.0 + 4.0 * f.value.stderr_ + kFurnaceBias);
    EXPECT_GE(f.value.mean, f.e_min - 4.0 * f.value.stderr_ - kFurnaceBias);
    EXPECT_GT(f.e_min, 0.95);  // the model's deficit is a few percent at most here
}

// The same furnace lit by a map whose texels are all 1: the environment is the same
// function, reached through the map's paths instead (importance sampling by cells, the
// escaped ray's texel located before the ray is traced, light chosen before shading).
TEST(WhiteFurnace, ConstantMapLightsLikeTheUniformEnvironment) {
    FloatImage map(1024, 512, {"R", "G", "B"});  // 4 x 4 texel cells
    std::fill(map.data.begin(), map.data.end(), 1.0f);
    const FurnaceResult f = run_furnace(0.0f, 1.0f, 60.0f, &map);
    ASSERT_GT(f.value.pixels, 500u);
    EXPECT_LT(std::fabs(f.excess.mean), 4.0 * f.excess.stderr_ + kFurnaceBias);
    EXPECT_LE(f.value.mean, 1.0 + 4.0 * f.value.stderr_ + kFurnaceBias);
    EXPECT_GE(f.value.mean, f.e_min - 4.0 * f.value.stderr_ - kFurnaceBias);
}

TEST(WhiteFurnace, SmootherWhiteDielectricAtMostEnvironment) {
    // Roughness 0.5: the spec's BRDF gains energy toward grazing views of smoother
    // dielectrics (bsdf.h). Expected value: E(mu) per pixel (0.996-1.011 over views
    // within 60 degrees); the sphere's mean must match it and stay <= 1 + noise.
    const FurnaceResult f = run_furnace(0.0f, 0.5f, 60.0f);
    ASSERT_GT(f.value.pixels, 500u);
    // The model itself exceeds 1 by up to ~1.1% near 60 degrees (fresnel_mix), so the
    // per-view albedo is allowed 2%; the sphere's mean over the views stays below 1.
    EXPECT_LE(f.e_max, 1.02);
    EXPECT_LT(std::fabs(f.excess.mean), 4.0 * f.excess.stderr_ + kFurnaceBias);
    EXPECT_LE(f.value.mean, 1.0 + 4.0 * f.value.stderr_ + kFurnaceBias);
    EXPECT_GT(f.value.mean, 0.9);
}

TEST(WhiteFurnace, WhiteMetalNeverExceedsEnvironment) {
    // A white metal reflects at most what it receives (single-scattering GGX only loses
    // energy). Every fully covered pixel, silhouettes included, stays below 1 + 4 sigma;
    // a Gaussian exceeds 4 sigma with probability 3e-5, so with ~1500 pixels even one
    // such pixel would be a 20x surprise: we allow 2 for heavier-than-Gaussian tails.
    for (float roughness : {0.2f, 0.6f, 1.0f}) {
        const FurnaceResult f = run_furnace(1.0f, roughness, 60.0f);
        ASSERT_GT(f.value.pixels, 500u);
        EXPECT_LE(f.value.mean, 1.0 + 4.0 * f.value.stderr_ + kFurnaceBias) << roughness;
        EXPECT_LE(f.e_max, 1.0 + 1e-4) << roughness;
        EXPECT_LT(std::fabs(f.excess.mean), 4.0 * f.excess.stderr_ + kFurnaceBias) << roughness;
        EXPECT_LE(f.pixels_over, 2u) << roughness;
    }
}

// ---------------------------------------------------------------------------------------
// NEE + MIS against BSDF sampling only

// An equirectangular sky: a gradient brighter toward +Y plus a broad warm "sun" disc of
// 20 degrees radius, 20x brighter, so that environment importance sampling matters.
FloatImage make_sky_map(int w, int h) {
    FloatImage map(w, h, {"R", "G", "B"});
    const vec3 sun = glm::normalize(vec3(0.6f, 0.6f, -0.5f));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            // Inverse of the documented mapping: u = 0.5 + atan2(dx, -dz) / 2pi, v = acos(dy) / pi.
            const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(w);
            const float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(h);
            const float phi = (u - 0.5f) * 2.0f * kPi, theta = v * kPi;
            const vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), -std::sin(theta) * std::cos(phi));
            vec3 c = vec3(0.15f, 0.2f, 0.3f) * (1.0f + std::max(0.0f, d.y));
            if (glm::dot(d, sun) > std::cos(20.0f * kPi / 180.0f)) c += vec3(6.0f, 5.0f, 3.5f);
            for (int ch = 0; ch < 3; ++ch) map.at(x, y, ch) = c[ch];
        }
    return map;
}

// A glossy sphere on a rough floor under an emissive quad (facing down) and the sky.
Scene make_mis_scene() {
    SceneBuilder b;
    b.add_mesh(make_quad(vec3(0.0f), vec3(3, 0, 0), vec3(0, 0, -3),
                         b.add_material(make_material(vec4(0.8f, 0.8f, 0.8f, 1.0f), 0.0f, 0.8f))));
    b.add_mesh(make_uv_sphere(0.5f, 64, 32,
                              b.add_material(make_material(vec4(0.9f, 0.5f, 0.2f, 1.0f), 0.3f, 0.3f))),
               vec3(0.0f, 0.5f, 0.0f));
    Material emitter = make_material(vec4(0.0f, 0.0f, 0.0f, 1.0f), 0.0f, 1.0f);
    emitter.emissive_factor = vec3(1.0f, 0.9f, 0.8f);
    emitter.emissive_strength = 8.0f;
    b.add_mesh(make_quad(vec3(-0.8f, 2.0f, 0.5f), vec3(0.5f, 0, 0), vec3(0, 0, 0.5f),
                         b.add_material(emitter)));
    return std::move(b.scene);
}

// Renders `s` with next-event estimation and with BSDF sampling alone (another seed) and
// checks that they agree over the image and in 4 x 4 blocks (48 x 48 images), and that
// light sampling made the image less noisy.
void expect_nee_matches_bsdf_only(const Scene& scene, RenderSettings s, const char* label) {
    const RenderResult nee = render_or_die(scene, s);
    s.next_event_estimation = false;
    s.seed = 8;  // independent samples, so that the two estimates' errors add in quadrature
    const RenderResult bsdf = render_or_die(scene, s);
    ASSERT_FALSE(nee.image.empty());
    ASSERT_FALSE(bsdf.image.empty());
    const Channels c(nee.image);
    ASSERT_TRUE(c.complete());
    EXPECT_GT(nee.stats.shadow_rays, 0u) << label;

    // Whole image and 4 x 4 blocks of 12 x 12 pixels (17 tests: 4 sigma keeps the chance
    // of any false alarm near 1e-3 while a few-percent bias anywhere shows).
    auto compare = [&](int x0, int y0, int x1, int y1, const char* what) {
        auto in = [&](int x, int y) { return x >= x0 && x < x1 && y >= y0 && y < y1; };
        const Estimate a = region_mean(nee.image, in, [&](int x, int y) { return pixel_luminance(nee.image, c, x, y); });
        const Estimate b = region_mean(bsdf.image, in, [&](int x, int y) { return pixel_luminance(bsdf.image, c, x, y); });
        const double se = std::hypot(a.stderr_, b.stderr_);
        EXPECT_LE(std::fabs(a.mean - b.mean), 4.0 * se)
            << label << ", " << what << " [" << x0 << "," << y0 << ")-(" << x1 << "," << y1
            << "): NEE " << a.mean << " +- " << a.stderr_ << ", BSDF only " << b.mean << " +- "
            << b.stderr_;
        return std::make_pair(a, b);
    };
    const auto [a, b] = compare(0, 0, 48, 48, "image");
    std::printf("MIS (%s): NEE+MIS mean %.5f +- %.5f, BSDF-only mean %.5f +- %.5f (z = %.2f)\n",
                label, a.mean, a.stderr_, b.mean, b.stderr_,
                (a.mean - b.mean) / std::hypot(a.stderr_, b.stderr_));
    // NEE is the point of the exercise: it must be less noisy here.
    EXPECT_LT(a.stderr_, b.stderr_) << label;
    for (int by = 0; by < 4; ++by)
        for (int bx = 0; bx < 4; ++bx) compare(bx * 12, by * 12, bx * 12 + 12, by * 12 + 12, "block");
}

TEST(Mis, NeeAndBsdfOnlyConvergeToTheSameMean) {
    const Scene scene = make_mis_scene();
    const FloatImage sky = make_sky_map(128, 64);
    RenderSettings s = look_at(48, 512, vec3(0.0f, 2.0f, 4.0f), vec3(0.0f, 0.4f, 0.0f), 45.0f);
    s.environment.mode = EnvironmentMode::Map;
    s.environment.map = &sky;
    s.max_bounces = 8;
    expect_nee_matches_bsdf_only(scene, s, "sky map");
}

// Under a uniform environment with more than 10x its power (LightSampler::build), the
// quad is sampled at only a share of the vertices (here 61%: its pi x 7.31 = 23 W against
// a tenth of the environment's pi r^2 x 4 pi x 0.5 = 375 W, r = 4.36 m) and weighted for
// it: still the same mean, and still less noise than BSDF sampling alone.
TEST(Mis, MinorLightsBesideAUniformEnvironmentStayUnbiased) {
    const Scene scene = make_mis_scene();
    RenderSettings s = look_at(48, 512, vec3(0.0f, 2.0f, 4.0f), vec3(0.0f, 0.4f, 0.0f), 45.0f);
    s.environment.mode = EnvironmentMode::Uniform;
    s.environment.color = vec3(0.5f);
    s.max_bounces = 8;
    expect_nee_matches_bsdf_only(scene, s, "uniform 0.5");
    // The share is in effect: a tenth of the radiance makes the quad a major light again,
    // sampled at every vertex (the paths are the same: roulette follows the throughput).
    RenderSettings small = s;
    small.spp = 64;
    const RenderResult minor = render_or_die(scene, small);
    small.environment.color = vec3(0.05f);
    const RenderResult major = render_or_die(scene, small);
    EXPECT_LT(minor.stats.shadow_rays * 10, major.stats.shadow_rays * 7);
    EXPECT_GT(minor.stats.shadow_rays * 10, major.stats.shadow_rays * 5);
}

// KHR_materials_clearcoat dims emission by the coat at the emitting point, seen from the
// receiver. Light sampling must dim it as the path loop does, or the floor under a coated
// lamp differs between the two estimators (z = 19 when light samples are left
// undimmed). The coat's normal map tilts it by up to 74 degrees in four directions, and
// the second lamp is placed mirrored and turned. The point-by-point agreement of light
// samples and hits under such placements is Accel.CoatedEmitterLightSamplesShadeLikeHits.
TEST(Mis, CoatedEmitterLightsAlikeWithAndWithoutLightSampling) {
    SceneBuilder b;
    b.add_mesh(make_quad(vec3(0.0f), vec3(3, 0, 0), vec3(0, 0, -3),
                         b.add_material(make_material(vec4(0.8f), 0.0f, 1.0f))));
    Image tilt;
    tilt.width = tilt.height = 2;
    tilt.pixels = {240, 128, 160, 255, 128, 240, 160, 255,  //
                   30, 128, 200, 255, 128, 20, 200, 255};
    b.scene.images.push_back(tilt);
    Texture map;
    map.image = 0;
    b.scene.textures.push_back(map);
    Material lamp = make_material(vec4(0.0f, 0.0f, 0.0f, 1.0f), 0.0f, 1.0f);
    lamp.emissive_factor = vec3(1.0f, 0.9f, 0.8f);
    lamp.emissive_strength = 6.0f;
    lamp.clearcoat_factor = 1.0f;
    lamp.clearcoat_normal_texture.texture = 0;
    const int32_t coated = b.add_material(lamp);
    b.add_mesh(make_quad(vec3(0.0f), vec3(0.5f, 0, 0), vec3(0, 0, 0.5f), coated),
               vec3(-0.6f, 1.2f, 0.0f));
    Mesh mirrored;
    mirrored.primitives.push_back(
        make_quad(vec3(0.0f), vec3(0.5f, 0, 0), vec3(0, 0, 0.5f), coated));
    b.scene.meshes.push_back(std::move(mirrored));
    Node node;
    node.mesh = static_cast<int32_t>(b.scene.meshes.size()) - 1;
    node.translation = vec3(0.7f, 1.1f, 0.1f);
    node.rotation = glm::angleAxis(0.5f, vec3(0.0f, 1.0f, 0.0f));
    node.scale = vec3(-1.0f, 1.0f, 1.0f);
    b.add_node(std::move(node));
    RenderSettings s = look_at(48, 512, vec3(0.0f, 2.0f, 4.0f), vec3(0.0f, 0.4f, 0.0f), 45.0f);
    s.environment.mode = EnvironmentMode::None;
    s.max_bounces = 8;
    expect_nee_matches_bsdf_only(b.scene, s, "coated lamp");
}

// ---------------------------------------------------------------------------------------
// Determinism

bool bit_identical(const FloatImage& a, const FloatImage& b) {
    return a.width == b.width && a.height == b.height && a.channels == b.channels &&
           a.data.size() == b.data.size() &&
           std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0;
}

TEST(Determinism, ThreadCountAndRepeatedRunsGiveBitIdenticalImages) {
    Scene scene = make_mis_scene();
    // Add a BLEND quad so that stochastic transparency takes part too.
    SceneBuilder extra;
    Material glass = make_material(vec4(0.2f, 0.6f, 0.9f, 0.5f), 0.0f, 0.4f);
    glass.alpha_mode = AlphaMode::Blend;
    glass.double_sided = true;
    scene.materials.push_back(glass);
    Mesh mesh;
    mesh.primitives.push_back(make_quad(vec3(0.6f, 0.6f, 0.8f), vec3(0.4f, 0, 0), vec3(0, 0.4f, 0),
                                        static_cast<int32_t>(scene.materials.size() - 1)));
    scene.meshes.push_back(mesh);
    Node node;
    node.mesh = static_cast<int32_t>(scene.meshes.size() - 1);
    scene.nodes.push_back(node);
    scene.scenes[0].nodes.push_back(static_cast<int32_t>(scene.nodes.size() - 1));

    const FloatImage sky = make_sky_map(64, 32);
    RenderSettings s = look_at(40, 16, vec3(0.0f, 2.0f, 4.0f), vec3(0.0f, 0.4f, 0.0f), 45.0f);
    s.environment.mode = EnvironmentMode::Map;
    s.environment.map = &sky;
    s.threads = 1;
    const RenderResult one = render_or_die(scene, s);
    s.threads = 2;
    const RenderResult two = render_or_die(scene, s);
    const RenderResult two_again = render_or_die(scene, s);
    s.seed += 1;
    const RenderResult other_seed = render_or_die(scene, s);
    ASSERT_FALSE(one.image.empty());
    EXPECT_TRUE(bit_identical(one.image, two.image)) << "1 vs 2 threads";
    EXPECT_TRUE(bit_identical(two.image, two_again.image)) << "two runs, same seed";
    EXPECT_FALSE(bit_identical(two.image, other_seed.image)) << "a new seed must change the noise";
    // Every channel takes part, AOVs and statistics included.
    EXPECT_EQ(one.image.channel_count(), 13);
}

// Camera-ray culling (render/camera_coverage.h) must not change a bit: with it on and
// off, every film channel, the recorded background and the adaptive stops agree, on a
// framed object (empty pixels around it) with a BLEND surface and an environment map.
TEST(Determinism, CameraRayCullingChangesNoBit) {
    SceneBuilder b;
    const int32_t red = b.add_material(make_material(vec4(0.8f, 0.2f, 0.2f, 1.0f), 0.0f, 0.5f));
    Material glass = make_material(vec4(0.2f, 0.6f, 0.9f, 0.5f), 0.0f, 0.4f);
    glass.alpha_mode = AlphaMode::Blend;
    glass.double_sided = true;
    const int32_t blend = b.add_material(glass);
    b.add_mesh(make_uv_sphere(0.5f, 24, 12, red));
    b.add_mesh(make_quad(vec3(0.6f, 0.3f, 0.4f), vec3(0.3f, 0, 0), vec3(0, 0.3f, 0), blend));
    const FloatImage sky = make_sky_map(64, 32);
    RenderSettings s = look_at(48, 16, vec3(0.0f, 0.5f, 4.0f), vec3(0.0f), 45.0f);
    s.environment.mode = EnvironmentMode::Map;
    s.environment.map = &sky;
    for (const bool background : {false, true})
        for (const float threshold : {0.0f, 0.05f}) {
            s.record_background = background;
            s.noise_threshold = threshold;
            s.spp = threshold > 0.0f ? 64 : 16;
            s.camera_ray_culling = true;
            const RenderResult on = render_or_die(b.scene, s);
            s.camera_ray_culling = false;
            const RenderResult off = render_or_die(b.scene, s);
            ASSERT_FALSE(on.image.empty());
            EXPECT_TRUE(bit_identical(on.image, off.image))
                << "background " << background << " threshold " << threshold;
            if (background) {
                EXPECT_TRUE(bit_identical(on.background, off.background));
            }
            EXPECT_GT(on.stats.culled_camera_rays, 0u);
            EXPECT_EQ(off.stats.culled_camera_rays, 0u);
        }
}

// Issue 7: the time budget and adaptive sampling trade time for quality but stay
// deterministic. A budgeted render picks its sample count from timing; rendering that
// count without a budget must give the same image bit for bit (the samples, their
// order per pixel and the film sums are the same). Adaptive stops depend only on each
// pixel's own samples, so thread count and repetition change nothing.
TEST(Determinism, TimeBudgetEqualsFixedSppAtTheCountItChose) {
    const Scene scene = make_mis_scene();
    RenderSettings s = look_at(32, 4096, vec3(0.0f, 2.0f, 4.0f), vec3(0.0f, 0.4f, 0.0f), 45.0f);
    s.threads = 2;
    s.time_budget_s = 0.3f;
    const RenderResult budgeted = render_or_die(scene, s);
    const uint32_t n = budgeted.stats.spp_used;
    ASSERT_GE(n, 1u);
    ASSERT_LT(n, 4096u) << "the budget should stop well before 4096 spp";
    s.time_budget_s = 0.0f;
    s.spp = n;
    s.threads = 1;
    const RenderResult fixed = render_or_die(scene, s);
    EXPECT_EQ(fixed.stats.spp_used, n);
    EXPECT_TRUE(bit_identical(budgeted.image, fixed.image)) << n << " spp";
}

TEST(Determinism, AdaptiveSamplingIsIndependentOfThreads) {
    const Scene scene = make_mis_scene();
    RenderSettings s = look_at(32, 256, vec3(0.0f, 2.0f, 4.0f), vec3(0.0f, 0.4f, 0.0f), 45.0f);
    s.noise_threshold = 0.05f;
    s.threads = 1;
    const RenderResult one = render_or_die(scene, s);
    s.threads = 2;
    const RenderResult two = render_or_die(scene, s);
    EXPECT_TRUE(bit_identical(one.image, two.image));
    // It did stop some pixels early: fewer camera samples than the full 256 per pixel.
    EXPECT_LT(one.stats.camera_samples, uint64_t{256} * 32 * 32);
    EXPECT_EQ(one.stats.camera_samples, two.stats.camera_samples);
}

// ---------------------------------------------------------------------------------------
// Alpha (glTF 2.0, 3.9.4 "Alpha Coverage")

Material alpha_material(AlphaMode mode, float alpha) {
    Material m = make_material(vec4(1.0f, 1.0f, 1.0f, alpha), 0.0f, 1.0f);
    m.alpha_mode = mode;
    m.double_sided = true;
    return m;
}

// Coverage of a quad filling the centre of the view, seen from +Z in front of nothing.
Estimate quad_coverage(AlphaMode mode, float alpha, size_t* fractional) {
    SceneBuilder b;
    b.add_mesh(make_quad(vec3(0.0f), vec3(1, 0, 0), vec3(0, 1, 0), b.add_material(alpha_material(mode, alpha))));
    RenderSettings s = look_at(32, 64, vec3(0.0f, 0.0f, 3.0f), vec3(0.0f), 30.0f);
    s.environment.mode = EnvironmentMode::Uniform;  // seen directly it adds nothing
    const RenderResult r = render_or_die(b.scene, s);
    const FloatImage& im = r.image;
    const Channels c(im);
    // The quad spans +-1 at distance 3: +-18.4 degrees, beyond the +-15 degree view, so
    // every pixel lies on it.
    Estimate e;
    double sum = 0.0;
    *fractional = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            const float a = im.at(x, y, c.a);
            sum += a;
            if (a > 0.0f && a < 1.0f) ++*fractional;
            // Premultiplied: where no sample hit, there is no colour either.
            if (a == 0.0f) {
                EXPECT_EQ(im.at(x, y, c.r), 0.0f);
            }
        }
    e.pixels = static_cast<size_t>(im.width * im.height);
    e.mean = sum / static_cast<double>(e.pixels);
    // Per camera sample, coverage is Bernoulli(alpha): variance alpha (1 - alpha).
    e.stderr_ = std::sqrt(alpha * (1.0 - alpha) / (static_cast<double>(e.pixels) * s.spp));
    return e;
}

TEST(Alpha, MaskBelowCutoffIsInvisibleAndAboveIsOpaque) {
    size_t fractional = 0;
    // alpha 0.3 < default cutoff 0.5: no camera sample may hit.
    const Estimate hidden = quad_coverage(AlphaMode::Mask, 0.3f, &fractional);
    EXPECT_EQ(hidden.mean, 0.0);
    // alpha 0.7 >= cutoff: fully opaque, no fractional pixel (MASK is not blending).
    const Estimate shown = quad_coverage(AlphaMode::Mask, 0.7f, &fractional);
    EXPECT_EQ(shown.mean, 1.0);
    EXPECT_EQ(fractional, 0u);
}

TEST(Alpha, BlendHalfGivesHalfCoverage) {
    size_t fractional = 0;
    const Estimate e = quad_coverage(AlphaMode::Blend, 0.5f, &fractional);
    std::printf("BLEND 0.5 coverage: %.5f +- %.5f\n", e.mean, e.stderr_);
    // 4 sigma of the Bernoulli estimate (stratified samples only make it tighter).
    EXPECT_NEAR(e.mean, 0.5, 4.0 * e.stderr_);
    // Stochastic per sample, not per pixel: with 64 samples a pixel is all-or-nothing
    // with probability 2^-63, so essentially every pixel must be fractional.
    EXPECT_GE(fractional, static_cast<size_t>(0.99 * 32 * 32));
}

// Floor lit by a sun straight down, a quad 1 m above it, camera off to the side so that
// it sees the quad's shadow region on the floor without looking through the quad.
RenderResult render_shadow_scene(const Material* occluder) {
    SceneBuilder b;
    b.add_mesh(make_quad(vec3(0.0f), vec3(2, 0, 0), vec3(0, 0, -2),
                         b.add_material(make_material(vec4(1.0f), 0.0f, 1.0f))));
    if (occluder)
        b.add_mesh(make_quad(vec3(0.0f, 1.0f, 0.0f), vec3(0.5f, 0, 0), vec3(0, 0, -0.5f),
                             b.add_material(*occluder)));
    b.add_sun_down(3.0f);
    // From (0, 3, 6) a ray to floor point (x, 0, z) crosses y = 1 at z = 2 + 2z/3 > 1.6
    // for |z| <= 0.5: it never passes through the quad (|z| <= 0.5).
    RenderSettings s = look_at(48, 32, vec3(0.0f, 3.0f, 6.0f), vec3(0.0f), 30.0f);
    s.environment.mode = EnvironmentMode::None;
    return render_or_die(b.scene, s);
}

TEST(Alpha, MaskBelowCutoffCastsNoShadowAndBlendHalfShadow) {
    const RenderResult open = render_shadow_scene(nullptr);
    const Material solid = alpha_material(AlphaMode::Mask, 0.7f);
    const RenderResult shadowed = render_shadow_scene(&solid);
    const Material hidden = alpha_material(AlphaMode::Mask, 0.3f);
    const RenderResult masked = render_shadow_scene(&hidden);
    const Material half = alpha_material(AlphaMode::Blend, 0.5f);
    const RenderResult blended = render_shadow_scene(&half);
    ASSERT_FALSE(open.image.empty());
    const Channels c(open.image);

    // The umbra: pixels the opaque quad darkens to less than half (the sun is a delta
    // light, so the shadow has a sharp edge; only indirect light off the quad remains).
    auto in_shadow = [&](int x, int y) {
        return open.image.at(x, y, c.a) == 1.0f &&
               pixel_luminance(shadowed.image, c, x, y) < 0.5 * pixel_luminance(open.image, c, x, y);
    };
    auto lum = [&](const RenderResult& r) {
        return region_mean(r.image, in_shadow, [&](int x, int y) { return pixel_luminance(r.image, c, x, y); });
    };
    const Estimate lit = lum(open), mask = lum(masked), blend = lum(blended), dark = lum(shadowed);
    ASSERT_GT(lit.pixels, 40u);  // the umbra is a visible patch
    std::printf("shadow region: %zu px, open %.5f, opaque %.5f, MASK 0.3 %.5f, BLEND 0.5 %.5f +- %.5f\n",
                lit.pixels, lit.mean, dark.mean, mask.mean, blend.mean, blend.stderr_);
    // An invisible MASK occluder leaves the floor exactly as lit (same rays, 4 sigma).
    EXPECT_NEAR(mask.mean, lit.mean, 4.0 * std::hypot(mask.stderr_, lit.stderr_) + 1e-6);
    // BLEND 0.5: each ray meets the quad as opaque with probability 1/2, so the floor
    // gets half the sun plus at most half of what the opaque quad's underside bounces
    // back onto it (the umbra's own value, `dark`).
    const double se = 4.0 * std::hypot(blend.stderr_, dark.stderr_);
    EXPECT_GT(blend.mean, 0.5 * lit.mean - se);
    EXPECT_LT(blend.mean, 0.5 * (lit.mean + dark.mean) + se);
}

// Different seeds must give independent noise, for every random decision: averaging
// renders with different seeds (the golden references do) is only valid then. The
// umbra of a BLEND 0.5 quad under a sun is almost pure shadow-ray noise (each camera
// sample's direct light passes with probability 1/2), so the per-pixel values of two
// seeds must be uncorrelated.
TEST(Determinism, DifferentSeedsGiveIndependentShadowNoise) {
    const Material half = alpha_material(AlphaMode::Blend, 0.5f);
    SceneBuilder b;
    b.add_mesh(make_quad(vec3(0.0f), vec3(2, 0, 0), vec3(0, 0, -2),
                         b.add_material(make_material(vec4(1.0f), 0.0f, 1.0f))));
    b.add_mesh(make_quad(vec3(0.0f, 1.0f, 0.0f), vec3(0.5f, 0, 0), vec3(0, 0, -0.5f), b.add_material(half)));
    b.add_sun_down(3.0f);
    RenderSettings s = look_at(48, 4, vec3(0.0f, 3.0f, 6.0f), vec3(0.0f), 30.0f);
    s.environment.mode = EnvironmentMode::None;
    const RenderResult r1 = render_or_die(b.scene, s);
    s.seed += 1;
    const RenderResult r2 = render_or_die(b.scene, s);
    const RenderResult open = render_shadow_scene(nullptr);
    const Material solid = alpha_material(AlphaMode::Mask, 0.7f);
    const RenderResult shadowed = render_shadow_scene(&solid);
    ASSERT_FALSE(r1.image.empty());
    const Channels c(r1.image);
    std::vector<double> a, bb;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x)
            if (pixel_luminance(shadowed.image, c, x, y) < 0.5 * pixel_luminance(open.image, c, x, y) &&
                open.image.at(x, y, c.a) == 1.0f) {
                a.push_back(pixel_luminance(r1.image, c, x, y));
                bb.push_back(pixel_luminance(r2.image, c, x, y));
            }
    ASSERT_GT(a.size(), 40u);
    const double n = static_cast<double>(a.size());
    const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
    const double mb = std::accumulate(bb.begin(), bb.end(), 0.0) / n;
    double sab = 0.0, saa = 0.0, sbb = 0.0;
    for (size_t i = 0; i < a.size(); ++i) {
        sab += (a[i] - ma) * (bb[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (bb[i] - mb) * (bb[i] - mb);
    }
    const double corr = sab / std::sqrt(saa * sbb);
    std::printf("umbra noise correlation between seeds: %.3f over %zu pixels\n", corr, a.size());
    // Independent: the sample correlation of n pairs has standard deviation 1/sqrt(n)
    // (about 0.11 for ~80 pixels); 4 of those.
    EXPECT_LT(std::fabs(corr), 4.0 / std::sqrt(n));
}

// ---------------------------------------------------------------------------------------
// KHR_materials_transmission

Material glass_material(const vec3& color, float roughness, float transmission = 1.0f) {
    Material m = make_material(vec4(color, 1.0f), 0.0f, roughness);
    m.transmission_factor = transmission;
    m.double_sided = true;
    return m;
}

// A white environment given as a map (all texels 1): the same radiance as a uniform
// white one, but light-sampled (a uniform environment is left to BSDF sampling), so
// that tests in it reach every path of the integrator: light samples on both sides of
// a surface, BSDF samples, and their MIS.
FloatImage white_map() {
    FloatImage map(256, 128, {"R", "G", "B"});
    std::fill(map.data.begin(), map.data.end(), 1.0f);
    return map;
}

// The mean luminance of the covered pixels of `scene` under a white environment (the
// light-sampled map), seen 24 x 24 at 64 spp from (0, 0, distance) toward the origin:
// the furnace of the glass tests below, where every ray that leaves the glass escapes.
Estimate glass_furnace(const Scene& scene, float distance, float fov_deg) {
    RenderSettings s = look_at(24, 64, vec3(0.0f, 0.0f, distance), vec3(0.0f), fov_deg);
    const FloatImage map = white_map();
    s.environment.mode = EnvironmentMode::Map;
    s.environment.map = &map;
    const RenderResult r = render_or_die(scene, s);
    if (r.image.empty()) return {};
    const Channels c(r.image);
    return region_mean(r.image, [&](int x, int y) { return r.image.at(x, y, c.a) == 1.0f; },
                       [&](int x, int y) { return pixel_luminance(r.image, c, x, y); });
}

// A glass quad filling the view under a uniform white environment: whatever it
// reflects or transmits escapes (a plane cannot see itself), so each pixel shows the
// BSDF's albedo over the whole sphere. A smooth white pane passes 1 - F straight
// through and mirrors F: the pixels are 1, also under a smooth clearcoat (which mirrors
// its share w and dims the pane's light, the transmitted part included, by 1 - w). A
// rough one loses only GGX's single-scattering deficit, and the integrator must find
// both lobes (light samples below the surface, transmitted BSDF samples, their MIS) to
// match the quadrature.
TEST(Transmission, GlassPaneInAWhiteFurnace) {
    for (const auto& [roughness, coat] : {std::pair{0.0f, 0.0f}, {0.5f, 0.0f}, {0.0f, 1.0f}}) {
        SceneBuilder b;
        Material glass = glass_material(vec3(1.0f), roughness);
        glass.clearcoat_factor = coat;
        b.add_mesh(make_quad(vec3(0.0f), vec3(4, 0, 0), vec3(0, 4, 0), b.add_material(glass)));
        const Estimate e = glass_furnace(b.scene, 3.0f, 8.0f);
        ASSERT_EQ(e.pixels, 24u * 24u);
        MetalRoughBsdf bsdf = make_metal_rough_bsdf(vec3(1.0f), 0.0f, roughness);
        set_transmission(bsdf, 1.0f, roughness > 0.0f);
        // The view is within 4 degrees of the normal: E varies by < 1e-4 there.
        const double expected = roughness > 0.0f ? directional_albedo(bsdf, 1.0, true) : 1.0;
        std::printf("glass pane roughness %.1f coat %.0f: %.5f +- %.5f, expected %.5f\n",
                    roughness, coat, e.mean, e.stderr_, expected);
        EXPECT_NEAR(e.mean, expected, 4.0 * e.stderr_ + 2e-3) << roughness;
        if (roughness > 0.0f) {
            EXPECT_GT(expected, 0.9);
        }
    }
}

// Glass between the sun and the floor: a smooth pane lets the sun through with its
// straight transmittance (1 - f0 = 0.96 at normal incidence, tinted by the base colour,
// scaled by transmissionFactor), instead of casting the opaque pane's shadow. Measured
// in the full umbra of the opaque pane (pixels it darkens below 10%). A pane's
// underside also bounces floor light back: at most what the same pane without
// transmission bounces (its diffuse share 1 - t is smaller, its mirror the same), and
// for a clear pane only its mirror, which a black pane (no transmittance, no diffuse)
// shows alone.
TEST(Transmission, SmoothGlassTintsTheShadowInsteadOfBlockingIt) {
    const RenderResult open = render_shadow_scene(nullptr);
    const Material solid = make_material(vec4(1.0f), 0.0f, 1.0f);
    const RenderResult shadowed = render_shadow_scene(&solid);
    const vec3 tint(1.0f, 0.5f, 0.25f);
    const Material clear = glass_material(vec3(1.0f), 0.0f), black = glass_material(vec3(0.0f), 0.0f),
                   tinted = glass_material(tint, 0.0f, 0.5f), tinted0 = glass_material(tint, 0.0f, 0.0f);
    const RenderResult r_clear = render_shadow_scene(&clear), r_black = render_shadow_scene(&black),
                       r_tinted = render_shadow_scene(&tinted), r_tinted0 = render_shadow_scene(&tinted0);
    ASSERT_FALSE(open.image.empty());
    const Channels c(open.image);
    auto in_umbra = [&](int x, int y) {
        return open.image.at(x, y, c.a) == 1.0f &&
               pixel_luminance(shadowed.image, c, x, y) < 0.1 * pixel_luminance(open.image, c, x, y);
    };
    // A channel's mean over the umbra relative to the open floor, and its 4-sigma
    // uncertainty.
    auto ratio = [&](const RenderResult& r, int ch, double* tol) {
        const auto value = [&](const RenderResult& q) {
            return region_mean(q.image, in_umbra, [&](int x, int y) { return q.image.at(x, y, ch); });
        };
        const Estimate e = value(r), o = value(open);
        *tol = 4.0 * e.stderr_ / o.mean;
        return e.mean / o.mean;
    };
    double tol_clear = 0.0, tol_black = 0.0;
    const double clear_g = ratio(r_clear, c.g, &tol_clear), black_g = ratio(r_black, c.g, &tol_black);
    ASSERT_GT(region_mean(open.image, in_umbra, [](int, int) { return 0.0; }).pixels, 30u);
    std::printf("umbra: clear glass %.4f, black pane %.4f\n", clear_g, black_g);
    EXPECT_LT(black_g, 0.1);
    EXPECT_GT(clear_g, 0.96 - tol_clear);
    EXPECT_LT(clear_g, 0.96 + black_g + tol_clear + tol_black);
    // Tint (1, 0.5, 0.25) at transmission 0.5: each channel passes 0.48 x its colour.
    const int chans[] = {c.r, c.g, c.b};
    for (int k = 0; k < 3; ++k) {
        double tol = 0.0, tol0 = 0.0;
        const double through = ratio(r_tinted, chans[k], &tol);
        const double bounce = ratio(r_tinted0, chans[k], &tol0);
        const double sun = 0.48 * tint[k];
        std::printf("channel %d: tinted pane %.4f, sun alone %.4f, bounce bound %.4f\n", k,
                    through, sun, bounce);
        EXPECT_GT(through, sun - tol) << "channel " << k;
        EXPECT_LT(through, sun + bounce + tol + tol0) << "channel " << k;
    }
}

// KHR_lights_punctual's point light inside a closed smooth glass bulb (the
// LightsPunctualLamp case): the floor right below receives the light through the bulb's
// (thin) wall, 1 - f0 = 0.96 of the bare light, where an opaque bulb would leave it
// dark. What the wall reflects inside the bulb and lets out elsewhere (a path from a
// point light off a mirror-like surface) is not found by a path tracer: it is a small
// known loss, not counted here.
TEST(Transmission, PointLightInsideAGlassBulbLightsTheFloor) {
    auto render = [](bool bulb) {
        SceneBuilder b;
        b.add_mesh(make_quad(vec3(0.0f), vec3(3, 0, 0), vec3(0, 0, -3),
                             b.add_material(make_material(vec4(1.0f), 0.0f, 1.0f))));
        if (bulb)
            b.add_mesh(make_uv_sphere(0.3f, 64, 32, b.add_material(glass_material(vec3(1.0f), 0.0f))),
                       vec3(0.0f, 1.0f, 0.0f));
        Light light;
        light.type = LightType::Point;
        light.intensity = 10.0f;
        b.scene.lights.push_back(light);
        Node node;
        node.light = 0;
        node.translation = vec3(0.0f, 1.0f, 0.0f);
        b.add_node(std::move(node));
        // Looking down at the floor below the bulb from beside it, past the bulb.
        RenderSettings s = look_at(32, 32, vec3(0.0f, 2.5f, 2.5f), vec3(0.0f), 12.0f);
        s.environment.mode = EnvironmentMode::None;
        return render_or_die(b.scene, s);
    };
    const RenderResult bare = render(false), glass = render(true);
    ASSERT_FALSE(bare.image.empty());
    const Channels c(bare.image);
    // Floor pixels near the point below the light (the view centre): the bulb is out of
    // view (it subtends less than the 6 degrees above the target, seen from the camera).
    auto centre = [&](int x, int y) {
        return std::abs(x - 16) <= 3 && std::abs(y - 16) <= 3 && glass.image.at(x, y, c.a) == 1.0f;
    };
    auto lum = [&](const RenderResult& r) {
        return region_mean(r.image, centre, [&](int x, int y) { return pixel_luminance(r.image, c, x, y); });
    };
    const Estimate e_bare = lum(bare), e_glass = lum(glass);
    ASSERT_EQ(e_bare.pixels, 49u);
    std::printf("floor under the bulb: bare %.5f, through glass %.5f (ratio %.4f)\n", e_bare.mean,
                e_glass.mean, e_glass.mean / e_bare.mean);
    // Rays to the light cross the wall within ~5 degrees of its normal there (Fresnel
    // within 0.1% of normal incidence); the floor's own light reflected back by the bulb
    // changes the rest by well under 1%.
    EXPECT_NEAR(e_glass.mean / e_bare.mean, 0.96, 0.01 + 4.0 * e_glass.stderr_ / e_bare.mean);
}

// Light sampling and the path loop must see the same glass: a floor under a
// single-sided smooth pane (facing up, so the floor sees its back face, which paths
// cross unweighted as culled) and a double-sided rough one, under a white sky (the
// light-sampled map), give the same mean with next-event estimation on and off.
TEST(Transmission, LightSamplingAgreesWithPathSamplingThroughGlass) {
    SceneBuilder b;
    b.add_mesh(make_quad(vec3(0.0f), vec3(3, 0, 0), vec3(0, 0, -3),
                         b.add_material(make_material(vec4(0.8f), 0.0f, 1.0f))));
    Material single = glass_material(vec3(1.0f, 0.8f, 0.6f), 0.0f);
    single.double_sided = false;
    b.add_mesh(make_quad(vec3(-0.6f, 0.5f, 0.0f), vec3(0.5f, 0, 0), vec3(0, 0, -0.8f),
                         b.add_material(single)));
    b.add_mesh(make_quad(vec3(0.6f, 0.5f, 0.0f), vec3(0.5f, 0, 0), vec3(0, 0, -0.8f),
                         b.add_material(glass_material(vec3(0.9f), 0.5f))));
    // Looking down at the floor under both panes through the gap beside them is not
    // possible; the camera sees the floor from below-level angles past the panes' edges
    // and the panes themselves, all of which must agree.
    RenderSettings s = look_at(32, 512, vec3(0.0f, 1.2f, 3.0f), vec3(0.0f, 0.2f, 0.0f), 40.0f);
    const FloatImage map = white_map();
    s.environment.mode = EnvironmentMode::Map;
    s.environment.map = &map;
    const RenderResult nee = render_or_die(b.scene, s);
    s.next_event_estimation = false;
    s.seed = 8;
    const RenderResult bsdf = render_or_die(b.scene, s);
    ASSERT_FALSE(nee.image.empty());
    const Channels c(nee.image);
    for (int by = 0; by < 2; ++by)
        for (int bx = 0; bx < 2; ++bx) {
            auto in = [&](int x, int y) { return x / 16 == bx && y / 16 == by; };
            const Estimate a = region_mean(nee.image, in, [&](int x, int y) { return pixel_luminance(nee.image, c, x, y); });
            const Estimate e = region_mean(bsdf.image, in, [&](int x, int y) { return pixel_luminance(bsdf.image, c, x, y); });
            std::printf("block %d,%d: NEE %.5f +- %.5f, BSDF only %.5f +- %.5f\n", bx, by, a.mean,
                        a.stderr_, e.mean, e.stderr_);
            EXPECT_LE(std::fabs(a.mean - e.mean), 4.0 * std::hypot(a.stderr_, e.stderr_))
                << "block " << bx << "," << by;
        }
}

// A uniform environment is not light-sampled (LightSampler::build): with no other light,
// next-event estimation has nothing to do, and the image is bit for bit the one without
// it (the sampler's dimensions are consumed the same way either way).
TEST(Mis, UniformEnvironmentIsLeftToBsdfSampling) {
    SceneBuilder b;
    b.add_mesh(make_quad(vec3(0.0f), vec3(3, 0, 0), vec3(0, 0, -3),
                         b.add_material(make_material(vec4(0.8f), 0.0f, 1.0f))));
    b.add_mesh(make_uv_sphere(0.4f, 32, 16, b.add_material(make_material(vec4(0.9f), 1.0f, 0.3f))),
               vec3(0.0f, 0.4f, 0.0f));
    RenderSettings s = look_at(24, 16, vec3(0.0f, 1.2f, 3.0f), vec3(0.0f, 0.3f, 0.0f), 40.0f);
    s.environment.mode = EnvironmentMode::Uniform;
    s.environment.color = vec3(1.0f);
    const RenderResult nee = render_or_die(b.scene, s);
    s.next_event_estimation = false;
    const RenderResult bsdf = render_or_die(b.scene, s);
    ASSERT_FALSE(nee.image.empty());
    EXPECT_TRUE(bit_identical(nee.image, bsdf.image));
    EXPECT_EQ(nee.stats.shadow_rays, 0u);
}

TEST(Transmission, GlassRendersBitIdenticallyOnAnyThreadCount) {
    SceneBuilder b;
    b.add_mesh(make_quad(vec3(0.0f), vec3(3, 0, 0), vec3(0, 0, -3),
                         b.add_material(make_material(vec4(1.0f), 0.0f, 1.0f))));
    b.add_mesh(make_uv_sphere(0.5f, 32, 16, b.add_material(glass_material(vec3(0.9f, 0.7f, 0.5f), 0.0f))),
               vec3(0.0f, 0.6f, 0.0f));
    b.add_mesh(make_uv_sphere(0.3f, 32, 16, b.add_material(glass_material(vec3(1.0f), 0.4f, 0.8f))),
               vec3(0.9f, 0.4f, 0.0f));
    b.add_sun_down(3.0f);
    RenderSettings s = look_at(32, 16, vec3(0.0f, 2.0f, 4.0f), vec3(0.0f, 0.4f, 0.0f), 35.0f);
    s.environment.mode = EnvironmentMode::Uniform;
    s.environment.color = vec3(0.3f);
    s.threads = 1;
    const RenderResult one = render_or_die(b.scene, s);
    s.threads = 2;
    const RenderResult two = render_or_die(b.scene, s);
    ASSERT_FALSE(one.image.empty());
    ASSERT_EQ(one.image.data.size(), two.image.data.size());
    EXPECT_EQ(std::memcmp(one.image.data.data(), two.image.data.data(),
                          one.image.data.size() * sizeof(float)),
              0);
}

// ---------------------------------------------------------------------------------------
// KHR_materials_volume

// Smooth glass that bounds a volume; single-sided, since doubleSided has no effect on
// volume boundaries (rays leave through the back faces).
Material volume_glass(float ior, const vec3& attenuation_color = vec3(1.0f),
                      float attenuation_distance = std::numeric_limits<float>::infinity()) {
    Material m = make_material(vec4(1.0f), 0.0f, 0.0f);
    m.transmission_factor = 1.0f;
    m.ior = ior;
    m.thickness_factor = 1.0f;
    m.attenuation_color = attenuation_color;
    m.attenuation_distance = attenuation_distance;
    return m;
}

// A closed box of half-extents h at the origin, faces outward (counter-clockwise seen
// from outside).
std::vector<Primitive> make_box(const vec3& h, int32_t material) {
    std::vector<Primitive> faces;
    for (int axis = 0; axis < 3; ++axis)
        for (const float sign : {1.0f, -1.0f}) {
            vec3 n(0.0f), a(0.0f), b(0.0f);
            n[axis] = sign * h[axis];
            // u x v must point along n: (axis+1, axis+2) is right-handed for +.
            a[(axis + 1) % 3] = 2.0f * h[(axis + 1) % 3];
            b[(axis + 2) % 3] = 2.0f * h[(axis + 2) % 3];
            faces.push_back(sign > 0.0f ? make_quad(n, a, b, material) : make_quad(n, b, a, material));
        }
    return faces;
}

void add_box(SceneBuilder& b, const vec3& h, int32_t material, const vec3& at = vec3(0.0f)) {
    for (Primitive& face : make_box(h, material)) b.add_mesh(std::move(face), at);
}

// Smooth, clear glass under a uniform white environment reflects and refracts every
// ray out again, so it must vanish into the furnace: a ball (no total internal
// reflection), and a turned cube, where rays meet inner faces past the critical angle
// (IOR 1.5 and 2.4): there the share that would pass is reflected, and below it the
// exit's Fresnel split moves part of it to reflection, both without losing energy. The
// only loss allowed beyond the noise is of paths cut by the bounce limit (8) after
// reflections of F = 0.04 each: below 1e-4.
TEST(Volume, ClearGlassVanishesInAWhiteFurnace) {
    struct Case {
        const char* name;
        bool cube;
        float ior;
        float dispersion;
    };
    // With KHR_materials_dispersion each path that enters carries one channel, weighted
    // 3: the furnace stays white on average.
    for (const Case& cs : {Case{"ball", false, 1.5f, 0.0f}, Case{"cube", true, 1.5f, 0.0f},
                           Case{"cube", true, 2.4f, 0.0f}, Case{"dispersive ball", false, 1.5f, 1.0f}}) {
        SceneBuilder b;
        Material m = volume_glass(cs.ior);
        m.dispersion = cs.dispersion;
        const int32_t glass = b.add_material(m);
        if (cs.cube) {
            for (Primitive& face : make_box(vec3(0.6f), glass)) {
                const int32_t node = b.add_mesh(std::move(face));
                b.scene.nodes[static_cast<size_t>(node)].rotation =
                    glm::angleAxis(0.5f, glm::normalize(vec3(1.0f, 1.0f, 0.3f)));
            }
        } else {
            b.add_mesh(make_uv_sphere(1.0f, 96, 48, glass));
        }
        const Estimate e = glass_furnace(b.scene, 4.0f, 10.0f);
        ASSERT_EQ(e.pixels, 24u * 24u);  // 10 degrees at distance 4 see only the glass
        std::printf("clear glass %s (IOR %.1f) in a white furnace: %zu px, %.5f +- %.5f\n", cs.name,
                    cs.ior, e.pixels, e.mean, e.stderr_);
        EXPECT_NEAR(e.mean, 1.0, 4.0 * e.stderr_ + 1e-4) << cs.name << " " << cs.ior;
    }
}

// A rough volume boundary refracts through Walter et al.'s BTDF. Alone (one quad, so
// every ray that enters or leaves escapes), under a uniform white environment, each
// pixel shows the BSDF's albedo over the whole sphere, as for the thin pane
// (Transmission.GlassPaneInAWhiteFurnace): the integrator must find the refracted lobe
// both by BSDF sampling and by light samples below the surface, with their MIS.
TEST(Volume, RoughBoundaryInAWhiteFurnaceMatchesQuadrature) {
    for (const bool from_inside : {false, true}) {
        SceneBuilder b;
        Material glass = volume_glass(1.5f);
        glass.roughness_factor = 0.6f;
        // Seen from inside: the quad faces away from the camera (a back face).
        b.add_mesh(from_inside ? make_quad(vec3(0.0f), vec3(0, 4, 0), vec3(4, 0, 0), b.add_material(glass))
                               : make_quad(vec3(0.0f), vec3(4, 0, 0), vec3(0, 4, 0), b.add_material(glass)));
        const Estimate e = glass_furnace(b.scene, 3.0f, 8.0f);
        ASSERT_EQ(e.pixels, 24u * 24u);
        MetalRoughBsdf bsdf = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.6f);
        set_dielectric_specular(bsdf, 1.5f, vec3(1.0f), 1.0f);
        set_transmission(bsdf, 1.0f, true);
        set_refraction(bsdf, from_inside ? 1.0f / 1.5f : 1.5f);
        const double expected = directional_albedo(bsdf, 1.0, true);
        std::printf("rough volume boundary from %s: %.5f +- %.5f, expected %.5f\n",
                    from_inside ? "inside" : "outside", e.mean, e.stderr_, expected);
        EXPECT_NEAR(e.mean, expected, 4.0 * e.stderr_ + 2e-3);
    }
}

// Light crossing a slab of thickness d keeps exp(-sigma d) with sigma = -ln(c) / D for
// attenuationColor c and attenuationDistance D: at d = D exactly c. IOR 1 bends and
// reflects nothing at normal incidence, so the view through the slab's centre is the
// white environment times c. A thin-walled slab (thickness 0) absorbs nothing.
TEST(Volume, AbsorptionFollowsBeerLambert) {
    const vec3 color(0.5f, 0.25f, 0.9f);
    for (const bool volume : {true, false}) {
        SceneBuilder b;
        Material glass = volume_glass(1.0f, color, 0.5f);
        if (!volume) glass.thickness_factor = 0.0f;
        add_box(b, vec3(1.0f, 1.0f, 0.25f), b.add_material(glass));
        RenderSettings s = look_at(16, 16, vec3(0.0f, 0.0f, 4.0f), vec3(0.0f), 4.0f);
        s.environment.mode = EnvironmentMode::Uniform;
        s.environment.color = vec3(1.0f);
        const RenderResult r = render_or_die(b.scene, s);
        ASSERT_FALSE(r.image.empty());
        const Channels c(r.image);
        // The pass-or-reflect choice at each face is noise common to the channels:
        // the luminance carries it (checked against its own standard error), the
        // channels' ratios to it do not.
        const vec3 expected = volume ? color : vec3(1.0f);
        const double expected_y = luminance(expected.x, expected.y, expected.z);
        const auto all = [](int, int) { return true; };
        const Estimate y = region_mean(r.image, all, [&](int x, int yy) { return pixel_luminance(r.image, c, x, yy); });
        std::printf("slab %s: luminance %.5f +- %.5f, expected %.5f\n", volume ? "volume" : "thin",
                    y.mean, y.stderr_, expected_y);
        // Schlick's (1 - cos)^5 at the view's 2 degrees off the normal: < 1e-6.
        EXPECT_NEAR(y.mean, expected_y, 4.0 * y.stderr_ + 1e-4);
        const int chans[] = {c.r, c.g, c.b};
        for (int k = 0; k < 3; ++k) {
            const Estimate e = region_mean(r.image, all, [&](int x, int yy) { return r.image.at(x, yy, chans[k]); });
            std::printf("  channel %d / luminance: %.5f, expected %.5f\n", k, e.mean / y.mean,
                        expected[k] / expected_y);
            EXPECT_NEAR(e.mean / y.mean, expected[k] / expected_y, 1e-3) << "channel " << k;
        }
    }
}

// A glass ball is a lens: rays through its upper half leave it heading down, so under
// a sky that is bright above the horizon and black below, the ball shows the sky in
// its lower half and black in its upper half, the reverse of a thin-walled ball (which
// passes the camera's rays straight on, slightly upward through its upper half).
TEST(Volume, GlassBallTurnsTheSkyUpsideDown) {
    constexpr int kW = 64, kH = 32;
    FloatImage sky(kW, kH, {"R", "G", "B"});
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
            for (int ch = 0; ch < 3; ++ch) sky.at(x, y, ch) = y < kH / 2 ? 1.0f : 0.0f;
    constexpr int kSize = 32;
    auto halves = [&](bool volume, double* upper, double* lower) {
        SceneBuilder b;
        Material glass = volume_glass(1.5f);
        if (!volume) {
            glass.thickness_factor = 0.0f;
            glass.double_sided = true;
        }
        b.add_mesh(make_uv_sphere(1.0f, 96, 48, b.add_material(glass)));
        // The ball fills 2 / (2 * 4 tan(20 deg)) = 69% of the view.
        RenderSettings s = look_at(kSize, 64, vec3(0.0f, 0.0f, 4.0f), vec3(0.0f), 40.0f);
        s.environment.mode = EnvironmentMode::Map;
        s.environment.map = &sky;
        const RenderResult r = render_or_die(b.scene, s);
        ASSERT_FALSE(r.image.empty());
        const Channels c(r.image);
        // The ball's inner part (within 60% of its radius on screen, away from the
        // grazing rim where Fresnel reflection of the sky dominates), above and below
        // its centre row.
        const float radius_px = 0.69f * kSize / 2.0f, centre = 0.5f * kSize;
        auto inner = [&](int x, int y, bool top) {
            const float dx = static_cast<float>(x) + 0.5f - centre;
            const float dy = static_cast<float>(y) + 0.5f - centre;
            return std::sqrt(dx * dx + dy * dy) < 0.6f * radius_px && (top ? dy < -1.0f : dy > 1.0f);
        };
        auto lum = [&](int x, int y) { return pixel_luminance(r.image, c, x, y); };
        *upper = region_mean(r.image, [&](int x, int y) { return inner(x, y, true); }, lum).mean;
        *lower = region_mean(r.image, [&](int x, int y) { return inner(x, y, false); }, lum).mean;
        std::printf("%s ball: upper half %.4f, lower half %.4f\n", volume ? "volume" : "thin",
                    *upper, *lower);
    };
    double up = 0.0, down = 0.0, thin_up = 0.0, thin_down = 0.0;
    halves(true, &up, &down);
    halves(false, &thin_up, &thin_down);
    // Bright means the sky came through (1 - F of it, twice: above 0.85); dark means
    // only the front face's reflection (F below 0.1 away from the rim).
    EXPECT_LT(up, 0.15);
    EXPECT_GT(down, 0.8);
    EXPECT_GT(thin_up, 0.8);
    EXPECT_LT(thin_down, 0.15);
}

// KHR_materials_dispersion: each channel refracts by its own IOR. A camera looks at a
// glass surface at 45 degrees (no specular reflection: specularFactor 0, so every ray
// passes), and the sky below is black above a polar angle that lies between where red
// and blue light refract to: red sees black, blue white, although with dispersion 0
// every channel goes the same way. The view spans 0.2 degrees, far less than the 0.6
// degrees between red and blue at V_d = 20.
TEST(Volume, DispersionSplitsChannelsBySnellsLaw) {
    Material glass = volume_glass(1.5f);
    glass.specular_factor = 0.0f;
    glass.dispersion = 1.0f;  // V_d = 20
    const float sin_i = std::sin(0.25f * kPi);
    auto polar_deg = [&](int c) {  // from +Y, of the refracted direction (below the surface)
        return 180.0f - std::asin(sin_i / glass.dispersed_ior(c)) * 180.0f / kPi;
    };
    const float red = polar_deg(0), blue = polar_deg(2), step = 0.5f * (red + blue);
    ASSERT_GT(blue - red, 0.5f);  // blue bends more, toward straight down
    constexpr int kH = 4096;
    FloatImage sky(4, kH, {"R", "G", "B"});
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < 4; ++x)
            for (int ch = 0; ch < 3; ++ch)
                sky.at(x, y, ch) = (static_cast<float>(y) + 0.5f) * 180.0f / kH > step ? 1.0f : 0.0f;
    // Without dispersion every channel refracts by the IOR (at the d line, 587.56 nm,
    // between red and green): against a step just above that direction all go white.
    const float d_line = 180.0f - std::asin(sin_i / glass.ior) * 180.0f / kPi;
    ASSERT_LT(d_line, step);
    FloatImage sky_d(4, kH, {"R", "G", "B"});
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < 4; ++x)
            for (int ch = 0; ch < 3; ++ch)
                sky_d.at(x, y, ch) = (static_cast<float>(y) + 0.5f) * 180.0f / kH > d_line - 0.15f ? 1.0f : 0.0f;
    auto render = [&](float dispersion, const FloatImage& map) {
        SceneBuilder b;
        Material m = glass;
        m.dispersion = dispersion;
        b.add_mesh(make_quad(vec3(0.0f), vec3(0, 0, 4), vec3(4, 0, 0), b.add_material(m)));
        RenderSettings s = look_at(16, 64, vec3(0.0f, 2.0f, 2.0f), vec3(0.0f), 0.2f);
        s.environment.mode = EnvironmentMode::Map;
        s.environment.map = &map;
        return render_or_die(b.scene, s);
    };
    const RenderResult dispersed = render(1.0f, sky), plain = render(0.0f, sky_d);
    ASSERT_FALSE(dispersed.image.empty());
    const Channels c(dispersed.image);
    auto mean = [&](const RenderResult& r, int ch) {
        return region_mean(r.image, [](int, int) { return true; }, [&](int x, int y) { return r.image.at(x, y, ch); }).mean;
    };
    std::printf("red refracts to %.3f deg, blue to %.3f, step at %.3f: dispersed R %.4f B %.4f, plain R %.4f B %.4f\n",
                red, blue, step, mean(dispersed, c.r), mean(dispersed, c.b), mean(plain, c.r), mean(plain, c.b));
    EXPECT_LT(mean(dispersed, c.r), 0.05);
    EXPECT_GT(mean(dispersed, c.b), 0.9);  // 1 in expectation, one third of the samples x 3
    for (int y = 0; y < plain.image.height; ++y)
        for (int x = 0; x < plain.image.width; ++x) {
            ASSERT_EQ(plain.image.at(x, y, c.r), 1.0f) << x << "," << y;
            ASSERT_EQ(plain.image.at(x, y, c.g), 1.0f) << x << "," << y;
            ASSERT_EQ(plain.image.at(x, y, c.b), 1.0f) << x << "," << y;
        }
    // A rough boundary (roughness 0.05, through the BSDF's refracted lobe) splits the
    // channels the same way; GGX's long tails put a few percent of each channel's light
    // across the step.
    glass.roughness_factor = 0.05f;
    const RenderResult rough = render(1.0f, sky);
    ASSERT_FALSE(rough.image.empty());
    std::printf("rough: R %.4f B %.4f\n", mean(rough, c.r), mean(rough, c.b));
    EXPECT_LT(mean(rough, c.r), 0.1);
    EXPECT_GT(mean(rough, c.b), 0.85);
}

// Leaving a smooth volume the reflectance is Schlick's at the outer angle: a camera on
// the inner side of a glass surface (a back face: rays leave the medium) sees the sky
// beyond it through 1 - F(cos_t), and beyond the critical angle (41.8 degrees for IOR
// 1.5) nothing. The sky is white above the horizon (beyond the surface) and black
// below, where reflections go.
TEST(Volume, LeavingGlassTransmitsOneMinusFresnelAtTheOuterAngle) {
    constexpr int kH = 256;
    FloatImage sky(4, kH, {"R", "G", "B"});
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < 4; ++x)
            for (int ch = 0; ch < 3; ++ch) sky.at(x, y, ch) = y < kH / 2 ? 1.0f : 0.0f;
    for (const float deg : {20.0f, 40.0f, 45.0f}) {
        SceneBuilder b;
        // Faces up (+Y): the camera below sees its back.
        b.add_mesh(make_quad(vec3(0.0f), vec3(0, 0, 4), vec3(4, 0, 0), b.add_material(volume_glass(1.5f))));
        const float t = deg * kPi / 180.0f;
        RenderSettings s = look_at(16, 64, vec3(0.0f, -2.0f * std::cos(t), 2.0f * std::sin(t)), vec3(0.0f), 0.5f);
        s.environment.mode = EnvironmentMode::Map;
        s.environment.map = &sky;
        const RenderResult r = render_or_die(b.scene, s);
        ASSERT_FALSE(r.image.empty());
        const Channels c(r.image);
        const Estimate e = region_mean(r.image, [](int, int) { return true; },
                                       [&](int x, int y) { return pixel_luminance(r.image, c, x, y); });
        const float sin_t = 1.5f * std::sin(t);
        double expected = 0.0;
        if (sin_t < 1.0f) {
            const double cos_t = std::sqrt(1.0 - sin_t * sin_t);
            expected = 1.0 - (0.04 + 0.96 * std::pow(1.0 - cos_t, 5.0));
        }
        std::printf("leaving glass at %.0f degrees: %.5f +- %.5f, expected %.5f\n", deg, e.mean,
                    e.stderr_, expected);
        // The view spans 0.5 degrees; at 40 degrees F(cos_t) changes by 0.02 across it.
        EXPECT_NEAR(e.mean, expected, 4.0 * e.stderr_ + 0.01) << deg;
    }
}

// A volume boundary bends light, so no straight shadow ray passes it: under a sun (a
// delta light, which only shadow rays can reach) a glass block casts a full shadow, where
// thin-walled glass lets 1 - f0 = 0.96 through
// (Transmission.SmoothGlassTintsTheShadowInsteadOfBlockingIt).
TEST(Volume, BoundariesBlockShadowRays) {
    const RenderResult open = render_shadow_scene(nullptr);
    const Material solid = make_material(vec4(1.0f), 0.0f, 1.0f);
    const RenderResult shadowed = render_shadow_scene(&solid);
    const Material glass = volume_glass(1.5f);
    const RenderResult through = render_shadow_scene(&glass);
    ASSERT_FALSE(open.image.empty());
    const Channels c(open.image);
    auto in_umbra = [&](int x, int y) {
        return open.image.at(x, y, c.a) == 1.0f &&
               pixel_luminance(shadowed.image, c, x, y) < 0.1 * pixel_luminance(open.image, c, x, y);
    };
    auto lum = [&](const RenderResult& r) {
        return region_mean(r.image, in_umbra, [&](int x, int y) { return pixel_luminance(r.image, c, x, y); });
    };
    const Estimate lit = lum(open), glass_shadow = lum(through);
    ASSERT_GT(lit.pixels, 30u);
    std::printf("umbra under a volume boundary: %.5f of the open floor\n", glass_shadow.mean / lit.mean);
    // What remains is floor light the pane's underside mirrors back (F ~ 0.04-0.1).
    EXPECT_LT(glass_shadow.mean, 0.1 * lit.mean);
}

// ---------------------------------------------------------------------------------------
// KHR_materials_diffuse_transmission

// A sheet in the sun (3 lux straight down), seen from right below: its underside shows
// the sun's light that the diffuse base transmits, dt (1 - F) dtc E / pi with F = 0.04
// (the view and the mirrored light are within 4 degrees of the normal, where Schlick's
// term adds less than 1e-12), and a sheet without the extension shows nothing. With a
// delta light and nothing else in the scene every sample has exactly that value: the
// light is found by light sampling through the surface, which the integrator must
// allow for a diffusely transmitting BSDF.
TEST(DiffuseTransmission, SunThroughASheetSeenFromBelow) {
    const vec3 dtc(1.0f, 0.5f, 0.25f);
    for (const float dt : {0.0f, 0.5f, 1.0f}) {
        SceneBuilder b;
        Material sheet = make_material(vec4(0.2f, 0.8f, 0.3f, 1.0f), 0.0f, 0.7f);
        sheet.double_sided = true;
        sheet.diffuse_transmission_factor = dt;
        sheet.diffuse_transmission_color_factor = dtc;
        b.add_mesh(make_quad(vec3(0.0f), vec3(2, 0, 0), vec3(0, 0, -2), b.add_material(sheet)));
        b.add_sun_down(3.0f);
        RenderSettings s =
            look_at(16, 4, vec3(0.0f, -3.0f, 0.0f), vec3(0.0f), 10.0f, vec3(0.0f, 0.0f, -1.0f));
        s.environment.mode = EnvironmentMode::None;
        const RenderResult r = render_or_die(b.scene, s);
        ASSERT_FALSE(r.image.empty());
        const Channels c(r.image);
        const int chans[] = {c.r, c.g, c.b};
        for (int k = 0; k < 3; ++k) {
            const Estimate e =
                region_mean(r.image, [&](int x, int y) { return r.image.at(x, y, c.a) == 1.0f; },
                            [&](int x, int y) { return r.image.at(x, y, chans[k]); });
            ASSERT_EQ(e.pixels, 16u * 16u);
            const double expected = dt * 0.96 * dtc[k] * 3.0 / kPi;
            std::printf("sheet dt %.1f channel %d: %.6f, expected %.6f\n", dt, k, e.mean, expected);
            EXPECT_NEAR(e.mean, expected, 1e-4 * expected + 1e-6) << dt << " " << k;
        }
    }
}

// A diffusely transmitting white sheet in a white furnace: what it reflects and what
// it transmits escape, so each pixel shows the BSDF's albedo over the whole sphere,
// which the integrator reaches only by sampling lights and directions on both sides
// (with their MIS). Against the quadrature of the same BSDF.
TEST(DiffuseTransmission, SheetInAWhiteFurnaceMatchesQuadrature) {
    for (const float dt : {0.4f, 1.0f}) {
        SceneBuilder b;
        Material sheet = make_material(vec4(1.0f), 0.0f, 0.5f);
        sheet.double_sided = true;
        sheet.diffuse_transmission_factor = dt;
        b.add_mesh(make_quad(vec3(0.0f), vec3(4, 0, 0), vec3(0, 4, 0), b.add_material(sheet)));
        const Estimate e = glass_furnace(b.scene, 3.0f, 8.0f);
        ASSERT_EQ(e.pixels, 24u * 24u);
        MetalRoughBsdf bsdf = make_metal_rough_bsdf(vec3(1.0f), 0.0f, 0.5f);
        set_diffuse_transmission(bsdf, dt, vec3(1.0f));
        const double expected = directional_albedo(bsdf, 1.0, true);
        std::printf("diffusely transmitting sheet dt %.1f: %.5f +- %.5f, expected %.5f\n", dt,
                    e.mean, e.stderr_, expected);
        EXPECT_NEAR(e.mean, expected, 4.0 * e.stderr_ + 2e-3) << dt;
    }
}

// ---------------------------------------------------------------------------------------
// Equirectangular mapping (render.h, EnvironmentSpec): u = 0.5 + atan2(x, -z) / 2pi,
// v = acos(y) / pi, v = 0 the top row.

TEST(Environment, BackgroundFollowsTheDocumentedMapping) {
    // Map texels encode their own centre: R = u, G = v.
    constexpr int kW = 256, kH = 128;
    FloatImage map(kW, kH, {"R", "G", "B"});
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            map.at(x, y, 0) = (static_cast<float>(x) + 0.5f) / kW;
            map.at(x, y, 1) = (static_cast<float>(y) + 0.5f) / kH;
            map.at(x, y, 2) = 0.5f;
        }
    const Scene empty = SceneBuilder().scene;
    struct Case {
        vec3 dir;
        float rotation_deg;
        float u, v;
    };
    const float k = 1.0f / std::sqrt(2.0f);
    const std::vector<Case> cases = {
        {vec3(0, 0, -1), 0.0f, 0.5f, 0.5f},    // -Z: the centre of the image
        {vec3(1, 0, 0), 0.0f, 0.75f, 0.5f},    // +X: three quarters across
        {vec3(-1, 0, 0), 0.0f, 0.25f, 0.5f},   // -X: one quarter across
        {vec3(0, k, -k), 0.0f, 0.5f, 0.25f},   // 45 degrees up toward -Z: upper half
        {vec3(0, -k, -k), 0.0f, 0.5f, 0.75f},  // 45 degrees down
        // Rotating the environment by +90 degrees about +Y (right-handed: -Z turns
        // toward -X) brings what lay toward -Z, the centre column, to -X.
        {vec3(-1, 0, 0), 90.0f, 0.5f, 0.5f},
    };
    for (const Case& cs : cases) {
        RenderSettings s = look_at(9, 4, vec3(0.0f), cs.dir, 1.0f,
                                   std::fabs(cs.dir.y) > 0.9f ? vec3(0, 0, -1) : vec3(0, 1, 0));
        s.environment.mode = EnvironmentMode::Map;
        s.environment.map = &map;
        s.environment.rotation_deg = cs.rotation_deg;
        s.record_background = true;
        const RenderResult r = render_or_die(empty, s);
        ASSERT_EQ(r.background.width, 9);
        // Centre pixel: its directions lie within 0.1 degree of the axis; texels are
        // 1.4 degrees wide, so the lookup is within one texel (1/W, 1/H) of the centre.
        EXPECT_NEAR(r.background.at(4, 4, 0), cs.u, 1.0f / kW)
            << cs.dir.x << "," << cs.dir.y << "," << cs.dir.z << " rot " << cs.rotation_deg;
        EXPECT_NEAR(r.background.at(4, 4, 1), cs.v, 1.0f / kH)
            << cs.dir.x << "," << cs.dir.y << "," << cs.dir.z << " rot " << cs.rotation_deg;
        // The environment seen directly adds nothing to the beauty or its coverage.
        const Channels c(r.image);
        EXPECT_EQ(r.image.at(4, 4, c.r), 0.0f);
        EXPECT_EQ(r.image.at(4, 4, c.a), 0.0f);
    }
}

}  // namespace
}  // namespace glint
