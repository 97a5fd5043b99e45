// Posing at a chosen animation time (glTF 2.0 section 3.11 "Animations"): evaluates the
// selected animation's channels into node TRS and morph weights, then world transforms
// through the node hierarchy. Pure: the same inputs give the same pose.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "glint/math.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint {

// What happens to a time outside the animation's key range. The glTF spec leaves this
// to the runtime; glint clamps by default.
enum class TimePolicy { Clamp, Loop };

constexpr int32_t kRestPose = -1;  // PoseOptions::animation value: no animation

struct PoseOptions {
    int32_t animation = 0;       // index into Scene::animations, or kRestPose
    float time_s = 0.0f;
    TimePolicy policy = TimePolicy::Clamp;
    int32_t scene = kInvalidIndex;  // kInvalidIndex: Scene::render_scene()
};

struct Pose {
    int32_t animation = kRestPose;  // the animation actually applied
    int32_t scene = kInvalidIndex;  // the scene posed
    float time_s = 0.0f;            // the time evaluated, after the policy
    std::vector<mat4> world_from_node;           // every node, in or out of the scene
    std::vector<std::vector<float>> morph_weights;  // per node with a mesh; may be empty
    std::vector<bool> in_scene;                  // node reachable from the scene's roots
};

// Resolves a user's selection: an index ("2"), an animation name, or "none" (rest
// pose). An empty selector means the first animation, or the rest pose when the asset
// has none. Error when nothing matches.
Result<int32_t> find_animation(const Scene& scene, const std::string& selector);

// Evaluates the pose. Invalid channels were already dropped by the importer; any
// non-finite result is replaced by the rest value with a warning.
Pose evaluate_pose(const Scene& scene, const PoseOptions& options,
                   Diagnostics& diagnostics);

}  // namespace glint
