// Tests of src/light/environment.h: the documented equirectangular mapping (-Z at the
// centre column, +Y the top row), rotation, importance sampling (pdf consistency,
// normalisation, unbiased integral of the map), uniform and studio environments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/color.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "light/environment.h"

namespace glint {
namespace {

TEST(Equirect, DocumentedMapping) {
    auto uv = direction_to_equirect(vec3(0, 0, -1));
    EXPECT_NEAR(uv.x, 0.5f, 1e-6f);  // -Z: centre column
    EXPECT_NEAR(uv.y, 0.5f, 1e-6f);
    EXPECT_NEAR(direction_to_equirect(vec3(0, 1, 0)).y, 0.0f, 1e-6f);   // +Y: top row
    EXPECT_NEAR(direction_to_equirect(vec3(0, -1, 0)).y, 1.0f, 1e-6f);  // -Y: bottom row
    EXPECT_NEAR(direction_to_equirect(vec3(1, 0, 0)).x, 0.75f, 1e-6f);
    EXPECT_NEAR(direction_to_equirect(vec3(-1, 0, 0)).x, 0.25f, 1e-6f);
    EXPECT_NEAR(std::fmod(direction_to_equirect(vec3(0, 0, 1)).x, 1.0f), 0.0f, 1e-6f);
    Pcg32 rng(1);
    for (int i = 0; i < 1000; ++i) {
        const vec3 d = sample_uniform_sphere(vec2(rng.next_float(), rng.next_float()));
        const vec3 back = equirect_to_direction(direction_to_equirect(d));
        EXPECT_NEAR(glm::length(back - d), 0.0f, 1e-5f);
    }
}

// 9 x 5 map: grey 0.1, the centre column (4) red, the top row green.
Environment make_marked(float rotation) {
    constexpr int w = 9, h = 5;
    std::vector<float> rgb(w * h * 3, 0.1f);
    for (int y = 0; y < h; ++y) {
        float* p = &rgb[(y * w + 4) * 3];
        p[0] = 5.0f, p[1] = 0.0f, p[2] = 0.0f;
    }
    for (int x = 0; x < w; ++x) {
        float* p = &rgb[x * 3];
        p[0] = 0.0f, p[1] = 3.0f, p[2] = 0.0f;
    }
    return Environment::make_from_rgb(w, h, rgb, rotation, 1.0f);
}

TEST(Environment, EvalFollowsTheMappingAndRotation) {
    const Environment env = make_marked(0.0f);
    EXPECT_EQ(env.eval(vec3(0, 0, -1)), vec3(5, 0, 0));
    EXPECT_EQ(env.eval(vec3(0, 1, 0)), vec3(0, 3, 0));
    EXPECT_EQ(env.eval(vec3(1, 0, 0)), vec3(0.1f));
    // Rotating by +90 degrees about +Y carries what was toward -Z to -X.
    const Environment rot = make_marked(0.5f * kPi);
    EXPECT_EQ(rot.eval(vec3(-1, 0, 0)), vec3(5, 0, 0));
    EXPECT_EQ(rot.eval(vec3(0, 0, -1)), vec3(0.1f));
    // Intensity scales.
    const Environment bright = Environment::make_from_rgb(1, 1, {1, 2, 3}, 0.0f, 2.0f);
    EXPECT_EQ(bright.eval(vec3(0.3f, 0.4f, 0.866f)), vec3(2, 4, 6));
}

// A smooth but strongly varying map with one bright "sun" texel, as RGB triples.
std::vector<float> make_test_rgb(int w, int h) {
    std::vector<float> rgb(static_cast<size_t>(w * h * 3));
    Pcg32 rng(5);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float* p = &rgb[static_cast<size_t>((y * w + x) * 3)];
            const float base = 0.2f + 0.8f * rng.next_float();
            p[0] = base * (1.0f + static_cast<float>(x) / static_cast<float>(w));
            p[1] = base;
            p[2] = base * (1.0f + static_cast<float>(y) / static_cast<float>(h));
        }
    float* sun = &rgb[static_cast<size_t>(((h / 4) * w + w / 3) * 3)];
    sun[0] = sun[1] = sun[2] = 500.0f;
    return rgb;
}

Environment make_test_map(int w, int h, float rotation) {
    return Environment::make_from_rgb(w, h, make_test_rgb(w, h), rotation, 1.0f);
}

TEST(Environment, SamplePdfMatchesPdfAndEval) {
    const Environment env = make_test_map(64, 32, 0.7f);
    Pcg32 rng(2);
    int checked = 0;
    for (int i = 0; i < 20000; ++i) {
        const EnvironmentSample s = env.sample(vec2(rng.next_float(), rng.next_float()));
        ASSERT_GT(s.pdf, 0.0f);
        ASSERT_NEAR(glm::length(s.wi), 1.0f, 1e-5f);
        // Away from texel borders the recomputed texel is the sampled one.
        const vec3 local(std::cos(0.7f) * s.wi.x - std::sin(0.7f) * s.wi.z, s.wi.y,
                         std::sin(0.7f) * s.wi.x + std::cos(0.7f) * s.wi.z);
        vec2 uv = direction_to_equirect(local);
        uv.x -= std::floor(uv.x);
        const float fx = uv.x * 64.0f, fy = uv.y * 32.0f;
        if (std::abs(fx - std::round(fx)) < 1e-3f || std::abs(fy - std::round(fy)) < 1e-3f)
            continue;
        ++checked;
        EXPECT_NEAR(env.pdf(s.wi), s.pdf, 1e-3f * s.pdf);
        EXPECT_EQ(env.eval(s.wi), s.radiance);
    }
    EXPECT_GT(checked, 19000);
}

// Escaped rays ask for radiance and density in one call; it must return the radiance
// of the direction's texel, read from the map's own data (the seam at u = 1 and the
// poles included; rotated maps agree with eval(dir) and pdf(dir)), and its density
// must be the piecewise-constant one: texel weight / mean weight / (2 pi^2 sin theta),
// the weight being luminance x sin(theta at the row centre). Non-finite directions see
// nothing, with density 0.
TEST(Environment, EvalWithPdfEqualsEvalAndTheTexelDensity) {
    const int w = 64, h = 32;
    const std::vector<float> rgb = make_test_rgb(w, h);
    const Environment env = make_test_map(w, h, 0.0f);  // unrotated: u = 1 is the seam
    const Environment rotated = make_test_map(w, h, 0.7f);
    auto texel_rgb = [&](int x, int y) {
        const float* p = &rgb[static_cast<size_t>((y * w + x) * 3)];
        return vec3(p[0], p[1], p[2]);
    };
    // The map's weights from its own data: luminance x sin(theta at the row centre).
    std::vector<double> weight(static_cast<size_t>(w * h));
    double mean = 0.0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const double wt = luminance(texel_rgb(x, y)) *
                              std::sin(kPi * (static_cast<float>(y) + 0.5f) / h);
            weight[static_cast<size_t>(y * w + x)] = wt;
            mean += wt / (w * h);
        }
    Pcg32 rng(5);
    std::vector<vec3> dirs = {vec3(0, 1, 0), vec3(0, -1, 0), vec3(0, 0, -1), vec3(0, 0, 1),
                              glm::normalize(vec3(-1e-7f, 0.3f, 1.0f)),  // u just above 0
                              glm::normalize(vec3(1e-7f, -0.2f, 1.0f))};  // u just below 1
    for (int i = 0; i < 20000; ++i)
        dirs.push_back(sample_uniform_sphere(vec2(rng.next_float(), rng.next_float())));
    for (const vec3& d : dirs) {
        for (const Environment* e : {&env, &rotated}) {
            float pdf = -1.0f;
            const vec3 le = e->eval(d, &pdf);
            ASSERT_EQ(le, e->eval(d)) << d.x << " " << d.y << " " << d.z;
            ASSERT_EQ(pdf, e->pdf(d));
        }
        float pdf = -1.0f;
        const vec3 le = env.eval(d, &pdf);
        const vec2 uv = direction_to_equirect(d);
        const float sin_theta = std::sqrt(d.x * d.x + d.z * d.z);
        const int x = std::clamp(static_cast<int>((uv.x - std::floor(uv.x)) * w), 0, w - 1);
        const int y = std::clamp(static_cast<int>(uv.y * h), 0, h - 1);
        const double expected = sin_theta > 0.0f
            ? weight[static_cast<size_t>(y * w + x)] / mean / (2.0 * kPi * kPi * sin_theta)
            : 0.0;
        // Away from texel borders, where float rounding may pick the neighbour.
        const float fx = (uv.x - std::floor(uv.x)) * w, fy = uv.y * h;
        if (std::abs(fx - std::round(fx)) < 1e-3f || std::abs(fy - std::round(fy)) < 1e-3f)
            continue;
        ASSERT_EQ(le, texel_rgb(x, y)) << d.x << " " << d.y << " " << d.z;
        ASSERT_NEAR(pdf, expected, 1e-3 * expected + 1e-9) << d.x << " " << d.y << " " << d.z;
    }
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const vec3& bad : {vec3(nan, 0, 1), vec3(0, nan, 0), vec3(INFINITY, 0, 0)}) {
        float pdf = -1.0f;
        EXPECT_EQ(env.eval(bad, &pdf), vec3(0.0f));
        EXPECT_EQ(pdf, 0.0f);
        EXPECT_EQ(env.eval(bad), vec3(0.0f));
    }
    const Environment uniform = Environment::make_uniform(vec3(0.5f));
    float pdf = 0.0f;
    EXPECT_EQ(uniform.eval(vec3(0, 1, 0), &pdf), vec3(0.5f));
    EXPECT_EQ(pdf, uniform_sphere_pdf());
}

