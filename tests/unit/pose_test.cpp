// evaluate_pose and find_animation (include/glint/pose.h) on hand-built scenes: world
// transforms through the hierarchy, channel selection, morph weight sources, clamp vs
// loop, the rest pose, and invalid input becoming warnings. Expected values by hand.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "glint/pose.h"

namespace glint {
namespace {

constexpr float kTol = 1e-5f;  // float products of a few unit-sized matrices

quat rot_z(float deg) {
    const float h = deg * kPi / 360.0f;
    return quat(std::cos(h), 0.0f, 0.0f, std::sin(h));
}

vec3 origin_of(const mat4& m) { return vec3(m[3]); }

void expect_vec_near(const vec3& a, const vec3& b, float tol = kTol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// Node 0 (root, T(1,0,0) R(90 z)) -> node 1 (T(1,0,0)); node 2 is a root outside scene 0.
Scene hierarchy() {
    Scene s;
    s.nodes.resize(3);
    s.nodes[0].translation = vec3(1, 0, 0);
    s.nodes[0].rotation = rot_z(90);
    s.nodes[0].children = {1};
    s.nodes[1].parent = 0;
    s.nodes[1].translation = vec3(1, 0, 0);
    s.nodes[2].translation = vec3(0, 0, 5);
    s.scenes.push_back({"main", {0}});
    s.default_scene = 0;
    return s;
}

AnimationSampler linear(std::vector<float> times, std::vector<float> values, int c) {
    AnimationSampler a;
    a.times = std::move(times);
    a.values = std::move(values);
    a.components = c;
    return a;
}

TEST(Pose, WorldTransformsComposeParentTimesLocal) {
    Scene s = hierarchy();
    Diagnostics d;
    PoseOptions o;
    o.animation = kRestPose;
    const Pose p = evaluate_pose(s, o, d);
    EXPECT_TRUE(d.empty());
    EXPECT_EQ(p.scene, 0);
    EXPECT_EQ(p.animation, kRestPose);
    // Child origin: T(1,0,0) R(90) (1,0,0) = (1,0,0) + (0,1,0).
    expect_vec_near(origin_of(p.world_from_node[1]), vec3(1, 1, 0));
    // Child's +X axis is rotated to +Y.
    expect_vec_near(vec3(p.world_from_node[1][0]), vec3(0, 1, 0));
    // Node 2 is outside the scene but still gets its transform (skins may use it).
    expect_vec_near(origin_of(p.world_from_node[2]), vec3(0, 0, 5));
    EXPECT_TRUE(p.in_scene[0]);
    EXPECT_TRUE(p.in_scene[1]);
    EXPECT_FALSE(p.in_scene[2]);
}

TEST(Pose, MatrixNodesUseTheirMatrix) {
    Scene s = hierarchy();
    s.nodes[1].has_matrix = true;
    s.nodes[1].matrix = mat4(2.0f);  // uniform scale 2, no translation
    s.nodes[1].matrix[3] = vec4(0, 3, 0, 1);
    Diagnostics d;
    PoseOptions o;
    o.animation = kRestPose;
    const Pose p = evaluate_pose(s, o, d);
    // T(1,0,0) R(90) (0,3,0) = (1,0,0) + (-3,0,0).
    expect_vec_near(origin_of(p.world_from_node[1]), vec3(-2, 0, 0));
}

TEST(Pose, OnlyTheSelectedAnimationContributes) {
    Scene s = hierarchy();
    Animation a0;
    a0.samplers.push_back(linear({0, 2}, {0, 0, 0, 4, 0, 0}, 3));
    a0.channels.push_back({0, 1, AnimationPath::Translation});
    a0.duration_s = 2;
    Animation a1;
    a1.name = "lift";
    a1.samplers.push_back(linear({0, 1}, {0, 0, 0, 0, 0, 10}, 3));
    a1.channels.push_back({0, 2, AnimationPath::Translation});
    a1.duration_s = 1;
    s.animations = {a0, a1};

    Diagnostics d;
    PoseOptions o;  // animation 0 by default
    o.time_s = 0.5f;
    Pose p = evaluate_pose(s, o, d);
    EXPECT_TRUE(d.empty());
    // Node 1 local translation (1,0,0) at t = 0.5; node 2 untouched by animation 1.
    expect_vec_near(origin_of(p.world_from_node[1]), vec3(1, 1, 0));
    expect_vec_near(origin_of(p.world_from_node[2]), vec3(0, 0, 5));

    o.animation = 1;
    p = evaluate_pose(s, o, d);
    expect_vec_near(origin_of(p.world_from_node[2]), vec3(0, 0, 5));  // t=0.5: z = 5
    expect_vec_near(origin_of(p.world_from_node[1]), vec3(1, 1, 0));  // rest (1,0,0)
}

TEST(Pose, ClampVersusLoop) {
    Scene s = hierarchy();
    Animation a;
    a.samplers.push_back(linear({0, 2}, {0, 0, 0, 4, 0, 0}, 3));
    a.channels.push_back({0, 2, AnimationPath::Translation});
    a.duration_s = 2;
    s.animations = {a};
    Diagnostics d;
    PoseOptions o;
    o.time_s = 2.5f;
    Pose p = evaluate_pose(s, o, d);  // clamp: last key (4,0,0)
    EXPECT_EQ(p.time_s, 2.0f);
    expect_vec_near(origin_of(p.world_from_node[2]), vec3(4, 0, 0));
    o.policy = TimePolicy::Loop;
    p = evaluate_pose(s, o, d);  // loop: 0.5 s -> (1,0,0)
    EXPECT_EQ(p.time_s, 0.5f);
    expect_vec_near(origin_of(p.world_from_node[2]), vec3(1, 0, 0));
    o.time_s = -0.5f;
    o.policy = TimePolicy::Clamp;
    p = evaluate_pose(s, o, d);  // before the first key: first key
    expect_vec_near(origin_of(p.world_from_node[2]), vec3(0, 0, 0));
}

TEST(Pose, RotationChannelAndRestPose) {
    Scene s = hierarchy();
    Animation a;
    std::vector<float> v = {0, 0, 0, 1};
    const quat q = rot_z(120);
    v.insert(v.end(), {q.x, q.y, q.z, q.w});
    a.samplers.push_back(linear({0, 1}, v, 4));
    a.channels.push_back({0, 0, AnimationPath::Rotation});
    a.duration_s = 1;
    s.animations = {a};
    Diagnostics d;
    PoseOptions o;
    o.time_s = 0.75f;  // 90 degrees: same as the rest rotation
    Pose p = evaluate_pose(s, o, d);
    expect_vec_near(origin_of(p.world_from_node[1]), vec3(1, 1, 0));
    o.time_s = 1.0f;  // 120 degrees: child at (1,0,0) + (cos 120, sin 120, 0)
    p = evaluate_pose(s, o, d);
    expect_vec_near(origin_of(p.world_from_node[1]), vec3(0.5f, 0.8660254f, 0));
    o.animation = kRestPose;
    p = evaluate_pose(s, o, d);
    expect_vec_near(origin_of(p.world_from_node[1]), vec3(1, 1, 0));
}

Scene morph_scene() {
    Scene s;
    Mesh m;
    Primitive prim;
    prim.positions = {vec3(0), vec3(1, 0, 0), vec3(0, 1, 0)};
    prim.indices = {0, 1, 2};
    prim.targets.resize(2);
    prim.targets[0].positions.assign(3, vec3(0, 0, 1));
    prim.targets[1].positions.assign(3, vec3(0, 0, 2));
    m.primitives.push_back(prim);
    s.meshes.push_back(m);
    s.nodes.resize(1);
    s.nodes[0].mesh = 0;
    s.scenes.push_back({"", {0}});
    return s;
}

TEST(Pose, MorphWeightSources) {
    Diagnostics d;
    PoseOptions o;
    // None anywhere: zero.
    Scene s = morph_scene();
    Pose p = evaluate_pose(s, o, d);
    EXPECT_EQ(p.morph_weights[0], (std::vector<float>{0.0f, 0.0f}));
    // Mesh weights.
    s.meshes[0].weights = {0.5f, 0.25f};
    p = evaluate_pose(s, o, d);
    EXPECT_EQ(p.morph_weights[0], (std::vector<float>{0.5f, 0.25f}));
    // Node weights override the mesh's.
    s.nodes[0].weights = {0.125f, 1.0f};
    p = evaluate_pose(s, o, d);
    EXPECT_EQ(p.morph_weights[0], (std::vector<float>{0.125f, 1.0f}));
    // The animation overrides both: LINEAR between (0,1) and (1,0) at u = 0.25.
    Animation a;
    a.samplers.push_back(linear({0, 4}, {0, 1, 1, 0}, 2));
    a.channels.push_back({0, 0, AnimationPath::Weights});
    a.duration_s = 4;
    s.animations = {a};
    o.time_s = 1.0f;
    p = evaluate_pose(s, o, d);
    ASSERT_EQ(p.morph_weights[0].size(), 2u);
    EXPECT_NEAR(p.morph_weights[0][0], 0.25f, kTol);
    EXPECT_NEAR(p.morph_weights[0][1], 0.75f, kTol);
    EXPECT_TRUE(d.empty()) << d.warnings[0];
    // The rest pose falls back to the node weights.
    o.animation = kRestPose;
    p = evaluate_pose(s, o, d);
    EXPECT_EQ(p.morph_weights[0], (std::vector<float>{0.125f, 1.0f}));
}

TEST(Pose, InvalidSelectionsWarnAndFallBack) {
    Scene s = hierarchy();
    Diagnostics d;
    PoseOptions o;
    o.animation = 3;  // no animations at all
    o.scene = 7;
    const Pose p = evaluate_pose(s, o, d);
    EXPECT_EQ(p.animation, kRestPose);
    EXPECT_EQ(p.scene, 0);
    ASSERT_EQ(d.warnings.size(), 2u);
    EXPECT_NE(d.warnings[0].find("scenes[7]"), std::string::npos);
    EXPECT_NE(d.warnings[1].find("animations[3]"), std::string::npos);
}

TEST(Pose, AnimatingAMatrixNodeIsIgnoredWithAWarning) {
    Scene s = hierarchy();
    s.source_path = "dir/rig.gltf";
    s.nodes[2].has_matrix = true;
    s.nodes[2].matrix = mat4(1.0f);
    Animation a;
    a.samplers.push_back(linear({0, 1}, {0, 0, 0, 1, 1, 1}, 3));
    a.channels.push_back({0, 2, AnimationPath::Translation});
    a.duration_s = 1;
    s.animations = {a};
    Diagnostics d;
    PoseOptions o;
    o.time_s = 1.0f;
    const Pose p = evaluate_pose(s, o, d);
    expect_vec_near(origin_of(p.world_from_node[2]), vec3(0));
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_EQ(d.warnings[0].rfind("rig.gltf: animations[0]", 0), 0u) << d.warnings[0];
    EXPECT_NE(d.warnings[0].find("channel ignored"), std::string::npos);
}

TEST(Pose, NonFiniteTimeAndSamplerMismatchWarn) {
    Scene s = hierarchy();
    Animation a;
    a.samplers.push_back(linear({0, 1}, {0, 0, 0, 1}, 4));  // rotation with 1 key's worth
    a.channels.push_back({0, 0, AnimationPath::Rotation});
    a.duration_s = 1;
    s.animations = {a};
    Diagnostics d;
    PoseOptions o;
    o.time_s = NAN;
    const Pose p = evaluate_pose(s, o, d);
    EXPECT_EQ(p.time_s, 0.0f);
    EXPECT_EQ(d.warnings.size(), 2u);  // the time, and the rest value kept for the channel
    for (const mat4& m : p.world_from_node) EXPECT_TRUE(is_finite(m));
    expect_vec_near(origin_of(p.world_from_node[1]), vec3(1, 1, 0));
}

TEST(FindAnimation, ByIndexNameOrNone) {
    Scene s;
    EXPECT_EQ(find_animation(s, "").value(), kRestPose);  // no animations: rest pose
    s.animations.resize(2);
    s.animations[1].name = "Walk";
    EXPECT_EQ(find_animation(s, "").value(), 0);
    EXPECT_EQ(find_animation(s, "none").value(), kRestPose);
    EXPECT_EQ(find_animation(s, "1").value(), 1);
    EXPECT_EQ(find_animation(s, "Walk").value(), 1);
    const Result<int32_t> bad = find_animation(s, "Run");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("'Run'"), std::string::npos);
    EXPECT_NE(bad.error().message.find("'Walk'"), std::string::npos);
    EXPECT_FALSE(find_animation(s, "2").ok());
}

}  // namespace
}  // namespace glint
