// flatten_scene (render_mesh.h): walks the posed scene, keeps rigid meshes as object-
// space prototypes with one instance per node and GPU instance, bakes skinned and morphed
// primitives in world space, then drops bad triangles and completes normals (flat when
// absent, glTF 2.0 3.7.2.1) and tangents. Next stage: the Embree build (accel/).
#include <algorithm>
#include <cmath>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "geom/deform.h"
#include "geom/render_mesh.h"
#include "geom/tangents.h"

namespace glint {

namespace {

// Parallel grains: enough elements per task (tens of microseconds of work) that task
// overhead stays negligible; results never depend on the split (per-element work,
// integer sums, boolean or, exact min/max).
constexpr size_t kTriangleGrain = 8192;
constexpr size_t kElementGrain = 16384;

std::string asset_name(const Scene& scene) {
    const std::string& p = scene.source_path;
    if (p.empty()) return "<scene>";
    const size_t slash = p.find_last_of("/\\");
    return slash == std::string::npos ? p : p.substr(slash + 1);
}

std::string prim_path(int32_t mesh, size_t prim) {
    return "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(prim) + "]";
}

const Material* material_of(const Scene& scene, int32_t index) {
    if (index >= 0 && index < static_cast<int32_t>(scene.materials.size()))
        return &scene.materials[index];
    return &default_material();
}

float determinant3(const mat4& m) { return glm::determinant(mat3(m)); }

// Triangles pass when all three positions are finite and the area is not zero. A zero
// cross product is the exact test: any nonzero one gives the face normal a direction.
bool triangle_ok(const vec3& a, const vec3& b, const vec3& c) {
    if (!is_finite(a) || !is_finite(b) || !is_finite(c)) return false;
    const vec3 n = glm::cross(b - a, c - a);
    return is_finite(n) && glm::dot(n, n) > 0.0f;
}

template <typename T>
std::vector<T> unshare(const std::vector<T>& values, const std::vector<uint32_t>& indices) {
    if (values.empty()) return {};
    std::vector<T> out(indices.size());
    for (size_t i = 0; i < indices.size(); ++i) out[i] = values[indices[i]];
    return out;
}

// Completes a RenderMesh whose positions (and supplied normals/tangents) are in the space
// it will be drawn in. `flip_all` / `mirrored` reverse the winding of triangles whose
// transform mirrors, so that baked world-space triangles keep counter-clockwise front
// faces (glTF 2.0, 3.7.2.1: a negative determinant makes the front face clockwise).
void finish_mesh(const Primitive& prim, const Material& material, bool flip_all,
                 const std::vector<uint8_t>* mirrored, const FlattenOptions& options,
                 RenderMesh& mesh) {
    const size_t n = mesh.positions.size();
    const size_t tri_count = prim.triangle_count();

    // --- Triangles: winding, then drop non-finite and degenerate ones -------------------
    std::vector<uint8_t> keep(tri_count, 0);
    const size_t kept = tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, tri_count, kTriangleGrain), size_t{0},
        [&](const tbb::blocked_range<size_t>& r, size_t count) {
            for (size_t t = r.begin(); t != r.end(); ++t) {
                const uint32_t* ix = &prim.indices[3 * t];
                // Index range: guaranteed by the importer, checked for hand-built scenes.
                keep[t] = ix[0] < n && ix[1] < n && ix[2] < n &&
                          triangle_ok(mesh.positions[ix[0]], mesh.positions[ix[1]],
                                      mesh.positions[ix[2]]);
                count += keep[t];
            }
            return count;
        },
        [](size_t a, size_t b) { return a + b; });  // integer sum: order-independent
    mesh.dropped_triangles += tri_count - kept;
    mesh.indices.resize(3 * kept);
    uint32_t* dst = mesh.indices.data();
    for (size_t t = 0; t < tri_count; ++t) {
        if (!keep[t]) continue;
        const uint32_t* ix = &prim.indices[3 * t];
        const bool flip = flip_all || (mirrored && (*mirrored)[ix[0]]);
        dst[0] = ix[0];
        dst[1] = flip ? ix[2] : ix[1];
        dst[2] = flip ? ix[1] : ix[2];
        dst += 3;
    }
    std::vector<uint8_t>().swap(keep);

    // Vertices no kept triangle uses may still be non-finite: make them harmless.
    for (vec3& p : mesh.positions)
        if (!is_finite(p)) p = vec3(0.0f);

    mesh.texcoords = prim.texcoords;
    for (auto& set : mesh.texcoords)
        if (set.size() != n) set.assign(n, vec2(0.0f));  // malformed: no usable UVs
    if (!prim.colors.empty() && prim.colors[0].size() == n) mesh.colors = prim.colors[0];
    if (mesh.tangents.size() != n) mesh.tangents.clear();

    auto face_normal = [&](size_t t) {
        const vec3& a = mesh.positions[mesh.indices[3 * t]];
        const vec3& b = mesh.positions[mesh.indices[3 * t + 1]];
        const vec3& c = mesh.positions[mesh.indices[3 * t + 2]];
        return glm::normalize(glm::cross(b - a, c - a));
    };

    if (mesh.normals.size() != n) {
        // --- Flat normals (glTF 2.0, 3.7.2.1): unshare, one face normal per corner --------
        const std::vector<uint32_t> corners = std::move(mesh.indices);
        mesh.positions = unshare(mesh.positions, corners);
        mesh.tangents = unshare(mesh.tangents, corners);
        for (auto& set : mesh.texcoords) set = unshare(set, corners);
        mesh.colors = unshare(mesh.colors, corners);
        mesh.indices.resize(corners.size());
        mesh.normals.resize(corners.size());
        for (size_t i = 0; i < corners.size(); ++i) mesh.indices[i] = static_cast<uint32_t>(i);
        for (size_t t = 0; 3 * t < corners.size(); ++t) {
            const vec3 fn = face_normal(t);
            mesh.normals[3 * t] = mesh.normals[3 * t + 1] = mesh.normals[3 * t + 2] = fn;
        }
    } else {
        // --- Supplied normals: unit length; a zero or non-finite one (e.g. a zero normal
        // in the asset) takes the face normal of a triangle that uses the vertex. -------
        std::vector<uint8_t> bad(n, 0);
        const bool any_bad = tbb::parallel_reduce(
            tbb::blocked_range<size_t>(0, n, kElementGrain), false,
            [&](const tbb::blocked_range<size_t>& r, bool found) {
                for (size_t v = r.begin(); v != r.end(); ++v) {
                    vec3& nv = mesh.normals[v];
                    const float len2 = glm::dot(nv, nv);
                    if (len2 > 0.0f && std::isfinite(len2)) {
                        nv *= 1.0f / std::sqrt(len2);
                    } else {
                        bad[v] = 1;
                        found = true;
                        nv = vec3(0.0f, 0.0f, 1.0f);  // unused vertices keep this
                    }
                }
                return found;
            },
            [](bool a, bool b) { return a || b; });
        for (size_t t = 0; any_bad && 3 * t < mesh.indices.size(); ++t)
            for (int c = 0; c < 3; ++c) {
                const uint32_t v = mesh.indices[3 * t + c];
                if (bad[v]) {
                    mesh.normals[v] = face_normal(t);
                    bad[v] = 0;
                }
            }
    }

    // --- Tangents ------------------------------------------------------------------------
    const size_t m = mesh.positions.size();
    if (mesh.tangents.size() == m) {
        for (size_t v = 0; v < m; ++v) {
            vec4& t = mesh.tangents[v];
            const vec3 xyz = vec3(t);
            const float len2 = glm::dot(xyz, xyz);
            const float w = t.w < 0.0f ? -1.0f : 1.0f;
            t = len2 > 0.0f && std::isfinite(len2)
                    ? vec4(xyz * (1.0f / std::sqrt(len2)), w)
                    : vec4(any_perpendicular(mesh.normals[v]), w);
        }
    } else {
        mesh.tangents.clear();
        // Tangents for the normal maps that need them: the base's, else the clearcoat's
        // (KHR_materials_clearcoat: a mesh without TANGENT gets them as the core spec says).
        // KHR_materials_anisotropy's direction lives in the tangent frame too: such a mesh
        // MUST have TANGENT or a normal map, and one that has neither gets tangents along
        // its anisotropy texture's UV set (set 0 without one) rather than an arbitrary
        // direction.
        const TextureRef& map = material.normal_texture.valid()
                                    ? material.normal_texture
                                    : material.clearcoat_normal_texture;
        const bool anisotropic = material.anisotropy_strength > 0.0f;
        if (options.generate_tangents && (map.valid() || anisotropic)) {
            const int32_t set = map.valid() ? map.tex_coord
                                : material.anisotropy_texture.valid()
                                    ? material.anisotropy_texture.tex_coord
                                    : 0;
            static const std::vector<vec2> kNoUv;
            const std::vector<vec2>& uv =
                set >= 0 && set < static_cast<int32_t>(mesh.texcoords.size())
                    ? mesh.texcoords[set]
                    : kNoUv;
            mesh.tangents = compute_tangents(mesh.positions, mesh.normals, uv, mesh.indices);
        }
    }
}

