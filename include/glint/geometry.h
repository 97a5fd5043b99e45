// Facts about the posed geometry for tools that do not render: world bounds and drawn
// triangle counts, computed exactly as the renderer flattens the scene.
#pragma once

#include <cstdint>

#include "glint/math.h"
#include "glint/pose.h"
#include "glint/scene.h"
#include "glint/status.h"

namespace glint {

struct GeometrySummary {
    Bounds3 bounds;              // world bounds of every drawn triangle (empty if none)
    uint64_t triangles = 0;      // drawn triangles, node and GPU instances counted
    uint64_t dropped_triangles = 0;  // non-finite or degenerate, left out by the renderer
    uint64_t hidden_nodes = 0;   // nodes of the posed scene that KHR_node_visibility hides
                                 // (by their own `visible` or an ancestor's)
};

// Poses nothing itself: flattens `pose` of `scene` and measures the result.
GeometrySummary summarize_geometry(const Scene& scene, const Pose& pose,
                                   Diagnostics& diagnostics);

}  // namespace glint
