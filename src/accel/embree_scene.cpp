// Embree 3 adapter: builds the two-level acceleration structure of a FlatScene (one
// Embree scene per rigid prototype placed more than once, instanced per RenderInstance;
// prototypes placed once copied to world space and baked meshes directly in the
// top-level scene) and answers glint's ray queries with glint's own Hit record.
// The only translation unit that calls Embree.
#include "accel/embree_scene.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include "accel/embree_handle.h"
#include "accel/hit.h"
#include "core/check.h"
#include "core/rng.h"  // mix32

namespace glint {

namespace {

// Collects messages from Embree's device error callback, which may run on any of the
// builder's worker threads.
struct ErrorSink {
    std::mutex mutex;
    std::vector<std::string> messages;

    void add(std::string message) {
        std::lock_guard<std::mutex> lock(mutex);
        messages.push_back(std::move(message));
    }
    std::vector<std::string> take() {
        std::lock_guard<std::mutex> lock(mutex);
        return std::exchange(messages, {});
    }
};

const char* error_name(RTCError code) {
    switch (code) {
        case RTC_ERROR_NONE: return "none";
        case RTC_ERROR_UNKNOWN: return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT: return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION: return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY: return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU: return "unsupported CPU";
        case RTC_ERROR_CANCELLED: return "cancelled";
    }
    return "unrecognised error";
}

void on_embree_error(void* user, RTCError code, const char* message) {
    static_cast<ErrorSink*>(user)->add(std::string("embree: ") + error_name(code) + ": " +
                                       (message ? message : ""));
}

RTCBuildQuality to_embree(BuildQuality quality) {
    switch (quality) {
        case BuildQuality::Low: return RTC_BUILD_QUALITY_LOW;
        case BuildQuality::Medium: return RTC_BUILD_QUALITY_MEDIUM;
        case BuildQuality::High:
        case BuildQuality::Auto: break;
    }
    return RTC_BUILD_QUALITY_HIGH;
}

}  // namespace

// What Embree hands back as geometryUserPtr: enough to call the renderer's coverage test
// and to hash the candidate's identity.
struct GeometryRecord {
    const RenderMesh* mesh = nullptr;
    const AlphaTest* alpha = nullptr;
    const AccelData* data = nullptr;
    // The geometry's identity in the coverage hash, independent of how it is built:
    // (instance slot, primitive) for a primitive of a placed instance, whether Embree
    // instances it (hash_instance then comes from the hit) or it was copied to world
    // space; (none, instance count + b) for baked mesh b.
    uint32_t hash_instance = RTC_INVALID_GEOMETRY_ID;
    uint32_t hash_geom = 0;
};

struct PrototypeData {
    SceneHandle scene;  // empty when the prototype has no triangles or is copied to world
    // Indexed by primitive (= Embree geomID); record.mesh is set for the primitives that
    // draw (triangles and valid indices).
    std::vector<GeometryRecord> records;
    bool drawable = false;   // some primitive draws
    bool flattened = false;  // its one instance is copied to world space, no scene built
};

// One geometry of the top-level scene, indexed by its Embree geomID: an Embree instance
// of a prototype scene, or triangles in world space (a baked mesh, or a primitive of an
// instance copied to world space, see AccelOptions::flatten_single_instances).
struct TopGeometry {
    int32_t slot = kInvalidIndex;  // Embree instance: its AccelData::instances slot
    // World-space triangles: the record Embree hands the alpha filter (record.mesh is the
    // RenderMesh that shades the hit), and the Hit's instance / primitive ids.
    GeometryRecord record;
    int32_t flat_instance = kInvalidIndex;
    int32_t primitive = kInvalidIndex;
    // -1 when the copied instance mirrors: Embree's Ng of the world-space triangle then
    // points to the back of the glTF winding (see fill_hit).
    float ng_sign = 1.0f;
};

struct AccelData {
    std::unique_ptr<ErrorSink> errors = std::make_unique<ErrorSink>();
    DeviceHandle device;
    AlphaTest alpha;
    std::vector<PrototypeData> prototypes;  // FlatScene::prototypes order
    std::vector<AccelInstance> instances;   // placed instances, by slot
    std::vector<int32_t> slot_of_flat;      // FlatScene instance -> slot, -1 if skipped
    std::vector<TopGeometry> top_geometry;  // by top-level geomID
    SceneHandle top;
    AccelStats stats;
    Bounds3 bounds;
};

// ---------------------------------------------------------------------------------------
// AccelScene

AccelScene::AccelScene() : data_(std::make_unique<AccelData>()) {}
AccelScene::~AccelScene() = default;
AccelScene::AccelScene(AccelScene&&) noexcept = default;
AccelScene& AccelScene::operator=(AccelScene&&) noexcept = default;

const AccelStats& AccelScene::stats() const { return data_->stats; }
Bounds3 AccelScene::bounds() const { return data_->bounds; }

RTCScene native_scene(const AccelScene& scene) { return scene.data()->top.get(); }

void drain_embree_errors(const AccelScene& scene, Diagnostics& diagnostics) {
    for (std::string& message : scene.data()->errors->take())
        diagnostics.warn(std::move(message));
}

const char* to_string(BuildQuality quality) {
    switch (quality) {
        case BuildQuality::Auto: return "auto";
        case BuildQuality::Low: return "low";
        case BuildQuality::Medium: return "medium";
        case BuildQuality::High: return "high";
    }
    return "?";
}

// ---------------------------------------------------------------------------------------
// Alpha filter

namespace {

// xi in [0, 1) for one (ray, candidate triangle) pair. Hashing the triangle's identity,
// not a hit counter, keeps the decision independent of the order in which Embree visits
// candidates and identical when a triangle is tested twice (spatial-split leaves).
inline float coverage_xi(uint32_t seed, uint32_t instance, uint32_t geom, uint32_t prim) {
    uint32_t h = mix32(seed ^ 0x9e3779b9u);
    h = mix32(h ^ instance);
    h = mix32(h ^ (geom * 0x85ebca6bu));
    h = mix32(h ^ prim);
    return static_cast<float>(h >> 8) * (1.0f / 16777216.0f);  // 24 bits: exact in float
}

// Shared by the intersection and occlusion filters: rejecting a candidate (valid = 0)
// lets the ray continue through it, so alpha-cut and transparent surfaces neither stop
// camera/indirect rays nor cast shadows. NaN coverage counts as transparent.
void alpha_filter(const RTCFilterFunctionNArguments* args) {
    const auto* record = static_cast<const GeometryRecord*>(args->geometryUserPtr);
    const AlphaTest& alpha = *record->alpha;
    const unsigned n = args->N;
    for (unsigned i = 0; i < n; ++i) {
        if (args->valid[i] != -1) continue;
        const uint32_t prim = RTCHitN_primID(args->hit, n, i);
        const float u = RTCHitN_u(args->hit, n, i);
        const float v = RTCHitN_v(args->hit, n, i);
        const float coverage = alpha.coverage(alpha.user, *record->mesh, prim, u, v);
        if (coverage >= 1.0f) continue;  // fully covered: keep without hashing
        uint32_t instance = RTCHitN_instID(args->hit, n, i, 0);
        instance = instance == RTC_INVALID_GEOMETRY_ID
                       ? record->hash_instance
                       : static_cast<uint32_t>(record->data->top_geometry[instance].slot);
        const uint32_t seed = RTCRayN_id(args->ray, n, i);
        if (!(coverage_xi(seed, instance, record->hash_geom, prim) < coverage))
            args->valid[i] = 0;
    }
}

// ---------------------------------------------------------------------------------------
// Build helpers

struct Builder {
    const FlatScene& flat;
    const AccelOptions& options;
    Diagnostics& diagnostics;
    AccelData& data;
    RTCBuildQuality quality = RTC_BUILD_QUALITY_HIGH;

