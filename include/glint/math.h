// GLM aliases and small geometric helpers used across glint.
// Conventions: right-handed, +Y up, column vectors, transforms named destination_from_source.
#pragma once

#include <cstdint>
#include <limits>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace glint {

using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using dvec3 = glm::dvec3;
using ivec2 = glm::ivec2;
using uvec4 = glm::uvec4;
using mat3 = glm::mat3;
using mat4 = glm::mat4;
using quat = glm::quat;  // glm stores (w, x, y, z) but constructs quat(w, x, y, z)

constexpr float kPi = 3.14159265358979323846f;
constexpr float kInvPi = 0.31830988618379067154f;

// Axis-aligned bounds; empty() until a point is added.
struct Bounds3 {
    vec3 min{std::numeric_limits<float>::infinity()};
    vec3 max{-std::numeric_limits<float>::infinity()};

    bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
    void extend(const vec3& p) {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
    void extend(const Bounds3& b) {
        if (b.empty()) return;
        min = glm::min(min, b.min);
        max = glm::max(max, b.max);
    }
    vec3 center() const { return 0.5f * (min + max); }
    vec3 extent() const { return max - min; }
    float diagonal() const { return empty() ? 0.0f : glm::length(max - min); }
};

inline bool is_finite(float v) { return v - v == 0.0f; }
inline bool is_finite(const vec2& v) { return is_finite(v.x) && is_finite(v.y); }
inline bool is_finite(const vec3& v) {
    return is_finite(v.x) && is_finite(v.y) && is_finite(v.z);
}
inline bool is_finite(const vec4& v) {
    return is_finite(v.x) && is_finite(v.y) && is_finite(v.z) && is_finite(v.w);
}
inline bool is_finite(const mat4& m) {
    return is_finite(m[0]) && is_finite(m[1]) && is_finite(m[2]) && is_finite(m[3]);
}

// Transforms a point by an affine matrix.
inline vec3 transform_point(const mat4& m, const vec3& p) {
    return vec3(m * vec4(p, 1.0f));
}
inline vec3 transform_vector(const mat4& m, const vec3& v) {
    return vec3(m * vec4(v, 0.0f));
}

// The matrix that carries normals: the upper 3x3's inverse transpose, or false when the
// transform is singular or non-finite (a node animated to scale 0 is a legitimate way to
// hide it).
inline bool normal_matrix(const mat4& world_from_object, mat3& out) {
    const mat3 linear(world_from_object);
    const float det = glm::determinant(linear);
    if (!is_finite(det) || det == 0.0f) return false;
    out = glm::transpose(glm::inverse(linear));
    return is_finite(out[0]) && is_finite(out[1]) && is_finite(out[2]);
}

}  // namespace glint
