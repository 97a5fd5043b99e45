// Vertex deformation for flatten_scene: morph targets (glTF 2.0, 3.7.2.2), then skinning
// (glTF 2.0, 3.7.3) or a rigid transform, giving world-space positions, normals and
// tangents. The vertex loop runs under tbb::parallel_for; each vertex is independent,
// so the result is bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "geom/render_mesh.h"

namespace glint {

// Joint matrices of a skin in the order skin.joints lists them (glTF 2.0, 3.7.3.1):
// world_from_joint[i] * inverseBindMatrices[i]. A missing inverse bind matrix is the
// identity (the spec's default).
std::vector<mat4> compute_joint_matrices(const Skin& skin, const Pose& pose);

// Checks the primitive's JOINTS_n against `joint_count`. Influences with zero weight are
// not checked (their joint is never read). Returns an empty string when every weighted
// influence names a joint of the skin, else the problem ("JOINTS_1: vertex 7 names joint
// 40, but the skin has 19 joints"). Also counts vertices whose weights sum to zero.
std::string check_skin_influences(const Primitive& primitive, size_t joint_count,
                                  size_t* unweighted_vertices);

// What deform_primitive found while skinning.
struct DeformReport {
    bool bad_joint = false;          // a weighted influence named a joint past the list;
                                     // the output is unusable (call check_skin_influences
                                     // for the message and deform again without joints)
    size_t unweighted_vertices = 0;  // weights summing to zero: placed by world_from_object
};

// Writes into `out` the primitive's positions, normals (when the primitive has them) and
// tangents (when it has them) after morphing by `morph_weights` (missing or zero
// weights skip a target) and then:
//  - with `joint_matrices`: linear blend skinning over every JOINTS_n/WEIGHTS_n set,
//    weights normalized to sum 1 (the spec requires that sum; normalizing removes the
//    quantization error of normalized-integer weights). The skinned node's own transform
//    is ignored (glTF 2.0, 3.7.3.3). A vertex whose weights sum to zero uses
//    `world_from_object` instead.
//  - without: `world_from_object` (the node's world transform, times a GPU instance's).
// Normals go through the inverse-transpose of the per-vertex matrix and are normalized;
// tangents (a direction in the surface) go through the matrix itself, so they stay
// perpendicular to the normal under non-uniform scale, and their w flips where the
// matrix mirrors. `mirrored` (resized to the vertex count) flags vertices whose matrix
// has a negative determinant. Non-finite results are left for the caller to drop.
DeformReport deform_primitive(const Primitive& primitive, const std::vector<float>& morph_weights,
                              const std::vector<mat4>* joint_matrices,
                              const mat4& world_from_object, RenderMesh& out,
                              std::vector<uint8_t>& mirrored);

}  // namespace glint
