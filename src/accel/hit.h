// glint's own hit record and the ray queries on an AccelScene (closest hit, any hit,
// 16-wide coherent packets). No Embree type leaves src/accel: the renderer sees only
// Ray (core/ray.h) and Hit.
#pragma once

#include <cstdint>

#include "accel/embree_scene.h"
#include "core/ray.h"
#include "geom/render_mesh.h"

namespace glint {

struct Hit {
    float t = 0.0f;  // ray parameter: the hit point is ray.origin + t * ray.direction
    // Barycentrics (Embree's convention): p = (1-u-v) p0 + u p1 + v p2 for the
    // triangle's vertices p0, p1, p2 = positions[indices[3*triangle + 0, 1, 2]].
    float u = 0.0f;
    float v = 0.0f;
    // Geometric normal in world space, on the front side of the glTF winding (glTF 2.0,
    // 3.7.2.1: counter-clockwise triangles face forward): the direction of
    // cross(p1 - p0, p2 - p0) carried to world space by the inverse transpose. Not
    // normalized, and its length is not meaningful (it depends on how the triangle was
    // built: instanced or copied to world space).
    vec3 ng{0.0f};
    const RenderMesh* mesh = nullptr;  // FlatScene-owned mesh that was hit
    uint32_t triangle = 0;             // triangle index within `mesh`
    // Index into FlatScene::instances, or kInvalidIndex for a baked (world-space) mesh.
    int32_t instance = kInvalidIndex;
    // Index of `mesh` in its prototype's primitives, or in FlatScene::baked.
    int32_t primitive = kInvalidIndex;
};

// Closest hit with t in [ray.t_min, ray.t_max], alpha-tested. False (hit untouched)
// on a miss.
bool intersect(const AccelScene& scene, const Ray& ray, Hit& hit);

// Any alpha-tested hit with t in [ray.t_min, ray.t_max] (shadow rays).
bool occluded(const AccelScene& scene, const Ray& ray);

// Closest hits of up to 16 rays traced as one coherent packet (camera rays of a tile).
// Lanes [count, 16) are inactive. Returns the bit mask of lanes that hit; `hits[i]` is
// written only for those lanes. `count` must be <= 16.
constexpr uint32_t kPacketSize = 16;
uint32_t intersect_packet16(const AccelScene& scene, const Ray* rays, uint32_t count,
                            Hit* hits);

// Transforms of the hit's mesh: identity for baked meshes.
const mat4& world_from_object(const AccelScene& scene, const Hit& hit);
const mat3& normal_world_from_object(const AccelScene& scene, const Hit& hit);
// -1 when the hit mesh's placement mirrors, else 1 (baked meshes: 1, their tangents are
// already flipped; see AccelInstance::handedness).
float tangent_handedness(const AccelScene& scene, const Hit& hit);

// Interpolated object-space position of the hit on its triangle, carried to world
// space. More precise than ray_point() for offsetting secondary rays. Inline: the path
// loop and the shadow rays' transmissive layers both need it, and GCC outlined the
// out-of-line version once it had two callers.
inline vec3 hit_position(const AccelScene& scene, const Hit& hit) {
    const RenderMesh& mesh = *hit.mesh;
    const uint32_t* tri = &mesh.indices[3 * static_cast<size_t>(hit.triangle)];
    const vec3 p = (1.0f - hit.u - hit.v) * mesh.positions[tri[0]] +
                   hit.u * mesh.positions[tri[1]] + hit.v * mesh.positions[tri[2]];
    return hit.instance == kInvalidIndex ? p
                                         : transform_point(world_from_object(scene, hit), p);
}

}  // namespace glint
