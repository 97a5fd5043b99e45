// Writing the posed, flattened scene as Wavefront OBJ: the geometry the renderer sees,
// in world space. Used by `glint pose` to debug rigs and by tests.
#pragma once

#include <cstdint>
#include <string>

#include "glint/math.h"
#include "glint/pose.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint {

// What was written.
struct ObjExportStats {
    uint64_t triangles = 0;          // `f` lines: every node instance and GPU instance
    uint64_t vertices = 0;           // `v` lines (equal to the `vn` lines)
    uint64_t dropped_triangles = 0;  // non-finite or degenerate after posing, left out
    Bounds3 bounds;                  // world bounds of the written triangles
};

// Flattens `scene` at `pose` (morph, skin, flat normals where absent) and writes every
// drawn triangle to `path`: `v` world-space positions, `vn` unit world-space normals,
// `f v//vn` with counter-clockwise front faces, one `g` group per placed primitive
// (named node<N>_mesh<M>_prim<P>, plus _inst<I> for GPU instances). Points and lines are
// not part of the Scene and so never written. Warnings go to `diagnostics`; an error is
// returned only when the file cannot be written (the message names the path and the
// system's reason). Overwrites an existing file.
Result<ObjExportStats> write_pose_obj(const Scene& scene, const Pose& pose,
                                      const std::string& path, Diagnostics& diagnostics);

}  // namespace glint
