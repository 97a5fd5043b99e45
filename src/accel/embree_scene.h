// Builds the Embree 3 acceleration structure of a posed, flattened scene (pipeline step
// "Embree build", after flatten and before lights/integration): one triangle geometry per
// RenderMesh, rigid prototypes committed once and instanced (or, when placed only once,
// copied to world space), deformed meshes baked in the top-level scene. The trace calls
// are in hit.h.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "geom/render_mesh.h"
#include "glint/status.h"

namespace glint {

// BVH build quality (Embree's RTC_BUILD_QUALITY_*). Without RTC_SCENE_FLAG_ROBUST,
// Embree's High build uses spatial splits and is 3.4-7.9x slower than Medium (measured by
// bench/raytrace_bench, 2 threads: 27 vs 3.4 CPU-ms for 15k triangles, 1.36 vs 0.40 CPU-s
// for 1M) for tracing 0-10% faster (Embree's figure). With ROBUST (glint's default)
// Embree builds no spatial splits and High costs the same as Medium. Low is a Morton
// build, 3-4x faster again, for noticeably slower tracing.
enum class BuildQuality { Auto, Low, Medium, High };

// Coverage test supplied by the renderer, which knows materials and textures; accel stays
// free of material code. Both functions must be thread-safe and pure (no state changes):
// Embree may call them several times for the same triangle (spatial splits put one
// triangle in several leaves) and in any order.
struct AlphaTest {
    const void* user = nullptr;  // passed back unchanged; must outlive the AccelScene
    // True when the mesh's material is not OPAQUE (glTF 2.0, 3.9.3 "alphaMode": MASK or
    // BLEND). Meshes for which it returns false get no filter function (fast path).
    bool (*needs_test)(const void* user, const RenderMesh& mesh) = nullptr;
    // Coverage in [0, 1] at barycentrics (u, v) of `triangle` (Embree's convention:
    // p = (1-u-v) p0 + u p1 + v p2). For MASK return 0 or 1 (alpha >= cutoff); for BLEND
    // return alpha. A candidate hit is kept when xi < coverage, where xi in [0, 1) is
    // hashed from Ray::seed and the triangle's identity (instance, mesh, triangle).
    float (*coverage)(const void* user, const RenderMesh& mesh, uint32_t triangle,
                      float u, float v) = nullptr;

    bool enabled() const { return needs_test != nullptr && coverage != nullptr; }
};

struct AccelOptions {
    // Auto: High while the scene has fewer than `auto_high_max_triangles` unique
    // (built) triangles, Medium above. Why 300k: a 512x512, 64 spp render traces ~50M
    // rays (~10 s on 2 threads); a 5% tracing gain (0.5 s) no longer pays for High's
    // extra build time beyond ~300k triangles (~1 s extra at 1M). Only matters without
    // ROBUST.
    BuildQuality quality = BuildQuality::Auto;
    uint64_t auto_high_max_triangles = 300'000;
    // RTC_SCENE_FLAG_ROBUST: Embree's watertight-style triangle test and traversal, so
    // no ray slips between two triangles sharing an edge (a light leak or a background
    // speckle on a closed mesh in a path tracer). Costs about 15% of closest-hit and 25%
    // of occlusion throughput on DamagedHelmet; on by default because correct silhouettes
    // matter more to glint than that.
    bool robust = true;
    // A prototype placed by exactly one instance (most rigid meshes: one node each) has
    // its triangles copied to world space into the top-level scene instead of being
    // instanced: rays then skip the instance level (its transform and second BVH). On
    // DamagedHelmet that is 17% of Embree's instructions (callgrind). Hits still name
    // the instance and shade through its transforms; only the intersection test sees
    // world-space vertices, so t, u and v differ from the instanced test in the last bits.
    // The coverage hash is the same either way, but the alpha test then reads its
    // coverage at those u, v. Costs a transformed copy of the prototype's positions
    // (12 bytes per vertex) in Embree's buffer.
    bool flatten_single_instances = true;
    AlphaTest alpha;
    // Asset name that prefixes warnings ("<asset>: meshes[m].primitives[p]: ...").
    std::string asset;
    // Embree device configuration string ("" = defaults, e.g. "verbose=1").
    std::string device_config;
};

struct AccelStats {
    BuildQuality quality = BuildQuality::Auto;  // the quality actually used
    uint64_t built_triangles = 0;               // unique triangles handed to Embree
    uint64_t instanced_triangles = 0;           // triangles of placed instances (copied
                                                // to world space ones included)
    uint32_t prototype_geometries = 0;
    uint32_t baked_geometries = 0;
    uint32_t instances = 0;            // placed instances (flattened ones included)
    uint32_t flattened_instances = 0;  // of which copied to world space
    uint32_t skipped_instances = 0;  // singular / non-finite transforms, empty prototypes
    uint32_t alpha_tested_geometries = 0;
    uint32_t shared_vertex_buffers = 0;  // glint's buffer handed to Embree as is
    uint32_t copied_vertex_buffers = 0;  // copied into a padded Embree buffer
    double build_seconds = 0.0;
};

// Per-instance data the renderer needs to shade a hit on an instanced mesh.
struct AccelInstance {
    const RenderMesh* meshes = nullptr;  // the prototype's primitives (FlatScene-owned)
    int32_t flat_instance = kInvalidIndex;  // index into FlatScene::instances
    mat4 world_from_object{1.0f};
    mat3 normal_world_from_object{1.0f};  // inverse transpose of the upper 3x3
    // -1 when world_from_object mirrors (negative determinant), else 1: the factor on
    // TANGENT.w that keeps the bitangent w (N x T) the transformed object bitangent.
    float handedness = 1.0f;
};

struct AccelData;  // Embree objects and id maps (embree_scene.cpp)

// The committed acceleration structure. Move-only. It refers to (shares) the index and
// vertex buffers of the FlatScene it was built from: that FlatScene must outlive it and
// must not be modified while it lives.
class AccelScene {
public:
    AccelScene();
    ~AccelScene();
    AccelScene(AccelScene&&) noexcept;
    AccelScene& operator=(AccelScene&&) noexcept;
    AccelScene(const AccelScene&) = delete;
    AccelScene& operator=(const AccelScene&) = delete;

    const AccelStats& stats() const;
    Bounds3 bounds() const;  // world bounds of the built geometry (Embree's)

    // Implementation access for src/accel only.
    AccelData* data() const { return data_.get(); }

private:
    std::unique_ptr<AccelData> data_;
};

// Builds the scene. Embree device errors (reported through the device error callback)
// turn into the Result error (further ones into warnings). Meshes with out-of-range
// indices and instances with non-finite transforms are skipped with a warning
// (flatten_scene never produces them); instances with a singular transform (a node
// animated to scale 0) or of an empty prototype draw nothing and are skipped silently,
// counted in AccelStats::skipped_instances. An empty FlatScene builds an empty scene
// that every ray misses.
Result<AccelScene> build_accel(const FlatScene& flat, const AccelOptions& options,
                               Diagnostics& diagnostics);

// Moves Embree errors reported after the build (while tracing) into `diagnostics`, one
// warning each. Call once after rendering; thread-safe with respect to tracing threads.
void drain_embree_errors(const AccelScene& scene, Diagnostics& diagnostics);

const char* to_string(BuildQuality quality);

}  // namespace glint
