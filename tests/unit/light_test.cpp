// Tests of src/light: KHR_lights_punctual spot falloff, range window and units, emissive
// triangles (sidedness, textured emission), and the light sampler (power-proportional
// selection, pdf consistency for MIS, irradiance of an area light against Lambert's
// closed form for polygons).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/rng.h"
#include "light/light_sampler.h"
#include "material/bsdf.h"
#include "material/shading_point.h"

namespace glint {
namespace {

Light spot_light(float inner, float outer, float intensity) {
    Light l;
    l.type = LightType::Spot;
    l.inner_cone_angle = inner;
    l.outer_cone_angle = outer;
    l.intensity = intensity;
    return l;
}

TEST(Punctual, SpotFalloffFollowsTheSpec) {
    const PunctualLight p = make_punctual_light(spot_light(0.3f, 0.6f, 8.0f), vec3(0.0f),
                                                vec3(0, 0, -1));
    auto li_at = [&](float angle) {
        const vec3 point = 2.0f * vec3(std::sin(angle), 0.0f, -std::cos(angle));
        return sample_punctual(p, point).li.x;
    };
    // Inside the inner cone: full intensity / d^2.
    EXPECT_NEAR(li_at(0.0f), 8.0f / 4.0f, 1e-5f);
    EXPECT_NEAR(li_at(0.25f), 8.0f / 4.0f, 1e-5f);
    // Outside the outer cone: nothing.
    EXPECT_EQ(li_at(0.65f), 0.0f);
    // Between: ((cos a - cos outer) / (cos inner - cos outer))^2, the spec's reference
    // code written out.
    const float a = 0.45f;
    const float t = (std::cos(a) - std::cos(0.6f)) / (std::cos(0.3f) - std::cos(0.6f));
    EXPECT_NEAR(li_at(a), 2.0f * t * t, 1e-5f);
    // Monotonic decrease from inner to outer.
    float prev = li_at(0.3f);
    for (float x = 0.31f; x < 0.6f; x += 0.01f) {
        EXPECT_LE(li_at(x), prev + 1e-7f);
        prev = li_at(x);
    }
    EXPECT_NEAR(spot_falloff(p, vec3(0, 0, -1)), 1.0f, 1e-6f);
}

TEST(Punctual, PointRangeWindowAndUnits) {
    Light l;
    l.type = LightType::Point;
    l.intensity = 10.0f;
    l.color = vec3(1.0f, 0.5f, 0.25f);
    l.range = 4.0f;
    const PunctualLight p = make_punctual_light(l, vec3(1, 2, 3), vec3(0, 0, -1));
    // d = 2: window 1 - (2/4)^4 = 15/16; candela / d^2.
    const PunctualSample s = sample_punctual(p, vec3(1, 2, 1));
    EXPECT_NEAR(s.distance, 2.0f, 1e-6f);
    EXPECT_NEAR(glm::length(s.wi - vec3(0, 0, 1)), 0.0f, 1e-6f);
    EXPECT_NEAR(s.li.x, 10.0f * (15.0f / 16.0f) / 4.0f, 1e-5f);
    EXPECT_NEAR(s.li.y, 0.5f * 10.0f * (15.0f / 16.0f) / 4.0f, 1e-5f);
    EXPECT_EQ(sample_punctual(p, vec3(1, 2, -1)).li, vec3(0.0f));  // at the range
    EXPECT_EQ(sample_punctual(p, vec3(1, 2, -3)).li, vec3(0.0f));  // beyond it
    EXPECT_FLOAT_EQ(range_window(3.0f, 0.0f), 1.0f);               // no range: 1 / d^2 only
    l.range = 0.0f;
    const PunctualLight inf = make_punctual_light(l, vec3(0.0f), vec3(0, 0, -1));
    EXPECT_NEAR(sample_punctual(inf, vec3(0, 0, 100)).li.x, 10.0f / 1e4f, 1e-9f);
    // Power: 4 pi I (luminance-weighted).
    EXPECT_NEAR(punctual_power(inf, 1.0f),
                4.0f * kPi * 10.0f * (0.2126f + 0.7152f * 0.5f + 0.0722f * 0.25f), 1e-3f);
}

TEST(Punctual, DirectionalIsInLuxWithoutFalloff) {
    Light l;
    l.type = LightType::Directional;
    l.intensity = 3.0f;
    const PunctualLight p = make_punctual_light(l, vec3(5.0f), vec3(0, -2, 0));
    const PunctualSample s = sample_punctual(p, vec3(100, -50, 3));
    EXPECT_EQ(s.wi, vec3(0, 1, 0));  // toward the light, against its direction
    EXPECT_TRUE(std::isinf(s.distance));
    EXPECT_EQ(s.li, vec3(3.0f));
    EXPECT_NEAR(punctual_power(p, 2.0f), kPi * 4.0f * 3.0f, 1e-4f);
}

TEST(Punctual, BadValuesUseDefaults) {
    Light l = spot_light(NAN, 3.0f, NAN);
    l.color = vec3(NAN);
    const PunctualLight p = make_punctual_light(l, vec3(NAN), vec3(0.0f));
    EXPECT_EQ(p.intensity, vec3(1.0f));
    EXPECT_EQ(p.position, vec3(0.0f));
    EXPECT_EQ(p.direction, vec3(0, 0, -1));
    EXPECT_NEAR(p.cos_outer, 0.0f, 1e-6f);  // outer clamped to pi / 2
}

// A scene with material 0 emitting (2, 2, 2) single-sided, material 1 double-sided, and
// material 2 with an emissive texture (a 1x1 sRGB image of code 188).
Scene make_scene() {
    Scene s;
    Material m0;
    m0.emissive_factor = vec3(1.0f);
    m0.emissive_strength = 2.0f;
    Material m1 = m0;
    m1.double_sided = true;
    Material m2;
    m2.emissive_factor = vec3(1.0f, 0.5f, 1.0f);
    m2.emissive_texture.texture = 0;
    s.materials = {m0, m1, m2};
    Image img;
    img.width = img.height = 1;
    img.pixels = {188, 188, 188, 255};
    s.images.push_back(img);
    Texture t;
    t.image = 0;
    s.textures.push_back(t);
    return s;
}

// Triangle in the plane y = height, front face toward -y (counter-clockwise seen from
// below), covering [x0, x0 + size] x [z0, z0 + size] / 2.
EmissiveTriangle tri(float x0, float z0, float size, float height, int32_t material) {
    EmissiveTriangle t;
    t.p0 = vec3(x0, height, z0);
    t.p1 = vec3(x0 + size, height, z0);
    t.p2 = vec3(x0, height, z0 + size);
    t.material = material;
    return t;
}

TEST(Emissive, SidednessAndTexturedEmission) {
    const Scene scene = make_scene();
    const EmissiveTriangle t = tri(0, 0, 1, 1, 0);
    const EmissiveTriangleInfo info = compute_emissive_info(scene, t);
    EXPECT_NEAR(info.area, 0.5f, 1e-6f);
    EXPECT_NEAR(glm::length(info.normal - vec3(0, -1, 0)), 0.0f, 1e-6f);
    const vec3 down(0, -1, 0);  // toward the front side
    EXPECT_EQ(eval_triangle_emission(scene, t, info, nullptr, nullptr, vec2(0.3f), down),
              vec3(2.0f));
    EXPECT_EQ(eval_triangle_emission(scene, t, info, nullptr, nullptr, vec2(0.3f), -down),
              vec3(0.0f));
    const EmissiveTriangle t1 = tri(0, 0, 1, 1, 1);
    const EmissiveTriangleInfo i1 = compute_emissive_info(scene, t1);
    EXPECT_EQ(eval_triangle_emission(scene, t1, i1, nullptr, nullptr, vec2(0.3f), -down),
              vec3(2.0f));
    const EmissiveTriangle t2 = tri(0, 0, 1, 1, 2);
    const EmissiveTriangleInfo i2 = compute_emissive_info(scene, t2);
    const vec3 e = eval_triangle_emission(scene, t2, i2, nullptr, nullptr, vec2(0.2f), down);
    EXPECT_NEAR(e.x, 0.5029f, 2e-4f);  // factor x sRGB-decoded code 188
    EXPECT_NEAR(e.y, 0.5f * 0.5029f, 2e-4f);
    EXPECT_NEAR(i2.average_emission.x, 0.5029f, 2e-4f);
}

// KHR_materials_clearcoat dims emission by the coat at the emitting point. A light
// sample of a coated emitter shades its point as a ray hit there is shaded: the coat's
// strength texture and its normal map at the point's UV, seen from the receiver.
TEST(LightSampler, CoatedEmitterSamplesCarryTheShadedEmission) {
    Scene scene = make_scene();
    // Image 1: a coat normal map tilted toward +x (R 230); image 2: coat strength R 200.
    for (const uint8_t r : {uint8_t{230}, uint8_t{200}}) {
        Image img;
        img.width = img.height = 1;
        img.pixels = {r, 128, 200, 255};
        scene.images.push_back(img);
        Texture t;
        t.image = static_cast<int32_t>(scene.images.size()) - 1;
        scene.textures.push_back(t);
    }
    Material coated = scene.materials[2];  // textured emission, single-sided
    coated.clearcoat_factor = 1.0f;
    coated.clearcoat_normal_texture.texture = 1;
    coated.clearcoat_texture.texture = 2;
    coated.clearcoat_texture.tex_coord = 1;  // a UV set the emissive texture does not use
    scene.materials.push_back(coated);
    const auto material = static_cast<int32_t>(scene.materials.size()) - 1;

    const EmissiveTriangle t = tri(-1, -1, 2, 1, material);  // in y = 1, facing -y
    EmitterSurface surface;
    const vec2 uv0[3] = {vec2(0.0f), vec2(1.0f, 0.0f), vec2(0.0f, 1.0f)};
    for (int v = 0; v < 3; ++v) {
        SurfaceAttributes& a = surface.vertex[static_cast<size_t>(v)];
        a.shading_normal = vec3(0, -1, 0);
        a.tangent = vec4(1, 0, 0, 1);
        a.uv_count = 2;
        a.uv = {uv0[v], vec2(0.5f), vec2(0.0f), vec2(0.0f)};
    }
    EmitterSurfaces surfaces;
    surfaces.index = {0};
    surfaces.surfaces = {surface};
    LightSampler ls;
    ls.build(scene, nullptr, {}, {t}, Bounds3(), surfaces);
    // The renderer's form, with the materials' textures bound once.
    const std::vector<MaterialTextures> bound = bind_scene_materials(scene);
    LightSampler fast;
    fast.build(scene, nullptr, {}, {t}, Bounds3(), surfaces, &bound);
    LightSampler bare;  // the same triangle without its surface: undimmed
    bare.build(scene, nullptr, {}, {t}, Bounds3());
    Pcg32 rng(5);
    int dimmed_more = 0;
    for (int i = 0; i < 2000; ++i) {
        const vec3 p(4.0f * rng.next_float() - 2.0f, -0.5f * rng.next_float(),
                     4.0f * rng.next_float() - 2.0f);
        const float u_select = rng.next_float();
        const vec2 u(rng.next_float(), rng.next_float());
        const LightSample s = ls.sample(p, u_select, u);
        ASSERT_TRUE(s.valid);
        // What a ray from p hitting that point would see.
        const float b2 = 1.0f - s.bary.x - s.bary.y;
        SurfaceAttributes hit;
        hit.geometric_normal = vec3(0, -1, 0);
        hit.shading_normal = vec3(0, -1, 0);
        hit.tangent = vec4(1, 0, 0, 1);
        hit.uv_count = 2;
        hit.uv = {s.bary.y * uv0[1] + b2 * uv0[2], vec2(0.5f), vec2(0.0f), vec2(0.0f)};
        const vec3 seen = compute_shading_point(scene, material, hit, -s.wi).emission;
        ASSERT_NEAR(s.li.x, seen.x, 1e-4f * seen.x);
        ASSERT_NEAR(s.li.y, seen.y, 1e-4f * seen.y);
        // The integrator's deferred form and eval_triangle agree.
        const LightSample g = ls.sample_geometry(p, ls.choose(u_select, u));
        ASSERT_EQ(ls.radiance(g), s.li);
        ASSERT_EQ(fast.radiance(fast.sample_geometry(p, fast.choose(u_select, u))), s.li);
        ASSERT_NEAR(ls.eval_triangle(0, s.bary, p).x, s.li.x, 1e-4f * s.li.x);
        // Dimmed by the coat: at least by its strength x 0.04, at most entirely.
        const vec3 undimmed = bare.sample(p, u_select, u).li;
        const float strength = 200.0f / 255.0f;
        ASSERT_LE(s.li.x, undimmed.x * (1.0f - strength * kDielectricF0) * (1.0f + 1e-5f));
        ASSERT_GT(s.li.x, 0.0f);
        // The tilted coat normal (toward +x) dims light leaving toward -x more.
        if (s.wi.x > 0.5f && s.li.x < undimmed.x * (1.0f - strength * 0.1f)) ++dimmed_more;
    }
    EXPECT_GT(dimmed_more, 10);
}

TEST(LightSampler, SelectsInProportionToPower) {
    const Scene scene = make_scene();
    // Triangles of area 0.5 and 4.5 with radiance 2, and a point light.
    std::vector<EmissiveTriangle> tris = {tri(0, 0, 1, 1, 0), tri(0, 0, 3, 1, 0)};
    Light l;
    l.intensity = 0.5f;  // point: 4 pi I = 2 pi
    std::vector<PunctualLight> pl = {make_punctual_light(l, vec3(0, 5, 0), vec3(0, 0, -1))};
    LightSampler ls;
    ls.build(scene, nullptr, pl, tris, Bounds3());
    // Expected powers: 2 pi (point), pi * 0.5 * 2 = pi, pi * 4.5 * 2 = 9 pi; total 12 pi.
    EXPECT_NEAR(ls.punctual_selection_probability(0), 2.0f / 12.0f, 1e-6f);
    EXPECT_NEAR(ls.triangle_selection_probability(0), 1.0f / 12.0f, 1e-6f);
    EXPECT_NEAR(ls.triangle_selection_probability(1), 9.0f / 12.0f, 1e-6f);
    EXPECT_EQ(ls.environment_selection_probability(), 0.0f);
    Pcg32 rng(3);
    int counts[3] = {0, 0, 0};
    constexpr int kN = 120000;
    for (int i = 0; i < kN; ++i) {
        const LightSample s = ls.sample(vec3(0.2f, 0, 0.2f), rng.next_float(),
                                        vec2(rng.next_float(), rng.next_float()));
        ASSERT_TRUE(s.valid);
        if (s.kind == LightKind::Punctual) {
            counts[0]++;
            EXPECT_TRUE(s.delta);
            EXPECT_NEAR(s.pdf, 2.0f / 12.0f, 1e-6f);
        } else {
            counts[1 + s.index]++;
        }
    }
    const double p[3] = {2.0 / 12, 1.0 / 12, 9.0 / 12};
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(counts[i], kN * p[i], 5.0 * std::sqrt(kN * p[i] * (1 - p[i])));
}

TEST(LightSampler, TrianglePdfAndRadianceMatchSamples) {
    const Scene scene = make_scene();
    std::vector<EmissiveTriangle> tris = {tri(-1, -1, 2, 1, 0), tri(0.5f, 0, 1, 2, 2)};
    LightSampler ls;
    ls.build(scene, nullptr, {}, tris, Bounds3());
    Pcg32 rng(4);
    const vec3 p(0.1f, 0.0f, -0.2f);
    for (int i = 0; i < 5000; ++i) {
        const LightSample s = ls.sample(p, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
        ASSERT_TRUE(s.valid);
        ASSERT_EQ(s.kind, LightKind::Triangle);
        const vec3 q = p + s.wi * s.distance;
        EXPECT_NEAR(ls.pdf_triangle(s.index, p, q), s.pdf, 1e-3f * s.pdf);
        // Barycentrics of q recovered by least squares in the triangle's plane.
        const EmissiveTriangle& t = tris[s.index];
        const vec3 e1 = t.p0 - t.p2, e2 = t.p1 - t.p2, r = q - t.p2;
        const float d11 = glm::dot(e1, e1), d12 = glm::dot(e1, e2), d22 = glm::dot(e2, e2);
        const float r1 = glm::dot(r, e1), r2 = glm::dot(r, e2), det = d11 * d22 - d12 * d12;
        const vec2 b((d22 * r1 - d12 * r2) / det, (d11 * r2 - d12 * r1) / det);
        const vec3 li = ls.eval_triangle(s.index, b, p);
        EXPECT_NEAR(li.x, s.li.x, 1e-3f * s.li.x);
    }
    // A point above the single-sided emitters (their back) receives nothing.
    const LightSample back = ls.sample(vec3(0, 5, 0), 0.01f, vec2(0.3f, 0.3f));
    EXPECT_FALSE(back.valid);
}

// Irradiance at p (normal n) from a polygon of constant radiance L: Lambert's formula
// E = L / 2 |sum_i angle(v_i, v_i+1) * dot(n, normalize(v_i x v_i+1))|, v_i the unit
// vectors from p to the vertices.
double polygon_irradiance(const std::vector<vec3>& poly, const vec3& p, const vec3& n, double L) {
    double sum = 0.0;
    for (size_t i = 0; i < poly.size(); ++i) {
        const dvec3 a = glm::normalize(dvec3(poly[i] - p));
        const dvec3 b = glm::normalize(dvec3(poly[(i + 1) % poly.size()] - p));
        const double angle = std::acos(std::clamp(glm::dot(a, b), -1.0, 1.0));
        sum += angle * glm::dot(dvec3(n), glm::normalize(glm::cross(a, b)));
    }
    return 0.5 * L * std::abs(sum);
}

TEST(LightSampler, AreaLightIrradianceMatchesLambertsFormula) {
    const Scene scene = make_scene();
    // A 2 x 1.5 rectangle at height 1 facing down, as two triangles (front toward -y).
    const vec3 a(-1, 1, -0.5f), b(1, 1, -0.5f), c(1, 1, 1), d(-1, 1, 1);
    EmissiveTriangle t0, t1;
    t0.p0 = a, t0.p1 = b, t0.p2 = c, t0.material = 0;
    t1.p0 = a, t1.p1 = c, t1.p2 = d, t1.material = 0;
    // Both triangles' normals face down (-y), toward the receiving point.
    LightSampler ls;
    ls.build(scene, nullptr, {}, {t0, t1}, Bounds3());
    const vec3 p(0.3f, 0.0f, 0.1f);
    const vec3 n = glm::normalize(vec3(0.2f, 1.0f, 0.1f));
    Pcg32 rng(6);
    double sum = 0.0, sum2 = 0.0;
    constexpr int kN = 200000;
    for (int i = 0; i < kN; ++i) {
        const LightSample smp = ls.sample(p, rng.next_float(), vec2(rng.next_float(), rng.next_float()));
        double v = 0.0;
        if (smp.valid) v = smp.li.x * std::max(0.0f, glm::dot(n, smp.wi)) / smp.pdf;
        sum += v;
        sum2 += v * v;
    }
    const double mean = sum / kN;
    const double err = std::sqrt((sum2 / kN - mean * mean) / kN);
    const double expected = polygon_irradiance({a, b, c, d}, p, n, 2.0);
    EXPECT_GT(expected, 0.1);
    EXPECT_NEAR(mean, expected, 5.0 * err + 1e-4);
}

TEST(LightSampler, EnvironmentSelectionAndPdf) {
    const Scene scene = make_scene();
    // A white map: radiance 1 everywhere, light-sampled by its texels.
    const Environment env =
        Environment::make_from_rgb(64, 32, std::vector<float>(64 * 32 * 3, 1.0f), 0.0f, 1.0f);
    LightSampler ls;
    Bounds3 bounds;
    bounds.extend(vec3(-1.0f));
    bounds.extend(vec3(1.0f));  // radius sqrt(3)
    ls.build(scene, &env, {}, {tri(0, 0, 1, 1, 0)}, bounds);
    // Environment power pi r^2 x the luminance integral (4 pi, up to the texels'
    // sin(theta) quadrature); triangle pi * 0.5 * 2 = pi.
    EXPECT_NEAR(env.luminance_integral(), 4.0 * kPi, 1e-2);
    const double pe = 3.0 * kPi * env.luminance_integral(), pt = kPi;
    EXPECT_NEAR(ls.environment_selection_probability(), pe / (pe + pt), 1e-5);
    const vec3 dir = glm::normalize(vec3(0.3f, -0.5f, 0.2f));
    EXPECT_NEAR(ls.pdf_environment(dir), pe / (pe + pt) * env.pdf(dir), 1e-6);
    const LightSample s = ls.sample(vec3(0.0f), 0.0f, vec2(0.25f, 0.5f));
    EXPECT_EQ(s.kind, LightKind::Environment);
    EXPECT_TRUE(std::isinf(s.distance));
    EXPECT_NEAR(s.pdf, ls.pdf_environment(s.wi), 1e-6f);
    // No lights at all: empty, and sample() reports nothing.
    LightSampler none;
    none.build(scene, nullptr, {}, {}, Bounds3());
    EXPECT_TRUE(none.empty());
    EXPECT_FALSE(none.sample(vec3(0.0f), 0.5f, vec2(0.5f)).valid);
}

// A uniform environment is never light-sampled (LightSampler::build: BSDF sampling is its
// importance sampling): escaped rays have light density 0. Emissive triangles with less
// than a tenth of its power are sampled at a matching share of the vertices (10 x their
// power over its), and the rest of the choices give no light sample; stronger ones, and
// all lights of a scene with punctual lights, keep all of them. A uniform environment
// alone leaves nothing to sample.
TEST(LightSampler, UniformEnvironmentIsNotLightSampled) {
    const Scene scene = make_scene();
    Bounds3 bounds;
    bounds.extend(vec3(-1.0f));
    bounds.extend(vec3(1.0f));  // radius sqrt(3)
    // Powers: the environment pi r^2 x 4 pi x radiance = 12 pi^2 radiance, the triangle
    // pi * 0.5 * 2 = pi: minor beside radiance 1 (pi < 1.2 pi^2), not beside 0.05.
    const double pt = kPi;
    for (const float radiance : {1.0f, 0.05f}) {
        const Environment env = Environment::make_uniform(vec3(radiance));
        LightSampler ls;
        ls.build(scene, &env, {}, {tri(0, 0, 1, 1, 0)}, bounds);
        EXPECT_EQ(ls.environment_selection_probability(), 0.0f);
        EXPECT_EQ(ls.environment_pmf(), 0.0f);
        EXPECT_EQ(ls.pdf_environment(glm::normalize(vec3(0.3f, 0.5f, 0.2f))), 0.0f);
        const double pe = 12.0 * kPi * kPi * radiance;
        const double q = std::min(1.0, 10.0 * pt / pe);
        EXPECT_NEAR(ls.triangle_selection_probability(0), q, 1e-5) << radiance;
        EXPECT_NEAR(ls.unsampled_probability(), 1.0 - q, 1e-5) << radiance;
        // The triangle's samples carry its selection probability; the rest are empty.
        const vec3 p(0.2f, 0.0f, 0.2f);
        Pcg32 rng(6);
        int triangles = 0;
        constexpr int kN = 20000;
        for (int i = 0; i < kN; ++i) {
            const vec2 u(rng.next_float(), rng.next_float());
            const LightSample s = ls.sample(p, rng.next_float(), u);
            if (!s.valid) {
                ASSERT_EQ(s.pdf, 0.0f);
                continue;
            }
            ++triangles;
            ASSERT_EQ(s.kind, LightKind::Triangle);
            ASSERT_NEAR(s.pdf, ls.pdf_triangle(0, p, p + s.wi * s.distance), 1e-4f * s.pdf);
        }
        EXPECT_NEAR(triangles, kN * q, 5.0 * std::sqrt(kN * q * (1.0 - q)) + 1e-9) << radiance;
        LightSampler alone;
        alone.build(scene, &env, {}, {}, bounds);
        EXPECT_TRUE(alone.empty());
        EXPECT_FALSE(alone.sample(vec3(0.0f), 0.5f, vec2(0.5f)).valid);
        // Punctual lights (which BSDF samples never reach) keep every vertex's sample,
        // and so does the triangle beside them.
        Light l;
        l.intensity = 0.01f;
        LightSampler spot;
        spot.build(scene, &env, {make_punctual_light(l, vec3(0, 5, 0), vec3(0, 0, -1))},
                   {tri(0, 0, 1, 1, 0)}, bounds);
        EXPECT_EQ(spot.unsampled_probability(), 0.0f);
        EXPECT_NEAR(spot.punctual_selection_probability(0) + spot.triangle_selection_probability(0),
                    1.0f, 1e-6f);
    }
}

// The integrator chooses the light before it knows the shaded point (so that an
// environment cell is read while the surface is shaded): choose() and then sample() must
// give exactly the sample that sample(p, u_select, u) gives, for every kind of light.
TEST(LightSampler, ChoosingFirstGivesTheSameSample) {
    const Scene scene = make_scene();
    std::vector<float> rgb(64 * 32 * 3);
    Pcg32 fill(4);
    for (float& v : rgb) v = fill.next_float();
    const Environment env = Environment::make_from_rgb(64, 32, rgb, 0.2f, 1.0f);
    PunctualLight point;
    point.type = LightType::Point;
    point.position = vec3(0.0f, 2.0f, 0.0f);
    point.intensity = vec3(30.0f);
    LightSampler ls;
    Bounds3 bounds;
    bounds.extend(vec3(-1.0f));
    bounds.extend(vec3(1.0f));
    ls.build(scene, &env, {point}, {tri(0, 0, 1, 1, 1), tri(-1, -1, 1, 1, 1)}, bounds);
    ASSERT_GT(ls.environment_selection_probability(), 0.0f);
    Pcg32 rng(9);
    bool kinds[3] = {false, false, false};
    for (int i = 0; i < 20000; ++i) {
        const vec3 p(rng.next_float() - 0.5f, rng.next_float() - 0.5f, 0.5f + rng.next_float());
        const float u_select = rng.next_float();
        const vec2 u(rng.next_float(), rng.next_float());
        const LightSample a = ls.sample(p, u_select, u);
        const LightSample b = ls.sample(p, ls.choose(u_select, u));
        ASSERT_EQ(a.valid, b.valid);
        ASSERT_EQ(a.kind, b.kind);
        ASSERT_EQ(a.index, b.index);
        ASSERT_EQ(a.wi, b.wi);
        ASSERT_EQ(a.li, b.li);
        ASSERT_EQ(a.pdf, b.pdf);
        ASSERT_EQ(a.distance == b.distance || (std::isinf(a.distance) && std::isinf(b.distance)),
                  true);
        // The integrator's form: the geometry first, a triangle's emission when asked.
        // Every sample with emission is valid there too, with the same values.
        const LightSample g = ls.sample_geometry(p, ls.choose(u_select, u));
        ASSERT_EQ(g.kind, a.kind);
        ASSERT_EQ(g.wi, a.wi);
        ASSERT_EQ(g.pdf, a.pdf);
        ASSERT_EQ(g.radiance_deferred, a.kind == LightKind::Triangle && g.pdf > 0.0f);
        if (a.valid) {
            ASSERT_TRUE(g.valid);
            ASSERT_EQ(ls.radiance(g), a.li);
        } else if (g.valid) {
            ASSERT_EQ(ls.radiance(g), vec3(0.0f));  // valid geometry, black emission
        }
        if (a.valid) kinds[static_cast<int>(a.kind)] = true;
    }
    EXPECT_TRUE(kinds[0] && kinds[1] && kinds[2]);
}

}  // namespace
}  // namespace glint
