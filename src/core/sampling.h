// Sampling building blocks for the integrator and the lights: warps from [0,1)^2 to
// disks, hemispheres, spheres, cones and triangles with their pdfs; the power heuristic;
// piecewise-constant 1D/2D distributions (CDF tables, O(log n) sampling); and the
// per-pixel low-discrepancy sampler (Owen-scrambled Sobol, Burley 2020).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/aligned_allocator.h"
#include "core/rng.h"
#include "glint/math.h"

namespace glint {

// The largest float below 1: samples are clamped to it so that a warp never sees u == 1.
constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

// ---------------------------------------------------------------------------------------
// Warps. All take u in [0,1)^2. Directions are unit vectors in a local frame (z up).

// Shirley-Chiu concentric map of the square to the unit disk (area preserving, low
// distortion). Density 1/pi on the disk.
vec2 sample_uniform_disk_concentric(const vec2& u);

// Cosine-weighted hemisphere around +z (Malley's method on the concentric disk).
vec3 sample_cosine_hemisphere(const vec2& u);
inline float cosine_hemisphere_pdf(float cos_theta) {
    return cos_theta > 0.0f ? cos_theta * kInvPi : 0.0f;
}

vec3 sample_uniform_sphere(const vec2& u);
inline float uniform_sphere_pdf() { return 0.25f * kInvPi; }

vec3 sample_uniform_hemisphere(const vec2& u);
inline float uniform_hemisphere_pdf() { return 0.5f * kInvPi; }

// Uniform over the cone of directions within acos(cos_theta_max) of +z.
vec3 sample_uniform_cone(const vec2& u, float cos_theta_max);
inline float uniform_cone_pdf(float cos_theta_max) {
    return 1.0f / (2.0f * kPi * (1.0f - cos_theta_max));
}

// Uniform point on a triangle as barycentrics (b0, b1); b2 = 1 - b0 - b1. The point is
// b0 * p0 + b1 * p1 + b2 * p2 and its density is 1 / area.
vec2 sample_uniform_triangle(const vec2& u);

// Veach's power heuristic (beta = 2) for nf samples of pdf f_pdf against ng of g_pdf.
inline float power_heuristic(float nf, float f_pdf, float ng, float g_pdf) {
    const float f = nf * f_pdf;
    const float g = ng * g_pdf;
    if (f == 0.0f) return 0.0f;
    // An infinite f (a delta pdf) takes the whole weight; written so that it gives 1,
    // not inf/inf = NaN.
    if (!is_finite(f * f)) return 1.0f;
    return (f * f) / (f * f + g * g);
}

// ---------------------------------------------------------------------------------------
// Piecewise-constant distributions

// A piecewise-constant density on [0,1) with n equal bins, proportional to the given
// non-negative function values (negative or non-finite values count as 0). When every
// value is 0, integral() is 0, sampling is uniform and every pdf/pmf query returns 0, so
// a caller that divides by the pdf must test it first.
class Distribution1D {
public:
    Distribution1D() = default;
    Distribution1D(const float* values, size_t n) { build(values, n); }
    explicit Distribution1D(const std::vector<float>& values) {
        build(values.data(), values.size());
    }

    // (Re)builds the tables; reuses the storage when the size does not change.
    void build(const float* values, size_t n);

    size_t size() const { return func_.size(); }
    // Integral over [0,1): mean of the values.
    float integral() const { return integral_; }
    float value(size_t i) const { return func_[i]; }

    // Continuous sample x in [0,1); *pdf is the density at x (w.r.t. dx on [0,1)) and
    // *bin the bin x falls in. O(log n).
    float sample_continuous(float u, float* pdf, uint32_t* bin = nullptr) const;
    // Discrete sample of bin i with probability pmf(i); *u_remapped is u rescaled to
    // [0,1) inside the chosen bin, a fresh uniform number for further use. O(log n).
    uint32_t sample_discrete(float u, float* pmf = nullptr, float* u_remapped = nullptr) const;

    // The probability that sample_discrete() returns bin i for a u on the grid of
    // glint's samplers (multiples of 2^-24, bits_to_unit_float): the share of the grid
    // inside [cdf[i], cdf[i + 1]), not value(i) / sum, from which it differs when a bin
    // spans few grid steps (a faint emitter among thousands, or in the top part of the
    // CDF, where floats are as coarse as the grid). Estimators that weight by the
    // probability (next-event estimation and its MIS weights) are then exact; a bin too
    // narrow to hold a grid point has probability 0 and is never chosen.
    float pmf(size_t i) const { return pmf_[i]; }
    // Density at x in [0,1) (0 outside).
    float pdf(float x) const;

