// flatten_scene (src/geom/render_mesh.h) on hand-built scenes: skinning with an identity
// bind, joint matrices with inverse binds, more than 4 influences, non-uniform scale and
// mirroring (normals stay perpendicular), morph-then-skin order, invalid joints, flat
// normals, dropped triangles, rigid instancing and thread-count determinism.
#include <cmath>
#include <cstring>
#include <string>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "geom/render_mesh.h"

namespace glint {
namespace {

constexpr float kTol = 1e-5f;  // float products of a few unit-sized matrices

void expect_vec_near(const vec3& a, const vec3& b, float tol = kTol) {
    EXPECT_NEAR(a.x, b.x, tol) << "x";
    EXPECT_NEAR(a.y, b.y, tol) << "y";
    EXPECT_NEAR(a.z, b.z, tol) << "z";
}

quat rot_z(float deg) {
    const float h = deg * kPi / 360.0f;
    return quat(std::cos(h), 0.0f, 0.0f, std::sin(h));
}

// One triangle in the z = 0 plane, normal +Z, skinned to joint 0 with weight 1.
Primitive skinned_triangle() {
    Primitive p;
    p.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
    p.normals.assign(3, vec3(0, 0, 1));
    p.indices = {0, 1, 2};
    p.joints = {std::vector<uvec4>(3, uvec4(0))};
    p.weights = {std::vector<vec4>(3, vec4(1, 0, 0, 0))};
    return p;
}

// Node 0: the skinned mesh node (with a transform that must be ignored); nodes 1..J:
// joints, roots of the scene as well.
Scene skin_scene(const Primitive& prim, size_t joint_count) {
    Scene s;
    s.source_path = "skin.gltf";
    Mesh m;
    m.primitives.push_back(prim);
    s.meshes.push_back(m);
    s.nodes.resize(1 + joint_count);
    s.nodes[0].mesh = 0;
    s.nodes[0].skin = 0;
    s.nodes[0].translation = vec3(100, 0, 0);  // glTF 2.0 3.7.3.3: ignored when skinned
    Skin skin;
    for (size_t j = 0; j < joint_count; ++j) {
        skin.joints.push_back(static_cast<int32_t>(1 + j));
        skin.inverse_bind_matrices.push_back(mat4(1.0f));
    }
    s.skins.push_back(skin);
    SceneRoot root;
    for (size_t i = 0; i <= joint_count; ++i) root.nodes.push_back(static_cast<int32_t>(i));
    s.scenes.push_back(root);
    return s;
}

FlatScene flatten(const Scene& s, Diagnostics& d, float time_s = 0.0f) {
    PoseOptions o;
    o.time_s = time_s;
    const Pose pose = evaluate_pose(s, o, d);
    return flatten_scene(s, pose, FlattenOptions{}, d);
}

TEST(Skinning, IdentityBindReturnsTheInput) {
    const Primitive prim = skinned_triangle();
    const Scene s = skin_scene(prim, 1);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    EXPECT_TRUE(d.empty());
    ASSERT_EQ(f.baked.size(), 1u);
    EXPECT_TRUE(f.instances.empty());
    const RenderMesh& m = f.baked[0];
    ASSERT_EQ(m.positions.size(), 3u);
    for (size_t v = 0; v < 3; ++v) {
        EXPECT_EQ(m.positions[v], prim.positions[v]);  // node's T(100,0,0) ignored
        EXPECT_EQ(m.normals[v], prim.normals[v]);
    }
    EXPECT_EQ(f.triangle_count, 1u);
    EXPECT_EQ(f.bounds.min, vec3(0, 0, 0));
    EXPECT_EQ(f.bounds.max, vec3(1, 1, 0));
}

TEST(Skinning, JointMatrixIsWorldTimesInverseBind) {
    Scene s = skin_scene(skinned_triangle(), 1);
    // Joint at T(0,2,0) R(90 z); inverse bind T(0,-1,0) -> joint matrix maps p to
    // R(p + (0,-1,0)) + (0,2,0). Vertex (1,0,0) -> R(1,-1,0) + (0,2,0) = (1,1,0) + (0,2,0).
    s.nodes[1].translation = vec3(0, 2, 0);
    s.nodes[1].rotation = rot_z(90);
    s.skins[0].inverse_bind_matrices[0][3] = vec4(0, -1, 0, 1);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    ASSERT_EQ(f.baked.size(), 1u);
    const RenderMesh& m = f.baked[0];
    expect_vec_near(m.positions[0], vec3(1, 2, 0));   // R(0,-1,0) = (1,0,0)
    expect_vec_near(m.positions[1], vec3(1, 3, 0));
    expect_vec_near(m.positions[2], vec3(0, 2, 0));   // R(0,0,0)
    expect_vec_near(m.normals[0], vec3(0, 0, 1));     // rotation about Z keeps +Z
}

TEST(Skinning, JointOutsideTheSceneStillMoves) {
    Scene s = skin_scene(skinned_triangle(), 1);
    s.scenes[0].nodes = {0};  // joint node 1 is not under the scene's roots
    s.nodes[1].translation = vec3(0, 0, 3);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    ASSERT_EQ(f.baked.size(), 1u);
    expect_vec_near(f.baked[0].positions[1], vec3(1, 0, 3));
}

TEST(Skinning, EightInfluencesFromTwoSets) {
    // Joints 0..7 translate by (k, 0, 0). Weights 0.1 on joints 0-3 (set 0) and 0.15 on
    // joints 4-7 (set 1): sum 1, offset 0.1*(0+1+2+3) + 0.15*(4+5+6+7) = 3.9. Reading
    // only the first set would give 0.6 (or 1.5 renormalized).
    Primitive prim = skinned_triangle();
    prim.joints = {std::vector<uvec4>(3, uvec4(0, 1, 2, 3)),
                   std::vector<uvec4>(3, uvec4(4, 5, 6, 7))};
    prim.weights = {std::vector<vec4>(3, vec4(0.1f)), std::vector<vec4>(3, vec4(0.15f))};
    Scene s = skin_scene(prim, 8);
    for (int k = 0; k < 8; ++k) s.nodes[1 + k].translation = vec3(float(k), 0, 0);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    EXPECT_TRUE(d.empty());
    ASSERT_EQ(f.baked.size(), 1u);
    expect_vec_near(f.baked[0].positions[0], vec3(3.9f, 0, 0));
    expect_vec_near(f.baked[0].positions[2], vec3(3.9f, 1, 0));
}

TEST(Skinning, WeightsAreNormalized) {
    // Weights 0.5 + 0.5 on one set but written as 0.25 + 0.25 (sum 0.5): normalized, the
    // vertex lands midway between joints at x = 0 and x = 2, i.e. x + 1.
    Primitive prim = skinned_triangle();
    prim.joints = {std::vector<uvec4>(3, uvec4(0, 1, 0, 0))};
    prim.weights = {std::vector<vec4>(3, vec4(0.25f, 0.25f, 0, 0))};
    Scene s = skin_scene(prim, 2);
    s.nodes[2].translation = vec3(2, 0, 0);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    expect_vec_near(f.baked[0].positions[1], vec3(2, 0, 0));
}

TEST(Skinning, NonUniformScaleKeepsNormalsPerpendicular) {
    // Triangle in the plane x + y = 1 (normal (1,1,0)/sqrt2), tangent along (1,-1,0)/sqrt2.
    // Joint scale S = diag(2,1,1): positions scale, the tangent becomes S t ~ (2,-1,0),
    // the normal S^-T n ~ (0.5,1,0); their dot product is 1 - 1 = 0.
    Primitive prim = skinned_triangle();
    prim.positions = {vec3(1, 0, 0), vec3(0, 1, 0), vec3(1, 0, 1)};
    const vec3 n0 = glm::normalize(vec3(1, 1, 0));
    prim.normals.assign(3, n0);
    prim.tangents.assign(3, vec4(glm::normalize(vec3(1, -1, 0)), 1.0f));
    Scene s = skin_scene(prim, 1);
    s.nodes[1].scale = vec3(2, 1, 1);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    ASSERT_EQ(f.baked.size(), 1u);
    const RenderMesh& m = f.baked[0];
    const vec3 expected_n = vec3(0.5f, 1.0f, 0.0f) / std::sqrt(1.25f);
    const vec3 expected_t = vec3(2.0f, -1.0f, 0.0f) / std::sqrt(5.0f);
    for (size_t v = 0; v < 3; ++v) {
        expect_vec_near(m.normals[v], expected_n);
        expect_vec_near(vec3(m.tangents[v]), expected_t);
        EXPECT_EQ(m.tangents[v].w, 1.0f);
        EXPECT_NEAR(glm::dot(m.normals[v], vec3(m.tangents[v])), 0.0f, kTol);
    }
    // The normal is perpendicular to the skinned surface itself.
    const vec3 e1 = m.positions[1] - m.positions[0], e2 = m.positions[2] - m.positions[0];
    EXPECT_NEAR(glm::dot(m.normals[0], e1), 0.0f, kTol);
    EXPECT_NEAR(glm::dot(m.normals[0], e2), 0.0f, kTol);
}

TEST(Skinning, MirroringFlipsWindingAndHandedness) {
    // Joint scale (-1,1,1) mirrors. The supplied normal +Z stays +Z (S^-T = S, z kept);
    // the tangent +X becomes -X and w flips so bitangent = w cross(n, t) is still +Y
    // (S applied to the original bitangent +Y). The triangle winding is reversed so the
    // world-space counter-clockwise face normal agrees with the vertex normal.
    Primitive prim = skinned_triangle();
    prim.tangents.assign(3, vec4(1, 0, 0, 1));
    Scene s = skin_scene(prim, 1);
    s.nodes[1].scale = vec3(-1, 1, 1);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    const RenderMesh& m = f.baked[0];
    expect_vec_near(m.normals[0], vec3(0, 0, 1));
    expect_vec_near(vec3(m.tangents[0]), vec3(-1, 0, 0));
    EXPECT_EQ(m.tangents[0].w, -1.0f);
    const vec3 b = m.tangents[0].w * glm::cross(m.normals[0], vec3(m.tangents[0]));
    expect_vec_near(b, vec3(0, 1, 0));
    const vec3 a = m.positions[m.indices[0]], bb = m.positions[m.indices[1]],
               c = m.positions[m.indices[2]];
    EXPECT_GT(glm::dot(glm::cross(bb - a, c - a), m.normals[0]), 0.0f);
}

TEST(Skinning, MorphThenSkin) {
    // Target delta (0,1,0) at weight 1, joint rotates 90 degrees about Z.
    // Morph first: R((1,0,0) + (0,1,0)) = R(1,1,0) = (-1,1,0).
    // (Skin first would give R(1,0,0) + (0,1,0) = (0,2,0).)
    Primitive prim = skinned_triangle();
    MorphTarget t;
    t.positions.assign(3, vec3(0, 1, 0));
    t.normals.assign(3, vec3(0));
    prim.targets.push_back(t);
    Scene s = skin_scene(prim, 1);
    s.meshes[0].weights = {1.0f};
    s.nodes[1].rotation = rot_z(90);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    ASSERT_EQ(f.baked.size(), 1u);
    expect_vec_near(f.baked[0].positions[1], vec3(-1, 1, 0));
}

TEST(Skinning, JointIndexPastTheListIgnoresTheSkin) {
    Primitive prim = skinned_triangle();
    prim.joints[0][1] = uvec4(5, 0, 0, 0);  // the skin has 1 joint
    Scene s = skin_scene(prim, 1);
    s.nodes[1].translation = vec3(0, 0, 7);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    ASSERT_EQ(d.warnings.size(), 1u);
    const std::string& w = d.warnings[0];
    EXPECT_NE(w.find("skin.gltf: meshes[0].primitives[0].attributes.JOINTS_0"), std::string::npos) << w;
    EXPECT_NE(w.find("skin ignored"), std::string::npos) << w;
    // Drawn with the node's own transform T(100,0,0) instead, never with joint 5.
    ASSERT_EQ(f.baked.size(), 1u);
    expect_vec_near(f.baked[0].positions[1], vec3(101, 0, 0));
}

TEST(Flatten, FlatNormalsWhenAbsent) {
    // glTF 2.0 3.7.2.1: flat normals. Two triangles sharing an edge, folded: each corner
    // gets its own triangle's face normal, so the shared vertices are unshared.
    Scene s;
    Mesh m;
    Primitive p;
    p.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)};
    p.indices = {0, 1, 2, 0, 3, 1};
    m.primitives.push_back(p);
    s.meshes.push_back(m);
    s.nodes.resize(1);
    s.nodes[0].mesh = 0;
    s.scenes.push_back({"", {0}});
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    ASSERT_EQ(f.prototypes.size(), 1u);
    const RenderMesh& r = f.prototypes[0].primitives[0];
    ASSERT_EQ(r.positions.size(), 6u);
    for (int c = 0; c < 3; ++c) expect_vec_near(r.normals[c], vec3(0, 0, 1));
    // (0,0,0) (0,0,1) (1,0,0): cross((0,0,1),(1,0,0)) = (0,1,0).
    for (int c = 3; c < 6; ++c) expect_vec_near(r.normals[c], vec3(0, 1, 0));
}

