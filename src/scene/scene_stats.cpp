// Scene-wide counts used by inspect, thumb reports and limits.
#include "glint/gltf_import.h"

namespace glint {

uint64_t count_scene_triangles(const Scene& scene, int32_t scene_index, bool skip_hidden) {
    if (scene_index < 0 || scene_index >= static_cast<int32_t>(scene.scenes.size())) return 0;
    // Iterative walk; the importer guarantees the node graph is a forest (no cycles, one
    // parent per node), so every node is visited once.
    uint64_t total = 0;
    std::vector<int32_t> stack(scene.scenes[scene_index].nodes.begin(),
                               scene.scenes[scene_index].nodes.end());
    while (!stack.empty()) {
        const Node& node = scene.nodes[stack.back()];
        stack.pop_back();
        if (skip_hidden && !node.visible) continue;  // the whole subtree is hidden
        if (node.mesh != kInvalidIndex) {
            uint64_t mesh_triangles = 0;
            for (const Primitive& p : scene.meshes[node.mesh].primitives)
                mesh_triangles += p.triangle_count();
            total += mesh_triangles * (node.instances.empty() ? 1 : node.instances.size());
        }
        stack.insert(stack.end(), node.children.begin(), node.children.end());
    }
    return total;
}

}  // namespace glint
