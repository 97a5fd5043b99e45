// Unit tests of render/camera_coverage: the mask must be conservative (no camera ray of
// a pixel outside it hits anything, checked against the real Embree scene) and must
// still cull the empty pixels around a framed model.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "accel/embree_scene.h"
#include "accel/hit.h"
#include "camera/camera.h"
#include "glm/gtc/matrix_transform.hpp"
#include "render/camera_coverage.h"

namespace glint {
namespace {

// A few random small triangles in [-1, 1]^3 (object space), as one mesh.
RenderMesh random_triangles(std::mt19937& rng, int count) {
    std::uniform_real_distribution<float> centre(-1.0f, 1.0f), edge(-0.15f, 0.15f);
    RenderMesh mesh;
    for (int t = 0; t < count; ++t) {
        const vec3 c(centre(rng), centre(rng), centre(rng));
        for (int k = 0; k < 3; ++k) {
            mesh.positions.push_back(c + vec3(edge(rng), edge(rng), edge(rng)));
            mesh.indices.push_back(static_cast<uint32_t>(mesh.positions.size() - 1));
        }
    }
    return mesh;
}

// Two prototypes (one placed twice, one once with a mirroring transform) and a baked
// mesh: every kind of geometry build_accel and the mask read.
FlatScene random_scene(std::mt19937& rng) {
    FlatScene flat;
    for (int p = 0; p < 2; ++p) {
        RenderPrototype prototype;
        prototype.primitives.push_back(random_triangles(rng, 6));
        flat.prototypes.push_back(std::move(prototype));
    }
    RenderInstance a;
    a.prototype = 0;
    a.world_from_object = glm::translate(mat4(1.0f), vec3(0.8f, 0.1f, 0.0f)) *
                          glm::rotate(mat4(1.0f), 0.7f, vec3(0, 1, 0));
    RenderInstance b = a;
    b.world_from_object = glm::translate(mat4(1.0f), vec3(-0.9f, -0.3f, 0.4f)) *
                          glm::scale(mat4(1.0f), vec3(0.6f));
    RenderInstance c;
    c.prototype = 1;
    c.world_from_object = glm::scale(mat4(1.0f), vec3(-1.0f, 0.8f, 1.2f));
    flat.instances = {a, b, c};
    flat.baked.push_back(random_triangles(rng, 6));
    return flat;
}

AccelScene build(const FlatScene& flat) {
    Diagnostics diagnostics;
    Result<AccelScene> accel = build_accel(flat, AccelOptions{}, diagnostics);
    EXPECT_TRUE(accel.ok());
    return std::move(accel).value();
}

// Traces camera rays through each pixel outside the mask at jitters that include the
// pixel's corners and expects every one to miss; returns how many pixels were culled.
size_t expect_culled_pixels_miss(const FlatScene& flat, const RenderCamera& camera,
                                 std::mt19937& rng) {
    const AccelScene accel = build(flat);
    const CameraCoverage coverage(flat, camera);
    EXPECT_TRUE(coverage.culls());
    std::uniform_real_distribution<float> jitter(0.0f, 1.0f);
    size_t culled = 0, hit_pixels = 0;
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) {
            const bool may_hit = coverage.may_hit(x, y);
            culled += !may_hit;
            std::vector<vec2> offsets = {{0.0f, 0.0f}, {0x1.fffffep-1f, 0.0f},
                                         {0.0f, 0x1.fffffep-1f},
                                         {0x1.fffffep-1f, 0x1.fffffep-1f}, {0.5f, 0.5f}};
            for (int i = 0; i < 11; ++i) offsets.emplace_back(jitter(rng), jitter(rng));
            bool any = false;
            for (const vec2& o : offsets) {
                Hit hit;
                const Ray ray = generate_ray(camera, static_cast<float>(x) + o.x,
                                             static_cast<float>(y) + o.y);
                any = any || intersect(accel, ray, hit);
            }
            hit_pixels += any;
            if (!may_hit) {
                EXPECT_FALSE(any) << "pixel " << x << ", " << y << " culled but hit";
            }
        }
    EXPECT_EQ(coverage.covered_pixels() + culled,
              static_cast<uint64_t>(camera.width) * static_cast<uint64_t>(camera.height));
    EXPECT_GT(hit_pixels, 0u);
    return culled;
}

TEST(CameraCoverage, PerspectiveCulledPixelsNeverHit) {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 6; ++trial) {
        const FlatScene flat = random_scene(rng);
        std::uniform_real_distribution<float> angle(0.0f, 6.2831853f);
        const float azimuth = angle(rng);
        const vec3 eye(5.0f * std::sin(azimuth), 1.5f, 5.0f * std::cos(azimuth));
        const RenderCamera camera =
            make_look_at_camera(eye, vec3(0.0f), vec3(0, 1, 0), 40.0f, 96, 64);
        const size_t culled = expect_culled_pixels_miss(flat, camera, rng);
        EXPECT_GT(culled, 96u * 64u / 4) << "trial " << trial;  // small triangles: mostly empty
    }
}