    // "<asset>: meshes[m].primitives[p]", the message prefix for one RenderMesh.
    std::string mesh_path(const RenderMesh& mesh) const {
        return options.asset + (options.asset.empty() ? "" : ": ") + "meshes[" +
               std::to_string(mesh.mesh) + "].primitives[" +
               std::to_string(mesh.primitive) + "]";
    }

    // Message of the first pending Embree error, or empty.
    std::string pending_error() {
        std::vector<std::string> messages = data.errors->take();
        if (messages.empty()) return {};
        for (size_t i = 1; i < messages.size(); ++i) diagnostics.warn(messages[i]);
        return messages.front();
    }

    // Validates a mesh's indices before Embree reads them: flatten_scene guarantees
    // them, but an out-of-range index would make Embree read past the vertex buffer.
    bool mesh_is_valid(const RenderMesh& mesh, const std::string& where) {
        if (mesh.indices.size() % 3 != 0) {
            diagnostics.warn(where + ": index count " +
                             std::to_string(mesh.indices.size()) +
                             " is not a multiple of 3; mesh skipped");
            return false;
        }
        const size_t vertex_count = mesh.positions.size();
        for (uint32_t index : mesh.indices) {
            if (index >= vertex_count) {
                diagnostics.warn(where + ": index " + std::to_string(index) +
                                 " is out of range for " + std::to_string(vertex_count) +
                                 " vertices; mesh skipped");
                return false;
            }
        }
        return true;
    }

