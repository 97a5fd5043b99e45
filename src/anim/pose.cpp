// evaluate_pose and find_animation (include/glint/pose.h): the selected animation's
// channels are sampled into node TRS and morph weights (glTF 2.0, 3.11), then world
// transforms are composed down the node hierarchy (glTF 2.0, 3.5.3). Next stage: geom.
#include "glint/pose.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "anim/sampler.h"

namespace glint {

namespace {

std::string asset_name(const Scene& scene) {
    const std::string& p = scene.source_path;
    if (p.empty()) return "<scene>";
    const size_t slash = p.find_last_of("/\\");
    return slash == std::string::npos ? p : p.substr(slash + 1);
}

const char* path_name(AnimationPath path) {
    switch (path) {
        case AnimationPath::Translation: return "translation";
        case AnimationPath::Rotation: return "rotation";
        case AnimationPath::Scale: return "scale";
        case AnimationPath::Weights: return "weights";
        case AnimationPath::Visibility: return "visible";
        case AnimationPath::Property: return "pointer";
    }
    return "?";
}

struct LocalTrs {
    vec3 translation{0.0f};
    quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
    vec3 scale{1.0f};
};

// Morph target count of a mesh: glTF 2.0, 3.7.2.2 requires every primitive to have the
// same number; the largest is used so a malformed mesh still gets a weight per target.
size_t target_count(const Mesh& mesh) {
    size_t n = 0;
    for (const Primitive& p : mesh.primitives) n = std::max(n, p.targets.size());
    return n;
}

mat4 local_matrix(const Node& node, const LocalTrs& trs) {
    if (node.has_matrix) return node.matrix;
    // glTF 2.0, 3.5.3: local transform = T * R * S.
    mat4 m = glm::translate(mat4(1.0f), trs.translation);
    m = m * glm::mat4_cast(trs.rotation);
    return glm::scale(m, trs.scale);
}

// A quaternion that is not unit length is not a rotation; glTF 2.0 3.5.3 requires unit
// quaternions, so a nonzero one is normalized and a zero or non-finite one becomes the
// identity.
quat unit_or_identity(const quat& q) {
    const float len = glm::length(q);
    if (!(len > 0.0f) || !std::isfinite(len)) return quat(1.0f, 0.0f, 0.0f, 0.0f);
    return q / len;
}

}  // namespace

namespace {

// The index `selector` names among `count` objects: a decimal index below count, else
// the first whose name is `selector`; -1 for none.
template <typename NameOf>
int32_t index_or_name(const std::string& selector, int32_t count, NameOf name_of) {
    const bool digits = !selector.empty() &&
                        std::all_of(selector.begin(), selector.end(),
                                    [](unsigned char ch) { return std::isdigit(ch) != 0; });
    if (digits && selector.size() <= 9) {
        const int32_t index = static_cast<int32_t>(std::stol(selector));
        if (index < count) return index;
    }
    for (int32_t i = 0; i < count; ++i)
        if (name_of(i) == selector) return i;
    return -1;
}

// "N (0 'a', 1, 2 'c')": the count and each index with its name, for error messages.
template <typename NameOf>
std::string list_named(int32_t count, NameOf name_of) {
    std::string text = std::to_string(count);
    if (count == 0) return text;
    text += " (";
    for (int32_t i = 0; i < count; ++i) {
        if (i > 0) text += ", ";
        text += std::to_string(i);
        if (!name_of(i).empty()) text += " '" + name_of(i) + "'";
    }
    return text + ")";
}

}  // namespace

Result<int32_t> find_animation(const Scene& scene, const std::string& selector) {
    const int32_t count = static_cast<int32_t>(scene.animations.size());
    if (selector.empty()) return count > 0 ? 0 : kRestPose;
    if (selector == "none") return kRestPose;
    const auto name_of = [&](int32_t i) -> const std::string& { return scene.animations[i].name; };
    const int32_t found = index_or_name(selector, count, name_of);
    if (found >= 0) return found;
    return Error{asset_name(scene) + ": animations: no animation '" + selector +
                 "'; the asset has " + list_named(count, name_of) +
                 ", or use 'none' for the rest pose"};
}

Result<int32_t> find_material_variant(const Scene& scene, const std::string& selector) {
    if (selector.empty()) return kInvalidIndex;
    const int32_t count = static_cast<int32_t>(scene.variants.size());
    const auto name_of = [&](int32_t i) -> const std::string& { return scene.variants[i]; };
    const int32_t found = index_or_name(selector, count, name_of);
    if (found >= 0) return found;
    return Error{asset_name(scene) + ": extensions.KHR_materials_variants.variants: no variant '" +
                 selector + "'; the asset has " + list_named(count, name_of)};
}

void select_material_variant(Scene& scene, int32_t variant) {
    if (variant < 0) return;
    for (Mesh& mesh : scene.meshes)
        for (Primitive& p : mesh.primitives)
            for (const Primitive::VariantMaterial& m : p.variant_materials)
                if (m.variant == variant) {
                    p.material = m.material;
                    break;
                }
}

Pose evaluate_pose(const Scene& scene, const PoseOptions& options,
                   Diagnostics& diagnostics) {
    const std::string asset = asset_name(scene);
    const size_t node_count = scene.nodes.size();
    Pose pose;
    pose.time_s = options.time_s;
    if (!std::isfinite(pose.time_s)) {
        diagnostics.warn(asset + ": animation time is not finite; 0 s is used");
        pose.time_s = 0.0f;
    }

    // --- Scene ------------------------------------------------------------------------
    pose.scene = options.scene;
    if (pose.scene != kInvalidIndex &&
        (pose.scene < 0 || pose.scene >= static_cast<int32_t>(scene.scenes.size()))) {
        diagnostics.warn(asset + ": scenes[" + std::to_string(pose.scene) +
                         "]: no such scene; the default scene is posed instead");
        pose.scene = kInvalidIndex;
    }
    if (pose.scene == kInvalidIndex) pose.scene = scene.render_scene();

    // --- Rest values ------------------------------------------------------------------
    std::vector<LocalTrs> local(node_count);
    std::vector<uint8_t> visible_here(node_count, 1);  // KHR_node_visibility, own value
    pose.morph_weights.resize(node_count);
    for (size_t i = 0; i < node_count; ++i) {
        const Node& node = scene.nodes[i];
        visible_here[i] = node.visible ? 1 : 0;
        local[i].translation = node.translation;
        local[i].rotation = unit_or_identity(node.rotation);
        local[i].scale = node.scale;
        if (node.mesh < 0 || node.mesh >= static_cast<int32_t>(scene.meshes.size()))
            continue;
        // glTF 2.0, 3.7.2.2: node weights override mesh weights; absent both, zero.
        const Mesh& mesh = scene.meshes[node.mesh];
        std::vector<float>& w = pose.morph_weights[i];
        w.assign(target_count(mesh), 0.0f);
        const std::vector<float>& source = !node.weights.empty() ? node.weights : mesh.weights;
        std::copy_n(source.begin(), std::min(source.size(), w.size()), w.begin());
    }

    // --- Animation channels -----------------------------------------------------------
    pose.animation = options.animation;
    // The default selection (0) on an asset without animations is the rest pose, quietly.
    if (pose.animation == 0 && scene.animations.empty()) pose.animation = kRestPose;
    if (pose.animation != kRestPose &&
        (pose.animation < 0 ||
         pose.animation >= static_cast<int32_t>(scene.animations.size()))) {
        diagnostics.warn(asset + ": animations[" + std::to_string(pose.animation) +
                         "]: no such animation; the rest pose is used");
        pose.animation = kRestPose;
    }
    if (pose.animation != kRestPose) {
        const Animation& anim = scene.animations[pose.animation];
        pose.time_s = apply_time_policy(anim, pose.time_s, options.policy);
        const std::string where = asset + ": animations[" + std::to_string(pose.animation) + "]";
        std::vector<float> value;
        for (size_t c = 0; c < anim.channels.size(); ++c) {
            const AnimationChannel& ch = anim.channels[c];
            const std::string channel = where + ".channels (kept channel " +
                                        std::to_string(c) + ", " + path_name(ch.path) + ")";
            if (ch.path == AnimationPath::Property) {
                // A material, light or camera value (KHR_animation_pointer): kept for
                // apply_animated_properties(), which checks the target against the scene.
                if (ch.sampler < 0 || ch.sampler >= static_cast<int32_t>(anim.samplers.size()) ||
                    anim.samplers[ch.sampler].components < 1 ||
                    anim.samplers[ch.sampler].components > 4) {
                    diagnostics.warn(channel + ": sampler index or width out of range; "
                                     "channel ignored");
                    continue;
                }
                Pose::PropertyValue v;
                v.property = ch.property;
                v.slot = ch.slot;
                v.target = ch.node;
                if (!eval_sampler(anim.samplers[ch.sampler], pose.time_s, false, v.value)) {
                    diagnostics.warn(channel + ": no finite value at t = " +
                                     std::to_string(pose.time_s) + " s; static value kept");
                    continue;
                }
                pose.properties.push_back(v);
                continue;
            }
            if (ch.sampler < 0 || ch.sampler >= static_cast<int32_t>(anim.samplers.size()) ||
                ch.node < 0 || ch.node >= static_cast<int32_t>(node_count)) {
                diagnostics.warn(channel + ": sampler or node index out of range; channel ignored");
                continue;
            }
            const AnimationSampler& sampler = anim.samplers[ch.sampler];
            const Node& node = scene.nodes[ch.node];
            const bool trs = ch.path != AnimationPath::Weights && ch.path != AnimationPath::Visibility;
            // glTF 2.0, 3.5.3: an animated node MUST NOT have a matrix. The matrix is the
            // authored intent, so it wins over the channel.
            if (trs && node.has_matrix) {
                diagnostics.warn(channel + ": targets node " + std::to_string(ch.node) +
                                 ", which has a matrix (glTF 2.0 3.5.3 forbids animating it); "
                                 "channel ignored");
                continue;
            }
            const int expected = ch.path == AnimationPath::Rotation     ? 4
                                 : ch.path == AnimationPath::Weights    ? sampler.components
                                 : ch.path == AnimationPath::Visibility ? 1
                                                                        : 3;
            if (sampler.components != expected || expected <= 0) {
                diagnostics.warn(channel + ": sampler has " +
                                 std::to_string(sampler.components) +
                                 " components per key; channel ignored");
                continue;
            }
            value.assign(static_cast<size_t>(sampler.components), 0.0f);
            if (!eval_sampler(sampler, pose.time_s, ch.path == AnimationPath::Rotation,
                              value.data())) {
                diagnostics.warn(channel + ": no finite value at t = " +
                                 std::to_string(pose.time_s) + " s; rest value kept");
                continue;
            }
            LocalTrs& l = local[ch.node];
            switch (ch.path) {
                case AnimationPath::Translation:
                    l.translation = vec3(value[0], value[1], value[2]);
                    break;
                case AnimationPath::Rotation:
                    l.rotation = quat(value[3], value[0], value[1], value[2]);
                    break;
                case AnimationPath::Scale:
                    l.scale = vec3(value[0], value[1], value[2]);
                    break;
                case AnimationPath::Weights: {
                    std::vector<float>& w = pose.morph_weights[ch.node];
                    if (w.empty()) {
                        diagnostics.warn(channel + ": node " + std::to_string(ch.node) +
                                         " has no morph targets; channel ignored");
                        break;
                    }
                    if (w.size() != value.size())
                        diagnostics.warn(channel + ": " + std::to_string(value.size()) +
                                         " weights for " + std::to_string(w.size()) +
                                         " morph targets; the common ones are used");
                    std::copy_n(value.begin(), std::min(value.size(), w.size()), w.begin());
                    break;
                }
                // KHR_animation_pointer: a bool is 0 (false) or anything else (true).
                case AnimationPath::Visibility: visible_here[ch.node] = value[0] != 0.0f; break;
                case AnimationPath::Property: break;  // handled above
            }
        }
    }

    // --- World transforms (glTF 2.0, 3.5.3: world = parent world * local) ----------------
    // Every node gets one, in the scene or not: skins may name joints outside the scene's
    // subtree. Iterative walk from each root; the importer guarantees a forest, and the
    // visited flags keep a malformed graph from looping.
    // KHR_node_visibility: a node is visible when it and all its ancestors are.
    pose.world_from_node.assign(node_count, mat4(1.0f));
    pose.visible.assign(node_count, true);
    std::vector<bool> visited(node_count, false);
    std::vector<int32_t> stack;
    auto walk = [&](int32_t root) {
        visited[root] = true;
        pose.world_from_node[root] = local_matrix(scene.nodes[root], local[root]);
        pose.visible[root] = visible_here[root] != 0;
        stack.push_back(root);
        while (!stack.empty()) {
            const int32_t n = stack.back();
            stack.pop_back();
            for (int32_t child : scene.nodes[n].children) {
                if (child < 0 || child >= static_cast<int32_t>(node_count) || visited[child])
                    continue;
                visited[child] = true;
                pose.world_from_node[child] =
                    pose.world_from_node[n] * local_matrix(scene.nodes[child], local[child]);
                pose.visible[child] = pose.visible[n] && visible_here[child] != 0;
                stack.push_back(child);
            }
        }
    };
    for (size_t i = 0; i < node_count; ++i) {
        const int32_t parent = scene.nodes[i].parent;
        if (parent < 0 || parent >= static_cast<int32_t>(node_count)) walk(static_cast<int32_t>(i));
    }
    for (size_t i = 0; i < node_count; ++i) {
        if (visited[i]) continue;
        diagnostics.warn(asset + ": nodes[" + std::to_string(i) +
                         "]: not reachable from a root (cycle in the node graph); "
                         "placed by its local transform alone");
        walk(static_cast<int32_t>(i));
    }
    for (size_t i = 0; i < node_count; ++i) {
        if (is_finite(pose.world_from_node[i])) continue;
        diagnostics.warn(asset + ": nodes[" + std::to_string(i) +
                         "]: world transform is not finite; identity used");
        pose.world_from_node[i] = mat4(1.0f);
    }

    // --- Scene membership ---------------------------------------------------------------
    pose.in_scene.assign(node_count, false);
    if (pose.scene != kInvalidIndex) {
        stack.clear();
        for (int32_t root : scene.scenes[pose.scene].nodes)
            if (root >= 0 && root < static_cast<int32_t>(node_count) && !pose.in_scene[root]) {
                pose.in_scene[root] = true;
                stack.push_back(root);
            }
        while (!stack.empty()) {
            const int32_t n = stack.back();
            stack.pop_back();
            for (int32_t child : scene.nodes[n].children)
                if (child >= 0 && child < static_cast<int32_t>(node_count) &&
                    !pose.in_scene[child]) {
                    pose.in_scene[child] = true;
                    stack.push_back(child);
                }
        }
    }
    return pose;
}

namespace {

float unit(float v) { return std::clamp(v, 0.0f, 1.0f); }

TextureRef* texture_slot(Material& m, TextureSlot slot) {
    switch (slot) {
        case TextureSlot::BaseColor: return &m.base_color_texture;
        case TextureSlot::MetallicRoughness: return &m.metallic_roughness_texture;
        case TextureSlot::Normal: return &m.normal_texture;
        case TextureSlot::Occlusion: return &m.occlusion_texture;
        case TextureSlot::Emissive: return &m.emissive_texture;
        case TextureSlot::Specular: return &m.specular_texture;
        case TextureSlot::SpecularColor: return &m.specular_color_texture;
        case TextureSlot::Clearcoat: return &m.clearcoat_texture;
        case TextureSlot::ClearcoatRoughness: return &m.clearcoat_roughness_texture;
        case TextureSlot::ClearcoatNormal: return &m.clearcoat_normal_texture;
        case TextureSlot::SheenColor: return &m.sheen_color_texture;
        case TextureSlot::SheenRoughness: return &m.sheen_roughness_texture;
        case TextureSlot::Anisotropy: return &m.anisotropy_texture;
        case TextureSlot::Iridescence: return &m.iridescence_texture;
        case TextureSlot::IridescenceThickness: return &m.iridescence_thickness_texture;
        case TextureSlot::Transmission: return &m.transmission_texture;
        case TextureSlot::DiffuseTransmission: return &m.diffuse_transmission_texture;
        case TextureSlot::DiffuseTransmissionColor: return &m.diffuse_transmission_color_texture;
        case TextureSlot::None: break;
    }
    return nullptr;
}

// One material value, held to the importer's ranges for the static one
// (gltf/import.cpp, read_materials and the read_* of each extension).
void apply_to_material(const Pose::PropertyValue& p, Material& m) {
    const float* v = p.value;
    switch (p.property) {
        case AnimatedProperty::BaseColorFactor:
            m.base_color_factor = glm::clamp(vec4(v[0], v[1], v[2], v[3]), 0.0f, 1.0f);
            break;
        case AnimatedProperty::MetallicFactor: m.metallic_factor = unit(v[0]); break;
        case AnimatedProperty::RoughnessFactor: m.roughness_factor = unit(v[0]); break;
        case AnimatedProperty::EmissiveFactor:
            m.emissive_factor = glm::max(vec3(v[0], v[1], v[2]), vec3(0.0f));
            break;
        case AnimatedProperty::EmissiveStrength: m.emissive_strength = std::max(0.0f, v[0]); break;
        case AnimatedProperty::AlphaCutoff: m.alpha_cutoff = std::max(0.0f, v[0]); break;
        case AnimatedProperty::NormalScale: m.normal_texture.scale = v[0]; break;
        case AnimatedProperty::ClearcoatNormalScale: m.clearcoat_normal_texture.scale = v[0]; break;
        case AnimatedProperty::OcclusionStrength: m.occlusion_texture.scale = v[0]; break;
        case AnimatedProperty::Ior: m.ior = v[0] == 0.0f || v[0] >= 1.0f ? v[0] : 1.5f; break;
        case AnimatedProperty::SpecularFactor: m.specular_factor = unit(v[0]); break;
        case AnimatedProperty::SpecularColorFactor:
            m.specular_color_factor = glm::max(vec3(v[0], v[1], v[2]), vec3(0.0f));
            break;
        case AnimatedProperty::ClearcoatFactor: m.clearcoat_factor = unit(v[0]); break;
        case AnimatedProperty::ClearcoatRoughnessFactor:
            m.clearcoat_roughness_factor = unit(v[0]);
            break;
        case AnimatedProperty::SheenColorFactor:
            m.sheen_color_factor = glm::clamp(vec3(v[0], v[1], v[2]), 0.0f, 1.0f);
            break;
        case AnimatedProperty::SheenRoughnessFactor: m.sheen_roughness_factor = unit(v[0]); break;
        case AnimatedProperty::AnisotropyStrength: m.anisotropy_strength = unit(v[0]); break;
        case AnimatedProperty::AnisotropyRotation: m.anisotropy_rotation = v[0]; break;
        case AnimatedProperty::IridescenceFactor: m.iridescence_factor = unit(v[0]); break;
        case AnimatedProperty::IridescenceIor: m.iridescence_ior = v[0] >= 1.0f ? v[0] : 1.3f; break;
        case AnimatedProperty::IridescenceThicknessMinimum:
            m.iridescence_thickness_min = v[0] >= 0.0f ? v[0] : 100.0f;
            break;
        case AnimatedProperty::IridescenceThicknessMaximum:
            m.iridescence_thickness_max = v[0] >= 0.0f ? v[0] : 400.0f;
            break;
        case AnimatedProperty::TransmissionFactor: m.transmission_factor = unit(v[0]); break;
        case AnimatedProperty::ThicknessFactor:
            m.thickness_factor = v[0] >= 0.0f ? v[0] : 0.0f;
            break;
        case AnimatedProperty::AttenuationDistance:
            m.attenuation_distance = v[0] > 0.0f ? v[0] : std::numeric_limits<float>::infinity();
            break;
        case AnimatedProperty::AttenuationColor:
            m.attenuation_color = glm::clamp(vec3(v[0], v[1], v[2]), 0.0f, 1.0f);
            break;
        case AnimatedProperty::Dispersion: m.dispersion = std::max(0.0f, v[0]); break;
        case AnimatedProperty::DiffuseTransmissionFactor:
            m.diffuse_transmission_factor = unit(v[0]);
            break;
        case AnimatedProperty::DiffuseTransmissionColorFactor:
            m.diffuse_transmission_color_factor = glm::clamp(vec3(v[0], v[1], v[2]), 0.0f, 1.0f);
            break;
        case AnimatedProperty::TextureOffset:
        case AnimatedProperty::TextureRotation:
        case AnimatedProperty::TextureScale:
            if (TextureRef* t = texture_slot(m, p.slot)) {
                // KHR_texture_transform: an animated transform applies even where the
                // asset gave the texture none (its defaults are the identity).
                t->transform.present = true;
                if (p.property == AnimatedProperty::TextureOffset)
                    t->transform.offset = vec2(v[0], v[1]);
                else if (p.property == AnimatedProperty::TextureRotation)
                    t->transform.rotation = v[0];
                else
                    t->transform.scale = vec2(v[0], v[1]);
            }
            break;
        default: break;
    }
}

// Light and camera values, with read_cameras_lights' ranges.
void apply_to_light(const Pose::PropertyValue& p, Light& l) {
    const float* v = p.value;
    switch (p.property) {
        case AnimatedProperty::LightColor:
            l.color = glm::max(vec3(v[0], v[1], v[2]), vec3(0.0f));
            break;
        case AnimatedProperty::LightIntensity: l.intensity = std::max(0.0f, v[0]); break;
        // A range is positive (KHR_lights_punctual); 0 would mean glint's "unlimited",
        // so a range animated down to 0 (or below) keeps the least positive one: the
        // light reaches nothing, as the fade toward it says.
        case AnimatedProperty::LightRange:
            l.range = std::max(v[0], std::numeric_limits<float>::min());
            break;
        // The cones are each clamped to [0, pi/2] alone; the inner one is held inside the
        // outer one where the light is made (make_punctual_light), so the result does not
        // depend on the order of the channels or on values applied before.
        case AnimatedProperty::LightInnerConeAngle:
            l.inner_cone_angle = glm::clamp(v[0], 0.0f, kPi / 2.0f);
            break;
        case AnimatedProperty::LightOuterConeAngle:
            l.outer_cone_angle = glm::clamp(v[0], 1e-4f, kPi / 2.0f);
            break;
        default: break;
    }
}

// The importer substitutes its defaults for invalid static values; so does this, so
// that a frame's camera depends only on its own sampled values.
void apply_to_camera(const Pose::PropertyValue& p, Camera& c) {
    const float v = p.value[0];
    const bool perspective = c.type == CameraType::Perspective;
    switch (p.property) {
        case AnimatedProperty::CameraYfov:
            if (perspective) c.yfov_rad = v > 1e-4f && v < kPi - 1e-4f ? v : 0.8f;
            break;
        case AnimatedProperty::CameraAspectRatio:
            if (perspective) c.aspect_ratio = std::max(0.0f, v);
            break;
        case AnimatedProperty::CameraZnear:
            c.znear = perspective ? (v > 0.0f ? v : 0.01f) : std::max(0.0f, v);
            break;
        case AnimatedProperty::CameraZfar: c.zfar = perspective ? std::max(0.0f, v) : v; break;
        case AnimatedProperty::CameraXmag:
            if (!perspective) c.xmag = v != 0.0f ? v : 1.0f;
            break;
        case AnimatedProperty::CameraYmag:
            if (!perspective) c.ymag = v != 0.0f ? v : 1.0f;
            break;
        default: break;
    }
}

}  // namespace

void apply_animated_properties(const Pose& pose, Scene& scene) {
    for (const Pose::PropertyValue& p : pose.properties) {
        if (p.target < 0) continue;
        const auto i = static_cast<size_t>(p.target);
        if (p.property >= AnimatedProperty::CameraYfov) {
            if (i < scene.cameras.size()) apply_to_camera(p, scene.cameras[i]);
        } else if (p.property >= AnimatedProperty::LightColor) {
            if (i < scene.lights.size()) apply_to_light(p, scene.lights[i]);
        } else if (i < scene.materials.size()) {
            apply_to_material(p, scene.materials[i]);
        }
    }
}

}  // namespace glint
