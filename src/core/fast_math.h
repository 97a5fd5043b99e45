// Polynomial float approximations of atan2, acos and sin/cos for the renderer's
// per-sample angles: the environment map's direction <-> texel mappings, which every
// light sample and escaped ray of a map-lit render evaluates (libm's atan2f, acosf and
// sincosf were 4.5% of such a render), and the azimuths of the sampling warps and GGX
// sampling (sincosf was 1.7% of a render under a uniform sky). Each is a few
// multiply-adds with no branches on the data beyond octant folding. The polynomials are
// near-minimax Chebyshev fits made by scripts/fit_fast_math.py (mpmath); their own
// errors are below 3e-8, so the results are within two float ulps of the exact
// functions (fast_math_test checks it).
#pragma once

#include <algorithm>
#include <cmath>

#include "glint/math.h"

namespace glint {

namespace fast_math_detail {

// Horner's rule, lowest coefficient first.
template <int N>
inline float polynomial(float x, const float (&c)[N]) {
    float r = c[N - 1];
    for (int i = N - 2; i >= 0; --i) r = r * x + c[i];
    return r;
}

// atan(t) / t as a polynomial in t^2, t in [0, 1]: error 1.8e-8.
inline constexpr float kAtan[9] = {0.999999981789f,  -0.333330367093f, 0.199918720291f,
                                   -0.141977977941f, 0.106183706370f,  -0.0745685482600f,
                                   0.0421376235892f, -0.0157312491222f, 0.00276628350176f};
// acos(x) / sqrt(1 - x), x in [0, 1]: error 2.8e-8.
inline constexpr float kAcos[8] = {1.57079629822f,   -0.214598155565f, 0.0889688532006f,
                                   -0.0501143031046f, 0.0307221224183f, -0.0168410524156f,
                                   0.00649152142844f, -0.00121173776981f};
// sin(r) / r and cos(r) as polynomials in r^2, |r| <= pi / 4: errors 4e-12 and 5e-11.
inline constexpr float kSin[5] = {0.999999999996f, -0.166666666316f, 0.00833332878246f,
                                  -0.000198392022122f, 2.71734568411e-6f};
inline constexpr float kCos[5] = {0.999999999952f, -0.499999996149f, 0.0416666166925f,
                                  -0.00138866179996f, 2.43798312512e-5f};

// pi and pi/2 as float plus the remainder, so that pi - r keeps r's accuracy.
inline constexpr float kPiHi = 3.14159274101257324219f;  // float(pi), rounded up
inline constexpr float kPiLo = -8.74227800037248e-8f;    // pi - kPiHi
inline constexpr float kHalfPiHi = 1.57079637050628662109f;
inline constexpr float kHalfPiLo = -4.37113900018624e-8f;

}  // namespace fast_math_detail

// atan2(y, x) in [-pi, pi] for finite arguments; 0 for (0, 0) (libm: +-0 or +-pi there,
// a direction with no azimuth either way). The sign of a zero y is not kept.
inline float fast_atan2(float y, float x) {
    using namespace fast_math_detail;
    const float ax = std::fabs(x), ay = std::fabs(y);
    const float hi = std::max(ax, ay), lo = std::min(ax, ay);
    if (!(hi > 0.0f)) return 0.0f;
    const float t = lo / hi;  // [0, 1]
    float r = t * polynomial(t * t, kAtan);
    if (ay > ax) r = (kHalfPiHi - r) + kHalfPiLo;
    if (x < 0.0f) r = (kPiHi - r) + kPiLo;
    return y < 0.0f ? -r : r;
}

// acos(x) in [0, pi]; x is clamped to [-1, 1] (NaN stays NaN).
inline float fast_acos(float x) {
    using namespace fast_math_detail;
    const float c = std::min(std::fabs(x), 1.0f);  // (fmin is a libm call)
    const float r = std::sqrt(1.0f - c) * polynomial(c, kAcos);
    return x < 0.0f ? (kPiHi - r) + kPiLo : r;
}

// sin(a) and cos(a) for the renderer's angles (|a| <= 2 pi; up to |a| = 16 the
// reduction stays exact); other arguments, NaN included, go to libm.
inline void fast_sincos(float a, float* s, float* c) {
    using namespace fast_math_detail;
    if (!(std::fabs(a) <= 16.0f)) {
        *s = std::sin(a);
        *c = std::cos(a);
        return;
    }
    // a = k pi/2 + r with |r| <= pi/4 (Cody and Waite's reduction): kQuarterTurnHi has
    // 20 significant bits, so k * kQuarterTurnHi is exact for |k| <= 15 (|a| <= 16 gives
    // |k| <= 10) and r keeps its low bits.
    constexpr float kQuarterTurnHi = 1.5707950592041015625f;
    constexpr float kQuarterTurnLo = 1.2675907950567313217e-6f;  // pi/2 - kQuarterTurnHi
    const float scaled = a * (2.0f * kInvPi);
    const int k = static_cast<int>(scaled + (scaled >= 0.0f ? 0.5f : -0.5f));
    const float kf = static_cast<float>(k);
    const float r = (a - kf * kQuarterTurnHi) - kf * kQuarterTurnLo;
    const float r2 = r * r;
    const float sr = r * polynomial(r2, kSin);
    const float cr = polynomial(r2, kCos);
    // Quadrant q = k mod 4: (sin, cos) = (sr, cr), (cr, -sr), (-sr, -cr), (-cr, sr).
    const int q = k & 3;
    const float sv = (q & 1) ? cr : sr;
    const float cv = (q & 1) ? sr : cr;
    *s = (q & 2) ? -sv : sv;
    *c = ((q + 1) & 2) ? -cv : cv;
}

}  // namespace glint