    // One triangle geometry sharing the mesh's index buffer, and its vertex buffer when
    // the vector's spare capacity provides the padding Embree needs (it reads 16 bytes
    // per float3 vertex, so the last one must be followed by 4 readable bytes). With
    // `world_from_object`, the vertices are copied transformed into Embree's buffer.
    GeometryHandle make_triangles(const RenderMesh& mesh, GeometryRecord& record,
                                  const mat4* world_from_object = nullptr) {
        GeometryHandle geometry(
            rtcNewGeometry(data.device.get(), RTC_GEOMETRY_TYPE_TRIANGLE));
        if (!geometry) return geometry;
        const size_t vertex_count = mesh.positions.size();
        if (world_from_object) {
            auto* vertices = static_cast<vec3*>(
                rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0,
                                        RTC_FORMAT_FLOAT3, sizeof(vec3), vertex_count));
            if (vertices)
                for (size_t i = 0; i < vertex_count; ++i)
                    vertices[i] = transform_point(*world_from_object, mesh.positions[i]);
            ++data.stats.copied_vertex_buffers;
        } else if (mesh.positions.capacity() > vertex_count) {
            rtcSetSharedGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0,
                                       RTC_FORMAT_FLOAT3, mesh.positions.data(), 0,
                                       sizeof(vec3), vertex_count);
            ++data.stats.shared_vertex_buffers;
        } else {
            // Embree's own buffers are allocated with the padding.
            void* vertices =
                rtcSetNewGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_VERTEX, 0,
                                        RTC_FORMAT_FLOAT3, sizeof(vec3), vertex_count);
            if (vertices)
                std::memcpy(vertices, mesh.positions.data(), vertex_count * sizeof(vec3));
            ++data.stats.copied_vertex_buffers;
        }
        rtcSetSharedGeometryBuffer(geometry.get(), RTC_BUFFER_TYPE_INDEX, 0,
                                   RTC_FORMAT_UINT3, mesh.indices.data(), 0,
                                   3 * sizeof(uint32_t), mesh.triangle_count());
        rtcSetGeometryBuildQuality(geometry.get(), quality);

        record.mesh = &mesh;
        record.alpha = &data.alpha;
        record.data = &data;
        if (data.alpha.enabled() && data.alpha.needs_test(data.alpha.user, mesh)) {
            rtcSetGeometryUserData(geometry.get(), &record);
            rtcSetGeometryIntersectFilterFunction(geometry.get(), alpha_filter);
            rtcSetGeometryOccludedFilterFunction(geometry.get(), alpha_filter);
            ++data.stats.alpha_tested_geometries;
        }
        rtcCommitGeometry(geometry.get());
        return geometry;
    }

    SceneHandle make_scene() {
        SceneHandle scene(rtcNewScene(data.device.get()));
        if (!scene) return scene;
        rtcSetSceneFlags(scene.get(),
                         options.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
        rtcSetSceneBuildQuality(scene.get(), quality);
        return scene;
    }
};

}  // namespace

