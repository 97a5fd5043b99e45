// summarize_geometry: the public face of flatten_scene for inspect and reports.
#include "glint/geometry.h"

#include "geom/render_mesh.h"

namespace glint {

GeometrySummary summarize_geometry(const Scene& scene, const Pose& pose,
                                   Diagnostics& diagnostics) {
    FlattenOptions options;
    options.generate_tangents = false;  // tangents do not change bounds or counts
    const FlatScene flat = flatten_scene(scene, pose, options, diagnostics);
    GeometrySummary out;
    out.bounds = flat.bounds;
    out.triangles = flat.triangle_count;
    out.dropped_triangles = flat.dropped_triangles;
    for (size_t i = 0; i < pose.in_scene.size() && i < pose.visible.size(); ++i)
        if (pose.in_scene[i] && !pose.visible[i]) ++out.hidden_nodes;
    return out;
}

}  // namespace glint
