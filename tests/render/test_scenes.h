// Hand-built scenes for the render tests: a UV sphere, quads, materials and lights put
// straight into a glint::Scene (no glTF file), so that the analytic tests know every
// quantity of the setup exactly. Header-only; used by analytic_test.cpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "glint/scene.h"

namespace glint::test {

// A UV sphere of `radius` at the origin with smooth (per-vertex, exact) normals,
// `slices` around +Y and `stacks` from pole to pole, counter-clockwise seen from
// outside (glTF 2.0, 3.7.2.1: front faces are counter-clockwise).
inline Primitive make_uv_sphere(float radius, int slices, int stacks, int32_t material) {
    Primitive p;
    p.material = material;
    for (int j = 0; j <= stacks; ++j) {
        const float theta = kPi * static_cast<float>(j) / static_cast<float>(stacks);
        for (int i = 0; i <= slices; ++i) {
            const float phi = 2.0f * kPi * static_cast<float>(i) / static_cast<float>(slices);
            const vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta),
                         std::sin(theta) * std::cos(phi));
            p.positions.push_back(radius * n);
            p.normals.push_back(n);
        }
    }
    const uint32_t row = static_cast<uint32_t>(slices + 1);
    for (uint32_t j = 0; j < static_cast<uint32_t>(stacks); ++j)
        for (uint32_t i = 0; i < static_cast<uint32_t>(slices); ++i) {
            const uint32_t a = j * row + i, b = a + row, c = b + 1, d = a + 1;
            // Skip the zero-area triangles at the poles.
            if (j != 0) p.indices.insert(p.indices.end(), {a, b, d});
            if (j + 1 != static_cast<uint32_t>(stacks)) p.indices.insert(p.indices.end(), {d, b, c});
        }
    return p;
}

// A quad centred at `center` spanned by the half-extent vectors `u` and `v`; its front
// face (counter-clockwise) and normal point along cross(u, v).
inline Primitive make_quad(const vec3& center, const vec3& u, const vec3& v, int32_t material) {
    Primitive p;
    p.material = material;
    const vec3 n = glm::normalize(glm::cross(u, v));
    p.positions = {center - u - v, center + u - v, center + u + v, center - u + v};
    p.normals = {n, n, n, n};
    p.texcoords = {{vec2(0, 1), vec2(1, 1), vec2(1, 0), vec2(0, 0)}};
    p.indices = {0, 1, 2, 0, 2, 3};
    return p;
}

inline Material make_material(const vec4& base_color, float metallic, float roughness) {
    Material m;
    m.base_color_factor = base_color;
    m.metallic_factor = metallic;
    m.roughness_factor = roughness;
    return m;
}

// Builds scenes node by node: every mesh gets its own node at `translation`.
struct SceneBuilder {
    Scene scene;

    SceneBuilder() {
        scene.scenes.push_back(SceneRoot{"test", {}});
        scene.default_scene = 0;
    }
    int32_t add_material(const Material& m) {
        scene.materials.push_back(m);
        return static_cast<int32_t>(scene.materials.size() - 1);
    }
    int32_t add_node(Node node) {
        scene.nodes.push_back(std::move(node));
        const int32_t index = static_cast<int32_t>(scene.nodes.size() - 1);
        scene.scenes[0].nodes.push_back(index);
        return index;
    }
    int32_t add_mesh(Primitive primitive, const vec3& translation = vec3(0.0f)) {
        Mesh mesh;
        mesh.primitives.push_back(std::move(primitive));
        scene.meshes.push_back(std::move(mesh));
        Node node;
        node.mesh = static_cast<int32_t>(scene.meshes.size() - 1);
        node.translation = translation;
        return add_node(std::move(node));
    }
    // KHR_lights_punctual directional light shining straight down (-Y): the node turns
    // the light's local -Z onto -Y by -90 degrees about +X.
    int32_t add_sun_down(float lux) {
        Light light;
        light.type = LightType::Directional;
        light.intensity = lux;
        scene.lights.push_back(light);
        Node node;
        node.light = static_cast<int32_t>(scene.lights.size() - 1);
        node.rotation = glm::angleAxis(-0.5f * kPi, vec3(1.0f, 0.0f, 0.0f));
        node.translation = vec3(0.0f, 5.0f, 0.0f);
        return add_node(std::move(node));
    }
};

}  // namespace glint::test
