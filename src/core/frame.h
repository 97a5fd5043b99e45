// Orthonormal shading frames: local coordinates have z along the (shading) normal.
// The BSDF works in this frame; the integrator converts world directions in and out.
#pragma once

#include <cmath>

#include "glint/math.h"

namespace glint {

struct Frame {
    vec3 t{1.0f, 0.0f, 0.0f};
    vec3 b{0.0f, 1.0f, 0.0f};
    vec3 n{0.0f, 0.0f, 1.0f};

    vec3 to_local(const vec3& v) const {
        return vec3(glm::dot(v, t), glm::dot(v, b), glm::dot(v, n));
    }
    vec3 to_world(const vec3& v) const { return v.x * t + v.y * b + v.z * n; }

    // A right-handed frame around a unit normal, without branches on a threshold
    // (Duff et al. 2017, "Building an Orthonormal Basis, Revisited", JCGT 6(1)).
    static Frame from_normal(const vec3& normal) {
        Frame f;
        f.n = normal;
        const float sign = std::copysign(1.0f, normal.z);
        const float a = -1.0f / (sign + normal.z);
        const float c = normal.x * normal.y * a;
        f.t = vec3(1.0f + sign * normal.x * normal.x * a, sign * c, -sign * normal.x);
        f.b = vec3(c, sign + normal.y * normal.y * a, -normal.y);
        return f;
    }

    // A frame from a unit normal and an (unnormalised, possibly degenerate) tangent:
    // the tangent is Gram-Schmidt orthogonalised against the normal; when it is parallel
    // to the normal (or zero), an arbitrary frame is used instead. `handedness` (+1/-1)
    // flips the bitangent as glTF's TANGENT.w requires (glTF 2.0, 3.7.2.1).
    static Frame from_normal_tangent(const vec3& normal, const vec3& tangent,
                                     float handedness) {
        const vec3 tp = tangent - normal * glm::dot(normal, tangent);
        const float len2 = glm::dot(tp, tp);
        // 1e-12: a squared length below this means the tangent is (numerically) parallel
        // to the normal or absent, and its direction carries no information.
        if (!(len2 > 1e-12f)) return from_normal(normal);
        Frame f;
        f.n = normal;
        f.t = tp / std::sqrt(len2);
        f.b = glm::cross(normal, f.t) * (handedness < 0.0f ? -1.0f : 1.0f);
        return f;
    }
};

}  // namespace glint
