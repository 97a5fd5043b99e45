// Tangent generation (src/geom/tangents.h) on quads whose UV layout fixes the answer by
// hand: tangent = dP/du projected into the tangent plane, w = +1 when dP/dv agrees with
// cross(normal, tangent) (the MikkTSpace / glTF 2.0 3.7.2.1 convention), -1 when mirrored.
#include <cmath>

#include <gtest/gtest.h>

#include "geom/render_mesh.h"
#include "geom/tangents.h"

namespace glint {
namespace {

constexpr float kTol = 1e-5f;  // float rounding of unit-sized vectors

void expect_vec_near(const vec3& a, const vec3& b) {
    EXPECT_NEAR(a.x, b.x, kTol);
    EXPECT_NEAR(a.y, b.y, kTol);
    EXPECT_NEAR(a.z, b.z, kTol);
}

// Unit quad in z = 0, normal +Z, two triangles sharing the diagonal.
const std::vector<vec3> kQuad = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(1, 1, 0), vec3(0, 1, 0)};
const std::vector<vec3> kUp(4, vec3(0, 0, 1));
const std::vector<uint32_t> kIndices = {0, 1, 2, 0, 2, 3};

std::vector<vec2> uvs_from(vec2 (*f)(const vec3&)) {
    std::vector<vec2> uv;
    for (const vec3& p : kQuad) uv.push_back(f(p));
    return uv;
}

TEST(Tangents, AlignedUvsGivePlusX) {
    const auto uv = uvs_from([](const vec3& p) { return vec2(p.x, p.y); });
    const auto t = compute_tangents(kQuad, kUp, uv, kIndices);
    ASSERT_EQ(t.size(), 4u);
    for (const vec4& v : t) {
        expect_vec_near(vec3(v), vec3(1, 0, 0));
        EXPECT_EQ(v.w, 1.0f);  // dP/dv = +Y = cross(+Z, +X)
    }
}

TEST(Tangents, MirroredUGivesMinusXAndNegativeHandedness) {
    const auto uv = uvs_from([](const vec3& p) { return vec2(-p.x, p.y); });
    const auto t = compute_tangents(kQuad, kUp, uv, kIndices);
    for (const vec4& v : t) {
        expect_vec_near(vec3(v), vec3(-1, 0, 0));
        EXPECT_EQ(v.w, -1.0f);  // cross(+Z, -X) = -Y, but dP/dv = +Y
    }
}

TEST(Tangents, RotatedUvs) {
    // u = y, v = -x: dP/du = +Y, dP/dv = -X = cross(+Z, +Y): w = +1.
    const auto uv = uvs_from([](const vec3& p) { return vec2(p.y, -p.x); });
    const auto t = compute_tangents(kQuad, kUp, uv, kIndices);
    for (const vec4& v : t) {
        expect_vec_near(vec3(v), vec3(0, 1, 0));
        EXPECT_EQ(v.w, 1.0f);
    }
}

TEST(Tangents, ProjectedIntoTheVertexTangentPlane) {
    // Tilted vertex normals: the tangent stays perpendicular to each one.
    std::vector<vec3> normals = kUp;
    normals[2] = glm::normalize(vec3(1, 0, 1));
    const auto uv = uvs_from([](const vec3& p) { return vec2(p.x, p.y); });
    const auto t = compute_tangents(kQuad, normals, uv, kIndices);
    EXPECT_NEAR(glm::dot(vec3(t[2]), normals[2]), 0.0f, kTol);
    expect_vec_near(vec3(t[2]), glm::normalize(vec3(1, 0, -1)));
}

TEST(Tangents, DegenerateUvsFallBackToAPerpendicular) {
    const std::vector<vec2> uv(4, vec2(0.5f));
    const auto t = compute_tangents(kQuad, kUp, uv, kIndices);
    for (const vec4& v : t) {
        EXPECT_NEAR(glm::dot(vec3(v), vec3(0, 0, 1)), 0.0f, kTol);
        EXPECT_NEAR(glm::length(vec3(v)), 1.0f, kTol);
        EXPECT_EQ(v.w, 1.0f);
    }
}

TEST(Tangents, FlattenGeneratesThemOnlyForNormalMappedMaterials) {
    Scene s;
    s.materials.resize(2);
    s.materials[1].normal_texture.texture = 0;
    Mesh m;
    Primitive p;
    p.positions = kQuad;
    p.normals = kUp;
    p.indices = kIndices;
    p.texcoords = {uvs_from([](const vec3& q) { return vec2(q.x, q.y); })};
    p.material = 0;
    m.primitives.push_back(p);
    p.material = 1;
    m.primitives.push_back(p);
    s.meshes.push_back(m);
    s.nodes.resize(1);
    s.nodes[0].mesh = 0;
    s.scenes.push_back({"", {0}});
    Diagnostics d;
    PoseOptions o;
    const FlatScene f = flatten_scene(s, evaluate_pose(s, o, d), FlattenOptions{}, d);
    ASSERT_EQ(f.prototypes.size(), 1u);
    EXPECT_TRUE(f.prototypes[0].primitives[0].tangents.empty());
    ASSERT_EQ(f.prototypes[0].primitives[1].tangents.size(), 4u);
    expect_vec_near(vec3(f.prototypes[0].primitives[1].tangents[0]), vec3(1, 0, 0));
}

}  // namespace
}  // namespace glint
