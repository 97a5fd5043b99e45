// Warps, piecewise-constant distributions and the Owen-scrambled Sobol pixel sampler.
// See sampling.h for the conventions (u in [0,1), densities w.r.t. the named measure).
#include "core/sampling.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/fast_math.h"
#include "core/rng.h"

namespace glint {

// ---------------------------------------------------------------------------------------
// Warps

vec2 sample_uniform_disk_concentric(const vec2& u) {
    const float ox = 2.0f * u.x - 1.0f;
    const float oy = 2.0f * u.y - 1.0f;
    if (ox == 0.0f && oy == 0.0f) return vec2(0.0f);
    float r, theta;
    if (std::abs(ox) > std::abs(oy)) {
        r = ox;
        theta = (kPi / 4.0f) * (oy / ox);
    } else {
        r = oy;
        theta = kPi / 2.0f - (kPi / 4.0f) * (ox / oy);
    }
    float sin_t = 0.0f, cos_t = 0.0f;
    fast_sincos(theta, &sin_t, &cos_t);
    return r * vec2(cos_t, sin_t);
}

vec3 sample_cosine_hemisphere(const vec2& u) {
    const vec2 d = sample_uniform_disk_concentric(u);
    const float z = std::sqrt(std::max(0.0f, 1.0f - d.x * d.x - d.y * d.y));
    return vec3(d.x, d.y, z);
}

vec3 sample_uniform_sphere(const vec2& u) {
    const float z = 1.0f - 2.0f * u.x;
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    float sin_p = 0.0f, cos_p = 0.0f;
    fast_sincos(2.0f * kPi * u.y, &sin_p, &cos_p);
    return vec3(r * cos_p, r * sin_p, z);
}

vec3 sample_uniform_hemisphere(const vec2& u) {
    const float z = u.x;
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    float sin_p = 0.0f, cos_p = 0.0f;
    fast_sincos(2.0f * kPi * u.y, &sin_p, &cos_p);
    return vec3(r * cos_p, r * sin_p, z);
}

vec3 sample_uniform_cone(const vec2& u, float cos_theta_max) {
    const float cos_theta = (1.0f - u.x) + u.x * cos_theta_max;
    const float sin_theta = std::sqrt(std::max(0.0f, 1.0f - cos_theta * cos_theta));
    float sin_p = 0.0f, cos_p = 0.0f;
    fast_sincos(2.0f * kPi * u.y, &sin_p, &cos_p);
    return vec3(sin_theta * cos_p, sin_theta * sin_p, cos_theta);
}

vec2 sample_uniform_triangle(const vec2& u) {
    // Square-root parameterisation: b0 = 1 - sqrt(u0), b1 = u1 sqrt(u0) has density 2
    // on the barycentric triangle, i.e. uniform in area.
    const float su0 = std::sqrt(u.x);
    return vec2(1.0f - su0, u.y * su0);
}

// ---------------------------------------------------------------------------------------
// Distribution1D

void Distribution1D::build(const float* values, size_t n) {
    func_.resize(n);
    cdf_.resize(n + 1);
    double sum = 0.0;  // double: a million float bins would otherwise lose low bits
    cdf_[0] = 0.0f;
    for (size_t i = 0; i < n; ++i) {
        const float v = values[i];
        func_[i] = (v > 0.0f && is_finite(v)) ? v : 0.0f;
        sum += func_[i];
    }
    pmf_.assign(n, 0.0f);
    if (n == 0 || !(sum > 0.0)) {
        integral_ = 0.0f;
        for (size_t i = 1; i <= n; ++i)
            cdf_[i] = static_cast<float>(static_cast<double>(i) / static_cast<double>(n));
        build_guide();
        return;
    }
    integral_ = static_cast<float>(sum / static_cast<double>(n));
    double run = 0.0;
    const double inv_sum = 1.0 / sum;
    for (size_t i = 0; i < n; ++i) {
        run += func_[i];
        cdf_[i + 1] = static_cast<float>(run * inv_sum);
    }
    cdf_[n] = 1.0f;
    // find_bin() returns i for the grid points k 2^-24 with cdf[i] <= k 2^-24 <
    // cdf[i + 1], i.e. ceil(cdf[i] 2^24) <= k < ceil(cdf[i + 1] 2^24) (exact in double:
    // a float times a power of two). Bins of zero weight hold none: cdf[i] = cdf[i + 1].
    constexpr double kGrid = 16777216.0;  // 2^24
    for (size_t i = 0; i < n; ++i) {
        const double lo = std::ceil(static_cast<double>(cdf_[i]) * kGrid);
        const double hi = std::ceil(static_cast<double>(cdf_[i + 1]) * kGrid);
        pmf_[i] = func_[i] > 0.0f ? static_cast<float>((hi - lo) / kGrid) : 0.0f;
    }
    build_guide();
}

void Distribution1D::build_guide() {
    guide_.clear();
    const size_t n = func_.size();
    if (n < kMinGuided) return;
    const size_t cells = std::min<size_t>(n, size_t{1} << 20);
    guide_.resize(cells + 1);
    for (size_t k = 0; k <= cells; ++k) {
        // The smallest float u that guide_cell() puts in cell k or later (1 past the
        // last cell: every u < 1 lies below it). guide_cell is monotone in u, so every
        // u of cell k has its bin between guide_[k] and guide_[k + 1].
        float u = 1.0f;
        if (k < cells) {
            u = static_cast<float>(k) / static_cast<float>(cells);
            while (u > 0.0f && guide_cell(std::nextafter(u, 0.0f)) >= k)
                u = std::nextafter(u, 0.0f);
            while (guide_cell(u) < k) u = std::nextafter(u, 1.0f);
        }
        guide_[k] = static_cast<uint32_t>(std::upper_bound(cdf_.begin(), cdf_.end(), u) -
                                          cdf_.begin());
    }
}

uint32_t Distribution1D::find_bin(float u) const {
    // Largest i with cdf[i] <= u; bins of zero width are never returned because
    // cdf[i] <= u < cdf[i + 1] implies cdf[i] < cdf[i + 1].
    // std::upper_bound, not the branch-free upper_bound_index: light selection searches
    // CDFs of thousands of emitters in which one entry (the environment) usually holds
    // most of the mass, so the bisection's branches predict well, while the branch-free
    // loop always pays log2(n) dependent loads (5.7% of a DamagedHelmet render). The
    // guide table narrows the search to the entries of u's cell: the same index.
    // The first bin first: light selection's CDF starts with the environment, which
    // usually holds most of the mass (a uniform environment's no-sample share
    // included), and its guide entry is a cache miss for a random u. The same index:
    // cdf[0] = 0 <= u < cdf[1].
    if (func_.size() > 1 && u < cdf_[1]) return 0;
    auto first = cdf_.begin(), last = cdf_.end();
    if (!guide_.empty() && u >= 0.0f && u < 1.0f) {
        const size_t k = guide_cell(u);
        last = first + guide_[k + 1];
        first += guide_[k];
    }
    const auto it = std::upper_bound(first, last, u);
    const auto i = static_cast<size_t>(std::max<std::ptrdiff_t>(0, (it - cdf_.begin()) - 1));
    return static_cast<uint32_t>(std::min(i, func_.size() - 1));
}

float Distribution1D::sample_continuous(float u, float* pdf, uint32_t* bin) const {
    const uint32_t i = find_bin(u);
    if (bin) *bin = i;
    const float width = cdf_[i + 1] - cdf_[i];
    float du = width > 0.0f ? (u - cdf_[i]) / width : 0.0f;
    du = std::clamp(du, 0.0f, kOneMinusEpsilon);
    if (pdf) *pdf = integral_ > 0.0f ? func_[i] / integral_ : 0.0f;
    const float x = (static_cast<float>(i) + du) / static_cast<float>(func_.size());
    return std::min(x, kOneMinusEpsilon);
}

uint32_t Distribution1D::sample_discrete(float u, float* pmf_out, float* u_remapped) const {
    const uint32_t i = find_bin(u);
    if (pmf_out) *pmf_out = pmf(i);
    if (u_remapped) {
        const float width = cdf_[i + 1] - cdf_[i];
        const float du = width > 0.0f ? (u - cdf_[i]) / width : 0.0f;
        *u_remapped = std::clamp(du, 0.0f, kOneMinusEpsilon);
    }
    return i;
}

float Distribution1D::pdf(float x) const {
    if (!(x >= 0.0f && x < 1.0f) || integral_ <= 0.0f) return 0.0f;
    const auto n = func_.size();
    const auto i = std::min(static_cast<size_t>(x * static_cast<float>(n)), n - 1);
    return func_[i] / integral_;
}

// ---------------------------------------------------------------------------------------
// Distribution2D

void Distribution2D::build(const float* values, int nu, int nv) {
    nu_ = std::max(nu, 0);
    nv_ = std::max(nv, 0);
    const auto w = static_cast<size_t>(nu_);
    const auto h = static_cast<size_t>(nv_);
    stride_ = (w + 1 + kLine - 1) / kLine * kLine;
    const size_t lines = stride_ / kLine;
    heads_stride_ = (lines - 1 + kLine - 1) / kLine * kLine;
    row_cdf_.assign(h * stride_, 2.0f);
    heads_.assign(h * heads_stride_, 2.0f);
    values_.resize(w * h);
    row_integral_.resize(h);
    // Each row's tables are Distribution1D's own, so that the samples are the ones a
    // bisection of its CDF gives, bit for bit.
    Distribution1D row;
    for (size_t y = 0; y < h; ++y) {
        row.build(values + y * w, w);
        const std::vector<float>& cdf = row.cdf();
        std::copy(cdf.begin(), cdf.end(),
                  row_cdf_.begin() + static_cast<std::ptrdiff_t>(y * stride_));
        for (size_t g = 1; g < lines; ++g)
            heads_[y * heads_stride_ + g - 1] = row_cdf_[y * stride_ + g * kLine];
        for (size_t x = 0; x < w; ++x) values_[y * w + x] = row.value(x);
        row_integral_[y] = row.integral();
    }
    marginal_.build(row_integral_.data(), h);
}

uint32_t Distribution2D::find_column(uint32_t row, float u, const float** cdf_out) const {
    // Counting entries <= u in a sorted table gives upper_bound's index (minus one for
    // the entry 0 counted implicitly); whole lines of kLine are counted so that the
    // compiler vectorises the comparisons.
    const float* cdf = row_cdf_.data() + static_cast<size_t>(row) * stride_;
    *cdf_out = cdf;
    // u >= 1 or NaN (never from glint's samplers): the bisection's answer, since the
    // padding would count for u >= 2 and NaN compares false with every entry.
    if (!(u < 1.0f)) {
        const float* end = cdf + static_cast<size_t>(nu_) + 1;
        const auto i = static_cast<size_t>(std::upper_bound(cdf, end, u) - cdf);
        return static_cast<uint32_t>(std::min(i > 0 ? i - 1 : 0, static_cast<size_t>(nu_) - 1));
    }
    const float* heads = heads_.data() + static_cast<size_t>(row) * heads_stride_;
    size_t line = 0;
    for (size_t j = 0; j < heads_stride_; j += kLine) {
        size_t count = 0;
        for (size_t k = 0; k < kLine; ++k) count += heads[j + k] <= u ? 1u : 0u;
        line += count;
    }
    const float* entries = cdf + line * kLine;
    size_t count = 0;
    for (size_t k = 1; k < kLine; ++k) count += entries[k] <= u ? 1u : 0u;
    return static_cast<uint32_t>(std::min(line * kLine + count, static_cast<size_t>(nu_) - 1));
}

bool Distribution2D::sample_point(const vec2& u, vec2* p, uint32_t* column_out,
                                  uint32_t* row_out) const {
    *column_out = 0;
    *row_out = 0;
    *p = vec2(0.0f);
    if (nu_ == 0 || nv_ == 0) return false;
    const bool inside = u.x >= 0.0f && u.x < 1.0f && u.y >= 0.0f && u.y < 1.0f;
    float pdf_v = 0.0f;
    uint32_t row = 0;
    const float v = marginal_.sample_continuous(u.y, &pdf_v, &row);
    const float* cdf = nullptr;
    const uint32_t i = find_column(row, u.x, &cdf);
    // As Distribution1D::sample_continuous computes it.
    const float width = cdf[i + 1] - cdf[i];
    float du = width > 0.0f ? (u.x - cdf[i]) / width : 0.0f;
    du = std::clamp(du, 0.0f, kOneMinusEpsilon);
    const float x = std::min((static_cast<float>(i) + du) / static_cast<float>(nu_),
                             kOneMinusEpsilon);
    *column_out = i;
    *row_out = row;
    *p = vec2(x, v);
    // A bin is chosen only for u inside it, so a chosen bin of zero width (zero value)
    // means a row or a function of zeros, which sample uniformly with density 0.
    return inside && pdf_v > 0.0f && width > 0.0f && row_integral_[row] > 0.0f;
}

vec2 Distribution2D::sample_continuous(const vec2& u, float* pdf_out, uint32_t* column_out,
                                       uint32_t* row_out) const {
    uint32_t column = 0, row = 0;
    vec2 p(0.0f);
    sample_point(u, &p, &column, &row);
    if (column_out) *column_out = column;
    if (row_out) *row_out = row;
    if (pdf_out) {
        float pdf_v = 0.0f;
        if (nu_ > 0 && nv_ > 0) {
            const float mean = marginal_.integral();
            pdf_v = mean > 0.0f ? marginal_.value(row) / mean : 0.0f;
            const float ri = row_integral_[row];
            const float pdf_u = ri > 0.0f ? value(row, column) / ri : 0.0f;
            pdf_v *= pdf_u;
        }
        *pdf_out = pdf_v;
    }
    return p;
}

float Distribution2D::pdf(const vec2& p) const {
    const float total = marginal_.integral();
    if (nu_ == 0 || nv_ == 0 || !(total > 0.0f)) return 0.0f;
    if (!(p.x >= 0.0f && p.x < 1.0f && p.y >= 0.0f && p.y < 1.0f)) return 0.0f;
    const int x = std::min(static_cast<int>(p.x * static_cast<float>(nu_)), nu_ - 1);
    const int y = std::min(static_cast<int>(p.y * static_cast<float>(nv_)), nv_ - 1);
    return value(static_cast<size_t>(y), static_cast<size_t>(x)) / total;
}

}  // namespace glint