TEST(Flatten, NonFiniteAndDegenerateTrianglesAreDropped) {
    Scene s;
    Mesh m;
    Primitive p;
    p.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0), vec3(2, 0, 0),
                   vec3(NAN, 0, 0)};
    p.normals.assign(5, vec3(0, 0, 1));
    p.indices = {0, 1, 2, /*collinear*/ 0, 1, 3, /*NaN*/ 0, 1, 4};
    m.primitives.push_back(p);
    s.meshes.push_back(m);
    s.nodes.resize(1);
    s.nodes[0].mesh = 0;
    s.scenes.push_back({"", {0}});
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    EXPECT_EQ(f.triangle_count, 1u);
    EXPECT_EQ(f.dropped_triangles, 2u);
    ASSERT_EQ(d.warnings.size(), 1u);
    const RenderMesh& r = f.prototypes[0].primitives[0];
    for (const vec3& q : r.positions) EXPECT_TRUE(is_finite(q));
    EXPECT_EQ(f.bounds.max, vec3(1, 1, 0));  // the unused vertex (2,0,0) does not count
}

TEST(Flatten, RigidMeshesAreInstancedMorphedOnesBaked) {
    Scene s;
    Mesh m;
    Primitive p;
    p.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0)};
    p.indices = {0, 1, 2};
    MorphTarget t;
    t.positions.assign(3, vec3(0, 0, 1));
    p.targets.push_back(t);
    m.primitives.push_back(p);
    m.weights = {0.0f};
    s.meshes.push_back(m);
    s.nodes.resize(3);
    s.nodes[0].mesh = 0;  // zero weight: rigid
    s.nodes[0].translation = vec3(5, 0, 0);
    s.nodes[1].mesh = 0;  // GPU instances: two placements of the same prototype
    s.nodes[1].instances = {mat4(1.0f), mat4(1.0f)};
    s.nodes[1].instances[1][3] = vec4(0, 10, 0, 1);
    s.nodes[2].mesh = 0;  // morphed: baked in world space
    s.nodes[2].weights = {0.5f};
    s.nodes[2].translation = vec3(0, 0, -4);
    s.scenes.push_back({"", {0, 1, 2}});
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    EXPECT_TRUE(d.empty());
    ASSERT_EQ(f.prototypes.size(), 1u);
    ASSERT_EQ(f.instances.size(), 3u);
    EXPECT_EQ(f.instances[2].world_from_object[3], vec4(0, 10, 0, 1));
    ASSERT_EQ(f.baked.size(), 1u);
    expect_vec_near(f.baked[0].positions[1], vec3(1, 0, -3.5f));
    EXPECT_EQ(f.triangle_count, 4u);
    expect_vec_near(f.bounds.min, vec3(0, 0, -3.5f));
    expect_vec_near(f.bounds.max, vec3(6, 11, 0));
}