// A 1k map is sampled in two levels (cells of 4 x 4 texels, then the texel inside the
// cell); the density must still be the full-resolution one. A one-texel "sun" holding
// most of the luminance is hit with exactly its texel probability, and every sample's
// pdf and radiance agree with pdf() and eval().
TEST(Environment, TwoLevelSamplingIsExactAtTexelResolution) {
    constexpr int w = 1024, h = 512;
    std::vector<float> rgb(static_cast<size_t>(w) * h * 3, 0.05f);
    const int sun_x = 601, sun_y = 203;  // not on a block boundary
    for (int c = 0; c < 3; ++c) rgb[(static_cast<size_t>(sun_y) * w + sun_x) * 3 + c] = 2.0e5f;
    const Environment env = Environment::make_from_rgb(w, h, rgb, 0.0f, 1.0f);
    // The sun's texel probability: its weight over all weights (luminance x sin(theta)
    // of the texel row; luminance of grey v is v).
    double total = 0.0, sun = 0.0;
    for (int y = 0; y < h; ++y) {
        const double s = std::sin(kPi * (y + 0.5) / h);
        total += s * 0.05 * (w - (y == sun_y ? 1 : 0));
        if (y == sun_y) sun = s * 2.0e5;
    }
    total += sun;
    const double p_sun = sun / total;
    Pcg32 rng(7);
    constexpr int n = 40000;
    int on_sun = 0;
    for (int i = 0; i < n; ++i) {
        const EnvironmentSample s = env.sample(vec2(rng.next_float(), rng.next_float()));
        ASSERT_GT(s.pdf, 0.0f);
        vec2 uv = direction_to_equirect(s.wi);
        uv.x -= std::floor(uv.x);
        const float fx = uv.x * w, fy = uv.y * h;
        if (std::abs(fx - std::round(fx)) < 1e-2f || std::abs(fy - std::round(fy)) < 1e-2f)
            continue;  // the direction round trip may cross a texel border
        on_sun += static_cast<int>(fx) == sun_x && static_cast<int>(fy) == sun_y;
        EXPECT_NEAR(env.pdf(s.wi), s.pdf, 2e-3f * s.pdf);
        EXPECT_EQ(env.eval(s.wi), s.radiance);
    }
    const double sigma = std::sqrt(n * p_sun * (1.0 - p_sun));
    // Samples skipped at borders are at most a few percent; compare with slack for them.
    EXPECT_NEAR(on_sun, n * p_sun, 5.0 * sigma + 0.05 * n * p_sun);
    EXPECT_GT(on_sun, n * p_sun * 0.9);
}