TEST(CameraCoverage, OrthographicCulledPixelsNeverHit) {
    std::mt19937 rng(11);
    for (int trial = 0; trial < 4; ++trial) {
        const FlatScene flat = random_scene(rng);
        RenderCamera camera =
            make_look_at_camera(vec3(1.0f, 2.0f, 6.0f), vec3(0.0f), vec3(0, 1, 0), 40.0f, 80, 80);
        camera.projection = Projection::Orthographic;
        camera.half_width = camera.half_height = 2.2f;
        const size_t culled = expect_culled_pixels_miss(flat, camera, rng);
        EXPECT_GT(culled, 80u * 80u / 4) << "trial " << trial;
    }
}

// A model far from the origin seen through a narrow field of view: a pixel is then only
// a few float ulps of the coordinates wide, and the margin must grow to match.
TEST(CameraCoverage, FarFromOriginNarrowViewStaysConservative) {
    std::mt19937 rng(3);
    FlatScene flat = random_scene(rng);
    const mat4 far_away = glm::translate(mat4(1.0f), vec3(3.0e4f, -2.0e4f, 1.0e4f));
    for (RenderInstance& instance : flat.instances)
        instance.world_from_object = far_away * instance.world_from_object;
    for (vec3& p : flat.baked[0].positions) p = transform_point(far_away, p);
    const vec3 target = transform_point(far_away, vec3(0.0f));
    const RenderCamera camera = make_look_at_camera(target + vec3(0.0f, 0.5f, 40.0f), target,
                                                    vec3(0, 1, 0), 4.0f, 64, 64);
    expect_culled_pixels_miss(flat, camera, rng);
}

// Triangles larger than the view and partly off the image exercise the clamps.
TEST(CameraCoverage, LargeAndOffImageTrianglesStayConservative) {
    std::mt19937 rng(5);
    FlatScene flat = random_scene(rng);
    RenderMesh big;
    big.positions = {{-30, -1.5f, -8}, {2.5f, -1.4f, -1}, {-1, 40, -6},    // past the left/top
                     {1.2f, 0.9f, 0.5f}, {9, 1.1f, 0.4f}, {1.3f, 7, 0.6f}};  // past the right
    big.indices = {0, 1, 2, 3, 4, 5};
    flat.baked.push_back(big);
    const RenderCamera camera =
        make_look_at_camera(vec3(0.5f, 0.5f, 5.0f), vec3(0.0f), vec3(0, 1, 0), 40.0f, 72, 56);
    expect_culled_pixels_miss(flat, camera, rng);
}

// A mesh whose indices build_accel rejects (out of range, or not a multiple of 3) draws
// nothing and must not be read past its vertices.
TEST(CameraCoverage, MeshesWithBadIndicesAreSkipped) {
    FlatScene flat;
    RenderMesh out_of_range;
    out_of_range.positions = {{-1, 0, -4}, {1, 0, -4}, {0, 1, -4}};
    out_of_range.indices = {0, 1, 99};
    RenderMesh ragged = out_of_range;
    ragged.indices = {0, 1, 2, 0};
    flat.baked = {out_of_range, ragged};
    const RenderCamera camera =
        make_look_at_camera(vec3(0.0f), vec3(0, 0, -1), vec3(0, 1, 0), 40.0f, 32, 32);
    const CameraCoverage coverage(flat, camera);
    EXPECT_TRUE(coverage.culls());
    EXPECT_EQ(coverage.covered_pixels(), 0u);
}

// The mask of one triangle seen by a camera at the origin looking down -Z.
CameraCoverage one_triangle(const std::vector<vec3>& positions, int width, int height) {
    FlatScene flat;
    RenderMesh mesh;
    mesh.positions = positions;
    mesh.indices = {0, 1, 2};
    flat.baked.push_back(mesh);
    return CameraCoverage(flat, make_look_at_camera(vec3(0.0f), vec3(0, 0, -1), vec3(0, 1, 0),
                                                    40.0f, width, height));
}

TEST(CameraCoverage, TriangleAcrossCameraPlaneCoversEverything) {
    const CameraCoverage coverage = one_triangle({{-1, 0, 4}, {1, 0, 4}, {0, 1, -4}}, 32, 32);
    EXPECT_FALSE(coverage.culls());
    EXPECT_EQ(coverage.covered_pixels(), 32u * 32u);
    EXPECT_TRUE(coverage.may_hit(0, 0));
}

TEST(CameraCoverage, TriangleBehindCameraCoversNothing) {
    const CameraCoverage coverage = one_triangle({{-1, 0, 4}, {1, 0, 4}, {0, 1, 5}}, 32, 32);
    EXPECT_TRUE(coverage.culls());
    EXPECT_EQ(coverage.covered_pixels(), 0u);
}

TEST(CameraCoverage, HugeImageDoesNotCull) {
    const CameraCoverage coverage =
        one_triangle({{-0.1f, 0, -4}, {0.1f, 0, -4}, {0, 0.1f, -4}}, 8192, 4096);
    EXPECT_FALSE(coverage.culls());
    EXPECT_TRUE(coverage.may_hit(0, 0));
    EXPECT_EQ(coverage.covered_pixels(), 8192u * 4096u);
}

}  // namespace
}  // namespace glint