Bounds3 vertex_bounds(const std::vector<vec3>& positions, const mat4* world_from_object) {
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, positions.size(), kElementGrain), Bounds3{},
        [&](const tbb::blocked_range<size_t>& r, Bounds3 b) {
            for (size_t i = r.begin(); i != r.end(); ++i)
                b.extend(world_from_object ? transform_point(*world_from_object, positions[i])
                                           : positions[i]);
            return b;
        },
        // min/max are exact, so the merge order cannot change the result.
        [](Bounds3 a, const Bounds3& b) {
            a.extend(b);
            return a;
        });
}

// Bounds of the vertices the mesh's triangles reference (unused ones do not count).
Bounds3 indexed_bounds(const RenderMesh& mesh) {
    return tbb::parallel_reduce(
        tbb::blocked_range<size_t>(0, mesh.indices.size(), kElementGrain), Bounds3{},
        [&](const tbb::blocked_range<size_t>& r, Bounds3 b) {
            for (size_t i = r.begin(); i != r.end(); ++i) b.extend(mesh.positions[mesh.indices[i]]);
            return b;
        },
        [](Bounds3 a, const Bounds3& b) {
            a.extend(b);
            return a;
        });
}

// Only the vertices that kept triangles reference contribute to bounds.
std::vector<vec3> used_positions(const RenderMesh& mesh) {
    std::vector<uint8_t> used(mesh.positions.size(), 0);
    for (uint32_t i : mesh.indices) used[i] = 1;
    std::vector<vec3> out;
    for (size_t v = 0; v < used.size(); ++v)
        if (used[v]) out.push_back(mesh.positions[v]);
    return out;
}

}  // namespace