// Maps are stored and sampled by cells of up to 4 x 4 texels: single texels for a map
// whose size does not halve (1001 x 500), 2 x 2 for 512 x 256 (the studio map's size)
// and 1000 x 502 (which halves only once), 4 x 4 for 1k and 2k maps (coarse grids of
// 256 and 512 cells across).
// Whatever the cell size, a one-texel sun is hit with its texel probability, texels of
// weight 0 inside a sampled cell are never chosen, and eval() of the direction a sample
// gives finds that sample's texel: the cell-by-cell texel order is the same one for
// both.
TEST(Environment, CellSamplingIsExactForEveryCellSize) {
    struct Size {
        int w, h;
    };
    for (const Size size : {Size{1001, 500}, Size{512, 256}, Size{1000, 502}, Size{1024, 512},
                            Size{2048, 1024}}) {
        const int w = size.w, h = size.h;
        std::vector<float> rgb(static_cast<size_t>(w) * h * 3, 0.0f);
        // A checkerboard of black and grey texels (so every cell mixes weights 0 and >0,
        // the black ones in varying positions) and a sun off the cell boundaries.
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                if ((x + y) % 2 == 0)
                    for (int c = 0; c < 3; ++c)
                        rgb[(static_cast<size_t>(y) * w + x) * 3 + c] = 0.05f + 0.01f * static_cast<float>(x % 3);
        const int sun_y = h * 2 / 5 + 1;
        const int sun_x = w * 3 / 5 + 1 + (w * 3 / 5 + 1 + sun_y) % 2;  // a grey texel
        ASSERT_EQ((sun_x + sun_y) % 2, 0);
        for (int c = 0; c < 3; ++c)
            rgb[(static_cast<size_t>(sun_y) * w + sun_x) * 3 + c] = 2.0e5f;
        const Environment env = Environment::make_from_rgb(w, h, rgb, 0.0f, 1.0f);
        double total = 0.0, sun = 0.0;
        for (int y = 0; y < h; ++y) {
            const double st = std::sin(kPi * (y + 0.5) / h);
            for (int x = 0; x < w; ++x) {
                const double l = rgb[(static_cast<size_t>(y) * w + x) * 3];  // grey
                total += st * l;
                if (x == sun_x && y == sun_y) sun = st * l;
            }
        }
        const double p_sun = sun / total;
        Pcg32 rng(11);
        constexpr int n = 40000;
        int on_sun = 0, checked = 0;
        for (int i = 0; i < n; ++i) {
            const vec2 u(rng.next_float(), rng.next_float());
            const EnvironmentSample s = env.sample(u);
            ASSERT_GT(s.pdf, 0.0f) << w << " " << u.x << " " << u.y;
            ASSERT_GT(luminance(s.radiance), 0.0f) << w;  // never a black texel
            vec2 uv = direction_to_equirect(s.wi);
            uv.x -= std::floor(uv.x);
            const float fx = uv.x * static_cast<float>(w), fy = uv.y * static_cast<float>(h);
            if (std::abs(fx - std::round(fx)) < 1e-2f || std::abs(fy - std::round(fy)) < 1e-2f)
                continue;  // the direction round trip may cross a texel border
            ++checked;
            const int tx = static_cast<int>(fx), ty = static_cast<int>(fy);
            on_sun += tx == sun_x && ty == sun_y;
            const float* texel = &rgb[(static_cast<size_t>(ty) * w + tx) * 3];
            ASSERT_EQ(s.radiance, vec3(texel[0], texel[1], texel[2])) << w << " " << tx << " " << ty;
            ASSERT_EQ(env.eval(s.wi), s.radiance);
            ASSERT_NEAR(env.pdf(s.wi), s.pdf, 2e-3f * s.pdf);
        }
        EXPECT_GT(checked, n * 9 / 10);
        const double sigma = std::sqrt(n * p_sun * (1.0 - p_sun));
        EXPECT_NEAR(on_sun, n * p_sun, 5.0 * sigma + 0.05 * n * p_sun) << w;
    }
}