    // The bin u falls in: the largest i with cdf[i] <= u (clamped to [0, n - 1]), as
    // std::upper_bound over cdf() finds it. Sampling's search, exposed for tests.
    uint32_t find_bin(float u) const;
    const std::vector<float>& cdf() const { return cdf_; }
    // Distributions with at least this many bins get a guide table: below it the full
    // bisection is at most four steps, as short as a guided one plus the cell lookup.
    static constexpr size_t kMinGuided = 16;

private:
    void build_guide();
    size_t guide_cell(float u) const {
        const size_t cells = guide_.size() - 1;
        return std::min(cells - 1, static_cast<size_t>(u * static_cast<float>(cells)));
    }

    std::vector<float> func_;
    std::vector<float> cdf_;  // size n + 1, cdf_[0] = 0, cdf_[n] = 1
    std::vector<float> pmf_;  // size n, see pmf()
    // Guide table (Chen and Ruan's 'guide table' method for discrete inversion): for u
    // in guide_cell k, the bin search only needs cdf_ entries guide_[k] .. guide_[k + 1].
    // g + 1 entries for g = min(n, 2^20) cells (the cap bounds the table at 4 MiB; past
    // it a cell spans a few bins, still a short search); empty below kMinGuided bins.
    std::vector<uint32_t> guide_;
    float integral_ = 0.0f;
};

// A piecewise-constant density on [0,1)^2 over an nu x nv grid of values stored row by
// row (row v, column u, index v * nu + u). Sampling picks a row from the marginal and a
// column from that row's conditional distribution: O(log nv + nu / 16).
class Distribution2D {
public:
    Distribution2D() = default;
    Distribution2D(const float* values, int nu, int nv) { build(values, nu, nv); }

    void build(const float* values, int nu, int nv);

    int width() const { return nu_; }
    int height() const { return nv_; }
    float integral() const { return marginal_.integral(); }

    // Sample p in [0,1)^2 with density *pdf with respect to area on the unit square;
    // *pdf = 0 when the function is zero everywhere.
    vec2 sample_continuous(const vec2& u, float* pdf, uint32_t* column = nullptr,
                           uint32_t* row = nullptr) const;
    // sample_continuous(u)'s point, column and row without its density, which needs
    // one more table read. True when the chosen cell has positive width in both CDFs,
    // which holds for every u in [0,1)^2 unless the function is zero everywhere; false
    // for u outside [0,1)^2 (NaN included). The density itself can still round to 0
    // where the function spans more than the float range (values 1e-38 beside 1e10).
    bool sample_point(const vec2& u, vec2* p, uint32_t* column, uint32_t* row) const;
    float pdf(const vec2& p) const;

private:
    // The column inside `row` for u: the largest i with cdf[i] <= u, clamped to
    // [0, nu - 1] (std::upper_bound's answer minus one), and the row's CDF.
    uint32_t find_column(uint32_t row, float u, const float** cdf) const;
    // The (clamped) function value of one cell.
    float value(size_t row, size_t column) const {
        return values_[row * static_cast<size_t>(nu_) + column];
    }