TEST(Flatten, LightsAndCamerasArePlaced) {
    Scene s;
    s.lights.resize(1);
    s.cameras.resize(1);
    s.nodes.resize(1);
    s.nodes[0].light = 0;
    s.nodes[0].camera = 0;
    s.nodes[0].translation = vec3(1, 2, 3);
    s.nodes[0].rotation = quat(std::cos(kPi / 4), std::sin(kPi / 4), 0.0f, 0.0f);  // 90 x
    s.scenes.push_back({"", {0}});
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    ASSERT_EQ(f.lights.size(), 1u);
    expect_vec_near(f.lights[0].position, vec3(1, 2, 3));
    expect_vec_near(f.lights[0].direction, vec3(0, 1, 0));  // R_x(90) (0,0,-1) = (0,1,0)
    ASSERT_EQ(f.cameras.size(), 1u);
    EXPECT_EQ(f.cameras[0].world_from_camera[3], vec4(1, 2, 3, 1));
}

TEST(Flatten, CollapsedOrNonFiniteAnimationNeverHandsOnNaN) {
    // Joint scale animated to 0 collapses the skinned triangle (dropped, counted); a NaN
    // key (which the importer would have rejected) keeps the rest value with a warning.
    Scene s = skin_scene(skinned_triangle(), 1);
    Animation a;
    AnimationSampler zero;
    zero.components = 3;
    zero.times = {0.0f};
    zero.values = {0.0f, 0.0f, 0.0f};
    AnimationSampler bad;
    bad.components = 3;
    bad.times = {0.0f};
    bad.values = {NAN, 0.0f, 0.0f};
    a.samplers = {zero, bad};
    a.channels = {{0, 1, AnimationPath::Scale}, {1, 1, AnimationPath::Translation}};
    s.animations.push_back(a);
    Diagnostics d;
    const FlatScene f = flatten(s, d);
    EXPECT_EQ(f.triangle_count, 0u);
    EXPECT_EQ(f.dropped_triangles, 1u);
    EXPECT_TRUE(f.bounds.empty());
    ASSERT_EQ(d.warnings.size(), 2u);  // the NaN channel, the dropped triangle
    EXPECT_NE(d.warnings[0].find("rest value kept"), std::string::npos) << d.warnings[0];
    for (const RenderMesh& m : f.baked) {
        for (const vec3& p : m.positions) EXPECT_TRUE(is_finite(p));
        for (const vec3& n : m.normals) EXPECT_TRUE(is_finite(n));
    }
}

