// A world-space ray: what cameras generate and what the accel module traces. Lives in
// core so that camera (-> scene, core) and accel (-> geom, core) share it without
// depending on each other.
#pragma once

#include <cstdint>
#include <limits>

#include "glint/math.h"

namespace glint {

struct Ray {
    vec3 origin{0.0f};
    vec3 direction{0.0f, 0.0f, -1.0f};  // need not be normalized; t is in its units
    float t_min = 0.0f;                 // hits with t in [t_min, t_max] count
    float t_max = std::numeric_limits<float>::infinity();
    // Per-ray random seed for stochastic alpha (BLEND) coverage: the accel module
    // hashes it with the identity of each candidate triangle. Derive it from pixel,
    // sample index and bounce, never from a thread id, so results stay deterministic.
    uint32_t seed = 0;
};

inline vec3 ray_point(const Ray& ray, float t) { return ray.origin + t * ray.direction; }

}  // namespace glint