// choose_cell(u, above) drops a cell only when every direction it could give lies below
// the plane of `above` (the integrator then rejects the sample anyway, so images do not
// change), and otherwise gives choose_cell(u)'s cell exactly. Normals include the axes
// and near-horizon ones, maps include rotation, uneven cell grids and cells too wide to
// bound.
TEST(Environment, DroppedCellsHoldOnlyDirectionsBelowTheSurface) {
    struct Case {
        int w, h;
        float rotation;
    };
    for (const Case c : {Case{1024, 512, 0.4f}, Case{1001, 500, 0.0f}, Case{2048, 1024, -2.0f},
                         Case{64, 32, 0.7f}, Case{4, 2, 0.0f}}) {
        const Environment env = make_test_map(c.w, c.h, c.rotation);
        Pcg32 rng(5);
        std::vector<vec3> normals = {vec3(0, 1, 0), vec3(0, -1, 0), vec3(1, 0, 0),
                                     vec3(0, 0, -1), glm::normalize(vec3(1, 1e-3f, 0))};
        for (int i = 0; i < 60; ++i)
            normals.push_back(sample_uniform_sphere(vec2(rng.next_float(), rng.next_float())));
        int dropped = 0, total = 0;
        float closest = -1.0f;  // the highest dot(wi, above) of a dropped cell's sample
        for (const vec3& above : normals)
            for (int i = 0; i < 2000; ++i) {
                const vec2 u(rng.next_float(), rng.next_float());
                const EnvironmentCell all = env.choose_cell(u);
                const EnvironmentCell kept = env.choose_cell(u, above);
                ASSERT_TRUE(all.records) << c.w;
                ++total;
                if (kept.records) {
                    ASSERT_EQ(kept.records, all.records);
                    ASSERT_EQ(kept.cx, all.cx);
                    ASSERT_EQ(kept.cy, all.cy);
                    ASSERT_EQ(kept.fx, all.fx);
                    ASSERT_EQ(kept.fy, all.fy);
                    continue;
                }
                ++dropped;
                // Positions across the dropped cell (its texels by weight), not only u's.
                for (float fy : {0.0f, 0.3f, 0.7f, kOneMinusEpsilon})
                    for (float fx : {0.0f, 0.5f, kOneMinusEpsilon}) {
                        EnvironmentCell probe = all;
                        probe.fx = fx;
                        probe.fy = fy;
                        const EnvironmentSample s = env.sample_cell(probe);
                        if (s.pdf > 0.0f) closest = std::max(closest, glm::dot(s.wi, above));
                    }
                ASSERT_LT(closest, 0.0f) << c.w << " above " << above.x << " " << above.y
                                         << " " << above.z;
            }
        // About half of all cells lie below a plane; cells that straddle it are kept.
        if (c.w >= 64) {
            EXPECT_GT(dropped, total * 4 / 10) << c.w;
        } else {
            EXPECT_EQ(dropped, 0);  // 1 x 1 texel cells of a 4 x 2 map span 90 degrees
        }
        EXPECT_LT(dropped, total * 6 / 10) << c.w;
    }
}