TEST(Skinning, BitIdenticalForAnyThreadCount) {
    // A grid large enough to be split across threads, 8 influences per vertex.
    Primitive prim;
    const int n = 300;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) prim.positions.push_back(vec3(static_cast<float>(x), static_cast<float>(y), 0) * 0.01f);
    for (int y = 0; y + 1 < n; ++y)
        for (int x = 0; x + 1 < n; ++x) {
            const uint32_t i = static_cast<uint32_t>(y * n + x);
            prim.indices.insert(prim.indices.end(), {i, i + 1, i + n, i + 1, i + n + 1, i + n});
        }
    const size_t vc = prim.positions.size();
    prim.normals.assign(vc, vec3(0, 0, 1));
    prim.joints.assign(2, std::vector<uvec4>(vc));
    prim.weights.assign(2, std::vector<vec4>(vc));
    for (size_t v = 0; v < vc; ++v) {
        for (int s = 0; s < 2; ++s) {
            prim.joints[s][v] = uvec4((v + 4 * s) % 16, (v + 4 * s + 1) % 16,
                                      (v + 4 * s + 2) % 16, (v + 4 * s + 3) % 16);
            prim.weights[s][v] = vec4(0.05f + 0.01f * float(v % 7), 0.1f, 0.2f, 0.15f);
        }
    }
    Scene s = skin_scene(prim, 16);
    for (int j = 0; j < 16; ++j) {
        const float fj = static_cast<float>(j);
        s.nodes[1 + j].rotation = glm::normalize(quat(1.0f, 0.1f * fj, 0.05f, -0.02f * fj));
        s.nodes[1 + j].translation = vec3(0.1f * fj, 0, 0);
        s.nodes[1 + j].scale = vec3(1.0f + 0.01f * fj);
    }
    auto run = [&](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        Diagnostics d;
        return flatten(s, d);
    };
    const FlatScene one = run(1);
    const FlatScene two = run(2);
    ASSERT_EQ(one.baked.size(), 1u);
    ASSERT_EQ(two.baked.size(), 1u);
    const RenderMesh& a = one.baked[0];
    const RenderMesh& b = two.baked[0];
    ASSERT_EQ(a.positions.size(), b.positions.size());
    EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(),
                          a.positions.size() * sizeof(vec3)), 0);
    EXPECT_EQ(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(vec3)),
              0);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(one.bounds.min, two.bounds.min);
    EXPECT_EQ(one.bounds.max, two.bounds.max);
}

}  // namespace
}  // namespace glint
