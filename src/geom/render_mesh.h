// Render-ready geometry: the posed scene flattened into triangle meshes (SoA) that the
// Embree builder, the shading code and `glint pose` consume. Rigid meshes stay in object
// space and are instanced; skinned and morphed primitives are baked in world space.
#pragma once

#include <cstdint>
#include <vector>

#include "glint/math.h"
#include "glint/pose.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint {

// One primitive's triangles. All per-vertex arrays have positions.size() entries (or
// are empty when absent). Normals are always present after flattening: flat normals are
// generated when the asset has none (glTF 2.0, 3.7.2.1), which unshares vertices.
// Tangents are present when the material uses a normal map (supplied or generated).
struct RenderMesh {
    std::vector<vec3> positions;
    std::vector<vec3> normals;
    std::vector<vec4> tangents;                // xyz + handedness w
    std::vector<std::vector<vec2>> texcoords;  // every TEXCOORD_n set
    std::vector<vec4> colors;                  // COLOR_0 (linear RGBA), or empty
    std::vector<uint32_t> indices;             // 3 per triangle
    int32_t material = kInvalidIndex;
    int32_t mesh = kInvalidIndex;              // source Scene::meshes index
    int32_t primitive = kInvalidIndex;         // source primitive index within the mesh
    int32_t node = kInvalidIndex;              // baked meshes: the node drawn (prototypes:
                                               // kInvalidIndex, see RenderInstance::node)
    uint64_t dropped_triangles = 0;            // non-finite or degenerate, left out

    size_t triangle_count() const { return indices.size() / 3; }
};

// A placement of a rigid prototype (one per node, per EXT_mesh_gpu_instancing instance).
struct RenderInstance {
    int32_t prototype = kInvalidIndex;  // index into FlatScene::prototypes
    int32_t node = kInvalidIndex;
    mat4 world_from_object{1.0f};
};

// A prototype: all primitives of one rigid Scene mesh, in object space.
struct RenderPrototype {
    int32_t mesh = kInvalidIndex;
    std::vector<RenderMesh> primitives;
};

// A punctual light or camera placed in world space by the pose.
struct PlacedLight {
    int32_t light = kInvalidIndex;
    int32_t node = kInvalidIndex;
    vec3 position{0.0f};
    vec3 direction{0.0f, 0.0f, -1.0f};  // the direction the light shines (node -Z)
};

struct PlacedCamera {
    int32_t camera = kInvalidIndex;
    int32_t node = kInvalidIndex;
    mat4 world_from_camera{1.0f};  // camera looks down its local -Z, +Y up
};

struct FlatScene {
    std::vector<RenderPrototype> prototypes;  // rigid meshes (object space)
    std::vector<RenderInstance> instances;
    std::vector<RenderMesh> baked;            // deformed primitives (world space)
    std::vector<PlacedLight> lights;
    std::vector<PlacedCamera> cameras;
    Bounds3 bounds;                           // world bounds of all drawn triangles
    uint64_t triangle_count = 0;              // drawn triangles, instances counted
    uint64_t dropped_triangles = 0;
};

struct FlattenOptions {
    // Generate tangents for primitives whose material has a normal map but whose
    // asset supplies no TANGENT.
    bool generate_tangents = true;
};

// Flattens the posed scene. Never hands on a non-finite vertex: triangles with
// non-finite or degenerate (zero-area) positions are dropped and counted.
FlatScene flatten_scene(const Scene& scene, const Pose& pose, const FlattenOptions& options,
                        Diagnostics& diagnostics);

}  // namespace glint