FlatScene flatten_scene(const Scene& scene, const Pose& pose, const FlattenOptions& options,
                        Diagnostics& diagnostics) {
    FlatScene flat;
    const std::string asset = asset_name(scene);
    const size_t node_count = std::min(scene.nodes.size(), pose.world_from_node.size());
    std::vector<int32_t> prototype_of_mesh(scene.meshes.size(), kInvalidIndex);
    std::vector<std::vector<std::vector<vec3>>> prototype_used;  // per prototype, per prim
    std::vector<std::vector<mat4>> joint_cache(scene.skins.size());
    std::vector<bool> joint_cached(scene.skins.size(), false);
    static const std::vector<float> kNoWeights;
    std::vector<uint8_t> mirrored;

    for (size_t ni = 0; ni < node_count; ++ni) {
        if (ni >= pose.in_scene.size() || !pose.in_scene[ni]) continue;
        const Node& node = scene.nodes[ni];
        const int32_t node_index = static_cast<int32_t>(ni);
        const mat4& world = pose.world_from_node[ni];
        // KHR_node_visibility: a hidden node keeps its camera, nothing else.
        const bool visible = ni >= pose.visible.size() || pose.visible[ni];

        // --- Lights and cameras (they shine / look down the node's local -Z) -------------
        if (visible && node.light >= 0 && node.light < static_cast<int32_t>(scene.lights.size())) {
            PlacedLight l;
            l.light = node.light;
            l.node = node_index;
            l.position = transform_point(world, vec3(0.0f));
            const vec3 d = transform_vector(world, vec3(0.0f, 0.0f, -1.0f));
            l.direction = glm::dot(d, d) > 0.0f ? glm::normalize(d) : vec3(0.0f, 0.0f, -1.0f);
            flat.lights.push_back(l);
        }
        if (node.camera >= 0 && node.camera < static_cast<int32_t>(scene.cameras.size()))
            flat.cameras.push_back({node.camera, node_index, world});

        if (!visible || node.mesh < 0 || node.mesh >= static_cast<int32_t>(scene.meshes.size()))
            continue;
        const Mesh& mesh = scene.meshes[node.mesh];
        const std::vector<float>& weights =
            ni < pose.morph_weights.size() ? pose.morph_weights[ni] : kNoWeights;
        bool morphed = false;
        for (const Primitive& p : mesh.primitives)
            for (size_t t = 0; t < p.targets.size() && t < weights.size(); ++t)
                morphed = morphed || weights[t] != 0.0f;
        const bool skinned =
            node.skin >= 0 && node.skin < static_cast<int32_t>(scene.skins.size());

        // EXT_mesh_gpu_instancing: each instance's transform applies before the node's.
        std::vector<mat4> placements;
        if (node.instances.empty()) {
            placements.push_back(world);
        } else {
            for (const mat4& inst : node.instances) placements.push_back(world * inst);
        }

        if (!skinned && !morphed) {
            // --- Rigid: one object-space prototype per mesh, instanced -----------------------
            int32_t& proto = prototype_of_mesh[node.mesh];
            if (proto == kInvalidIndex) {
                proto = static_cast<int32_t>(flat.prototypes.size());
                RenderPrototype rp;
                rp.mesh = node.mesh;
                std::vector<std::vector<vec3>> used;
                for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
                    const Primitive& prim = mesh.primitives[pi];
                    RenderMesh rm;
                    rm.material = prim.material;
                    rm.mesh = node.mesh;
                    rm.primitive = static_cast<int32_t>(pi);
                    rm.positions = prim.positions;
                    rm.normals = prim.normals;
                    rm.tangents = prim.tangents;
                    finish_mesh(prim, *material_of(scene, prim.material), false, nullptr,
                                options, rm);
                    if (rm.dropped_triangles > 0)
                        diagnostics.warn(asset + ": " + prim_path(node.mesh, pi) + ": " +
                                         std::to_string(rm.dropped_triangles) +
                                         " triangles non-finite or degenerate; left out");
                    used.push_back(used_positions(rm));
                    rp.primitives.push_back(std::move(rm));
                }
                flat.prototypes.push_back(std::move(rp));
                prototype_used.push_back(std::move(used));
            }
            const RenderPrototype& rp = flat.prototypes[proto];
            for (const mat4& placement : placements) {
                flat.instances.push_back({proto, node_index, placement});
                for (size_t pi = 0; pi < rp.primitives.size(); ++pi) {
                    flat.triangle_count += rp.primitives[pi].triangle_count();
                    flat.dropped_triangles += rp.primitives[pi].dropped_triangles;
                    flat.bounds.extend(vertex_bounds(prototype_used[proto][pi], &placement));
                }
            }
            continue;
        }

        // --- Deformed: baked in world space, primitive by primitive ---------------------------
        const std::vector<mat4>* joints = nullptr;
        if (skinned) {
            if (!joint_cached[node.skin]) {
                joint_cache[node.skin] = compute_joint_matrices(scene.skins[node.skin], pose);
                joint_cached[node.skin] = true;
            }
            joints = &joint_cache[node.skin];
            if (!node.instances.empty()) {
                diagnostics.warn(asset + ": nodes[" + std::to_string(ni) +
                                 "].extensions.EXT_mesh_gpu_instancing: the node is skinned, "
                                 "and skinning ignores the node's transforms (glTF 2.0 3.7.3.3); "
                                 "drawn once, instance transforms ignored");
            }
        }
        for (size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
            const Primitive& prim = mesh.primitives[pi];
            const std::string where = asset + ": " + prim_path(node.mesh, pi);
            const std::vector<mat4>* prim_joints = joints;
            if (prim_joints) {
                if (prim.joints.empty() || prim.weights.empty()) {
                    diagnostics.warn(where + ": node " + std::to_string(ni) + " has skins[" +
                                     std::to_string(node.skin) +
                                     "] but the primitive has no JOINTS_0/WEIGHTS_0; drawn "
                                     "unskinned with the node's transform");
                    prim_joints = nullptr;
                }
            }
            const size_t copies = prim_joints ? 1 : placements.size();
            for (size_t c = 0; c < copies; ++c) {
                RenderMesh rm;
                rm.material = prim.material;
                rm.mesh = node.mesh;
                rm.primitive = static_cast<int32_t>(pi);
                rm.node = node_index;
                DeformReport report =
                    deform_primitive(prim, weights, prim_joints, placements[c], rm, mirrored);
                if (report.bad_joint) {
                    // Rare: name the problem, then redo the primitive unskinned.
                    diagnostics.warn(where + ".attributes." +
                                     check_skin_influences(prim, prim_joints->size(), nullptr) +
                                     " (skins[" + std::to_string(node.skin) +
                                     "]); skin ignored, drawn with the node's transform");
                    prim_joints = nullptr;
                    report = deform_primitive(prim, weights, nullptr, placements[c], rm, mirrored);
                } else if (report.unweighted_vertices > 0) {
                    diagnostics.warn(where + ".attributes.WEIGHTS_0: " +
                                     std::to_string(report.unweighted_vertices) +
                                     " vertices have all weights zero; they follow the "
                                     "node's transform");
                }
                const bool flip_all = !prim_joints && determinant3(placements[c]) < 0.0f;
                finish_mesh(prim, *material_of(scene, prim.material), flip_all,
                            prim_joints ? &mirrored : nullptr, options, rm);
                if (rm.dropped_triangles > 0)
                    diagnostics.warn(where + ": " + std::to_string(rm.dropped_triangles) +
                                     " triangles non-finite or degenerate after posing (node " +
                                     std::to_string(ni) + "); left out");
                flat.triangle_count += rm.triangle_count();
                flat.dropped_triangles += rm.dropped_triangles;
                flat.bounds.extend(indexed_bounds(rm));
                flat.baked.push_back(std::move(rm));
            }
        }
    }
    std::vector<uint8_t>().swap(mirrored);
    return flat;
}

}  // namespace glint
