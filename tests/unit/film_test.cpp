// Film accumulation: weighted means, coverage alpha, first-hit AOV averaging, the
// running luminance variance against the textbook formula, rejection of non-finite
// samples, and lock-free parallel tile writes giving the serial result bit for bit.
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>

#include <cmath>
#include <cstring>

#include "glint/film.h"

namespace glint {
namespace {

FilmSample grey(float v, float alpha = 1.0f) {
    FilmSample s;
    s.radiance = vec3(v);
    s.alpha = alpha;
    return s;
}

TEST(Film, ChannelLayout) {
    Film film(2, 1);
    const FloatImage image = film.to_float_image();
    EXPECT_EQ(image.channels,
              (std::vector<std::string>{"R", "G", "B", "A", "albedo.R", "albedo.G",
                                        "albedo.B", "normal.X", "normal.Y", "normal.Z",
                                        "depth.Z"}));
    FilmOutputOptions options;
    options.include_variance = true;
    const FloatImage with_var = film.to_float_image(options);
    EXPECT_EQ(with_var.find_channel("variance.Y"), 11);
    EXPECT_EQ(with_var.find_channel("samples.N"), 12);
    // No samples: every channel is 0.
    for (float v : with_var.data) EXPECT_EQ(v, 0.0f);
}

TEST(Film, BeautyIsPremultipliedMeanAndAlphaIsCoverage) {
    Film film(1, 1);
    // Two hits of radiance 1 and two misses (0 with a transparent background).
    EXPECT_TRUE(film.add_sample(0, 0, grey(1.0f, 1.0f)));
    EXPECT_TRUE(film.add_sample(0, 0, grey(1.0f, 1.0f)));
    EXPECT_TRUE(film.add_sample(0, 0, grey(0.0f, 0.0f)));
    EXPECT_TRUE(film.add_sample(0, 0, grey(0.0f, 0.0f)));
    const FloatImage image = film.to_float_image();
    EXPECT_FLOAT_EQ(image.at(0, 0, 0), 0.5f);  // premultiplied: 1 * coverage 0.5
    EXPECT_FLOAT_EQ(image.at(0, 0, 3), 0.5f);
}

TEST(Film, WeightedSamples) {
    Film film(1, 1);
    FilmSample a = grey(1.0f);
    a.weight = 3.0f;
    FilmSample b = grey(5.0f);
    b.weight = 1.0f;
    film.add_sample(0, 0, a);
    film.add_sample(0, 0, b);
    // (3 * 1 + 1 * 5) / 4 = 2.
    EXPECT_FLOAT_EQ(film.to_float_image().at(0, 0, 1), 2.0f);
}

TEST(Film, LuminanceVarianceMatchesTextbookFormula) {
    Film film(1, 1);
    // Grey samples 1, 2, 3, 4: luminance equals the grey value (weights sum to 1).
    // Mean 2.5, sum of squared deviations 5, unbiased variance 5 / 3.
    for (float v : {1.0f, 2.0f, 3.0f, 4.0f}) film.add_sample(0, 0, grey(v));
    EXPECT_EQ(film.sample_count(0, 0), 4u);
    EXPECT_NEAR(film.mean_luminance(0, 0), 2.5f, 1e-6f);
    EXPECT_NEAR(film.luminance_variance(0, 0), 5.0f / 3.0f, 1e-5f);
    EXPECT_NEAR(film.variance_of_mean(0, 0), 5.0f / 12.0f, 1e-5f);
    FilmOutputOptions options;
    options.include_variance = true;
    const FloatImage image = film.to_float_image(options);
    EXPECT_NEAR(image.at(0, 0, 11), 5.0f / 3.0f, 1e-5f);
    EXPECT_EQ(image.at(0, 0, 12), 4.0f);
}

TEST(Film, ColouredSampleVarianceUsesRec709Luminance) {
    Film film(1, 1);
    FilmSample red;
    red.radiance = vec3(1.0f, 0.0f, 0.0f);
    film.add_sample(0, 0, red);
    film.add_sample(0, 0, grey(0.0f));
    // Luminances 0.2126 and 0: mean 0.1063, unbiased variance 2 * 0.1063^2.
    EXPECT_NEAR(film.mean_luminance(0, 0), 0.1063f, 1e-6f);
    EXPECT_NEAR(film.luminance_variance(0, 0), 2.0f * 0.1063f * 0.1063f, 1e-6f);
}

TEST(Film, SingleSampleHasZeroVariance) {
    Film film(1, 1);
    film.add_sample(0, 0, grey(7.0f));
    EXPECT_EQ(film.luminance_variance(0, 0), 0.0f);
}

TEST(Film, FirstHitAovs) {
    Film film(1, 1);
    FilmSample hit = grey(1.0f);
    hit.hit = true;
    hit.albedo = vec3(0.8f, 0.4f, 0.2f);
    hit.normal = vec3(0.0f, 1.0f, 0.0f);
    hit.depth = 2.0f;
    FilmSample hit2 = hit;
    hit2.depth = 4.0f;
    film.add_sample(0, 0, hit);
    film.add_sample(0, 0, hit2);
    film.add_sample(0, 0, grey(0.0f, 0.0f));  // a miss
    film.add_sample(0, 0, grey(0.0f, 0.0f));
    const FloatImage image = film.to_float_image();
    // Albedo and normal averaged over all samples (misses count 0): half coverage.
    EXPECT_FLOAT_EQ(image.at(0, 0, image.find_channel("albedo.R")), 0.4f);
    EXPECT_FLOAT_EQ(image.at(0, 0, image.find_channel("normal.Y")), 0.5f);
    // Depth averaged over hits only.
    EXPECT_FLOAT_EQ(image.at(0, 0, image.find_channel("depth.Z")), 3.0f);
}

TEST(Film, NonFiniteSamplesAreRejected) {
    Film film(1, 1);
    EXPECT_FALSE(film.add_sample(0, 0, grey(std::nanf(""))));
    EXPECT_FALSE(film.add_sample(0, 0, grey(INFINITY)));
    FilmSample bad_weight = grey(1.0f);
    bad_weight.weight = 0.0f;
    EXPECT_FALSE(film.add_sample(0, 0, bad_weight));
    FilmSample bad_aov = grey(1.0f);
    bad_aov.hit = true;
    bad_aov.depth = NAN;
    EXPECT_FALSE(film.add_sample(0, 0, bad_aov));
    EXPECT_EQ(film.sample_count(0, 0), 0u);
    EXPECT_TRUE(film.add_sample(0, 0, grey(1.0f)));
    EXPECT_FLOAT_EQ(film.to_float_image().at(0, 0, 0), 1.0f);
}

// A deterministic sample value for pixel (x, y) and sample index s.
FilmSample synthetic(int x, int y, int s) {
    FilmSample sample;
    const float v = float((x * 7 + y * 13 + s * 5) % 17) / 4.0f;
    sample.radiance = vec3(v, 0.5f * v, 0.25f * v);
    sample.alpha = (s % 3 == 0) ? 0.0f : 1.0f;
    sample.hit = sample.alpha > 0.0f;
    sample.albedo = vec3(0.1f * float(s % 4));
    sample.normal = vec3(0.0f, 0.0f, 1.0f);
    sample.depth = 1.0f + float(s);
    return sample;
}

// add_empty_samples(n) must leave every channel and statistic exactly as n
// add_sample(FilmSample{}) calls do: on a fresh pixel, after other empty samples, and
// after a sample with radiance (where it cannot take the shortcut), in any mix.
TEST(Film, EmptySamplesAtOnceEqualOneByOne) {
    Film a(4, 1), b(4, 1);
    FilmSample lit;
    lit.radiance = vec3(0.3f, 0.7f, 0.1f);
    lit.alpha = 1.0f;
    lit.hit = true;
    lit.albedo = vec3(0.5f);
    lit.normal = vec3(0.0f, 0.0f, 1.0f);
    lit.depth = 2.0f;
    auto empties = [&](int x, uint32_t n) {
        a.add_empty_samples(x, 0, n);
        for (uint32_t i = 0; i < n; ++i) b.add_sample(x, 0, FilmSample{});
    };
    empties(0, 16);          // fresh pixel
    empties(1, 5);           // then more empties
    empties(1, 11);
    a.add_sample(2, 0, lit); // radiance first: the slow path
    b.add_sample(2, 0, lit);
    empties(2, 16);
    empties(3, 7);           // empties, radiance, empties
    a.add_sample(3, 0, lit);
    b.add_sample(3, 0, lit);
    empties(3, 9);
    FilmOutputOptions o;
    o.include_variance = true;
    const FloatImage ia = a.to_float_image(o), ib = b.to_float_image(o);
    ASSERT_EQ(ia.data.size(), ib.data.size());
    EXPECT_EQ(std::memcmp(ia.data.data(), ib.data.data(), ia.data.size() * sizeof(float)), 0);
    for (int x = 0; x < 4; ++x) {
        EXPECT_EQ(a.sample_count(x, 0), b.sample_count(x, 0));
        EXPECT_EQ(a.mean_luminance(x, 0), b.mean_luminance(x, 0));
        EXPECT_EQ(a.variance_of_mean(x, 0), b.variance_of_mean(x, 0));
    }
    EXPECT_EQ(a.sample_count(1, 0), 16u);
    EXPECT_GT(a.mean_luminance(3, 0), 0.0f);
}

TEST(Film, ParallelDisjointTilesEqualSerialBitForBit) {
    const int w = 37, h = 23, spp = 9, tile = 8;
    Film serial(w, h), parallel(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int s = 0; s < spp; ++s) serial.add_sample(x, y, synthetic(x, y, s));
    const int tiles_x = (w + tile - 1) / tile, tiles_y = (h + tile - 1) / tile;
    tbb::parallel_for(0, tiles_x * tiles_y, [&](int t) {
        const int x0 = (t % tiles_x) * tile, y0 = (t / tiles_x) * tile;
        for (int y = y0; y < std::min(y0 + tile, h); ++y)
            for (int x = x0; x < std::min(x0 + tile, w); ++x)
                for (int s = 0; s < spp; ++s) parallel.add_sample(x, y, synthetic(x, y, s));
    });
    FilmOutputOptions options;
    options.include_variance = true;
    const FloatImage a = serial.to_float_image(options);
    const FloatImage b = parallel.to_float_image(options);
    ASSERT_EQ(a.data.size(), b.data.size());
    EXPECT_EQ(std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace glint
