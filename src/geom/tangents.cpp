// Our MikkTSpace-like tangent generator (see tangents.h for where it differs).
#include "geom/tangents.h"

#include <cmath>

namespace glint {

vec3 any_perpendicular(const vec3& n) {
    // Cross with the coordinate axis least aligned with n: that cross product has length
    // at least sqrt(2/3), so it never degenerates.
    const vec3 a = glm::abs(n);
    const vec3 axis = a.x <= a.y && a.x <= a.z ? vec3(1, 0, 0)
                      : a.y <= a.z             ? vec3(0, 1, 0)
                                               : vec3(0, 0, 1);
    const vec3 t = glm::cross(n, axis);
    const float len = glm::length(t);
    return len > 0.0f ? t / len : vec3(1, 0, 0);
}

namespace {

// Projects v into the plane perpendicular to unit n and normalizes; zero if nothing is
// left (v parallel to n or zero).
vec3 project_unit(const vec3& v, const vec3& n) {
    const vec3 p = v - n * glm::dot(n, v);
    const float len = glm::length(p);
    return len > 0.0f && std::isfinite(len) ? p / len : vec3(0.0f);
}

float corner_angle(const vec3& a, const vec3& b) {
    const float la = glm::length(a), lb = glm::length(b);
    if (!(la > 0.0f) || !(lb > 0.0f)) return 0.0f;
    return std::acos(glm::clamp(glm::dot(a, b) / (la * lb), -1.0f, 1.0f));
}

}  // namespace

std::vector<vec4> compute_tangents(const std::vector<vec3>& positions,
                                   const std::vector<vec3>& normals,
                                   const std::vector<vec2>& uvs,
                                   const std::vector<uint32_t>& indices) {
    const size_t n = positions.size();
    std::vector<vec3> tsum(n, vec3(0.0f)), bsum(n, vec3(0.0f));
    const bool have_uv = uvs.size() == n;
    for (size_t t = 0; have_uv && t + 2 < indices.size(); t += 3) {
        const uint32_t v[3] = {indices[t], indices[t + 1], indices[t + 2]};
        const vec3 e1 = positions[v[1]] - positions[v[0]];
        const vec3 e2 = positions[v[2]] - positions[v[0]];
        const vec2 d1 = uvs[v[1]] - uvs[v[0]];
        const vec2 d2 = uvs[v[2]] - uvs[v[0]];
        // Solve [e1 e2] = [T B] [d1 d2]: T and B are dP/du and dP/dv.
        const float det = d1.x * d2.y - d2.x * d1.y;
        if (det == 0.0f || !std::isfinite(det)) continue;  // zero UV area: no gradient
        const vec3 tdir = (e1 * d2.y - e2 * d1.y) / det;
        // The bitangent points toward decreasing v: glTF's UV origin is the image's top-
        // left corner (3.8.1) while normal maps store +Y toward the image's top, so
        // glTF exporters run MikkTSpace on (u, 1 - v). Same handedness as theirs.
        const vec3 bdir = -(e2 * d1.x - e1 * d2.x) / det;
        for (int c = 0; c < 3; ++c) {
            const vec3& p = positions[v[c]];
            const float angle = corner_angle(positions[v[(c + 1) % 3]] - p,
                                             positions[v[(c + 2) % 3]] - p);
            const vec3& nv = normals[v[c]];
            tsum[v[c]] += angle * project_unit(tdir, nv);
            bsum[v[c]] += angle * project_unit(bdir, nv);
        }
    }
    std::vector<vec4> tangents(n);
    for (size_t i = 0; i < n; ++i) {
        const vec3& nv = normals[i];
        vec3 t = project_unit(tsum[i], nv);
        if (t == vec3(0.0f)) t = any_perpendicular(nv);
        // glTF/MikkTSpace: bitangent = w * cross(normal, tangent).
        const float w = glm::dot(glm::cross(nv, t), bsum[i]) < 0.0f ? -1.0f : 1.0f;
        tangents[i] = vec4(t, w);
    }
    return tangents;
}

}  // namespace glint
