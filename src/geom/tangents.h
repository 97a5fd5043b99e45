// Tangent generation for primitives that use a normal map but supply no TANGENT
// (glTF 2.0, 3.7.2.1: "client implementations SHOULD calculate tangents using default
// MikkTSpace algorithms"). Our own MikkTSpace-like generator; flatten.cpp calls it.
#pragma once

#include <cstdint>
#include <vector>

#include "glint/math.h"

namespace glint {

// Per-vertex tangents for an indexed triangle list: xyz unit length and perpendicular to
// the vertex normal, w = +1 or -1 so that bitangent = w * cross(normal, tangent)
// (glTF 2.0 3.7.2.1). Tangent = dP/du; bitangent = -dP/dv, i.e. toward the top of the
// image, because glTF's v grows downward (3.8.1) and normal maps store +Y upward: this
// is MikkTSpace run on (u, 1 - v), as glTF exporters do, and matches the TANGENT data
// they write (checked against NormalTangentMirrorTest in tangents_test.cpp). `normals` must be unit length, one per
// position; `uvs` the normal texture's TEXCOORD set (empty: an arbitrary tangent frame).
//
// Like MikkTSpace: per-triangle tangent and bitangent from the UV gradients, projected
// into each vertex's tangent plane and accumulated with the corner angle as weight;
// w from the orientation of the accumulated bitangent. Where it differs: MikkTSpace
// also splits a shared vertex whose triangles disagree in UV orientation (mirrored
// UVs) or lie on different smoothing groups, giving each side its own tangent; here a
// shared vertex keeps the one accumulated frame (the majority orientation by angle), so
// at a mirror seam that shares vertices the tangents can differ from MikkTSpace's. Flat-
// shaded (unshared) meshes and meshes whose seams are split get the same directions as
// MikkTSpace up to its float rounding. Triangles with zero UV area contribute nothing;
// a vertex left without a tangent gets one perpendicular to its normal, w = +1.
std::vector<vec4> compute_tangents(const std::vector<vec3>& positions,
                                   const std::vector<vec3>& normals,
                                   const std::vector<vec2>& uvs,
                                   const std::vector<uint32_t>& indices);

// A unit vector perpendicular to unit `n`, chosen deterministically.
vec3 any_perpendicular(const vec3& n);

}  // namespace glint
