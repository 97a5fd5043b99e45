// Move-only RAII owners for Embree 3 objects (device, scene, geometry). Only files in
// src/accel/ (and benchmarks that measure raw Embree throughput) include this header:
// no Embree type appears in any other glint interface.
#pragma once

#include <embree3/rtcore.h>

#include <utility>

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

}  // namespace glint