// Sample numbers outside [0, 1) or NaN (glint's sampler never makes them) give either
// no sample or a valid one, and never read outside the map (the sanitizer build checks).
TEST(Environment, SampleOfBadNumbersIsSafe) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const Environment& env : {make_test_map(1024, 512, 0.0f), make_test_map(64, 32, 0.0f)})
        for (const vec2 u : {vec2(nan, 0.5f), vec2(0.5f, nan), vec2(nan), vec2(-1.0f, 2.0f),
                             vec2(1.0f), vec2(INFINITY, -INFINITY)}) {
            const EnvironmentSample s = env.sample(u);
            if (s.pdf > 0.0f) {
                EXPECT_TRUE(is_finite(s.wi));
                EXPECT_NEAR(glm::length(s.wi), 1.0f, 1e-5f);
            } else {
                EXPECT_EQ(s.pdf, 0.0f);
            }
        }
}

// locate() + eval(texel) is the integrator's way to ask eval(dir): located before the
// ray is traced and prefetched, read when it escapes. It must give the same radiance and
// density, also for non-finite directions and for a uniform environment.
TEST(Environment, LocatedTexelEvaluatesLikeTheDirection) {
    const Environment maps[] = {make_test_map(1024, 512, 0.4f), make_test_map(64, 32, 0.0f),
                                Environment::make_uniform(vec3(0.3f, 0.4f, 0.5f))};
    Pcg32 rng(3);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    std::vector<vec3> dirs = {vec3(0, 1, 0), vec3(0, -1, 0), vec3(nan, 0, 1), vec3(INFINITY, 0, 0)};
    for (int i = 0; i < 5000; ++i)
        dirs.push_back(sample_uniform_sphere(vec2(rng.next_float(), rng.next_float())));
    for (const Environment& env : maps)
        for (const vec3& d : dirs) {
            const EnvironmentTexel t = env.locate(d);
            env.prefetch(t);
            float pdf_dir = -1.0f, pdf_texel = -2.0f;
            const vec3 by_dir = env.eval(d, &pdf_dir);
            const vec3 by_texel = env.eval(t, &pdf_texel);
            ASSERT_EQ(by_dir, by_texel);
            ASSERT_EQ(pdf_dir, pdf_texel);
            ASSERT_EQ(t.valid, env.kind() == Environment::Kind::Map && is_finite(d));
            // What each kind gives without a located texel: a map nothing, a uniform
            // environment its radiance and the uniform density.
            if (env.kind() == Environment::Kind::Uniform) {
                ASSERT_EQ(by_texel, vec3(0.3f, 0.4f, 0.5f));
                ASSERT_EQ(pdf_texel, uniform_sphere_pdf());
            } else if (!t.valid) {
                ASSERT_EQ(by_texel, vec3(0.0f));
                ASSERT_EQ(pdf_texel, 0.0f);
            }
        }
}

