// Move-only RAII owners for Embree 3 objects (device, scene, geometry). Only files in
// src/accel/ (and benchmarks that measure raw Embree throughput) include this header:
// no Embree type appears in any other glint interface.
#pragma once

#include <embree3/rtcore.h>

#include <utility>

#include "core/ray.h"

namespace glint {

// Owns one reference to an Embree object; releases it on destruction. `Release` is the
// matching rtcRelease* function. Copying would need rtcRetain*; glint never shares
// handles, so the wrapper is move-only.
template <typename T, void (*Release)(T)>
class EmbreeHandle {
public:
    EmbreeHandle() = default;
    explicit EmbreeHandle(T object) : object_(object) {}
    ~EmbreeHandle() { reset(); }

    EmbreeHandle(const EmbreeHandle&) = delete;
    EmbreeHandle& operator=(const EmbreeHandle&) = delete;
    EmbreeHandle(EmbreeHandle&& other) noexcept
        : object_(std::exchange(other.object_, nullptr)) {}
    EmbreeHandle& operator=(EmbreeHandle&& other) noexcept {
        if (this != &other) {
            reset();
            object_ = std::exchange(other.object_, nullptr);
        }
        return *this;
    }

    T get() const { return object_; }
    explicit operator bool() const { return object_ != nullptr; }
    void reset() {
        if (object_) Release(object_);
        object_ = nullptr;
    }

private:
    T object_ = nullptr;
};

using DeviceHandle = EmbreeHandle<RTCDevice, rtcReleaseDevice>;
using SceneHandle = EmbreeHandle<RTCScene, rtcReleaseScene>;
using GeometryHandle = EmbreeHandle<RTCGeometry, rtcReleaseGeometry>;

class AccelScene;

// The committed top-level Embree scene, for benchmarks that compare glint's trace calls
// with raw rtcIntersect1 / rtcOccluded1. Valid while `scene` lives; not owned.
RTCScene native_scene(const AccelScene& scene);

// glint's ray as Embree's (id carries the alpha-coverage seed). Shared by the trace
// calls and the raw-throughput benchmark so both trace exactly the same rays.
inline RTCRay to_embree(const Ray& ray) {
    RTCRay r;
    r.org_x = ray.origin.x;
    r.org_y = ray.origin.y;
    r.org_z = ray.origin.z;
    r.tnear = ray.t_min;
    r.dir_x = ray.direction.x;
    r.dir_y = ray.direction.y;
    r.dir_z = ray.direction.z;
    r.time = 0.0f;
    r.tfar = ray.t_max;
    r.mask = 0xffffffffu;
    r.id = ray.seed;
    r.flags = 0;
    return r;
}

}  // namespace glint
