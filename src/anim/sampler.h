// Keyframe sampler evaluation (glTF 2.0, 3.11 "Animations" and Appendix C "Animation
// Sampler Interpolation Modes"): STEP, LINEAR (slerp for rotations) and CUBICSPLINE.
// evaluate_pose (pose.cpp) calls these once per channel; they are pure functions.
#pragma once

#include "glint/pose.h"
#include "glint/scene.h"

namespace glint {

// Maps a requested time to the time the channels are evaluated at. Clamp limits it to
// [animation.start_s, animation.duration_s]; Loop wraps it into [0, duration_s) (glTF
// clips start at time 0). A non-finite time maps to 0.
float apply_time_policy(const Animation& animation, float time_s, TimePolicy policy);

// Writes sampler.components floats: the sampler's value at `time_s`. Times before the
// first key give the first key's value, after the last key the last key's (clamp); an
// exact key time gives that key's value; a single key is constant. `is_rotation`
// selects the quaternion rules: shorter-arc slerp for LINEAR and normalization after
// CUBICSPLINE. Quaternions are (x, y, z, w) as stored in glTF.
// Returns false, leaving `out` unspecified, when the sampler has no keys, its value
// count does not match, or the result is not finite (the caller keeps the rest value).
[[nodiscard]] bool eval_sampler(const AnimationSampler& sampler, float time_s,
                                bool is_rotation, float* out);

// Spherical linear interpolation of unit quaternions (x, y, z, w) along the shorter arc
// (glTF 2.0, Appendix C: "the shortest path"); result normalized.
void slerp_shortest(const float* a, const float* b, float u, float* out);

}  // namespace glint
