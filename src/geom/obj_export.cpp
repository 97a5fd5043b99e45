// write_pose_obj (include/glint/obj_export.h): flatten, then stream OBJ text. Rigid
// instances are transformed here (positions by world_from_object, normals by its
// inverse-transpose, winding reversed when it mirrors); baked meshes are already in world
// space. Numbers are printed in shortest round-trip form, so the file is exact.
#include "glint/obj_export.h"

#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstring>
#include <iterator>

#include <fmt/format.h>

#include "geom/render_mesh.h"

namespace glint {

namespace {

class ObjWriter {
public:
    explicit ObjWriter(std::FILE* file) : file_(file) {}

    // Appends one mesh placed by `world_from_object` (identity for baked meshes).
    void add(const RenderMesh& mesh, const mat4& world_from_object, bool identity,
             const std::string& group) {
        fmt::format_to(std::back_inserter(buffer_), "g {}\n", group);
        const mat3 linear = mat3(world_from_object);
        const mat3 normal_from_object = glm::transpose(glm::inverse(linear));
        const bool flip = !identity && glm::determinant(linear) < 0.0f;
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            const vec3 p = identity ? mesh.positions[v]
                                    : transform_point(world_from_object, mesh.positions[v]);
            fmt::format_to(std::back_inserter(buffer_), "v {} {} {}\n", p.x, p.y, p.z);
            flush_if_full();
        }
        for (size_t v = 0; v < mesh.normals.size(); ++v) {
            vec3 n = mesh.normals[v];
            if (!identity) {
                n = normal_from_object * n;
                const float len2 = glm::dot(n, n);
                if (len2 > 0.0f) n *= 1.0f / std::sqrt(len2);
            }
            fmt::format_to(std::back_inserter(buffer_), "vn {} {} {}\n", n.x, n.y, n.z);
            flush_if_full();
        }
        for (size_t t = 0; 3 * t + 2 < mesh.indices.size(); ++t) {
            // OBJ indices are 1-based and count from the start of the file.
            const uint64_t a = base_ + mesh.indices[3 * t] + 1;
            uint64_t b = base_ + mesh.indices[3 * t + 1] + 1;
            uint64_t c = base_ + mesh.indices[3 * t + 2] + 1;
            if (flip) std::swap(b, c);
            fmt::format_to(std::back_inserter(buffer_), "f {}//{} {}//{} {}//{}\n", a, a, b,
                           b, c, c);
            flush_if_full();
        }
        base_ += mesh.positions.size();
    }

    bool finish() {
        flush();
        return ok_;
    }
    uint64_t vertices() const { return base_; }

private:
    void flush_if_full() {
        // 1 MiB chunks: large enough to amortize fwrite, small enough to stay in cache.
        if (buffer_.size() >= (1u << 20)) flush();
    }
    void flush() {
        if (buffer_.size() > 0 && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) !=
                                    buffer_.size())
            ok_ = false;
        buffer_.clear();
    }

    std::FILE* file_;
    fmt::memory_buffer buffer_;
    uint64_t base_ = 0;
    bool ok_ = true;
};

}  // namespace

Result<ObjExportStats> write_pose_obj(const Scene& scene, const Pose& pose,
                                      const std::string& path, Diagnostics& diagnostics) {
    const FlatScene flat = flatten_scene(scene, pose, FlattenOptions{}, diagnostics);
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) return Error{path + ": cannot open for writing: " + std::strerror(errno)};
    ObjWriter writer(file);
    std::fputs("# glint pose: world-space posed geometry\n", file);

    // Baked (skinned or morphed) primitives are in world space already.
    for (const RenderMesh& mesh : flat.baked)
        writer.add(mesh, mat4(1.0f), true,
                   fmt::format("node{}_mesh{}_prim{}_baked", mesh.node, mesh.mesh, mesh.primitive));
    // Rigid prototypes, once per instance.
    std::vector<int> instance_number(scene.nodes.size(), 0);
    for (const RenderInstance& inst : flat.instances) {
        const RenderPrototype& proto = flat.prototypes[inst.prototype];
        const bool gpu = inst.node >= 0 && !scene.nodes[inst.node].instances.empty();
        const int k = inst.node >= 0 ? instance_number[inst.node]++ : 0;
        for (const RenderMesh& mesh : proto.primitives) {
            std::string group =
                fmt::format("node{}_mesh{}_prim{}", inst.node, mesh.mesh, mesh.primitive);
            if (gpu) group += fmt::format("_inst{}", k);
            writer.add(mesh, inst.world_from_object, false, group);
        }
    }
    const bool written = writer.finish();
    const bool closed = std::fclose(file) == 0;
    if (!written || !closed)
        return Error{path + ": write failed: " + std::strerror(errno) + "; output incomplete"};

    ObjExportStats stats;
    stats.triangles = flat.triangle_count;
    stats.vertices = writer.vertices();
    stats.dropped_triangles = flat.dropped_triangles;
    stats.bounds = flat.bounds;
    return stats;
}

}  // namespace glint