TEST(Environment, PdfIntegratesToOne) {
    const Environment env = make_test_map(64, 32, 0.3f);
    // Midpoint quadrature in (theta, phi) with the sin(theta) Jacobian, 8x finer than
    // the map in each direction (the pdf has a 1 / sin(theta) factor that a grid in
    // cos(theta) would resolve poorly at the poles).
    const int nt = 256, np = 512;
    double sum = 0.0;
    for (int i = 0; i < nt; ++i) {
        const double theta = kPi * (i + 0.5) / nt;
        const double y = std::cos(theta), r = std::sin(theta);
        for (int j = 0; j < np; ++j) {
            const double phi = 2.0 * kPi * (j + 0.5) / np;
            sum += r * env.pdf(vec3(static_cast<float>(r * std::cos(phi)),
                                    static_cast<float>(y),
                                    static_cast<float>(r * std::sin(phi))));
        }
    }
    EXPECT_NEAR(sum * (kPi / nt) * (2.0 * kPi / np), 1.0, 1e-3);
}

TEST(Environment, ImportanceSampledIntegralMatchesTheMap) {
    constexpr int w = 64, h = 32;
    const Environment env = make_test_map(w, h, 0.0f);
    // The exact integral of the piecewise-constant map: texel solid angle
    // (2 pi / w) (cos theta0 - cos theta1).
    std::vector<float> rgb(w * h * 3);
    dvec3 exact(0.0);
    for (int y = 0; y < h; ++y) {
        const double pi = kPi;
        const double t0 = pi * y / h, t1 = pi * (y + 1) / h;
        const double omega = 2.0 * kPi / w * (std::cos(t0) - std::cos(t1));
        for (int x = 0; x < w; ++x) {
            const vec3 d = equirect_to_direction(
                vec2((static_cast<float>(x) + 0.5f) / w, (static_cast<float>(y) + 0.5f) / h));
            exact += dvec3(env.eval(d)) * omega;
        }
    }
    Pcg32 rng(8);
    dvec3 sum(0.0), sum2(0.0);
    constexpr int kN = 400000;
    for (int i = 0; i < kN; ++i) {
        const EnvironmentSample s = env.sample(vec2(rng.next_float(), rng.next_float()));
        const dvec3 v = dvec3(s.radiance) / static_cast<double>(s.pdf);
        sum += v;
        sum2 += v * v;
    }
    const dvec3 mean = sum / double(kN);
    for (int c = 0; c < 3; ++c) {
        const double err = std::sqrt((sum2[c] / kN - mean[c] * mean[c]) / kN);
        EXPECT_NEAR(mean[c], exact[c], 5.0 * err + 1e-4 * exact[c]) << c;
    }
    // Luminance integral used for light selection (texel-centre sin theta): within 0.2%.
    const double lum_exact = 0.2126 * exact.x + 0.7152 * exact.y + 0.0722 * exact.z;
    EXPECT_NEAR(env.luminance_integral(), lum_exact, 2e-3 * lum_exact);
}

