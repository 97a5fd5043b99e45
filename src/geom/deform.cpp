// Morph then skin (or rigidly transform) one primitive's vertices; see deform.h.
#include "geom/deform.h"

#include <algorithm>
#include <atomic>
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
    const size_t n = primitive.vertex_count();
    size_t sets = std::min(primitive.joints.size(), primitive.weights.size());
    for (size_t s = 0; s < sets; ++s)
        if (primitive.joints[s].size() != n || primitive.weights[s].size() != n) sets = s;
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

// An affine matrix as three rows (x, y, z outputs) of 4 floats, row-major: the blend of
// 8 influences then costs 8 x 12 multiply-adds instead of 8 x 16, in plain float lanes
// the compiler vectorizes.
struct Affine {
    alignas(16) float m[12];

    vec4 row(int i) const { return vec4(m[4 * i], m[4 * i + 1], m[4 * i + 2], m[4 * i + 3]); }
};

Affine to_affine(const mat4& mat) {
    Affine a;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) a.m[4 * r + c] = mat[c][r];  // glm is column-major
    return a;
}

// Per-vertex matrix pieces: the cofactor matrix (det * inverse-transpose, as rows) of the
// 3x3 part, and the sign of its determinant.
struct Cofactor {
    vec3 c[3];
    float det_sign;
};

Cofactor cofactor_of(const Affine& a) {
    const vec3 a0(a.row(0)), a1(a.row(1)), a2(a.row(2));
    Cofactor k;
    k.c[0] = glm::cross(a1, a2);
    k.c[1] = glm::cross(a2, a0);
    k.c[2] = glm::cross(a0, a1);
    k.det_sign = glm::dot(a0, k.c[0]) < 0.0f ? -1.0f : 1.0f;
    return k;
}

vec3 safe_normalize(const vec3& v) {
    const float len2 = glm::dot(v, v);
    // Zero or non-finite: left as is for the caller's fix-up pass (flatten.cpp).
    return len2 > 0.0f ? v * (1.0f / std::sqrt(len2)) : v;
}

}  // namespace

DeformReport deform_primitive(const Primitive& primitive,
                              const std::vector<float>& morph_weights,
                              const std::vector<mat4>* joint_matrices,
                              const mat4& world_from_object, RenderMesh& out,
                              std::vector<uint8_t>& mirrored) {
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

    const Affine rigid = to_affine(world_from_object);
    const Cofactor rigid_cof = cofactor_of(rigid);
    // Influence sets in use: paired JOINTS_n/WEIGHTS_n with one entry per vertex (the
    // importer guarantees that; hand-built scenes are checked).
    size_t sets = joint_matrices ? std::min(primitive.joints.size(), primitive.weights.size())
                                 : 0;
    for (size_t s = 0; s < sets; ++s)
        if (primitive.joints[s].size() != n || primitive.weights[s].size() != n) sets = s;
    const bool skinned = joint_matrices != nullptr && sets > 0;
    std::vector<Affine> joints;
    if (skinned)
        for (const mat4& m : *joint_matrices) joints.push_back(to_affine(m));
    const size_t joint_count = joints.size();
    std::vector<const uvec4*> joint_sets(sets);
    std::vector<const vec4*> weight_sets(sets);
    for (size_t s = 0; s < sets; ++s) {
        joint_sets[s] = primitive.joints[s].data();
        weight_sets[s] = primitive.weights[s].data();
    }
    std::atomic<bool> bad_joint{false};
    std::atomic<size_t> unweighted{0};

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
            const Affine* m = &rigid;
            const Cofactor* cof = &rigid_cof;
            Affine blend;
            Cofactor blend_cof;
            if (skinned) {
                Affine acc{};
                float sum = 0.0f;
                for (size_t s = 0; s < sets; ++s) {
                    const uvec4 j = joint_sets[s][v];
                    const vec4 w = weight_sets[s][v];
                    for (int k = 0; k < 4; ++k) {
                        const float wk = w[k];
                        if (wk == 0.0f) continue;
                        if (j[k] >= joint_count) {
                            bad_joint.store(true, std::memory_order_relaxed);
                            continue;
                        }
                        const float* jm = joints[j[k]].m;
                        for (int e = 0; e < 12; ++e) acc.m[e] += wk * jm[e];
                        sum += wk;
                    }
                }
                if (sum > 0.0f) {
                    const float inv = 1.0f / sum;
                    for (float& e : acc.m) e *= inv;
                    blend = acc;
                    blend_cof = cofactor_of(blend);
                    m = &blend;
                    cof = &blend_cof;
                } else {
                    unweighted.fetch_add(1, std::memory_order_relaxed);
                }
            }

            const vec4 p1(p, 1.0f);
            const vec4 m0 = m->row(0), m1 = m->row(1), m2 = m->row(2);
            out.positions[v] = vec3(glm::dot(m0, p1), glm::dot(m1, p1), glm::dot(m2, p1));
            if (has_normals) {
                const vec3 nn(glm::dot(cof->c[0], nrm), glm::dot(cof->c[1], nrm),
                              glm::dot(cof->c[2], nrm));
                out.normals[v] = safe_normalize(nn * cof->det_sign);
            }
            if (has_tangents) {
                const vec4 t0(vec3(tan), 0.0f);
                const vec3 tt(glm::dot(m0, t0), glm::dot(m1, t0), glm::dot(m2, t0));
                out.tangents[v] = vec4(safe_normalize(tt), tan.w * cof->det_sign);
            }
            mirrored[v] = cof->det_sign < 0.0f ? 1 : 0;
        }
    });
    DeformReport report;
    report.bad_joint = bad_joint.load();
    report.unweighted_vertices = unweighted.load();
    return report;
}

}  // namespace glint
