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
    // KHR_node_visibility at time_s: the node and all its ancestors are visible (a hidden
    // node's meshes and lights are not rendered; cameras are unaffected).
    std::vector<bool> visible;
    // KHR_animation_pointer's material, light and camera values at time_s, in channel
    // order; apply_animated_properties() writes them into a Scene.
    struct PropertyValue {
        AnimatedProperty property = AnimatedProperty::BaseColorFactor;
        TextureSlot slot = TextureSlot::None;
        int32_t target = kInvalidIndex;  // material, light or camera index
        float value[4] = {0.0f, 0.0f, 0.0f, 0.0f};
    };
    std::vector<PropertyValue> properties;
};

// Resolves a user's selection: an index ("2"), an animation name, or "none" (rest
// pose). An empty selector means the first animation, or the rest pose when the asset
// has none. Error when nothing matches.
Result<int32_t> find_animation(const Scene& scene, const std::string& selector);

// KHR_materials_variants: the variant `selector` names (an index or a variant name);
// kInvalidIndex for an empty selector (the default materials). Error when nothing
// matches, listing the asset's variants.
Result<int32_t> find_material_variant(const Scene& scene, const std::string& selector);
// Gives every primitive that maps `variant` that variant's material (the extension's
// "mappings"); the others keep theirs. kInvalidIndex changes nothing. Call it once,
// on the imported scene, before decoding its images.
void select_material_variant(Scene& scene, int32_t variant);

// Evaluates the pose. Invalid channels were already dropped by the importer; any
// non-finite result is replaced by the rest value with a warning.
// Details (glTF 2.0 3.11 and Appendix C, and where the spec leaves a choice):
//  - Time: Clamp evaluates every channel at the time clamped to its own keys and reports
//    time_s clamped to [start_s, duration_s]; Loop wraps into [0, duration_s) (so
//    t = duration_s gives the first key). A non-finite time becomes 0 with a warning.
//  - Rotations (rest and animated) are normalized; a zero quaternion is the identity.
//  - A TRS channel on a node with a matrix is ignored with a warning (3.5.3 forbids it).
//  - An out-of-range animation or scene index falls back to the rest pose / default
//    scene with a warning; animation 0 on an asset without animations is the rest pose.
//  - world_from_node covers every node, including joints outside the posed scene.
//  - Thread-safe and allocation-only: no global state.
Pose evaluate_pose(const Scene& scene, const PoseOptions& options,
                   Diagnostics& diagnostics);

// Writes the pose's animated material, light and camera properties into `scene`, which
// the renderer then reads like static values (KHR_animation_pointer; glTF 2.0, 3.11:
// an animated property takes the sampler's value, the rest keep theirs). Values are
// held to the rules the importer applies to static ones (factors clamped to [0, 1], no
// negative emission, the importer's default for an invalid IOR or field of view, ...),
// so each written value depends only on its sampled value: applying the poses of a
// turntable's frames one after another gives each frame what its pose alone gives.
// Call it with the scene the pose was evaluated on.
void apply_animated_properties(const Pose& pose, Scene& scene);

}  // namespace glint
