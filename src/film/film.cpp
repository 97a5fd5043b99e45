// Film accumulation: weighted sums per pixel for beauty and first-hit AOVs, and a
// weighted running mean/variance of luminance (West 1979, the weighted form of
// Welford's update) for adaptive sampling and noise-aware image comparison.
#include "glint/film.h"

#include <cmath>

#include "core/check.h"

namespace glint {
namespace {

// Rec. 709 relative luminance of linear RGB, the quantity whose variance is tracked.
double sample_luminance(const vec3& c) {
    return 0.2126 * double(c.x) + 0.7152 * double(c.y) + 0.0722 * double(c.z);
}

}  // namespace

Film::Film(int width, int height) : width_(width), height_(height) {
    GLINT_CHECK(width >= 0 && height >= 0);
    pixels_.resize(size_t(width) * size_t(height));
}

const Film::Pixel& Film::pixel(int x, int y) const {
    GLINT_CHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
    return pixels_[size_t(y) * size_t(width_) + size_t(x)];
}

bool Film::add_sample(int x, int y, const FilmSample& s) {
    GLINT_CHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
    if (!is_finite(s.radiance) || !is_finite(s.alpha) || !is_finite(s.weight) ||
        !(s.weight > 0.0f))
        return false;
    if (s.hit && (!is_finite(s.albedo) || !is_finite(s.normal) || !is_finite(s.depth)))
        return false;
    Pixel& p = pixels_[size_t(y) * size_t(width_) + size_t(x)];
    const double w = s.weight;
    for (int c = 0; c < 3; ++c) p.rgb[c] += w * double(s.radiance[c]);
    p.alpha += w * double(s.alpha);

    // Weighted incremental mean and M2 (West 1979): stable for millions of samples.
    const double y_lum = sample_luminance(s.radiance);
    const double new_weight = p.weight + w;
    const double delta = y_lum - p.mean_y;
    p.mean_y += delta * (w / new_weight);
    p.m2_y += w * delta * (y_lum - p.mean_y);
    p.weight = new_weight;
    ++p.count;

    if (s.hit) {
        for (int c = 0; c < 3; ++c) {
            p.albedo[c] += s.weight * s.albedo[c];
            p.normal[c] += s.weight * s.normal[c];
        }
        p.depth += w * double(s.depth);
        p.hit_weight += w;
    }
    return true;
}

namespace {

bool is_plus_zero(double v) { return v == 0.0 && !std::signbit(v); }

}  // namespace

void Film::add_empty_samples(int x, int y, uint32_t n) {
    GLINT_CHECK(x >= 0 && x < width_ && y >= 0 && y < height_);
    Pixel& p = pixels_[size_t(y) * size_t(width_) + size_t(x)];
    // An empty sample adds +0 to every sum, leaves a +0 mean and M2 at +0 and adds 1 to
    // the weight: exact, also n at once, while the weight is the integer sample count.
    if (is_plus_zero(p.rgb[0]) && is_plus_zero(p.rgb[1]) && is_plus_zero(p.rgb[2]) &&
        is_plus_zero(p.alpha) && is_plus_zero(p.mean_y) && is_plus_zero(p.m2_y) &&
        p.weight == double(p.count)) {
        p.weight += double(n);
        p.count += n;
        return;
    }
    for (uint32_t i = 0; i < n; ++i) add_sample(x, y, FilmSample{});
}

uint32_t Film::sample_count(int x, int y) const { return pixel(x, y).count; }

float Film::mean_luminance(int x, int y) const {
    return static_cast<float>(pixel(x, y).mean_y);
}

float Film::luminance_variance(int x, int y) const {
    const Pixel& p = pixel(x, y);
    if (p.count < 2 || p.weight <= 0.0) return 0.0f;
    // Weighted M2 / W is the biased variance; n / (n - 1) makes it unbiased for equal
    // weights (the box-filter case the renderer uses).
    const double n = p.count;
    return static_cast<float>(p.m2_y / p.weight * n / (n - 1.0));
}

float Film::variance_of_mean(int x, int y) const {
    const uint32_t n = sample_count(x, y);
    return n == 0 ? 0.0f : luminance_variance(x, y) / static_cast<float>(n);
}

FloatImage Film::to_float_image(const FilmOutputOptions& options) const {
    std::vector<std::string> names = film_channel_names();
    if (options.include_variance) {
        names.push_back("variance.Y");
        names.push_back("samples.N");
    }
    FloatImage image(width_, height_, names);
    const size_t nc = names.size();
    for (int y = 0; y < height_; ++y) {
        for (int x = 0; x < width_; ++x) {
            const Pixel& p = pixels_[size_t(y) * size_t(width_) + size_t(x)];
            float* out = &image.data[image.index(x, y, 0)];
            if (p.weight <= 0.0) continue;  // no samples: zeros
            const double inv_w = 1.0 / p.weight;
            for (int c = 0; c < 3; ++c) {
                out[c] = static_cast<float>(p.rgb[c] * inv_w);
                out[4 + c] = static_cast<float>(p.albedo[c] * inv_w);
                out[7 + c] = static_cast<float>(p.normal[c] * inv_w);
            }
            out[3] = static_cast<float>(p.alpha * inv_w);
            out[10] = p.hit_weight > 0.0 ? static_cast<float>(p.depth / p.hit_weight) : 0.0f;
            if (nc > 11) {
                out[11] = luminance_variance(x, y);
                out[12] = static_cast<float>(p.count);
            }
        }
    }
    return image;
}

}  // namespace glint
