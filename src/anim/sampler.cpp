// Keyframe interpolation per glTF 2.0 Appendix C. Arithmetic is done in double and
// rounded once to float, so results at exact keys are exactly the key values.
#include "anim/sampler.h"

#include <algorithm>
#include <cmath>

namespace glint {

float apply_time_policy(const Animation& animation, float time_s, TimePolicy policy) {
    if (!std::isfinite(time_s)) return 0.0f;
    const float duration = animation.duration_s;
    if (policy == TimePolicy::Loop) {
        if (!(duration > 0.0f)) return 0.0f;  // a zero-length clip has one pose
        double t = std::fmod(static_cast<double>(time_s), static_cast<double>(duration));
        if (t < 0.0) t += duration;
        // fmod of a negative time can round up to exactly `duration`; wrap it to 0.
        if (t >= duration) t = 0.0;
        return static_cast<float>(t);
    }
    return std::clamp(time_s, std::min(animation.start_s, duration), duration);
}

void slerp_shortest(const float* a, const float* b, float u, float* out) {
    double qa[4], qb[4];
    double d = 0.0;
    for (int i = 0; i < 4; ++i) {
        qa[i] = a[i];
        qb[i] = b[i];
        d += qa[i] * qb[i];
    }
    // q and -q are the same rotation: flip b so the path takes the shorter arc.
    if (d < 0.0) {
        for (double& c : qb) c = -c;
        d = -d;
    }
    double wa, wb;
    // Nearly parallel quaternions: sin(theta) underflows in relative terms, and linear
    // interpolation then differs from slerp by less than float precision (the error is
    // O(theta^2) with theta < 1.5e-3 for d > 1 - 1e-6).
    if (d > 1.0 - 1e-6) {
        wa = 1.0 - u;
        wb = u;
    } else {
        const double theta = std::acos(std::min(d, 1.0));
        const double s = std::sin(theta);
        wa = std::sin((1.0 - u) * theta) / s;
        wb = std::sin(u * theta) / s;
    }
    double r[4], len2 = 0.0;
    for (int i = 0; i < 4; ++i) {
        r[i] = wa * qa[i] + wb * qb[i];
        len2 += r[i] * r[i];
    }
    const double inv = len2 > 0.0 ? 1.0 / std::sqrt(len2) : 0.0;
    for (int i = 0; i < 4; ++i) out[i] = static_cast<float>(r[i] * inv);
}

namespace {

// Normalizes a quaternion in place; false when it has no direction.
bool normalize_quat(float* q) {
    const double len2 = double(q[0]) * q[0] + double(q[1]) * q[1] + double(q[2]) * q[2] +
                        double(q[3]) * q[3];
    if (!(len2 > 0.0) || !std::isfinite(len2)) return false;
    const double inv = 1.0 / std::sqrt(len2);
    for (int i = 0; i < 4; ++i) q[i] = static_cast<float>(q[i] * inv);
    return true;
}

bool all_finite(const float* v, int n) {
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

}  // namespace

bool eval_sampler(const AnimationSampler& sampler, float time_s, bool is_rotation,
                  float* out) {
    const size_t keys = sampler.times.size();
    const int c = sampler.components;
    const bool cubic = sampler.interpolation == Interpolation::CubicSpline;
    const size_t stride = static_cast<size_t>(c) * (cubic ? 3 : 1);  // floats per key
    if (keys == 0 || c <= 0 || sampler.values.size() != keys * stride) return false;
    if (is_rotation && c != 4) return false;
    // In a CUBICSPLINE key the value sits between the in- and out-tangent.
    const size_t value_offset = cubic ? static_cast<size_t>(c) : 0;
    auto key_value = [&](size_t k) { return sampler.values.data() + k * stride + value_offset; };

    // Before the first key, at or after the last, or a single key: the key value.
    // (Appendix C: outside the range the value is clamped to the first/last key.)
    size_t k = 0;
    if (keys == 1 || !(time_s > sampler.times.front())) {
        k = 0;
    } else if (time_s >= sampler.times.back()) {
        k = keys - 1;
    } else {
        // The interval [times[k], times[k+1]) that holds time_s.
        k = static_cast<size_t>(
                std::upper_bound(sampler.times.begin(), sampler.times.end(), time_s) -
                sampler.times.begin()) - 1;
        if (time_s != sampler.times[k]) {
            const double t0 = sampler.times[k];
            const double t1 = sampler.times[k + 1];
            const double td = t1 - t0;  // > 0: the importer keeps times strictly increasing
            const double u = (static_cast<double>(time_s) - t0) / td;
            const float* v0 = key_value(k);
            const float* v1 = key_value(k + 1);
            switch (sampler.interpolation) {
                case Interpolation::Step:
                    std::copy(v0, v0 + c, out);
                    break;
                case Interpolation::Linear:
                    if (is_rotation) {
                        slerp_shortest(v0, v1, static_cast<float>(u), out);
                    } else {
                        for (int i = 0; i < c; ++i)
                            out[i] = static_cast<float>((1.0 - u) * v0[i] + u * v1[i]);
                    }
                    break;
                case Interpolation::CubicSpline: {
                    // Hermite basis; tangents are per second, so they are scaled by the
                    // key interval td (Appendix C, "Cubic Spline Interpolation").
                    const float* b0 = v0 + c;                 // out-tangent of key k
                    const float* a1 = v1 - c;                 // in-tangent of key k+1
                    const double u2 = u * u, u3 = u2 * u;
                    const double h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
                    const double h10 = (u3 - 2.0 * u2 + u) * td;
                    const double h01 = -2.0 * u3 + 3.0 * u2;
                    const double h11 = (u3 - u2) * td;
                    for (int i = 0; i < c; ++i)
                        out[i] = static_cast<float>(h00 * v0[i] + h10 * b0[i] +
                                                    h01 * v1[i] + h11 * a1[i]);
                    if (is_rotation && !normalize_quat(out)) return false;
                    break;
                }
            }
            return all_finite(out, c);
        }
    }
    const float* v = key_value(k);
    std::copy(v, v + c, out);
    // Key values of rotations are unit quaternions per the spec; renormalize anyway
    // so a slightly denormalized asset still gives a rotation.
    if (is_rotation && !normalize_quat(out)) return false;
    return all_finite(out, c);
}

}  // namespace glint