Result<AccelScene> build_accel(const FlatScene& flat, const AccelOptions& options,
                               Diagnostics& diagnostics) {
    const auto start = std::chrono::steady_clock::now();
    AccelScene result;
    AccelData& data = *result.data();
    data.alpha = options.alpha;

    // Device, with the error callback registered before anything else can fail.
    data.device = DeviceHandle(rtcNewDevice(options.device_config.c_str()));
    if (!data.device) {
        return Error{std::string("embree: cannot create device: ") +
                     error_name(rtcGetDeviceError(nullptr))};
    }
    rtcSetDeviceErrorFunction(data.device.get(), on_embree_error, data.errors.get());

    // Quality: decided once from the unique triangles the builder will see.
    uint64_t unique_triangles = 0;
    for (const RenderPrototype& prototype : flat.prototypes)
        for (const RenderMesh& mesh : prototype.primitives)
            unique_triangles += mesh.triangle_count();
    for (const RenderMesh& mesh : flat.baked) unique_triangles += mesh.triangle_count();
    BuildQuality quality = options.quality;
    if (quality == BuildQuality::Auto) {
        quality = unique_triangles < options.auto_high_max_triangles
                      ? BuildQuality::High
                      : BuildQuality::Medium;
    }
    data.stats.quality = quality;
    Builder builder{flat, options, diagnostics, data, to_embree(quality)};

    // Which instances draw (a finite, invertible transform of an existing prototype),
    // and how often each prototype is placed.
    std::vector<uint8_t> placeable(flat.instances.size(), 0);
    std::vector<uint32_t> placements(flat.prototypes.size(), 0);
    for (size_t i = 0; i < flat.instances.size(); ++i) {
        const RenderInstance& instance = flat.instances[i];
        mat3 nm;
        if (instance.prototype < 0 ||
            instance.prototype >= static_cast<int32_t>(flat.prototypes.size()) ||
            !is_finite(instance.world_from_object) ||
            !normal_matrix(instance.world_from_object, nm))
            continue;
        placeable[i] = 1;
        ++placements[static_cast<size_t>(instance.prototype)];
    }

    // Prototypes: one Embree scene each, committed before any instance refers to it;
    // none for a prototype that is copied to world space instead.
    data.prototypes.resize(flat.prototypes.size());
    for (size_t p = 0; p < flat.prototypes.size(); ++p) {
        const RenderPrototype& prototype = flat.prototypes[p];
        PrototypeData& proto = data.prototypes[p];
        proto.flattened = options.flatten_single_instances && placements[p] == 1;
        proto.records.resize(prototype.primitives.size());
        for (size_t k = 0; k < prototype.primitives.size(); ++k) {
            const RenderMesh& mesh = prototype.primitives[k];
            if (mesh.triangle_count() == 0) continue;
            const std::string where = builder.mesh_path(mesh);
            if (!builder.mesh_is_valid(mesh, where)) continue;
            GeometryRecord& record = proto.records[k];
            record.mesh = &mesh;
            proto.drawable = true;
            if (proto.flattened) continue;  // built with its instance
            if (!proto.scene) proto.scene = builder.make_scene();
            if (!proto.scene) break;
            record.hash_geom = static_cast<uint32_t>(k);
            GeometryHandle geometry = builder.make_triangles(mesh, record);
            if (!geometry) break;
            rtcAttachGeometryByID(proto.scene.get(), geometry.get(), record.hash_geom);
            data.stats.built_triangles += mesh.triangle_count();
            ++data.stats.prototype_geometries;
        }
        if (std::string error = builder.pending_error(); !error.empty())
            return Error{error};
        if (proto.scene) rtcCommitScene(proto.scene.get());
        if (std::string error = builder.pending_error(); !error.empty())
            return Error{error};
    }

    // Top level, in FlatScene order: instances (an Embree instance, or the primitives of
    // a flattened one), then baked meshes. Embree keeps pointers to the TopGeometry
    // records, so the vector is sized for all of them first and never reallocates.
    data.top = builder.make_scene();
    if (!data.top) {
        std::string error = builder.pending_error();
        return Error{error.empty() ? "embree: cannot create scene" : error};
    }
    size_t top_count = flat.baked.size();
    for (size_t i = 0; i < flat.instances.size(); ++i) {
        if (!placeable[i]) continue;
        const auto p = static_cast<size_t>(flat.instances[i].prototype);
        top_count += data.prototypes[p].flattened ? flat.prototypes[p].primitives.size() : 1;
    }
    data.top_geometry.reserve(top_count);
    // Adds a world-space triangle geometry for `mesh` (transformed by world_from_object
    // when given) to the top level.
    auto add_world_triangles = [&](const RenderMesh& mesh, int32_t flat_instance,
                                   int32_t primitive, const mat4* world_from_object,
                                   uint32_t hash_instance, uint32_t hash_geom) {
        GLINT_CHECK_LT(data.top_geometry.size(), data.top_geometry.capacity());
        const auto geom_id = static_cast<uint32_t>(data.top_geometry.size());
        TopGeometry& top = data.top_geometry.emplace_back();
        top.record.hash_instance = hash_instance;
        top.record.hash_geom = hash_geom;
        top.flat_instance = flat_instance;
        top.primitive = primitive;
        // (M a) x (M b) = det(M) M^-T (a x b): a mirroring copy reverses Embree's Ng.
        if (world_from_object && glm::determinant(mat3(*world_from_object)) < 0.0f)
            top.ng_sign = -1.0f;
        // An identity placement needs no copy: the object-space buffer may be shared.
        const bool identity = world_from_object && *world_from_object == mat4(1.0f);
        GeometryHandle geometry =
            builder.make_triangles(mesh, top.record, identity ? nullptr : world_from_object);
        if (!geometry) return false;
        rtcAttachGeometryByID(data.top.get(), geometry.get(), geom_id);
        data.stats.built_triangles += mesh.triangle_count();
        return true;
    };

    data.instances.reserve(flat.instances.size());
    data.slot_of_flat.assign(flat.instances.size(), kInvalidIndex);
    const std::string prefix = options.asset + (options.asset.empty() ? "" : ": ");
    for (size_t i = 0; i < flat.instances.size(); ++i) {
        const RenderInstance& instance = flat.instances[i];
        if (instance.prototype < 0 ||
            instance.prototype >= static_cast<int32_t>(flat.prototypes.size())) {
            diagnostics.warn(prefix + "instances[" + std::to_string(i) + "]: prototype " +
                             std::to_string(instance.prototype) +
                             " is out of range; instance skipped");
            ++data.stats.skipped_instances;
            continue;
        }
        const auto p = static_cast<size_t>(instance.prototype);
        const PrototypeData& proto = data.prototypes[p];
        if (!proto.drawable) {  // nothing to draw
            ++data.stats.skipped_instances;
            continue;
        }
        if (!is_finite(instance.world_from_object)) {
            diagnostics.warn(prefix + "nodes[" + std::to_string(instance.node) +
                             "]: non-finite world transform; instance skipped");
            ++data.stats.skipped_instances;
            continue;
        }
        if (!placeable[i]) {  // singular: draws nothing
            ++data.stats.skipped_instances;
            continue;
        }
        AccelInstance placed;
        placed.meshes = flat.prototypes[p].primitives.data();
        placed.flat_instance = static_cast<int32_t>(i);
        placed.world_from_object = instance.world_from_object;
        // Invertible: `placeable` said so.
        GLINT_CHECK(normal_matrix(instance.world_from_object, placed.normal_world_from_object));
        // (M n) x (M t) = det(M) M^-T (n x t): under a mirroring placement the bitangent
        // N x T of the transformed vectors is reversed (geom/deform.cpp flips the w of
        // baked tangents the same way).
        if (glm::determinant(mat3(instance.world_from_object)) < 0.0f) placed.handedness = -1.0f;
        const auto slot = static_cast<int32_t>(data.instances.size());
        if (proto.flattened) {
            for (size_t k = 0; k < proto.records.size(); ++k)
                if (proto.records[k].mesh &&
                    !add_world_triangles(*proto.records[k].mesh, static_cast<int32_t>(i),
                                         static_cast<int32_t>(k), &instance.world_from_object,
                                         static_cast<uint32_t>(slot),
                                         static_cast<uint32_t>(k)))
                    break;
            ++data.stats.flattened_instances;
        } else {
            GeometryHandle geometry(
                rtcNewGeometry(data.device.get(), RTC_GEOMETRY_TYPE_INSTANCE));
            if (!geometry) break;
            rtcSetGeometryInstancedScene(geometry.get(), proto.scene.get());
            rtcSetGeometryTransform(geometry.get(), 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR,
                                    &instance.world_from_object[0][0]);
            rtcCommitGeometry(geometry.get());
            GLINT_CHECK_LT(data.top_geometry.size(), data.top_geometry.capacity());
            data.top_geometry.emplace_back().slot = slot;
            rtcAttachGeometryByID(data.top.get(), geometry.get(),
                                  static_cast<uint32_t>(data.top_geometry.size() - 1));
        }
        data.slot_of_flat[i] = slot;
        data.instances.push_back(placed);
        for (const GeometryRecord& record : proto.records)
            if (record.mesh) data.stats.instanced_triangles += record.mesh->triangle_count();
    }
    data.stats.instances = static_cast<uint32_t>(data.instances.size());

    for (size_t b = 0; b < flat.baked.size(); ++b) {
        const RenderMesh& mesh = flat.baked[b];
        if (mesh.triangle_count() == 0) continue;
        const std::string where = builder.mesh_path(mesh);
        if (!builder.mesh_is_valid(mesh, where)) continue;
        if (!add_world_triangles(mesh, kInvalidIndex, static_cast<int32_t>(b), nullptr,
                                 RTC_INVALID_GEOMETRY_ID,
                                 static_cast<uint32_t>(data.instances.size() + b)))
            break;
        ++data.stats.baked_geometries;
    }
    if (std::string error = builder.pending_error(); !error.empty()) return Error{error};

    rtcCommitScene(data.top.get());
    if (std::string error = builder.pending_error(); !error.empty()) return Error{error};

    RTCBounds bounds;
    rtcGetSceneBounds(data.top.get(), &bounds);
    if (bounds.lower_x <= bounds.upper_x) {
        data.bounds.extend(vec3(bounds.lower_x, bounds.lower_y, bounds.lower_z));
        data.bounds.extend(vec3(bounds.upper_x, bounds.upper_y, bounds.upper_z));
    }
    data.stats.build_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

// ---------------------------------------------------------------------------------------
// Ray queries

namespace {


// Fills glint's hit from Embree's ids. Embree reports Ng in the object space of the
// instanced geometry, as cross(p1 - p0, p2 - p0) for glTF's counter-clockwise front;
// for world-space triangles it is already in world space (turned to the front of the
// winding for a mirrored copy).
inline void fill_hit(const AccelData& data, float t, float u, float v, vec3 ng,
                     uint32_t prim, uint32_t geom, uint32_t inst, Hit& hit) {
    hit.t = t;
    hit.u = u;
    hit.v = v;
    hit.triangle = prim;
    if (inst != RTC_INVALID_GEOMETRY_ID) {
        const AccelInstance& instance =
            data.instances[static_cast<size_t>(data.top_geometry[inst].slot)];
        hit.mesh = instance.meshes + geom;
        hit.instance = instance.flat_instance;
        hit.primitive = static_cast<int32_t>(geom);
        hit.ng = instance.normal_world_from_object * ng;
    } else {
        const TopGeometry& top = data.top_geometry[geom];
        hit.mesh = top.record.mesh;
        hit.instance = top.flat_instance;
        hit.primitive = top.primitive;
        hit.ng = top.ng_sign * ng;
    }
}

const mat4 kIdentity4{1.0f};
const mat3 kIdentity3{1.0f};

}  // namespace

bool intersect(const AccelScene& scene, const Ray& ray, Hit& hit) {
    const AccelData& data = *scene.data();
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rayhit;
    rayhit.ray = to_embree(ray);
    rayhit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rayhit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(data.top.get(), &context, &rayhit);
    if (rayhit.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    fill_hit(data, rayhit.ray.tfar, rayhit.hit.u, rayhit.hit.v,
             vec3(rayhit.hit.Ng_x, rayhit.hit.Ng_y, rayhit.hit.Ng_z), rayhit.hit.primID,
             rayhit.hit.geomID, rayhit.hit.instID[0], hit);
    return true;
}

bool occluded(const AccelScene& scene, const Ray& ray) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r = to_embree(ray);
    rtcOccluded1(scene.data()->top.get(), &context, &r);
    // Embree sets tfar to -inf when the ray is occluded.
    return r.tfar == -std::numeric_limits<float>::infinity();
}

uint32_t intersect_packet16(const AccelScene& scene, const Ray* rays, uint32_t count,
                            Hit* hits) {
    GLINT_CHECK_LE(count, kPacketSize);
    const AccelData& data = *scene.data();
    alignas(64) int valid[kPacketSize];
    alignas(64) RTCRayHit16 packet;
    for (uint32_t i = 0; i < kPacketSize; ++i) {
        const Ray& ray = rays[i < count ? i : 0];
        valid[i] = i < count ? -1 : 0;
        packet.ray.org_x[i] = ray.origin.x;
        packet.ray.org_y[i] = ray.origin.y;
        packet.ray.org_z[i] = ray.origin.z;
        packet.ray.tnear[i] = ray.t_min;
        packet.ray.dir_x[i] = ray.direction.x;
        packet.ray.dir_y[i] = ray.direction.y;
        packet.ray.dir_z[i] = ray.direction.z;
        packet.ray.time[i] = 0.0f;
        packet.ray.tfar[i] = ray.t_max;
        packet.ray.mask[i] = 0xffffffffu;
        packet.ray.id[i] = ray.seed;
        packet.ray.flags[i] = 0;
        packet.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
    }
    if (count == 0) return 0;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect16(valid, data.top.get(), &context, &packet);
    uint32_t mask = 0;
    for (uint32_t i = 0; i < count; ++i) {
        if (packet.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) continue;
        mask |= 1u << i;
        fill_hit(data, packet.ray.tfar[i], packet.hit.u[i], packet.hit.v[i],
                 vec3(packet.hit.Ng_x[i], packet.hit.Ng_y[i], packet.hit.Ng_z[i]),
                 packet.hit.primID[i], packet.hit.geomID[i], packet.hit.instID[0][i],
                 hits[i]);
    }
    return mask;
}

namespace {

const AccelInstance* find_instance(const AccelScene& scene, const Hit& hit) {
    const AccelData& data = *scene.data();
    if (hit.instance < 0 ||
        hit.instance >= static_cast<int32_t>(data.slot_of_flat.size()))
        return nullptr;
    const int32_t slot = data.slot_of_flat[static_cast<size_t>(hit.instance)];
    return slot < 0 ? nullptr : &data.instances[static_cast<size_t>(slot)];
}

}  // namespace

const mat4& world_from_object(const AccelScene& scene, const Hit& hit) {
    const AccelInstance* instance = find_instance(scene, hit);
    return instance ? instance->world_from_object : kIdentity4;
}

const mat3& normal_world_from_object(const AccelScene& scene, const Hit& hit) {
    const AccelInstance* instance = find_instance(scene, hit);
    return instance ? instance->normal_world_from_object : kIdentity3;
}

float tangent_handedness(const AccelScene& scene, const Hit& hit) {
    const AccelInstance* instance = find_instance(scene, hit);
    return instance ? instance->handedness : 1.0f;
}

}  // namespace glint
