// Tests of src/core/rng.h and sampling.h: PCG32 reference values, warps (moments with
// closed forms), 1D/2D piecewise-constant distributions and the Owen-scrambled Sobol
// pixel sampler (determinism and (0,m,2)-net stratification).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/rng.h"
#include "core/sampling.h"

namespace glint {
namespace {

TEST(Pcg32, MatchesReferenceSequence) {
    // pcg32-demo of the PCG reference (pcg32_srandom_r(&rng, 42, 54)) prints these.
    Pcg32 rng(42u, 54u);
    const uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u,
                                 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
    for (uint32_t e : expected) EXPECT_EQ(rng.next_u32(), e);
}

TEST(Pcg32, FloatsInUnitInterval) {
    Pcg32 rng(7u);
    double sum = 0.0;
    constexpr int kN = 100000;
    for (int i = 0; i < kN; ++i) {
        const float f = rng.next_float();
        ASSERT_GE(f, 0.0f);
        ASSERT_LT(f, 1.0f);
        sum += f;
    }
    // Mean of U(0,1): 0.5 with standard error 1/sqrt(12 N) ~ 9e-4; 5 sigma.
    EXPECT_NEAR(sum / kN, 0.5, 5e-3);
}

TEST(Hash, DistinctInputsGiveDistinctOutputs) {
    std::set<uint32_t> seen;
    for (uint32_t x = 0; x < 64; ++x)
        for (uint32_t y = 0; y < 64; ++y) seen.insert(hash_u32(x, y, 1));
    // 4096 values in 2^32: a collision has probability ~0.002.
    EXPECT_GE(seen.size(), 4095u);
    EXPECT_NE(hash_u32(1, 2), hash_u32(2, 1));
    EXPECT_EQ(bits_to_unit_float(0xffffffffu) < 1.0f, true);
}

TEST(Warps, CosineHemisphereMoments) {
    Pcg32 rng(1);
    constexpr int kN = 200000;
    double mean_z = 0.0;
    for (int i = 0; i < kN; ++i) {
        const vec3 d = sample_cosine_hemisphere(vec2(rng.next_float(), rng.next_float()));
        ASSERT_NEAR(glm::length(d), 1.0f, 1e-5f);
        ASSERT_GE(d.z, 0.0f);
        mean_z += d.z;
    }
    // E[cos] under cos/pi: integral of cos^2 / pi over the hemisphere = 2/3.
    // Var(cos) = 1/2 - 4/9; standard error ~5e-4; 5 sigma -> 3e-3.
    EXPECT_NEAR(mean_z / kN, 2.0 / 3.0, 3e-3);
    EXPECT_FLOAT_EQ(cosine_hemisphere_pdf(1.0f), kInvPi);
    EXPECT_EQ(cosine_hemisphere_pdf(-0.1f), 0.0f);
}

TEST(Warps, UniformSphereAndConeMoments) {
    Pcg32 rng(2);
    constexpr int kN = 200000;
    double z2 = 0.0, cone_z = 0.0;
    const float cos_max = 0.8f;
    for (int i = 0; i < kN; ++i) {
        const vec2 u(rng.next_float(), rng.next_float());
        const vec3 s = sample_uniform_sphere(u);
        ASSERT_NEAR(glm::length(s), 1.0f, 1e-5f);
        z2 += s.z * s.z;
        const vec3 c = sample_uniform_cone(u, cos_max);
        ASSERT_GE(c.z, cos_max - 1e-6f);
        cone_z += c.z;
    }
    EXPECT_NEAR(z2 / kN, 1.0 / 3.0, 3e-3);            // E[z^2] = 1/3 on the sphere
    EXPECT_NEAR(cone_z / kN, (1.0 + cos_max) / 2.0, 1e-3);  // z uniform in [cos_max, 1]
    EXPECT_FLOAT_EQ(uniform_cone_pdf(cos_max), 1.0f / (2.0f * kPi * 0.2f));
}

TEST(Warps, DiskAndTriangle) {
    Pcg32 rng(3);
    constexpr int kN = 200000;
    double r2 = 0.0, b0 = 0.0, b1 = 0.0;
    for (int i = 0; i < kN; ++i) {
        const vec2 u(rng.next_float(), rng.next_float());
        const vec2 d = sample_uniform_disk_concentric(u);
        ASSERT_LE(glm::dot(d, d), 1.0f + 1e-6f);
        r2 += glm::dot(d, d);
        const vec2 b = sample_uniform_triangle(u);
        ASSERT_GE(b.x, 0.0f);
        ASSERT_GE(b.y, 0.0f);
        ASSERT_LE(b.x + b.y, 1.0f + 1e-6f);
        b0 += b.x;
        b1 += b.y;
    }
    EXPECT_NEAR(r2 / kN, 0.5, 3e-3);  // E[r^2] = 1/2 for the uniform unit disk
    EXPECT_NEAR(b0 / kN, 1.0 / 3.0, 3e-3);  // centroid
    EXPECT_NEAR(b1 / kN, 1.0 / 3.0, 3e-3);
}

TEST(Mis, PowerHeuristic) {
    EXPECT_FLOAT_EQ(power_heuristic(1, 1.0f, 1, 1.0f), 0.5f);
    EXPECT_FLOAT_EQ(power_heuristic(1, 3.0f, 1, 1.0f), 0.9f);
    EXPECT_FLOAT_EQ(power_heuristic(1, 0.0f, 1, 1.0f), 0.0f);
    EXPECT_FLOAT_EQ(power_heuristic(1, INFINITY, 1, 1.0f), 1.0f);
}

TEST(Distribution1D, PmfPdfAndSampling) {
    const std::vector<float> f = {1.0f, 2.0f, 0.0f, 4.0f, 3.0f};
    Distribution1D d(f);
    EXPECT_FLOAT_EQ(d.integral(), 2.0f);  // mean of the values
    EXPECT_FLOAT_EQ(d.pmf(0), 0.1f);
    EXPECT_FLOAT_EQ(d.pmf(3), 0.4f);
    EXPECT_FLOAT_EQ(d.pmf(2), 0.0f);
    // cdf = 0, .1, .3, .3, .7, 1
    EXPECT_EQ(d.sample_discrete(0.05f), 0u);
    EXPECT_EQ(d.sample_discrete(0.299f), 1u);
    EXPECT_EQ(d.sample_discrete(0.3f), 3u);  // the empty bin 2 is never chosen
    float um = 0.0f;
    EXPECT_EQ(d.sample_discrete(0.5f, nullptr, &um), 3u);
    EXPECT_NEAR(um, 0.5f, 1e-6f);
    float pdf = 0.0f;
    uint32_t bin = 0;
    const float x = d.sample_continuous(0.5f, &pdf, &bin);
    EXPECT_EQ(bin, 3u);
    EXPECT_NEAR(x, 0.7f, 1e-6f);  // halfway through bin 3 = [0.6, 0.8)
    EXPECT_FLOAT_EQ(pdf, 2.0f);   // 4 / 2
    EXPECT_FLOAT_EQ(d.pdf(x), pdf);

    // Empirical frequencies follow the pmf (5 sigma of a binomial).
    Pcg32 rng(4);
    std::vector<int> counts(f.size(), 0);
    constexpr int kN = 100000;
    for (int i = 0; i < kN; ++i) counts[d.sample_discrete(rng.next_float())]++;
    for (size_t i = 0; i < f.size(); ++i) {
        const double p = d.pmf(i);
        EXPECT_NEAR(counts[i], kN * p, 5.0 * std::sqrt(kN * p * (1 - p)) + 1e-9);
    }
}

// pmf(i) is the probability with which sample_discrete returns i for the numbers glint's
// samplers make (every multiple of 2^-24 in [0, 1) equally likely), exactly: next-event
// estimation divides by it and MIS weighs by it. Bins that hold few grid points are the
// hard case: thousands of faint emitters beside one dominant light, with the dominant
// one first (the faint ones in the top part of the CDF, where floats are as coarse as
// the grid) or last, and bins too narrow for any grid point.
TEST(Distribution1D, PmfIsTheProbabilityOnTheSamplersGrid) {
    constexpr uint32_t kGrid = 1u << 24;
    std::vector<float> faint(3000);
    Pcg32 rng(12);
    for (float& v : faint) v = 1e-9f + 2e-6f * rng.next_float();
    std::vector<float> first = {1.0f}, last = faint;
    first.insert(first.end(), faint.begin(), faint.end());
    last.push_back(1.0f);
    last.insert(last.begin() + 7, 0.0f);  // a bin of zero weight among them
    for (const std::vector<float>* values : {&first, &last}) {
        const Distribution1D d(*values);
        std::vector<uint32_t> counts(values->size(), 0), first_k(values->size(), 0);
        for (uint32_t k = 0; k < kGrid; ++k) {
            const uint32_t i = d.find_bin(static_cast<float>(k) * 0x1p-24f);
            if (counts[i]++ == 0) first_k[i] = k;
        }
        int never = 0;
        double total = 0.0;
        for (size_t i = 0; i < values->size(); ++i) {
            ASSERT_EQ(d.pmf(i), static_cast<float>(counts[i]) * 0x1p-24f) << i;
            float pmf = -1.0f;
            if (counts[i] > 0) {
                // sample_discrete reports the same probability for the bin it returns.
                EXPECT_EQ(d.sample_discrete(static_cast<float>(first_k[i]) * 0x1p-24f, &pmf), i);
                EXPECT_EQ(pmf, d.pmf(i));
            }
            never += counts[i] == 0 && (*values)[i] > 0.0f;
            total += d.pmf(i);
        }
        EXPECT_EQ(total, 1.0);
        // The faint bins hold 0 to about 34 grid points each beside the dominant one:
        // some hold none, which value(i) / sum would have given a probability.
        EXPECT_GT(never, 0);
    }
}

TEST(Distribution1D, AllZeroAndNonFinite) {
    const std::vector<float> z = {0.0f, -1.0f, NAN};
    Distribution1D d(z);
    EXPECT_EQ(d.integral(), 0.0f);
    float pdf = 1.0f;
    const float x = d.sample_continuous(0.4f, &pdf);
    EXPECT_EQ(pdf, 0.0f);
    EXPECT_GE(x, 0.0f);
    EXPECT_LT(x, 1.0f);
    EXPECT_EQ(d.pmf(0), 0.0f);
}

TEST(Distribution2D, PdfNormalisedAndSamplesMatch) {
    constexpr int kNu = 7, kNv = 5;
    std::vector<float> f(kNu * kNv);
    for (int y = 0; y < kNv; ++y)
        for (int x = 0; x < kNu; ++x) f[y * kNu + x] = static_cast<float>((x + 1) * (y % 3));
    Distribution2D d(f.data(), kNu, kNv);
    double total = 0.0;
    for (float v : f) total += v;
    // Integral over the unit square = mean of the values.
    EXPECT_NEAR(d.integral(), total / (kNu * kNv), 1e-5);
    Pcg32 rng(5);
    std::vector<int> counts(f.size(), 0);
    constexpr int kN = 200000;
    for (int i = 0; i < kN; ++i) {
        float pdf = 0.0f;
        const vec2 p = d.sample_continuous(vec2(rng.next_float(), rng.next_float()), &pdf);
        ASSERT_GE(p.x, 0.0f);
        ASSERT_LT(p.x, 1.0f);
        ASSERT_LT(p.y, 1.0f);
        ASSERT_NEAR(pdf, d.pdf(p), 1e-4f * pdf);
        const int cx = std::min(static_cast<int>(p.x * kNu), kNu - 1);
        const int cy = std::min(static_cast<int>(p.y * kNv), kNv - 1);
        ASSERT_GT(f[cy * kNu + cx], 0.0f);  // never in a zero cell
        counts[cy * kNu + cx]++;
    }
    for (size_t i = 0; i < f.size(); ++i) {
        const double p = f[i] / total;
        EXPECT_NEAR(counts[i], kN * p, 5.0 * std::sqrt(kN * p * (1 - p)) + 1e-9);
    }
}

// The bits of f, so that NaNs compare equal when they are the same NaN.
uint32_t float_bits(float f) {
    uint32_t bits = 0;
    std::memcpy(&bits, &f, sizeof(bits));
    return bits;
}

// Each row's column is found by counting CDF entries in whole cache lines (the row's
// line heads, then one line); the samples must be the ones a bisection of the same row
// CDF gives (the CDF built as Distribution2D always built it: double running sums times
// 1 / sum, the last entry 1), bit for bit, including rows of zeros (uniform) and rows
// with a single non-zero value, for widths below one line, at a line's size, between
// lines and over several lines of heads; sample_point() gives the same point, column
// and row without the density.
TEST(Distribution2D, CountedRowsGiveTheBisectionsSamples) {
    for (const int kNu : {7, 15, 16, 255, 256, 700}) {
    SCOPED_TRACE("width " + std::to_string(kNu));
    constexpr int kNv = 9;
    std::vector<float> f(static_cast<size_t>(kNu) * kNv, 0.0f);
    Pcg32 fill(21);
    for (int y = 0; y < kNv; ++y)
        for (int x = 0; x < kNu; ++x) {
            float v = 0.0f;
            if (y == 3) v = 0.0f;                                // all zero
            else if (y == 5) v = x == kNu / 3 ? 4.0f : 0.0f;     // one texel
            else v = fill.next_float() < 0.3f ? 0.0f : std::pow(fill.next_float(), 4.0f);
            f[y * kNu + x] = v;
        }
    const Distribution2D d(f.data(), kNu, kNv);
    std::vector<float> row_integral(kNv);
    std::vector<std::vector<float>> cdfs(kNv, std::vector<float>(kNu + 1));
    for (int y = 0; y < kNv; ++y) {
        std::vector<float>& cdf = cdfs[y];
        double sum = 0.0;
        for (int x = 0; x < kNu; ++x) sum += f[y * kNu + x];
        cdf[0] = 0.0f;
        double run = 0.0;
        for (int x = 0; x < kNu; ++x) {
            run += f[y * kNu + x];
            cdf[x + 1] = sum > 0.0 ? static_cast<float>(run * (1.0 / sum))
                                   : static_cast<float>(static_cast<double>(x + 1) / kNu);
        }
        cdf[kNu] = 1.0f;
        row_integral[y] = static_cast<float>(sum / kNu);
    }
    const Distribution1D marginal(row_integral);
    // u.x outside [0, 1) (never from glint's samplers): the same answers, NaN included,
    // and no sample from sample_point().
    const float specials[] = {std::nanf(""), -1.0f, -0.0f, 1.0f, 1.5f, 2.0f, 3.0f,
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
    Pcg32 rng(8);
    for (int i = 0; i < 100000 + 9 * 16; ++i) {
        // Every 16th u is a CDF entry itself, the boundary a search must get right.
        vec2 u(rng.next_float(), rng.next_float());
        float pdf_v = 0.0f;
        uint32_t row = 0;
        const float v = marginal.sample_continuous(u.y, &pdf_v, &row);
        const std::vector<float>& cdf = cdfs[row];
        if (i % 16 == 0) u.x = cdf[rng.next_u32() % static_cast<uint32_t>(kNu)];
        if (i >= 100000) u.x = specials[(i - 100000) / 16];
        float pdf = 0.0f;
        uint32_t column_out = 0, row_out = 0;
        const vec2 p = d.sample_continuous(u, &pdf, &column_out, &row_out);
        const size_t end = upper_bound_index(cdf.data(), cdf.size(), u.x);
        const size_t col = std::min<size_t>(end > 0 ? end - 1 : 0, kNu - 1);
        const float width = cdf[col + 1] - cdf[col];
        const float du =
            std::clamp(width > 0.0f ? (u.x - cdf[col]) / width : 0.0f, 0.0f, kOneMinusEpsilon);
        const float x = std::min((static_cast<float>(col) + du) / static_cast<float>(kNu),
                                 kOneMinusEpsilon);
        const float ri = row_integral[row];
        const float pdf_u = ri > 0.0f ? f[row * kNu + col] / ri : 0.0f;
        // Bit patterns: a NaN point must be the same NaN.
        ASSERT_EQ(float_bits(p.x), float_bits(x)) << u.x << " " << u.y;
        ASSERT_EQ(p.y, v);
        ASSERT_EQ(pdf, pdf_v * pdf_u);
        ASSERT_EQ(column_out, col);
        ASSERT_EQ(row_out, row);
        vec2 q(-1.0f);
        uint32_t qc = 0, qr = 0;
        const bool positive = d.sample_point(u, &q, &qc, &qr);
        ASSERT_EQ(float_bits(q.x), float_bits(p.x));
        ASSERT_EQ(q.y, p.y);
        ASSERT_EQ(qc, col);
        ASSERT_EQ(qr, row);
        const bool inside = u.x >= 0.0f && u.x < 1.0f;  // -0 is inside
        ASSERT_EQ(positive, inside && pdf > 0.0f) << u.x;
    }
    }
}

TEST(Sobol, OwenScrambleIsNestedPermutation) {
    // The top k output bits depend only on the top k input bits and, for fixed
    // lower-level choices, form a permutation: the 256 values i << 24 map to 256
    // distinct top bytes.
    for (uint32_t seed : {0u, 1u, 0xdeadbeefu}) {
        std::set<uint32_t> tops;
        for (uint32_t i = 0; i < 256; ++i)
            tops.insert(nested_uniform_scramble(i << 24, seed) >> 24);
        EXPECT_EQ(tops.size(), 256u);
        const uint32_t a = nested_uniform_scramble(0x12345678u, seed) >> 24;
        const uint32_t b = nested_uniform_scramble(0x12ffffffu, seed) >> 24;
        EXPECT_EQ(a, b);
    }
    // Second Sobol dimension in natural (not Gray-code) index order, from its direction
    // numbers 1/2, 3/4, 5/8 worked by hand.
    const double expected[] = {0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
    for (uint32_t i = 0; i < 8; ++i)
        EXPECT_DOUBLE_EQ(sobol_dimension1(i) * 0x1p-32, expected[i]) << i;
}

// The branch-free search must return std::upper_bound's index for every array length,
// runs of equal values (zero-width CDF bins), values on, between and beyond the
// entries, and NaN.
TEST(UpperBoundIndex, MatchesStdUpperBound) {
    Pcg32 rng(7);
    for (size_t n = 0; n <= 70; ++n) {
        std::vector<float> a(n);
        float acc = 0.0f;
        for (size_t i = 0; i < n; ++i) {
            if (rng.next_float() < 0.7f) acc += rng.next_float();  // 30%: repeat the value
            a[i] = acc;
        }
        std::vector<float> queries = {-1.0f, 0.0f, acc, acc + 1.0f, std::nanf("")};
        for (const float v : a) queries.push_back(v);
        for (int k = 0; k < 50; ++k) queries.push_back(rng.next_float() * (acc + 0.5f));
        for (const float u : queries) {
            const auto expected =
                static_cast<size_t>(std::upper_bound(a.begin(), a.end(), u) - a.begin());
            ASSERT_EQ(upper_bound_index(a.data(), n, u), expected) << "n " << n << " u " << u;
        }
    }
}

// PixelSampler drops the bit reversals that cancel; its numbers must be exactly those of
// the documented composition of scrambles, for every dimension and sample index.
TEST(PixelSampler, EqualsTheComposedScrambles) {
    for (uint32_t sample : {0u, 1u, 7u, 63u, 64u, 1000u, 65535u, 0xfffffffeu}) {
        PixelSampler sampler(17, 230, sample, 42);
        const uint32_t pixel_seed = hash_u32(17u, 230u, 42u, 0x5ca1ab1eu);
        for (uint32_t d = 0; d < 40; ++d) {
            const uint32_t s = hash_u32(pixel_seed, d);
            const uint32_t index = nested_uniform_scramble(sample, s);
            const uint32_t x = nested_uniform_scramble(sobol_dimension0(index), mix32(s ^ 0x1u));
            const uint32_t y = nested_uniform_scramble(sobol_dimension1(index), mix32(s ^ 0x2u));
            if (d % 3 == 0) {
                ASSERT_EQ(sampler.next_1d(), bits_to_unit_float(x)) << sample << " " << d;
            } else {
                const vec2 u = sampler.next_2d();
                ASSERT_EQ(u.x, bits_to_unit_float(x)) << sample << " " << d;
                ASSERT_EQ(u.y, bits_to_unit_float(y)) << sample << " " << d;
            }
        }
    }
}

// The guide table only narrows the search: find_bin must return what std::upper_bound
// over the whole CDF gives, for u on and next to every CDF entry and guide-cell edge,
// for spiky, sparse (zero bins), uniform and all-zero functions of many sizes, and for
// a first bin that holds most of the mass (an environment beside faint emitters, which
// find_bin answers before the guide table) or none of it.
TEST(Distribution1D, GuidedSearchEqualsFullSearch) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    for (size_t n : {size_t{1}, size_t{15}, size_t{16}, size_t{17}, size_t{100}, size_t{1000},
                     size_t{15452}}) {
        for (int kind = 0; kind < 6; ++kind) {
            std::vector<float> f(n);
            for (size_t i = 0; i < n; ++i) {
                const float r = value(rng);
                f[i] = kind == 0 ? r * r * r * r                     // spiky
                       : kind == 1 ? (r < 0.7f ? 0.0f : r)           // sparse
                       : kind == 2 ? 1.0f                            // uniform
                       : kind == 3 ? 0.0f                            // all zero
                                   : r;
            }
            if (kind == 0 && n > 2) f[n / 2] = 1e6f;  // one emitter holding most power
            if (kind == 4) f[0] = 1e5f;               // the environment holding most
            if (kind == 5) f[0] = 0.0f;               // a first bin of no weight
            const Distribution1D d(f);
            const std::vector<float>& cdf = d.cdf();
            auto reference = [&](float u) {
                const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
                const auto i = static_cast<size_t>(
                    std::max<std::ptrdiff_t>(0, (it - cdf.begin()) - 1));
                return static_cast<uint32_t>(std::min(i, n - 1));
            };
            std::vector<float> us;
            for (float c : cdf)
                for (float u : {c, std::nextafter(c, 0.0f), std::nextafter(c, 1.0f)})
                    if (u >= 0.0f && u < 1.0f) us.push_back(u);
            const size_t cells = std::min<size_t>(n, size_t{1} << 20);
            for (size_t k = 0; k <= cells; ++k) {
                const float edge = static_cast<float>(k) / static_cast<float>(cells);
                for (float u : {edge, std::nextafter(edge, 0.0f), std::nextafter(edge, 1.0f)})
                    if (u >= 0.0f && u < 1.0f) us.push_back(u);
            }
            for (int i = 0; i < 2000; ++i) us.push_back(value(rng) * 0x1.fffffep-1f);
            for (float u : us)
                ASSERT_EQ(d.find_bin(u), reference(u)) << "n " << n << " kind " << kind
                                                       << " u " << u;
        }
    }
}

// Past 2^20 bins the guide has fewer cells than bins; u outside [0, 1) (or NaN) takes
// the full search; rebuilding an object smaller (or below kMinGuided) drops the old
// guide. All must still give std::upper_bound's bin.
TEST(Distribution1D, GuidedSearchEdgeCases) {
    auto reference = [](const Distribution1D& d, float u) {
        const std::vector<float>& cdf = d.cdf();
        const auto it = std::upper_bound(cdf.begin(), cdf.end(), u);
        const auto i = static_cast<size_t>(std::max<std::ptrdiff_t>(0, (it - cdf.begin()) - 1));
        return static_cast<uint32_t>(std::min(i, d.size() - 1));
    };
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> value(0.0f, 1.0f);
    std::vector<float> f((size_t{1} << 20) + 3);
    for (float& v : f) v = value(rng) < 0.5f ? 0.0f : value(rng);
    Distribution1D d(f);
    const float specials[] = {std::nanf(""), -0.0f, -1.0f, 1.0f, 1.5f,
                              std::numeric_limits<float>::infinity(), 0x1.fffffep-1f, 0.0f};
    for (float u : specials) EXPECT_EQ(d.find_bin(u), reference(d, u)) << u;
    for (int i = 0; i < 20000; ++i) {
        const float u = value(rng) * 0x1.fffffep-1f;
        ASSERT_EQ(d.find_bin(u), reference(d, u)) << u;
    }
    for (size_t n : {size_t{1000}, size_t{10}}) {
        std::vector<float> g(n);
        for (float& v : g) v = value(rng);
        d.build(g.data(), g.size());
        for (float u : specials) EXPECT_EQ(d.find_bin(u), reference(d, u)) << n << " " << u;
        for (int i = 0; i < 5000; ++i) {
            const float u = value(rng) * 0x1.fffffep-1f;
            ASSERT_EQ(d.find_bin(u), reference(d, u)) << n << " " << u;
        }
    }
}

// Samplers sharing one pixel's PixelSeeds (as the integrator's camera batches do) give
// exactly the numbers of standalone samplers, whatever order they draw in, with
// set_dimension jumps and dimensions past the cached ones.
TEST(PixelSampler, SharedPixelSeedsGiveTheSameNumbers) {
    for (uint32_t seed : {0u, 42u}) {
        PixelSeeds seeds(17, 230, seed);
        std::vector<PixelSampler> shared, alone;
        for (uint32_t sample = 0; sample < 16; ++sample) {
            shared.emplace_back(seeds, sample * 3 + 5);
            alone.emplace_back(17, 230, sample * 3 + 5, seed);
        }
        for (uint32_t step = 0; step < 200; ++step) {
            const size_t i = (step * 7) % shared.size();
            if (step % 17 == 0) {
                const uint32_t d = (step * 13) % (PixelSeeds::kCached + 20);
                shared[i].set_dimension(d);
                alone[i].set_dimension(d);
            }
            if (step % 2 == 0) {
                ASSERT_EQ(shared[i].next_1d(), alone[i].next_1d()) << step;
            } else {
                const vec2 a = shared[i].next_2d(), b = alone[i].next_2d();
                ASSERT_EQ(a.x, b.x) << step;
                ASSERT_EQ(a.y, b.y) << step;
            }
            ASSERT_EQ(shared[i].dimension(), alone[i].dimension());
        }
    }
}

// Counts, for every elementary interval shape 2^-a x 2^-(m-a), how many of the n = 2^m
// points fall into each interval; a (0,m,2)-net has exactly one in each.
bool is_net(const std::vector<vec2>& pts, int m) {
    for (int a = 0; a <= m; ++a) {
        const int nx = 1 << a, ny = 1 << (m - a);
        std::vector<int> c(static_cast<size_t>(nx * ny), 0);
        for (const vec2& p : pts) {
            const int ix = static_cast<int>(p.x * static_cast<float>(nx));
            const int iy = static_cast<int>(p.y * static_cast<float>(ny));
            if (++c[static_cast<size_t>(iy * nx + ix)] > 1) return false;
        }
    }
    return true;
}

TEST(PixelSampler, DeterministicStratifiedAndDecorrelated) {
    constexpr int kM = 6;  // 64 samples per pixel
    for (uint32_t px : {0u, 17u, 511u}) {
        for (uint32_t dim = 0; dim < 5; ++dim) {
            std::vector<vec2> pts;
            for (uint32_t s = 0; s < (1u << kM); ++s) {
                PixelSampler a(px, 3, s, 42);
                PixelSampler b(px, 3, s, 42);
                a.set_dimension(dim);
                b.set_dimension(dim);
                const vec2 va = a.next_2d();
                ASSERT_EQ(va, b.next_2d());
                ASSERT_GE(va.x, 0.0f);
                ASSERT_LT(va.y, 1.0f);
                pts.push_back(va);
            }
            EXPECT_TRUE(is_net(pts, kM)) << "pixel " << px << " dim " << dim;
            // The first 16 samples alone are a (0,4,2)-net as well (progressive).
            EXPECT_TRUE(is_net(std::vector<vec2>(pts.begin(), pts.begin() + 16), 4));
        }
    }
    // 1D: 64 samples fall one per 1/64 stratum.
    std::set<int> strata;
    for (uint32_t s = 0; s < 64; ++s) {
        PixelSampler p(5, 6, s, 1);
        strata.insert(static_cast<int>(p.next_1d() * 64.0f));
    }
    EXPECT_EQ(strata.size(), 64u);
    // Different pixels, seeds and dimensions give different numbers.
    PixelSampler p0(1, 2, 0, 0), p1(2, 1, 0, 0), p2(1, 2, 0, 1);
    const vec2 a = p0.next_2d();
    EXPECT_NE(a, p1.next_2d());
    EXPECT_NE(a, p2.next_2d());
    EXPECT_NE(a, p0.next_2d());
}

TEST(PixelSampler, MeanOfManyPixelsIsUniform) {
    double sum = 0.0, sum_xy = 0.0;
    int n = 0;
    for (uint32_t y = 0; y < 64; ++y)
        for (uint32_t x = 0; x < 64; ++x) {
            PixelSampler p(x, y, 3, 9);
            const vec2 v = p.next_2d();
            sum += v.x + v.y;
            sum_xy += (v.x - 0.5) * (v.y - 0.5);
            n += 2;
        }
    EXPECT_NEAR(sum / n, 0.5, 0.01);       // 8192 values: sigma ~3e-3
    EXPECT_NEAR(sum_xy / (n / 2), 0.0, 0.006);  // no x/y correlation: sigma ~1.3e-3
}

}  // namespace
}  // namespace glint