    int nu_ = 0;
    int nv_ = 0;
    // Each row's CDF (Distribution1D's: nu + 1 entries from 0 to 1) at row_cdf_[row *
    // stride_], padded to whole cache lines of kLine floats with 2 (above every u).
    // A row is chosen at random for every sample, so its search is a cache miss: a
    // bisection (or a guide table, then the CDF, then the value) was a chain of
    // dependent misses. Instead `heads_` holds, per row, the first entry of each of
    // its CDF lines after the first (padded with 2 as well; 1 line per row for a 1k
    // map's 256 x 128 cells, 8 KiB for all rows): counting the heads <= u names the
    // CDF line, counting inside it the column. One read of the row's CDF, and no
    // data-dependent branches.
    static constexpr size_t kLine = 16;
    size_t stride_ = 0;        // floats per row in row_cdf_, a multiple of kLine
    size_t heads_stride_ = 0;  // floats per row in heads_, a multiple of kLine (or 0)
    std::vector<float, AlignedAllocator<float, 64>> row_cdf_;
    std::vector<float, AlignedAllocator<float, 64>> heads_;
    std::vector<float> values_;         // nv x nu, clamped to >= 0 as Distribution1D does
    std::vector<float> row_integral_;   // nv: the mean of each row's values
    Distribution1D marginal_;
};

// std::upper_bound over a sorted float array (the index of the first element greater
// than u, n if none), without data-dependent branches: sampling searches CDFs with
// random u, where each branch of the usual bisection is a coin flip the CPU mispredicts
// half the time. The loop length depends only on n. Same predicate as upper_bound
// (!(u < x)), so the same index for every u, NaN included.
inline size_t upper_bound_index(const float* a, size_t n, float u) {
    if (n == 0) return 0;
    const float* base = a;
    while (n > 1) {
        const size_t half = n / 2;
        base = !(u < base[half]) ? base + half : base;
        n -= half;
    }
    return static_cast<size_t>(base - a) + (!(u < *base) ? 1u : 0u);
}

// ---------------------------------------------------------------------------------------
// Low-discrepancy per-pixel sampler

namespace sampling_detail {

constexpr uint32_t reverse_bits(uint32_t x) {
    x = ((x & 0x55555555u) << 1) | ((x >> 1) & 0x55555555u);
    x = ((x & 0x33333333u) << 2) | ((x >> 2) & 0x33333333u);
    x = ((x & 0x0f0f0f0fu) << 4) | ((x >> 4) & 0x0f0f0f0fu);
    x = ((x & 0x00ff00ffu) << 8) | ((x >> 8) & 0x00ff00ffu);
    return (x << 16) | (x >> 16);
}

// Burley 2020, section 3: a hash in which every output bit depends only on the input
// bits at or below it (additions and multiplications by even constants only carry
// upwards), so on bit-reversed values it acts as a nested uniform (Owen) scramble.
inline uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// The second Sobol dimension is linear over GF(2) in the index bits: the XOR of the
// direction numbers v_k of the set bits k, with v_0 = 2^31 and v_k = v_{k-1} xor
// (v_{k-1} >> 1) (primitive polynomial x + 1; Pascal's triangle mod 2). Tabulating
// that XOR for every value of each index byte turns 32 dependent steps into four
// loads (4 KiB, built at compile time). Scrambled indices use all 32 bits, so the
// loop this replaces always ran its full length.
struct Sobol1Tables {
    uint32_t byte[4][256];
    // reverse_bits() of each entry: bit reversal is linear over GF(2) as well, so the
    // XOR of reversed entries is the reversed dimension, which the scramble consumes.
    uint32_t reversed[4][256];
};
constexpr Sobol1Tables make_sobol1_tables() {
    Sobol1Tables t{};
    uint32_t v[32] = {};
    v[0] = 1u << 31;
    for (int k = 1; k < 32; ++k) v[k] = v[k - 1] ^ (v[k - 1] >> 1);
    for (int b = 0; b < 4; ++b)
        for (uint32_t value = 0; value < 256; ++value) {
            uint32_t x = 0;
            for (int i = 0; i < 8; ++i)
                if (value & (1u << i)) x ^= v[8 * b + i];
            t.byte[b][value] = x;
            t.reversed[b][value] = reverse_bits(x);
        }
    return t;
}
inline constexpr Sobol1Tables kSobol1 = make_sobol1_tables();

}  // namespace sampling_detail

// Hash-based Owen scrambling of the bits of x (Burley 2020, "Practical Hash-based Owen
// Scrambling", JCGT 9(4), section 3): reverse the bits, apply the Laine-Karras style
// hash (each bit only depends on lower bits), reverse back.
inline uint32_t nested_uniform_scramble(uint32_t x, uint32_t seed) {
    using namespace sampling_detail;
    return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

// The first two dimensions of the Sobol sequence as 32-bit fixed-point numbers.
// Dimension 0 is van der Corput (bit reversal).
inline uint32_t sobol_dimension0(uint32_t index) {
    return sampling_detail::reverse_bits(index);
}
inline uint32_t sobol_dimension1(uint32_t index) {
    const auto& t = sampling_detail::kSobol1.byte;
    return t[0][index & 0xffu] ^ t[1][(index >> 8) & 0xffu] ^ t[2][(index >> 16) & 0xffu] ^
           t[3][index >> 24];
}
// reverse_bits(sobol_dimension1(index)).
inline uint32_t sobol_dimension1_reversed(uint32_t index) {
    const auto& t = sampling_detail::kSobol1.reversed;
    return t[0][index & 0xffu] ^ t[1][(index >> 8) & 0xffu] ^ t[2][(index >> 16) & 0xffu] ^
           t[3][index >> 24];
}

// Deterministic low-discrepancy numbers for one camera sample.
//
// Design (Burley 2020, section 4, "shuffled and scrambled Sobol", padded 2D): every call
// consumes one "dimension" d. A 2D request draws the first two Sobol dimensions (a
// (0,2)-sequence) at a shuffled index, index' = owen(sample_index, h(pixel, seed, d)),
// and Owen-scrambles each coordinate with its own seed. The shuffle is the same for every
// sample of a pixel and dimension, so the samples 0..2^m-1 of one pixel form a (0,m,2)-net
// in each 2D pair (stratified for any power-of-two spp, good for other counts), while
// different pairs and pixels are decorrelated by the independent hashes. 1D requests use
// dimension 0 the same way. Cost: a handful of integer multiplies per number, no tables,
// no state beyond a few words, so the integrator may create one per camera sample.
//
// The code below computes exactly
//   index = nested_uniform_scramble(sample_index, s)
//   x     = nested_uniform_scramble(sobol_dimension0(index), s1)
//   y     = nested_uniform_scramble(sobol_dimension1(index), s2)
// with the bit reversals that cancel removed: the reversed sample index is kept,
// sobol_dimension0 is itself a reversal, and dimension 1 is tabulated reversed. That is
// three reversals per 2D number instead of seven (sampling_test checks the identity).
// The seeds s = hash(pixel, d), s1 = mix32(s ^ 1) and s2 = mix32(s ^ 2) depend only on
// the pixel and the dimension; PixelSeeds computes them once for all the samples of a
// pixel that share it.

// The scramble seeds of one pixel, per dimension: computed on first use and kept for
// dimensions below kCached (the integrator's first 7 bounces and most of the 8th),
// recomputed for higher ones. Shared by the PixelSamplers of one pixel on one thread;
// not thread-safe.
class PixelSeeds {
public:
    struct Dimension {
        uint32_t shuffle;  // s: the index shuffle
        uint32_t x;        // s1: scramble of the first coordinate
        uint32_t y;        // s2: scramble of the second coordinate
    };
    static constexpr uint32_t kCached = 64;

    PixelSeeds(uint32_t px, uint32_t py, uint32_t seed)
        : pixel_seed_(hash_u32(px, py, seed, 0x5ca1ab1eu)) {}

    uint32_t pixel_seed() const { return pixel_seed_; }

    static Dimension compute(uint32_t pixel_seed, uint32_t d) {
        const uint32_t s = hash_u32(pixel_seed, d);
        return {s, mix32(s ^ 0x1u), mix32(s ^ 0x2u)};
    }

    const Dimension& at(uint32_t d) {
        if (d >= kCached) {
            scratch_ = compute(pixel_seed_, d);
            return scratch_;
        }
        if (!((filled_ >> d) & 1u)) {
            cache_[d] = compute(pixel_seed_, d);
            filled_ |= uint64_t{1} << d;
        }
        return cache_[d];
    }

private:
    uint32_t pixel_seed_;
    uint64_t filled_ = 0;  // bit d: cache_[d] holds dimension d
    Dimension cache_[kCached];
    Dimension scratch_{};
};

class PixelSampler {
public:
    PixelSampler() = default;  // a placeholder to assign a real sampler to
    PixelSampler(uint32_t px, uint32_t py, uint32_t sample_index, uint32_t seed)
        : pixel_seed_(hash_u32(px, py, seed, 0x5ca1ab1eu)),
          reversed_index_(sampling_detail::reverse_bits(sample_index)) {}
    // The same numbers, with the pixel's seeds taken from `seeds` (which must outlive
    // the sampler) instead of hashed for every number.
    PixelSampler(PixelSeeds& seeds, uint32_t sample_index)
        : seeds_(&seeds),
          pixel_seed_(seeds.pixel_seed()),
          reversed_index_(sampling_detail::reverse_bits(sample_index)) {}

    float next_1d() {
        using namespace sampling_detail;
        const PixelSeeds::Dimension s = seeds(dimension_++);
        const uint32_t index =
            reverse_bits(laine_karras_permutation(reversed_index_, s.shuffle));
        const uint32_t x = reverse_bits(laine_karras_permutation(index, s.x));
        return bits_to_unit_float(x);
    }
    vec2 next_2d() {
        using namespace sampling_detail;
        const PixelSeeds::Dimension s = seeds(dimension_++);
        const uint32_t index =
            reverse_bits(laine_karras_permutation(reversed_index_, s.shuffle));
        const uint32_t x = reverse_bits(laine_karras_permutation(index, s.x));
        const uint32_t y =
            reverse_bits(laine_karras_permutation(sobol_dimension1_reversed(index), s.y));
        return vec2(bits_to_unit_float(x), bits_to_unit_float(y));
    }

    // Consumes one dimension without computing its number (a 1D or 2D request that is
    // not needed), so that the numbers after it stay the same.
    void skip() { ++dimension_; }

    // Skip to a given dimension (e.g. a fixed dimension per bounce so that a path's
    // alpha-test decisions do not shift the later numbers).
    void set_dimension(uint32_t d) { dimension_ = d; }
    uint32_t dimension() const { return dimension_; }

private:
    PixelSeeds::Dimension seeds(uint32_t d) const {
        return seeds_ ? seeds_->at(d) : PixelSeeds::compute(pixel_seed_, d);
    }

    PixelSeeds* seeds_ = nullptr;  // null: hash the seeds for every number
    uint32_t pixel_seed_ = 0;
    uint32_t reversed_index_ = 0;  // reverse_bits(sample index)
    uint32_t dimension_ = 0;
};

}  // namespace glint
