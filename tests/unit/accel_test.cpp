// Unit tests of src/accel: a hand-made FlatScene (a unit-quad prototype instanced with
// different transforms plus one baked triangle) traced through the real Embree device.
// Every expected t, barycentric and normal is derived by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "accel/embree_handle.h"
#include "accel/embree_scene.h"
#include "accel/hit.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "glm/gtc/matrix_transform.hpp"
#include "light/emissive.h"
#include "material/shading_point.h"
#include "render/integrator.h"
#include "tbb/global_control.h"

namespace glint {
namespace {

// Tolerance for t, u, v: Embree's watertight intersection of these axis-aligned,
// small-integer configurations is exact up to a few float ulps of values ~10.
constexpr float kTol = 1e-5f;

// Unit quad in the object XY plane, z = 0, counter-clockwise seen from +Z:
// triangle 0 = (0,0) (1,0) (1,1) covers y <= x, triangle 1 = (0,0) (1,1) (0,1) covers
// y >= x. On triangle 0, p = (u + v, v); on triangle 1, p = (u, u + v).
RenderMesh make_quad(int32_t material, bool pad) {
    RenderMesh mesh;
    if (pad) mesh.positions.reserve(5);  // spare capacity: Embree may share it
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    if (!pad) mesh.positions.shrink_to_fit();
    mesh.normals.assign(4, vec3(0, 0, 1));
    mesh.indices = {0, 1, 2, 0, 2, 3};
    mesh.material = material;
    return mesh;
}

// Scene layout (world space):
//  instance 0 (A): the quad translated to z = -5, facing +Z.
//  instance 1: zero scale (an animated-away node); skipped, must not shift ids.
//  instance 2 (B): T(10,0,0) * Ry(90 deg) * S(2): object (x, y, 0) -> (10, 2y, -2x),
//                  object +Z -> world +X.
//  instance 3: an empty prototype; skipped.
//  baked 0: triangle (-3,0,2) (-1,0,2) (-3,2,2): p = (-3 + 2u, 2v, 2), Ng = +Z.
FlatScene make_scene() {
    FlatScene flat;
    RenderPrototype quad;
    quad.mesh = 0;
    quad.primitives.push_back(make_quad(0, true));
    flat.prototypes.push_back(quad);
    flat.prototypes.push_back(RenderPrototype{});  // empty

    RenderInstance a;
    a.prototype = 0;
    a.node = 10;
    a.world_from_object = glm::translate(mat4(1.0f), vec3(0, 0, -5));
    RenderInstance zero = a;
    zero.node = 11;
    zero.world_from_object = glm::scale(mat4(1.0f), vec3(0.0f));
    RenderInstance b;
    b.prototype = 0;
    b.node = 12;
    b.world_from_object = glm::translate(mat4(1.0f), vec3(10, 0, 0)) *
                          glm::rotate(mat4(1.0f), 0.5f * kPi, vec3(0, 1, 0)) *
                          glm::scale(mat4(1.0f), vec3(2.0f));
    RenderInstance empty;
    empty.prototype = 1;
    flat.instances = {a, zero, b, empty};

    RenderMesh tri;
    tri.positions = {{-3, 0, 2}, {-1, 0, 2}, {-3, 2, 2}};
    tri.normals.assign(3, vec3(0, 0, 1));
    tri.indices = {0, 1, 2};
    tri.mesh = 1;
    flat.baked.push_back(tri);
    return flat;
}

Ray make_ray(vec3 origin, vec3 direction) {
    Ray ray;
    ray.origin = origin;
    ray.direction = direction;
    return ray;
}

AccelScene build(const FlatScene& flat, const AccelOptions& options = {}) {
    Diagnostics diagnostics;
    Result<AccelScene> accel = build_accel(flat, options, diagnostics);
    EXPECT_TRUE(accel.ok()) << accel.error().message;
    EXPECT_TRUE(diagnostics.empty());
    return std::move(accel).value();
}

TEST(Accel, InstancesAndBakedMeshHitAtKnownPoints) {
    const FlatScene flat = make_scene();
    const AccelScene accel = build(flat);
    EXPECT_EQ(accel.stats().instances, 2u);
    EXPECT_EQ(accel.stats().skipped_instances, 2u);
    EXPECT_EQ(accel.stats().built_triangles, 3u);  // quad once + baked triangle
    EXPECT_EQ(accel.stats().instanced_triangles, 4u);

    // A from above at object (0.75, 0.25): triangle 0, v = 0.25, u = 0.5, t = 5.
    Hit hit;
    ASSERT_TRUE(intersect(accel, make_ray({0.75f, 0.25f, 0}, {0, 0, -1}), hit));
    EXPECT_NEAR(hit.t, 5.0f, kTol);
    EXPECT_NEAR(hit.u, 0.5f, kTol);
    EXPECT_NEAR(hit.v, 0.25f, kTol);
    EXPECT_EQ(hit.triangle, 0u);
    EXPECT_EQ(hit.instance, 0);
    EXPECT_EQ(hit.primitive, 0);
    EXPECT_EQ(hit.mesh, &flat.prototypes[0].primitives[0]);
    EXPECT_GT(hit.ng.z, 0.0f);
    EXPECT_NEAR(hit.ng.x, 0.0f, kTol);
    EXPECT_NEAR(hit.ng.y, 0.0f, kTol);

    // A from below at (0.25, 0.75): triangle 1, u = 0.25, v = 0.5, t = 5; Ng still +Z
    // (geometric normal follows the winding, not the ray).
    ASSERT_TRUE(intersect(accel, make_ray({0.25f, 0.75f, -10}, {0, 0, 1}), hit));
    EXPECT_NEAR(hit.t, 5.0f, kTol);
    EXPECT_EQ(hit.triangle, 1u);
    EXPECT_NEAR(hit.u, 0.25f, kTol);
    EXPECT_NEAR(hit.v, 0.5f, kTol);
    EXPECT_GT(hit.ng.z, 0.0f);

    // t is in units of the (unnormalized) direction: |d| = 2 halves it.
    ASSERT_TRUE(intersect(accel, make_ray({0.75f, 0.25f, 0}, {0, 0, -2}), hit));
    EXPECT_NEAR(hit.t, 2.5f, kTol);

    // B at world (10, 0.5, -1.5) = object (0.75, 0.25): triangle 0, u = 0.5, v = 0.25,
    // from x = 20 along -X: t = 10. Ng in world space points along +X.
    const Ray ray_b = make_ray({20, 0.5f, -1.5f}, {-1, 0, 0});
    ASSERT_TRUE(intersect(accel, ray_b, hit));
    EXPECT_NEAR(hit.t, 10.0f, kTol);
    EXPECT_NEAR(hit.u, 0.5f, kTol);
    EXPECT_NEAR(hit.v, 0.25f, kTol);
    EXPECT_EQ(hit.triangle, 0u);
    EXPECT_EQ(hit.instance, 2);  // FlatScene index, unaffected by the skipped instance
    EXPECT_GT(hit.ng.x, 0.0f);
    EXPECT_NEAR(hit.ng.y / hit.ng.x, 0.0f, kTol);
    EXPECT_NEAR(hit.ng.z / hit.ng.x, 0.0f, kTol);
    const mat4& m = world_from_object(accel, hit);
    EXPECT_EQ(m, flat.instances[2].world_from_object);
    const vec3 p = hit_position(accel, hit);
    EXPECT_NEAR(glm::length(p - vec3(10, 0.5f, -1.5f)), 0.0f, 1e-5f);

    // Baked triangle from z = 10: (-2.5, 0.5) -> u = 0.25, v = 0.25, t = 8.
    ASSERT_TRUE(intersect(accel, make_ray({-2.5f, 0.5f, 10}, {0, 0, -1}), hit));
    EXPECT_NEAR(hit.t, 8.0f, kTol);
    EXPECT_NEAR(hit.u, 0.25f, kTol);
    EXPECT_NEAR(hit.v, 0.25f, kTol);
    EXPECT_EQ(hit.instance, kInvalidIndex);
    EXPECT_EQ(hit.primitive, 0);
    EXPECT_EQ(hit.mesh, &flat.baked[0]);
    EXPECT_GT(hit.ng.z, 0.0f);
    EXPECT_EQ(world_from_object(accel, hit), mat4(1.0f));

    // Misses: beside everything, and the skipped zero-scale instance draws nothing.
    EXPECT_FALSE(intersect(accel, make_ray({5, 5, 5}, {0, 1, 0}), hit));
}

TEST(Accel, RayIntervalAndOcclusionAgree) {
    const FlatScene flat = make_scene();
    const AccelScene accel = build(flat);
    Ray ray = make_ray({0.75f, 0.25f, 0}, {0, 0, -1});  // hits A at t = 5
    Hit hit;
    ray.t_max = 4.0f;
    EXPECT_FALSE(intersect(accel, ray, hit));
    EXPECT_FALSE(occluded(accel, ray));
    ray.t_max = 6.0f;
    EXPECT_TRUE(intersect(accel, ray, hit));
    EXPECT_TRUE(occluded(accel, ray));
    ray.t_min = 5.5f;
    EXPECT_FALSE(intersect(accel, ray, hit));
    EXPECT_FALSE(occluded(accel, ray));

    const std::vector<Ray> rays = {
        make_ray({20, 0.5f, -1.5f}, {-1, 0, 0}), make_ray({-2.5f, 0.5f, 10}, {0, 0, -1}),
        make_ray({5, 5, 5}, {0, 1, 0}), make_ray({0.5f, 0.9f, 3}, {0, 0, -1}),
        make_ray({0.5f, 1.5f, 3}, {0, 0, -1})};
    for (const Ray& r : rays) EXPECT_EQ(intersect(accel, r, hit), occluded(accel, r));
}

TEST(Accel, VertexBuffersSharedWhenPaddedElseCopied) {
    FlatScene flat;
    RenderPrototype p;
    p.primitives.push_back(make_quad(0, true));
    p.primitives.push_back(make_quad(0, false));
    flat.prototypes.push_back(std::move(p));  // moved: a copy would drop the capacity
    RenderInstance instance;
    instance.prototype = 0;
    flat.instances.push_back(instance);
    // Whether shrink_to_fit really released the spare element is up to the library;
    // count what the vectors actually hold.
    uint32_t padded = 0;
    for (const RenderMesh& m : flat.prototypes[0].primitives)
        padded += m.positions.capacity() > m.positions.size();
    EXPECT_EQ(padded, 1u);
    const AccelScene accel = build(flat);
    EXPECT_EQ(accel.stats().shared_vertex_buffers, padded);
    EXPECT_EQ(accel.stats().copied_vertex_buffers, 2u - padded);
    // Both copies of the quad are hit at the same point: the closest is either one.
    Hit hit;
    ASSERT_TRUE(intersect(accel, make_ray({0.75f, 0.25f, 1}, {0, 0, -1}), hit));
    EXPECT_NEAR(hit.t, 1.0f, kTol);
}

TEST(Accel, EmptyAndDegenerateScenesBuildAndMiss) {
    FlatScene flat;
    AccelScene accel = build(flat);
    Hit hit;
    const Ray ray = make_ray({0, 0, 0}, {0, 0, -1});
    EXPECT_FALSE(intersect(accel, ray, hit));
    EXPECT_FALSE(occluded(accel, ray));
    Ray rays[kPacketSize];
    for (Ray& r : rays) r = ray;
    Hit hits[kPacketSize];
    EXPECT_EQ(intersect_packet16(accel, rays, kPacketSize, hits), 0u);
    EXPECT_TRUE(accel.bounds().empty());

    // Empty meshes, an instance of an empty prototype, a mesh with an out-of-range index
    // (skipped with a warning), and a zero-direction ray.
    flat.prototypes.resize(1);
    flat.prototypes[0].primitives.resize(1);
    flat.instances.resize(1);
    flat.instances[0].prototype = 0;
    flat.baked.resize(2);
    flat.baked[1].positions = {{0, 0, -1}, {1, 0, -1}, {0, 1, -1}};
    flat.baked[1].indices = {0, 1, 7};
    Diagnostics diagnostics;
    Result<AccelScene> built = build_accel(flat, AccelOptions{}, diagnostics);
    ASSERT_TRUE(built.ok()) << built.error().message;
    EXPECT_EQ(diagnostics.warnings.size(), 1u);
    EXPECT_FALSE(intersect(*built, ray, hit));
    EXPECT_FALSE(intersect(*built, make_ray({0, 0, 0}, {0, 0, 0}), hit));
}

TEST(Accel, PacketMatchesSingleRays) {
    const FlatScene flat = make_scene();
    const AccelScene accel = build(flat);
    // A 4x4 grid of rays from above, covering instance A, the baked triangle's column
    // and empty space; plus the same grid with only 11 active lanes.
    Ray rays[kPacketSize];
    for (uint32_t i = 0; i < kPacketSize; ++i) {
        // Off every triangle edge: packet and single-ray kernels may resolve exact edge
        // hits differently.
        const float x = -2.8f + 1.1f * static_cast<float>(i % 4);
        const float y = 0.15f + 0.3f * static_cast<float>(i / 4);
        rays[i] = make_ray({x, y, 10}, {0.01f, 0, -1});
        rays[i].seed = i;
    }
    for (uint32_t count : {kPacketSize, 11u}) {
        Hit hits[kPacketSize];
        const uint32_t mask = intersect_packet16(accel, rays, count, hits);
        uint32_t expected_hits = 0;
        for (uint32_t i = 0; i < count; ++i) {
            Hit single;
            const bool did_hit = intersect(accel, rays[i], single);
            expected_hits += did_hit;
            ASSERT_EQ(did_hit, ((mask >> i) & 1u) != 0) << "lane " << i;
            if (!did_hit) continue;
            EXPECT_EQ(hits[i].t, single.t);
            EXPECT_EQ(hits[i].u, single.u);
            EXPECT_EQ(hits[i].v, single.v);
            EXPECT_EQ(hits[i].mesh, single.mesh);
            EXPECT_EQ(hits[i].triangle, single.triangle);
            EXPECT_EQ(hits[i].instance, single.instance);
        }
        EXPECT_EQ(mask >> count, 0u);
        EXPECT_GT(expected_hits, 2u);  // the grid really crosses geometry
    }
}

// ---------------------------------------------------------------------------------------
// Alpha

struct CoverageTable {
    int32_t alpha_material = 7;
    float coverage[2] = {0.0f, 1.0f};  // per triangle of the alpha quad
    mutable int calls = 0;             // single-threaded tests only
};

bool needs_test(const void* user, const RenderMesh& mesh) {
    return mesh.material == static_cast<const CoverageTable*>(user)->alpha_material;
}

float coverage_at(const void* user, const RenderMesh&, uint32_t triangle, float, float) {
    const auto* table = static_cast<const CoverageTable*>(user);
    ++table->calls;
    return table->coverage[triangle];
}

// The unit quad at z = -5 (opaque, material 0) behind an alpha-tested copy at z = -2.
FlatScene make_alpha_scene() {
    FlatScene flat;
    RenderPrototype opaque;
    opaque.primitives.push_back(make_quad(0, true));
    RenderPrototype cutout;
    cutout.primitives.push_back(make_quad(7, true));
    flat.prototypes = {opaque, cutout};
    RenderInstance back;
    back.prototype = 0;
    back.world_from_object = glm::translate(mat4(1.0f), vec3(0, 0, -5));
    RenderInstance front;
    front.prototype = 1;
    front.world_from_object = glm::translate(mat4(1.0f), vec3(0, 0, -2));
    flat.instances = {back, front};
    return flat;
}

TEST(Accel, AlphaFilterRejectsHitsForCameraAndShadowRays) {
    const FlatScene flat = make_alpha_scene();
    CoverageTable table;  // triangle 0 transparent, triangle 1 opaque
    AccelOptions options;
    options.alpha = AlphaTest{&table, needs_test, coverage_at};
    const AccelScene accel = build(flat, options);
    EXPECT_EQ(accel.stats().alpha_tested_geometries, 1u);

    // Through triangle 0 of the cutout (coverage 0) to the opaque quad at t = 5.
    Hit hit;
    Ray through = make_ray({0.75f, 0.25f, 0}, {0, 0, -1});
    ASSERT_TRUE(intersect(accel, through, hit));
    EXPECT_NEAR(hit.t, 5.0f, kTol);
    EXPECT_EQ(hit.instance, 0);
    EXPECT_GT(table.calls, 0);
    // A shadow ray ending before the opaque quad is not blocked by the cutout.
    through.t_max = 4.0f;
    EXPECT_FALSE(occluded(accel, through));

    // Triangle 1 (coverage 1) stops both kinds of rays at t = 2.
    Ray blocked = make_ray({0.25f, 0.75f, 0}, {0, 0, -1});
    ASSERT_TRUE(intersect(accel, blocked, hit));
    EXPECT_NEAR(hit.t, 2.0f, kTol);
    EXPECT_EQ(hit.instance, 1);
    blocked.t_max = 4.0f;
    EXPECT_TRUE(occluded(accel, blocked));

    // Packets go through the same filter.
    Ray rays[2] = {make_ray({0.75f, 0.25f, 0}, {0, 0, -1}),
                   make_ray({0.25f, 0.75f, 0}, {0, 0, -1})};
    Hit hits[kPacketSize];
    ASSERT_EQ(intersect_packet16(accel, rays, 2, hits), 3u);
    EXPECT_NEAR(hits[0].t, 5.0f, kTol);
    EXPECT_NEAR(hits[1].t, 2.0f, kTol);

    // Without the hook the cutout is opaque everywhere (fast path, no filter).
    const AccelScene plain = build(flat);
    EXPECT_EQ(plain.stats().alpha_tested_geometries, 0u);
    ASSERT_TRUE(intersect(plain, make_ray({0.75f, 0.25f, 0}, {0, 0, -1}), hit));
    EXPECT_NEAR(hit.t, 2.0f, kTol);
}

TEST(Accel, StochasticCoverageIsDeterministicAndUnbiased) {
    const FlatScene flat = make_alpha_scene();
    CoverageTable table;
    table.coverage[0] = 0.3f;
    table.coverage[1] = 0.3f;
    AccelOptions options;
    options.alpha = AlphaTest{&table, needs_test, coverage_at};
    const AccelScene accel = build(flat, options);

    constexpr int kRays = 20000;
    int stopped = 0;
    Hit hit;
    for (int i = 0; i < kRays; ++i) {
        Ray ray = make_ray({0.75f, 0.25f, 0}, {0, 0, -1});
        ray.seed = static_cast<uint32_t>(i);
        ASSERT_TRUE(intersect(accel, ray, hit));
        const bool front = hit.t < 3.0f;
        stopped += front;
        // Same seed, same decision: again, and for the shadow ray up to t = 4.
        Hit again;
        ASSERT_TRUE(intersect(accel, ray, again));
        EXPECT_EQ(again.t, hit.t);
        ray.t_max = 4.0f;
        EXPECT_EQ(occluded(accel, ray), front);
    }
    // Binomial(20000, 0.3): standard deviation sqrt(n p (1-p)) / n = 0.0032; 5 sigma.
    EXPECT_NEAR(static_cast<double>(stopped) / kRays, 0.3, 5 * 0.0032);
}

// The coverage hash names a triangle by (instance slot, primitive) however the instance
// is built, so copying a single instance to world space must keep every stochastic
// decision, also for Embree instances placed after a copied one (their top-level ids
// then differ from their slots) and for a baked mesh behind them all.
TEST(Accel, StochasticCoverageSameFlattenedOrInstanced) {
    FlatScene flat;
    RenderPrototype once, twice;
    once.primitives.push_back(make_quad(7, true));
    // A second primitive off the rays' path: the copied instance then takes two
    // top-level ids, so the Embree instances after it have ids above their slots.
    once.primitives.push_back(make_quad(7, true));
    for (vec3& p : once.primitives[1].positions) p.x += 10.0f;
    twice.primitives.push_back(make_quad(7, true));
    flat.prototypes = {once, twice};
    RenderInstance a, b, c;
    a.prototype = 0;
    a.world_from_object = glm::translate(mat4(1.0f), vec3(0, 0, -2));
    b.prototype = 1;
    b.world_from_object = glm::translate(mat4(1.0f), vec3(0, 0, -3));
    c = b;
    c.world_from_object = glm::translate(mat4(1.0f), vec3(0, 0, -4));
    flat.instances = {a, b, c};
    RenderMesh floor;
    floor.positions = {{-1, -1, -5}, {3, -1, -5}, {-1, 3, -5}};
    floor.indices = {0, 1, 2};
    floor.material = 7;
    flat.baked.push_back(floor);

    CoverageTable table;
    table.coverage[0] = table.coverage[1] = 0.5f;
    AccelOptions options;
    options.alpha = AlphaTest{&table, needs_test, coverage_at};
    AccelOptions instanced_options = options;
    instanced_options.flatten_single_instances = false;
    const AccelScene flattened = build(flat, options);
    const AccelScene instanced = build(flat, instanced_options);
    EXPECT_EQ(flattened.stats().flattened_instances, 1u);
    EXPECT_EQ(instanced.stats().flattened_instances, 0u);

    int layers[4] = {0, 0, 0, 0};  // hits per instance, then the floor
    for (uint32_t seed = 0; seed < 4000; ++seed) {
        // Away from the quads' diagonal and edges, where rounding could pick a side.
        const float x = 0.05f + 0.4f * static_cast<float>(seed % 61) / 61.0f;
        const float y = 0.55f + 0.4f * static_cast<float>(seed % 53) / 53.0f;
        Ray ray = make_ray({x, y, 0}, {0, 0, -1});
        ray.seed = seed;
        Hit hf, hi;
        const bool found_f = intersect(flattened, ray, hf);
        ASSERT_EQ(found_f, intersect(instanced, ray, hi)) << "seed " << seed;
        Ray shadow = ray;
        shadow.t_max = 10.0f;
        ASSERT_EQ(occluded(flattened, shadow), occluded(instanced, shadow)) << "seed " << seed;
        Hit packet_f[kPacketSize], packet_i[kPacketSize];
        ASSERT_EQ(intersect_packet16(flattened, &ray, 1, packet_f),
                  intersect_packet16(instanced, &ray, 1, packet_i));
        if (!found_f) continue;
        EXPECT_EQ(hf.instance, hi.instance) << "seed " << seed;
        EXPECT_EQ(hf.primitive, hi.primitive) << "seed " << seed;
        EXPECT_EQ(hf.triangle, hi.triangle) << "seed " << seed;
        EXPECT_EQ(hf.mesh, hi.mesh) << "seed " << seed;
        EXPECT_EQ(packet_f[0].instance, packet_i[0].instance) << "seed " << seed;
        ++layers[hf.instance >= 0 ? hf.instance : 3];
    }
    for (int layer : layers) EXPECT_GT(layer, 100);  // every layer takes part
}

TEST(Accel, BuildQualityAutoAndExplicit) {
    const FlatScene flat = make_scene();
    EXPECT_EQ(build(flat).stats().quality, BuildQuality::High);  // 3 triangles < 300k
    AccelOptions options;
    options.auto_high_max_triangles = 2;
    EXPECT_EQ(build(flat, options).stats().quality, BuildQuality::Medium);
    for (BuildQuality q : {BuildQuality::Low, BuildQuality::Medium, BuildQuality::High}) {
        options.quality = q;
        options.robust = q != BuildQuality::Low;
        const AccelScene accel = build(flat, options);
        EXPECT_EQ(accel.stats().quality, q);
        Hit hit;
        ASSERT_TRUE(intersect(accel, make_ray({20, 0.5f, -1.5f}, {-1, 0, 0}), hit));
        EXPECT_NEAR(hit.t, 10.0f, kTol);
    }
}

// Determinism is a product rule: the BVH Embree builds with 1 and with 2 TBB threads
// must answer every ray identically (same t bits, same triangle), including rays aimed
// at shared edges and vertices, where a different tree could pick the other triangle.
TEST(Accel, HitsIdenticalForOneAndTwoBuildThreads) {
    // A 128 x 128 grid of quads on z = 0 (32768 triangles), enough for a deep tree.
    FlatScene flat;
    RenderMesh grid;
    constexpr uint32_t kN = 128;
    for (uint32_t j = 0; j <= kN; ++j)
        for (uint32_t i = 0; i <= kN; ++i)
            grid.positions.emplace_back(static_cast<float>(i), static_cast<float>(j),
                                        0.01f * static_cast<float>((i * 7 + j * 3) % 5));
    for (uint32_t j = 0; j < kN; ++j) {
        for (uint32_t i = 0; i < kN; ++i) {
            const uint32_t a = j * (kN + 1) + i, b = a + 1, c = a + kN + 1, d = c + 1;
            grid.indices.insert(grid.indices.end(), {a, b, d, a, d, c});
        }
    }
    flat.baked.push_back(grid);

    std::vector<Ray> rays;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> coord(0.0f, static_cast<float>(kN));
    for (int k = 0; k < 4000; ++k)
        rays.push_back(make_ray({coord(rng), coord(rng), 5}, {0.1f, -0.05f, -1}));
    for (uint32_t k = 0; k < 1000; ++k) {  // exactly through vertices and diagonals
        const float x = static_cast<float>(k % kN), y = static_cast<float>((k * 37) % kN);
        rays.push_back(make_ray({x, y, 5}, {0, 0, -1}));
        rays.push_back(make_ray({x + 0.5f, y + 0.5f, 5}, {0, 0, -1}));
    }
    auto trace_all = [&](int threads) {
        tbb::global_control control(tbb::global_control::max_allowed_parallelism,
                                    static_cast<size_t>(threads));
        const AccelScene accel = build(flat);
        std::vector<std::pair<float, uint32_t>> out;
        for (const Ray& r : rays) {
            Hit hit;
            out.emplace_back(intersect(accel, r, hit) ? hit.t : -1.0f,
                             intersect(accel, r, hit) ? hit.triangle : ~0u);
        }
        return out;
    };
    const auto one = trace_all(1);
    const auto two = trace_all(2);
    ASSERT_EQ(one.size(), two.size());
    size_t hits = 0;
    for (size_t i = 0; i < one.size(); ++i) {
        EXPECT_EQ(one[i].first, two[i].first) << "ray " << i;
        EXPECT_EQ(one[i].second, two[i].second) << "ray " << i;
        hits += one[i].first >= 0.0f;
    }
    EXPECT_GT(hits, 4000u);
}

// A prototype placed once is copied to world space (AccelOptions::
// flatten_single_instances); the hits it gives must be the instanced ones: same mesh,
// instance, primitive and triangle, the same t, u, v up to rounding, and the geometric
// normal on the same (front) side, also under a mirroring transform, which reverses the
// world-space winding.
// Two prototypes of `mesh`, one instance each: instance 0 mirrored (x scaled by -2) at
// z = -3, instance 1 turned and scaled by 3 around z = -6.
FlatScene mirrored_and_turned(const RenderMesh& mesh) {
    FlatScene flat;
    RenderPrototype quad;
    quad.primitives.push_back(mesh);
    flat.prototypes = {quad, quad};
    RenderInstance mirrored;
    mirrored.prototype = 0;
    mirrored.world_from_object = glm::translate(mat4(1.0f), vec3(0.5f, 0, -3)) *
                                 glm::scale(mat4(1.0f), vec3(-2.0f, 1.5f, 1.0f));
    RenderInstance turned;
    turned.prototype = 1;
    turned.world_from_object = glm::translate(mat4(1.0f), vec3(-1.5f, 0.25f, -6)) *
                               glm::rotate(mat4(1.0f), 0.4f, vec3(1, 1, 0)) *
                               glm::scale(mat4(1.0f), vec3(3.0f));
    flat.instances = {mirrored, turned};
    return flat;
}

TEST(Accel, FlattenedSingleInstancesHitLikeInstances) {
    const FlatScene flat = mirrored_and_turned(make_quad(0, false));

    AccelOptions instanced_options;
    instanced_options.flatten_single_instances = false;
    const AccelScene flattened = build(flat);
    const AccelScene instanced = build(flat, instanced_options);
    EXPECT_EQ(flattened.stats().flattened_instances, 2u);
    EXPECT_EQ(flattened.stats().instances, 2u);
    EXPECT_EQ(flattened.stats().built_triangles, 4u);
    EXPECT_EQ(instanced.stats().flattened_instances, 0u);
    EXPECT_EQ(instanced.stats().instances, 2u);

    size_t hits = 0, mirrored_hits = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            // From z = 5 and from z = -12: both faces of both quads.
            for (float z : {5.0f, -12.0f}) {
                const vec3 target(-4.0f + 8.0f * (static_cast<float>(x) + 0.5f) / 64.0f,
                                  -3.0f + 6.0f * (static_cast<float>(y) + 0.5f) / 64.0f,
                                  -4.5f);
                const Ray ray = make_ray({0.1f, 0.2f, z}, target - vec3(0.1f, 0.2f, z));
                Hit a, b;
                const bool hit_a = intersect(flattened, ray, a);
                const bool hit_b = intersect(instanced, ray, b);
                // A ray within rounding of an edge may hit on one side only.
                if (hit_a != hit_b) continue;
                if (!hit_a) continue;
                ++hits;
                mirrored_hits += a.instance == 0;
                EXPECT_EQ(a.mesh, b.mesh);
                EXPECT_EQ(a.instance, b.instance);
                EXPECT_EQ(a.primitive, b.primitive);
                EXPECT_EQ(a.triangle, b.triangle);
                EXPECT_NEAR(a.t, b.t, 1e-4f * b.t);
                EXPECT_NEAR(a.u, b.u, 1e-4f);
                EXPECT_NEAR(a.v, b.v, 1e-4f);
                EXPECT_GT(glm::dot(glm::normalize(a.ng), glm::normalize(b.ng)), 0.9999f)
                    << "instance " << a.instance;
                EXPECT_LT(glm::length(hit_position(flattened, a) - hit_position(instanced, b)),
                          1e-4f);
            }
        }
    EXPECT_GT(mirrored_hits, 300u);
    EXPECT_GT(hits - mirrored_hits, 300u);
}

// glTF 2.0 3.7.2.1 builds the bitangent as cross(normal, tangent.xyz) w. Under a mirroring
// placement the transformed normal and tangent give the reversed bitangent, so the hit's
// tangent w flips, instanced or flattened (as geom/deform.cpp flips baked tangents):
// the world bitangent is then the transformed object bitangent, and normal maps and
// anisotropy directions are mirrored with the mesh instead of turned inside out.
TEST(Accel, MirroredPlacementsFlipTheTangentHandedness) {
    RenderMesh mesh = make_quad(0, false);
    mesh.tangents.assign(4, vec4(1, 0, 0, 1));  // bitangent +Y in object space
    const FlatScene flat = mirrored_and_turned(mesh);
    AccelOptions instanced_options;
    instanced_options.flatten_single_instances = false;
    for (const bool flatten : {true, false}) {
        const AccelScene accel = flatten ? build(flat) : build(flat, instanced_options);
        for (size_t i = 0; i < flat.instances.size(); ++i) {
            const mat4& m = flat.instances[i].world_from_object;
            const vec3 target = vec3(m * vec4(0.3f, 0.6f, 0.0f, 1.0f));
            // From just in front of the quad, so that the other one cannot be in the way.
            const vec3 n = glm::normalize(glm::transpose(glm::inverse(mat3(m))) * vec3(0, 0, 1));
            Hit hit;
            ASSERT_TRUE(intersect(accel, make_ray(target + 0.25f * n, -n), hit)) << i;
            ASSERT_EQ(hit.instance, static_cast<int32_t>(i));
            const SurfaceAttributes a = interpolate_hit(accel, hit);
            EXPECT_EQ(a.tangent.w, i == 0 ? -1.0f : 1.0f) << "flatten " << flatten;
            const vec3 b = glm::cross(glm::normalize(a.shading_normal), vec3(a.tangent)) *
                           a.tangent.w;
            const vec3 expected = glm::normalize(mat3(m) * vec3(0, 1, 0));
            EXPECT_GT(glm::dot(glm::normalize(b), expected), 0.999f)
                << "instance " << i << " flatten " << flatten;
        }
    }
}

// KHR_materials_clearcoat dims emission by the coat at the point. A light sample of a
// coated emitter (append_emissive_triangles, then eval_triangle_emission) must carry what
// the path loop shades at a ray hit on the same point, seen from the same side: the same
// UV sets, normal and tangent frame under mirroring and turning placements, instanced or
// flattened. The coat's normal map has four different tilts and its strength texture
// reads a second UV set, so a vertex order, UV set or handedness that differs shows.
TEST(Accel, CoatedEmitterLightSamplesShadeLikeHits) {
    Scene scene;
    Image tilt;
    tilt.width = tilt.height = 2;
    tilt.pixels = {240, 128, 160, 255, 128, 240, 160, 255,  //
                   30, 128, 200, 255, 128, 20, 200, 255};
    Image strength;
    strength.width = 2;
    strength.height = 1;
    strength.pixels = {255, 0, 0, 255, 60, 0, 0, 255};
    scene.images = {tilt, strength};
    scene.textures.resize(2);
    scene.textures[0].image = 0;
    scene.textures[1].image = 1;
    Material m;
    m.emissive_factor = vec3(1.0f, 0.8f, 0.6f);
    m.emissive_strength = 5.0f;
    m.clearcoat_factor = 1.0f;
    m.clearcoat_normal_texture.texture = 0;
    m.clearcoat_texture.texture = 1;
    m.clearcoat_texture.tex_coord = 1;
    scene.materials = {m};
    RenderMesh mesh = make_quad(0, false);
    mesh.tangents.assign(4, vec4(1, 0, 0, 1));
    mesh.texcoords = {{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, {{0, 0}, {0, 1}, {1, 1}, {1, 0}}};
    const FlatScene flat = mirrored_and_turned(mesh);
    AccelOptions instanced_options;
    instanced_options.flatten_single_instances = false;
    Pcg32 rng(17);
    for (const bool flatten : {true, false}) {
        const AccelScene accel = flatten ? build(flat) : build(flat, instanced_options);
        for (size_t i = 0; i < flat.instances.size(); ++i) {
            std::vector<EmissiveTriangle> triangles;
            EmitterSurfaces surfaces;
            ASSERT_TRUE(append_emissive_triangles(scene, mesh, flat.instances[i].world_from_object,
                                                  triangles, surfaces));
            ASSERT_EQ(triangles.size(), 2u);
            ASSERT_EQ(surfaces.index.size(), 2u);
            int compared = 0;
            float lowest = 1.0f, highest = 0.0f;  // emission / undimmed, over the samples
            for (int k = 0; k < 400; ++k) {
                const size_t t = static_cast<size_t>(k % 2);
                const EmissiveTriangle& e = triangles[t];
                const EmissiveTriangleInfo info = compute_emissive_info(scene, e);
                const vec2 bary = sample_uniform_triangle(vec2(rng.next_float(), rng.next_float()));
                const vec3 q = bary.x * e.p0 + bary.y * e.p1 + (1.0f - bary.x - bary.y) * e.p2;
                // A receiver in front, in a varying direction.
                const vec3 side(rng.next_float() - 0.5f, rng.next_float() - 0.5f,
                                rng.next_float() - 0.5f);
                const vec3 p = q + 0.5f * info.normal + 0.6f * side;
                if (!(glm::dot(p - q, info.normal) > 0.05f)) continue;
                const vec3 toward = glm::normalize(p - q);
                const vec3 light = eval_triangle_emission(scene, e, info, surfaces.find(t),
                                                          nullptr, bary, toward);
                Hit hit;
                if (!intersect(accel, make_ray(p, q - p), hit) ||
                    hit.instance != static_cast<int32_t>(i) ||
                    glm::length(hit_position(accel, hit) - q) > 1e-4f)
                    continue;  // the other quad is in the way
                const vec3 seen =
                    compute_shading_point(scene, 0, interpolate_hit(accel, hit), toward).emission;
                ASSERT_NEAR(light.x, seen.x, 2e-3f * seen.x)
                    << "instance " << i << " flatten " << flatten << " sample " << k;
                ASSERT_NEAR(light.z, seen.z, 2e-3f * seen.z);
                const vec3 bare = eval_triangle_emission(scene, e, info, nullptr, nullptr, bary,
                                                         toward);
                lowest = std::min(lowest, light.x / bare.x);
                highest = std::max(highest, light.x / bare.x);
                ++compared;
            }
            EXPECT_GT(compared, 100) << "instance " << i;
            // The coat dims by 4% to over 10% over these points and directions (its
            // normal is bent so that the view's mirror stays above the surface).
            EXPECT_LT(lowest, 0.9f) << "instance " << i;
            EXPECT_GT(highest, 0.95f) << "instance " << i;
        }
    }
}

// Embree errors travel through the device error callback into glint's diagnostics.
// Attaching a null geometry is an Embree RTC_ERROR_INVALID_ARGUMENT reported through
// that callback (Debian's Embree asserts on most other misuse, so this one is chosen).
TEST(Accel, EmbreeErrorsBecomeDiagnostics) {
    const FlatScene flat = make_scene();
    const AccelScene accel = build(flat);
    Diagnostics diagnostics;
    drain_embree_errors(accel, diagnostics);
    EXPECT_TRUE(diagnostics.empty());
    EXPECT_EQ(rtcAttachGeometry(native_scene(accel), nullptr), RTC_INVALID_GEOMETRY_ID);
    drain_embree_errors(accel, diagnostics);
    ASSERT_EQ(diagnostics.warnings.size(), 1u);
    EXPECT_EQ(diagnostics.warnings[0].rfind("embree: invalid argument", 0), 0u)
        << diagnostics.warnings[0];
}

}  // namespace
}  // namespace glint
