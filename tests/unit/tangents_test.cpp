// Tangent generation (src/geom/tangents.h) on quads whose UV layout fixes the answer by
// hand: tangent = dP/du projected into the tangent plane, w = +1 when -dP/dv (toward the
// image top, glTF's v grows downward) agrees with cross(normal, tangent), else -1.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "geom/render_mesh.h"
#include "geom/tangents.h"
#include "glint/gltf_import.h"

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

// The usual upright layout: u = x, v = 1 - y (v grows down the image). Tangent = dP/du
// = +X; bitangent = -dP/dv = +Y (toward the image top) = cross(+Z, +X): w = +1.
TEST(Tangents, UprightUvsGivePlusXAndPositiveHandedness) {
    const auto uv = uvs_from([](const vec3& p) { return vec2(p.x, 1.0f - p.y); });
    const auto t = compute_tangents(kQuad, kUp, uv, kIndices);
    ASSERT_EQ(t.size(), 4u);
    for (const vec4& v : t) {
        expect_vec_near(vec3(v), vec3(1, 0, 0));
        EXPECT_EQ(v.w, 1.0f);
    }
}

// Image not flipped (v = y): the image top is -Y, so bitangent -Y = -cross(+Z, +X).
TEST(Tangents, UnflippedVGivesNegativeHandedness) {
    const auto uv = uvs_from([](const vec3& p) { return vec2(p.x, p.y); });
    for (const vec4& v : compute_tangents(kQuad, kUp, uv, kIndices)) {
        expect_vec_near(vec3(v), vec3(1, 0, 0));
        EXPECT_EQ(v.w, -1.0f);
    }
}

TEST(Tangents, MirroredUGivesMinusXAndNegativeHandedness) {
    // u = -x, v = 1 - y: tangent -X, bitangent +Y, cross(+Z, -X) = -Y: w = -1.
    const auto uv = uvs_from([](const vec3& p) { return vec2(-p.x, 1.0f - p.y); });
    const auto t = compute_tangents(kQuad, kUp, uv, kIndices);
    for (const vec4& v : t) {
        expect_vec_near(vec3(v), vec3(-1, 0, 0));
        EXPECT_EQ(v.w, -1.0f);
    }
}

TEST(Tangents, RotatedUvs) {
    // u = y, v = x: dP/du = +Y, bitangent -dP/dv = -X = cross(+Z, +Y): w = +1.
    const auto uv = uvs_from([](const vec3& p) { return vec2(p.y, p.x); });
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

TEST(Tangents, FlattenGeneratesThemOnlyForMaterialsThatNeedThem) {
    Scene s;
    s.materials.resize(4);
    s.materials[1].normal_texture.texture = 0;
    // A clearcoat normal map needs them as well, on a material with no base normal map.
    s.materials[2].clearcoat_factor = 1.0f;
    s.materials[2].clearcoat_normal_texture.texture = 0;
    // KHR_materials_anisotropy's direction lives in the tangent frame: an anisotropic
    // material gets them without any normal map (along UV set 0).
    s.materials[3].anisotropy_strength = 0.5f;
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
    p.material = 2;
    m.primitives.push_back(p);
    p.material = 3;
    p.texcoords[0] = uvs_from([](const vec3& q) { return vec2(q.y, q.x); });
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
    ASSERT_EQ(f.prototypes[0].primitives[2].tangents.size(), 4u);
    expect_vec_near(vec3(f.prototypes[0].primitives[2].tangents[0]), vec3(1, 0, 0));
    ASSERT_EQ(f.prototypes[0].primitives[3].tangents.size(), 4u);
    expect_vec_near(vec3(f.prototypes[0].primitives[3].tangents[0]), vec3(0, 1, 0));
}

// NormalTangentMirrorTest ships MikkTSpace tangents (with mirrored UVs, so both signs of
// w). Stripping them and regenerating must give the same handedness and nearly the same
// direction on the large majority of vertices; differences are allowed where MikkTSpace
// splits vertices that we keep shared (see tangents.h).
TEST(Tangents, AgreeWithSuppliedMikkTSpaceTangents) {
    const std::string path = std::string(GLINT_SHARED_ASSETS) +
                             "/NormalTangentMirrorTest/glTF-Binary/NormalTangentMirrorTest.glb";
    if (!std::ifstream(path).good()) GTEST_SKIP() << "shared assets absent";
    Diagnostics d;
    ImportOptions io;
    io.load_images = false;
    Result<Scene> imported = import_gltf(path, io, d);
    ASSERT_TRUE(imported.ok()) << imported.error().message;
    Scene stripped = *imported;
    size_t supplied = 0;
    for (Mesh& m : stripped.meshes)
        for (Primitive& p : m.primitives) {
            supplied += p.tangents.size();
            p.tangents.clear();
        }
    ASSERT_GT(supplied, 0u);
    PoseOptions o;
    const FlatScene a = flatten_scene(*imported, evaluate_pose(*imported, o, d), {}, d);
    const FlatScene b = flatten_scene(stripped, evaluate_pose(stripped, o, d), {}, d);
    ASSERT_EQ(a.prototypes.size(), b.prototypes.size());
    size_t total = 0, same_sign = 0, close = 0, negative = 0;
    for (size_t i = 0; i < a.prototypes.size(); ++i)
        for (size_t j = 0; j < a.prototypes[i].primitives.size(); ++j) {
            const RenderMesh& ra = a.prototypes[i].primitives[j];
            const RenderMesh& rb = b.prototypes[i].primitives[j];
            if (ra.tangents.empty()) continue;
            ASSERT_EQ(ra.tangents.size(), rb.tangents.size());
            for (size_t v = 0; v < ra.tangents.size(); ++v) {
                ++total;
                negative += ra.tangents[v].w < 0.0f;
                same_sign += ra.tangents[v].w == rb.tangents[v].w;
                // Within about 8 degrees.
                close += glm::dot(vec3(ra.tangents[v]), vec3(rb.tangents[v])) > 0.99f;
            }
        }
    ASSERT_GT(total, 0u);
    EXPECT_GT(negative, 0u);  // the asset really exercises mirrored UVs
    const double sign_rate = double(same_sign) / double(total);
    const double close_rate = double(close) / double(total);
    std::printf("tangents: %zu vertices, handedness agrees %.4f, direction within 8 deg %.4f\n",
                total, sign_rate, close_rate);
    // 99%: every vertex away from a mirror seam must agree; seams are a thin minority.
    EXPECT_GT(sign_rate, 0.99);
    EXPECT_GT(close_rate, 0.95);
}

}  // namespace
}  // namespace glint