// Map sampling must carry the stratification of its numbers over to directions: glint's
// sampler gives each pixel a stratified set of (u.x, u.y), and on rough surfaces under a
// smooth map (thumbnails: the studio map at 16 spp) most of the noise reduction comes
// from that. The irradiance-like integral of the studio map's luminance times
// max(0, n . w) is estimated from 256 numbers, once on a jittered 16 x 16 grid and once
// independent; over 64 repetitions the stratified estimates' RMS error must be well
// below the independent ones' (the inverted CDFs give 0.11-0.34 for these normals). An
// alias table for the cell choice, which keeps the density but scatters nearby u over
// unrelated cells, gave 0.77-1.08 here, and had raised the RMSE of a 16-spp render of
// scenes/mr_spheres.gltf by 29%.
TEST(Environment, StratifiedNumbersGiveStratifiedSamples) {
    const Environment env = Environment::make_studio();
    for (const vec3 n : {glm::normalize(vec3(-0.55f, 0.6f, 0.6f)), vec3(0.0f, 1.0f, 0.0f),
                         glm::normalize(vec3(1.0f, -0.2f, -0.3f))}) {
        const auto estimate = [&](const vec2& u) {
            const EnvironmentSample s = env.sample(u);
            if (!(s.pdf > 0.0f)) return 0.0;
            return static_cast<double>(luminance(s.radiance)) *
                   std::max(0.0, static_cast<double>(glm::dot(n, s.wi))) /
                   static_cast<double>(s.pdf);
        };
        // The reference: many independent samples.
        Pcg32 ref_rng(77);
        double reference = 0.0;
        constexpr int kRef = 1 << 21;
        for (int i = 0; i < kRef; ++i)
            reference += estimate(vec2(ref_rng.next_float(), ref_rng.next_float()));
        reference /= kRef;
        ASSERT_GT(reference, 0.0);
        constexpr int kGrid = 16, kRepeats = 64;
        Pcg32 rng(5);
        double err_strat = 0.0, err_iid = 0.0;
        for (int r = 0; r < kRepeats; ++r) {
            double strat = 0.0, iid = 0.0;
            for (int i = 0; i < kGrid; ++i)
                for (int j = 0; j < kGrid; ++j) {
                    const vec2 jitter(rng.next_float(), rng.next_float());
                    strat += estimate(vec2((static_cast<float>(i) + jitter.x) / kGrid,
                                           (static_cast<float>(j) + jitter.y) / kGrid));
                    iid += estimate(vec2(rng.next_float(), rng.next_float()));
                }
            strat /= kGrid * kGrid;
            iid /= kGrid * kGrid;
            err_strat += (strat - reference) * (strat - reference);
            err_iid += (iid - reference) * (iid - reference);
        }
        const double ratio = std::sqrt(err_strat / err_iid);
        EXPECT_LT(ratio, 0.5) << "normal " << n.x << " " << n.y << " " << n.z;
    }
}

