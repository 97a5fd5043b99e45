// Keyframe sampler evaluation (src/anim/sampler.h) against values computed by hand from
// the glTF 2.0 Appendix C formulas: STEP, LINEAR, slerp (shorter arc), CUBICSPLINE
// tangent scaling, exact keys, clamping, single keys and the loop/clamp time policy.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "anim/sampler.h"

namespace glint {
namespace {

// Float tolerance for values a few units in size computed in double and rounded once.
constexpr float kTol = 1e-6f;

AnimationSampler make_sampler(Interpolation mode, std::vector<float> times,
                              std::vector<float> values, int components) {
    AnimationSampler s;
    s.interpolation = mode;
    s.times = std::move(times);
    s.values = std::move(values);
    s.components = components;
    return s;
}

float eval1(const AnimationSampler& s, float t) {
    float v = -12345.0f;
    EXPECT_TRUE(eval_sampler(s, t, false, &v));
    return v;
}

TEST(AnimSampler, StepHoldsTheEarlierKey) {
    const auto s = make_sampler(Interpolation::Step, {0.0f, 1.0f, 2.0f}, {0, 10, 20}, 1);
    EXPECT_EQ(eval1(s, 0.5f), 0.0f);
    EXPECT_EQ(eval1(s, 1.0f), 10.0f);     // exact key
    EXPECT_EQ(eval1(s, 1.999f), 10.0f);
    EXPECT_EQ(eval1(s, 2.0f), 20.0f);     // last key
    EXPECT_EQ(eval1(s, -3.0f), 0.0f);     // before the first: clamped
    EXPECT_EQ(eval1(s, 7.0f), 20.0f);     // after the last: clamped
}

TEST(AnimSampler, LinearTranslation) {
    const auto s = make_sampler(Interpolation::Linear, {1.0f, 3.0f},
                                {0, 0, 0, 2, 4, -6}, 3);
    float v[3];
    ASSERT_TRUE(eval_sampler(s, 2.0f, false, v));  // u = 0.5
    EXPECT_NEAR(v[0], 1.0f, kTol);
    EXPECT_NEAR(v[1], 2.0f, kTol);
    EXPECT_NEAR(v[2], -3.0f, kTol);
    ASSERT_TRUE(eval_sampler(s, 1.5f, false, v));  // u = 0.25
    EXPECT_NEAR(v[0], 0.5f, kTol);
    EXPECT_NEAR(v[1], 1.0f, kTol);
    EXPECT_NEAR(v[2], -1.5f, kTol);
    ASSERT_TRUE(eval_sampler(s, 0.0f, false, v));  // before the first key
    EXPECT_EQ(v[0], 0.0f);
    EXPECT_EQ(v[2], 0.0f);
    ASSERT_TRUE(eval_sampler(s, 3.0f, false, v));  // exactly the last key
    EXPECT_EQ(v[1], 4.0f);
    ASSERT_TRUE(eval_sampler(s, 100.0f, false, v));
    EXPECT_EQ(v[2], -6.0f);
}

TEST(AnimSampler, ExactKeyReturnsTheKeyValueBitForBit) {
    // 0.1 and 0.7 are not exact in binary: interpolating at u = 0 or 1 could round.
    const auto s = make_sampler(Interpolation::Linear, {0.0f, 0.1f, 0.7f, 1.3f},
                                {0.3f, 0.1f, 0.7f, 0.9f}, 1);
    EXPECT_EQ(eval1(s, 0.1f), 0.1f);
    EXPECT_EQ(eval1(s, 0.7f), 0.7f);
}

// Quaternion (x, y, z, w) of a rotation by `deg` degrees about +Z.
std::vector<float> rot_z(double deg) {
    const double h = deg * 3.14159265358979323846 / 360.0;
    return {0.0f, 0.0f, static_cast<float>(std::sin(h)), static_cast<float>(std::cos(h))};
}

TEST(AnimSampler, LinearRotationIsSlerp) {
    std::vector<float> values = rot_z(0);
    const auto q1 = rot_z(90);
    values.insert(values.end(), q1.begin(), q1.end());
    const auto s = make_sampler(Interpolation::Linear, {0.0f, 1.0f}, values, 4);
    float q[4];
    // Slerp moves at constant angular speed: u = 0.25 is 22.5 degrees (nlerp would not).
    ASSERT_TRUE(eval_sampler(s, 0.25f, true, q));
    const auto e = rot_z(22.5);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(q[i], e[i], kTol) << i;
}

TEST(AnimSampler, SlerpTakesTheShorterArcAcrossTheAntipode) {
    // Second key is -q(90 deg): the same rotation, dot < 0. The shorter arc goes to
    // +90 degrees, so the midpoint is +45 degrees about Z, not 135.
    std::vector<float> values = rot_z(0);
    for (float c : rot_z(90)) values.push_back(-c);
    const auto s = make_sampler(Interpolation::Linear, {0.0f, 2.0f}, values, 4);
    float q[4];
    ASSERT_TRUE(eval_sampler(s, 1.0f, true, q));
    const auto e = rot_z(45);
    // q and -q are equal rotations; compare up to sign.
    const float sign = q[3] < 0.0f ? -1.0f : 1.0f;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(sign * q[i], e[i], kTol) << i;

    // Exactly antipodal keys (q and -q): constant rotation, no NaN.
    float a[4] = {0.0f, 0.6f, 0.0f, 0.8f}, b[4] = {0.0f, -0.6f, 0.0f, -0.8f}, r[4];
    slerp_shortest(a, b, 0.37f, r);
    EXPECT_NEAR(r[1], 0.6f, kTol);
    EXPECT_NEAR(r[3], 0.8f, kTol);
}

TEST(AnimSampler, CubicSplineScalesTangentsByTheKeyInterval) {
    // Keys at 0 and 2 (interval 2): v0 = 0, out-tangent b0 = 1, v1 = 0, a1 = 0.
    // At u = 0.5: h10 = (u^3 - 2u^2 + u) * td = 0.125 * 2 = 0.25; unscaled would be 0.125.
    // In-tangent of the first key and out-tangent of the last are never used (99).
    const auto s = make_sampler(Interpolation::CubicSpline, {0.0f, 2.0f},
                                {99, 0, 1, /*key 1:*/ 0, 0, 99}, 1);
    EXPECT_NEAR(eval1(s, 1.0f), 0.25f, kTol);
    // u = 0.25: h10 * td = (1/64 - 2/16 + 1/4) * 2 = 0.28125.
    EXPECT_NEAR(eval1(s, 0.5f), 0.28125f, kTol);

    // In-tangent of the second key: h11 = (u^3 - u^2) * td = (0.125 - 0.25) * 2 = -0.25.
    const auto s2 = make_sampler(Interpolation::CubicSpline, {0.0f, 2.0f},
                                 {99, 0, 0, /*key 1:*/ 1, 0, 99}, 1);
    EXPECT_NEAR(eval1(s2, 1.0f), -0.25f, kTol);
}

TEST(AnimSampler, CubicSplineValuesAndKeys) {
    // v0 = 1, v1 = 3, zero tangents: h00 + 3 h01. At u = 0.25:
    // h00 = 2/64 - 3/16 + 1 = 0.84375, h01 = -2/64 + 3/16 = 0.15625 -> 1.3125.
    const auto s = make_sampler(Interpolation::CubicSpline, {1.0f, 2.0f},
                                {5, 1, 0, /*key 1:*/ 0, 3, 7}, 1);
    EXPECT_NEAR(eval1(s, 1.25f), 1.3125f, kTol);
    EXPECT_EQ(eval1(s, 1.0f), 1.0f);   // exact key: the value, not a tangent
    EXPECT_EQ(eval1(s, 2.0f), 3.0f);
    EXPECT_EQ(eval1(s, 0.0f), 1.0f);   // clamped before
    EXPECT_EQ(eval1(s, 9.0f), 3.0f);   // clamped after
}

TEST(AnimSampler, CubicSplineRotationIsNormalized) {
    // Identity to 90 deg about Z with zero tangents: at u = 0.5 the Hermite blend is
    // 0.5 q0 + 0.5 q1 = (0, 0, 0.35355, 0.85355), length 0.92388; normalized, that is
    // the 45-degree rotation.
    std::vector<float> values = {0, 0, 0, 0};
    for (float c : rot_z(0)) values.push_back(c);
    for (int i = 0; i < 8; ++i) values.push_back(0.0f);
    for (float c : rot_z(90)) values.push_back(c);
    for (int i = 0; i < 4; ++i) values.push_back(0.0f);
    const auto s = make_sampler(Interpolation::CubicSpline, {0.0f, 1.0f}, values, 4);
    float q[4];
    ASSERT_TRUE(eval_sampler(s, 0.5f, true, q));
    const auto e = rot_z(45);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(q[i], e[i], kTol) << i;
}

TEST(AnimSampler, SingleKeyIsConstant) {
    const auto lin = make_sampler(Interpolation::Linear, {0.5f}, {4, 5, 6}, 3);
    const auto cub = make_sampler(Interpolation::CubicSpline, {0.5f}, {1, 2, 3, 4, 5, 6, 7, 8, 9}, 3);
    for (float t : {-1.0f, 0.5f, 3.0f}) {
        float v[3];
        ASSERT_TRUE(eval_sampler(lin, t, false, v));
        EXPECT_EQ(v[0], 4.0f);
        EXPECT_EQ(v[2], 6.0f);
        ASSERT_TRUE(eval_sampler(cub, t, false, v));
        EXPECT_EQ(v[0], 4.0f);  // the value sits between the tangents
        EXPECT_EQ(v[2], 6.0f);
    }
}

TEST(AnimSampler, InconsistentSamplerIsRejected) {
    float v[3];
    EXPECT_FALSE(eval_sampler(make_sampler(Interpolation::Linear, {0.0f, 1.0f}, {1, 2, 3}, 3),
                              0.5f, false, v));
    EXPECT_FALSE(eval_sampler(make_sampler(Interpolation::Linear, {}, {}, 3), 0.5f, false, v));
    // CUBICSPLINE needs 3 values per component per key.
    EXPECT_FALSE(eval_sampler(
        make_sampler(Interpolation::CubicSpline, {0.0f, 1.0f}, {1, 2}, 1), 0.5f, false, v));
}

TEST(AnimTimePolicy, ClampAndLoop) {
    Animation a;
    a.start_s = 0.5f;
    a.duration_s = 2.0f;
    EXPECT_EQ(apply_time_policy(a, 5.0f, TimePolicy::Clamp), 2.0f);
    EXPECT_EQ(apply_time_policy(a, 0.0f, TimePolicy::Clamp), 0.5f);
    EXPECT_EQ(apply_time_policy(a, 1.25f, TimePolicy::Clamp), 1.25f);
    EXPECT_EQ(apply_time_policy(a, 5.0f, TimePolicy::Loop), 1.0f);
    EXPECT_EQ(apply_time_policy(a, 4.0f, TimePolicy::Loop), 0.0f);
    EXPECT_EQ(apply_time_policy(a, -0.5f, TimePolicy::Loop), 1.5f);
    EXPECT_EQ(apply_time_policy(a, 1.25f, TimePolicy::Loop), 1.25f);
    EXPECT_EQ(apply_time_policy(a, NAN, TimePolicy::Clamp), 0.0f);
    Animation zero;
    EXPECT_EQ(apply_time_policy(zero, 3.0f, TimePolicy::Loop), 0.0f);
}

}  // namespace
}  // namespace glint
