// Morph then skin (or rigidly transform) one primitive's vertices; see deform.h.
#include "geom/deform.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace glint {

std::vector<mat4> compute_joint_matrices(const Skin& skin, const Pose& pose) {
    std::vector<mat4> joints(skin.joints.size(), mat4(1.0f));
    for (size_t i = 0; i < skin.joints.size(); ++i) {
        const int32_t node = skin.joints[i];
        const mat4 world = node >= 0 && node < static_cast<int32_t>(pose.world_from_node.size())
                               ? pose.world_from_node[node]
                               : mat4(1.0f);
        const mat4 inverse_bind =
            i < skin.inverse_bind_matrices.size() ? skin.inverse_bind_matrices[i] : mat4(1.0f);
        joints[i] = world * inverse_bind;
    }
    return joints;
}

std::string check_skin_influences(const Primitive& primitive, size_t joint_count,
                                  size_t* unweighted_vertices) {
    const size_t sets = std::min(primitive.joints.size(), primitive.weights.size());
    const size_t n = primitive.vertex_count();
    size_t unweighted = 0;
    std::string problem;
    for (size_t v = 0; v < n && problem.empty(); ++v) {
        float sum = 0.0f;
        for (size_t s = 0; s < sets; ++s) {
            const uvec4& j = primitive.joints[s][v];
            const vec4& w = primitive.weights[s][v];
            for (int k = 0; k < 4; ++k) {
                if (w[k] == 0.0f) continue;
                sum += w[k];
                if (j[k] >= joint_count) {
                    problem = "JOINTS_" + std::to_string(s) + ": vertex " + std::to_string(v) +
                              " names joint " + std::to_string(j[k]) + ", but the skin has " +
                              std::to_string(joint_count) + " joints";
                    break;
                }
            }
        }
        if (!(sum > 0.0f)) ++unweighted;
    }
    if (unweighted_vertices) *unweighted_vertices = unweighted;
    return problem;
}

namespace {

// A morph target with a nonzero weight.
struct ActiveTarget {
    const MorphTarget* target;
    float weight;
};

// Per-vertex matrix pieces: the 3x3 part, its cofactor matrix (det * inverse-transpose)
// and the sign of its determinant.
struct LinearPart {
    mat3 m;
    mat3 cofactor;
    float det_sign;
};

LinearPart linear_part(const mat4& m4) {
    LinearPart lp;
    lp.m = mat3(m4);
    lp.cofactor = mat3(glm::cross(lp.m[1], lp.m[2]), glm::cross(lp.m[2], lp.m[0]),
                       glm::cross(lp.m[0], lp.m[1]));
    const float det = glm::dot(lp.m[0], lp.cofactor[0]);
    lp.det_sign = det < 0.0f ? -1.0f : 1.0f;
    return lp;
}

vec3 safe_normalize(const vec3& v) {
    const float len2 = glm::dot(v, v);
    // Zero or non-finite: left as is for the caller's fix-up pass (flatten.cpp).
    return len2 > 0.0f ? v * (1.0f / std::sqrt(len2)) : v;
}

}  // namespace

void deform_primitive(const Primitive& primitive, const std::vector<float>& morph_weights,
                      const std::vector<mat4>* joint_matrices, const mat4& world_from_object,
                      RenderMesh& out, std::vector<uint8_t>& mirrored) {
    const size_t n = primitive.vertex_count();
    const bool has_normals = primitive.normals.size() == n;
    const bool has_tangents = primitive.tangents.size() == n;
    out.positions.resize(n);
    out.normals.resize(has_normals ? n : 0);
    out.tangents.resize(has_tangents ? n : 0);
    mirrored.assign(n, 0);

    std::vector<ActiveTarget> active;
    for (size_t i = 0; i < primitive.targets.size() && i < morph_weights.size(); ++i)
        if (morph_weights[i] != 0.0f) active.push_back({&primitive.targets[i], morph_weights[i]});

    const LinearPart rigid = linear_part(world_from_object);
    const size_t sets = joint_matrices
                            ? std::min(primitive.joints.size(), primitive.weights.size())
                            : 0;
    const bool skinned = joint_matrices != nullptr && sets > 0;

    // Grain: a few thousand vertices amortize the task overhead; the split does not
    // change results because each vertex is computed on its own.
    constexpr size_t kGrain = 4096;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kGrain),
                      [&](const tbb::blocked_range<size_t>& range) {
        for (size_t v = range.begin(); v != range.end(); ++v) {
            // Morph: base plus weighted deltas (glTF 2.0, 3.7.2.2).
            vec3 p = primitive.positions[v];
            vec3 nrm = has_normals ? primitive.normals[v] : vec3(0.0f);
            vec4 tan = has_tangents ? primitive.tangents[v] : vec4(0.0f);
            for (const ActiveTarget& a : active) {
                if (a.target->positions.size() == n) p += a.weight * a.target->positions[v];
                if (has_normals && a.target->normals.size() == n)
                    nrm += a.weight * a.target->normals[v];
                if (has_tangents && a.target->tangents.size() == n)
                    tan += vec4(a.weight * a.target->tangents[v], 0.0f);
            }

            // Skin: sum of weight * joint matrix over all influence sets (3.7.3.3).
            mat4 m = world_from_object;
            bool blended = false;
            if (skinned) {
                mat4 acc(0.0f);
                float sum = 0.0f;
                for (size_t s = 0; s < sets; ++s) {
                    const uvec4 j = primitive.joints[s][v];
                    const vec4 w = primitive.weights[s][v];
                    for (int k = 0; k < 4; ++k) {
                        if (w[k] == 0.0f) continue;
                        const mat4& jm = (*joint_matrices)[j[k]];
                        acc[0] += w[k] * jm[0];
                        acc[1] += w[k] * jm[1];
                        acc[2] += w[k] * jm[2];
                        acc[3] += w[k] * jm[3];
                        sum += w[k];
                    }
                }
                if (sum > 0.0f) {
                    const float inv = 1.0f / sum;
                    m = acc * inv;
                    blended = true;
                }
            }
            const LinearPart lp = blended ? linear_part(m) : rigid;

            out.positions[v] = vec3(m * vec4(p, 1.0f));
            if (has_normals) out.normals[v] = safe_normalize(lp.cofactor * nrm * lp.det_sign);
            if (has_tangents)
                out.tangents[v] = vec4(safe_normalize(lp.m * vec3(tan)), tan.w * lp.det_sign);
            mirrored[v] = lp.det_sign < 0.0f ? 1 : 0;
        }
    });
}

}  // namespace glint