TEST(Environment, UniformEnvironment) {
    const Environment env = Environment::make_uniform(vec3(0.5f, 1.0f, 2.0f));
    EXPECT_EQ(env.kind(), Environment::Kind::Uniform);
    EXPECT_EQ(env.eval(vec3(0, -1, 0)), vec3(0.5f, 1.0f, 2.0f));
    EXPECT_FLOAT_EQ(env.pdf(vec3(1, 0, 0)), 1.0f / (4.0f * kPi));
    const EnvironmentSample s = env.sample(vec2(0.2f, 0.9f));
    EXPECT_FLOAT_EQ(s.pdf, 1.0f / (4.0f * kPi));
    EXPECT_EQ(s.radiance, vec3(0.5f, 1.0f, 2.0f));
    EXPECT_NEAR(env.luminance_integral(), 4.0f * kPi * luminance(vec3(0.5f, 1.0f, 2.0f)), 1e-4f);
    EXPECT_TRUE(Environment::make_uniform(vec3(0.0f)).is_black());
    const Environment black_map = Environment::make_from_rgb(4, 2, std::vector<float>(24, 0.0f),
                                                             0.0f, 1.0f);
    EXPECT_TRUE(black_map.is_black());
    EXPECT_EQ(black_map.sample(vec2(0.5f)).pdf, 0.0f);
    EXPECT_EQ(black_map.pdf(vec3(0, 0, -1)), 0.0f);
}

TEST(Environment, FromImageChannelsWarningsAndErrors) {
    FloatImage img(2, 1, {"B", "G", "R", "A"});
    img.at(0, 0, 0) = 3.0f, img.at(0, 0, 1) = 2.0f, img.at(0, 0, 2) = 1.0f;
    img.at(1, 0, 0) = -1.0f, img.at(1, 0, 1) = NAN, img.at(1, 0, 2) = 4.0f;
    Diagnostics diag;
    auto env = Environment::make_from_image(img, 0.0f, 1.0f, diag);
    ASSERT_TRUE(env.ok());
    ASSERT_EQ(diag.warnings.size(), 1u);
    // Column 0 covers u in [0, 0.5): toward -X (u = 0.25).
    EXPECT_EQ(env->eval(vec3(-1, 0, 0)), vec3(1, 2, 3));
    EXPECT_EQ(env->eval(vec3(1, 0, 0)), vec3(4, 0, 0));
    Diagnostics d2;
    EXPECT_FALSE(Environment::make_from_image(FloatImage(), 0.0f, 1.0f, d2).ok());
}

TEST(Environment, StudioIsSoftNeutralAndNormalised) {
    const Environment env = Environment::make_studio();
    ASSERT_EQ(env.kind(), Environment::Kind::Map);
    ASSERT_FALSE(env.is_black());
    const vec3 key = glm::normalize(vec3(-0.55f, 0.60f, 0.60f));
    const vec3 l_key = env.eval(key);
    const vec3 l_floor = env.eval(vec3(0, -1, 0));
    const vec3 l_top = env.eval(vec3(0, 1, 0));
    EXPECT_GT(luminance(l_key), 5.0f * luminance(l_top));
    EXPECT_GT(luminance(l_top), luminance(l_floor));
    // Neutral: the key is only slightly warm.
    EXPECT_NEAR(l_key.x / l_key.z, 1.0f, 0.1f);
    // Irradiance / pi on a white Lambertian facing the key is ~1 (the normalisation).
    const int nt = 400, np = 800;
    double e = 0.0;
    for (int i = 0; i < nt; ++i) {
        const double y = 1.0 - 2.0 * (i + 0.5) / nt;
        const double r = std::sqrt(1.0 - y * y);
        for (int j = 0; j < np; ++j) {
            const double phi = 2.0 * kPi * (j + 0.5) / np;
            const vec3 d(static_cast<float>(r * std::cos(phi)), static_cast<float>(y),
                         static_cast<float>(r * std::sin(phi)));
            e += luminance(env.eval(d)) * std::max(0.0f, glm::dot(d, key));
        }
    }
    e *= (2.0 / nt) * (2.0 * kPi / np);
    EXPECT_NEAR(e / kPi, 1.0, 0.02);
    for (float v : make_studio_image(64, 32)) ASSERT_TRUE(is_finite(v) && v >= 0.0f);
}

}  // namespace
}  // namespace glint
