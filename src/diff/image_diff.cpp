// Pixel metrics between two float images: absolute errors, PSNR, and the noise-aware
// changed-pixel test with the changed region's bounding box; plus the magma-like
// heatmap used to visualise any error map.
#include "glint/image_diff.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace glint {
namespace {

std::string size_text(const FloatImage& image) {
    return std::to_string(image.width) + "x" + std::to_string(image.height);
}

// Resolves the channel pairs to compare. Fills `pairs` with (index in a, index in b).
Status match_channels(const FloatImage& a, const FloatImage& b,
                      const DiffThresholds& t, std::vector<std::pair<int, int>>& pairs,
                      std::vector<std::string>& names) {
    if (a.width != b.width || a.height != b.height)
        return Error{"image sizes differ: " + size_text(a) + " vs " + size_text(b)};
    if (a.empty()) return Error{"images are empty"};
    if (t.channels.empty()) {
        for (int c = 0; c < a.channel_count(); ++c) {
            const int cb = b.find_channel(a.channels[size_t(c)]);
            if (cb >= 0) {
                pairs.emplace_back(c, cb);
                names.push_back(a.channels[size_t(c)]);
            }
        }
        if (pairs.empty()) return Error{"the images have no channel name in common"};
    } else {
        for (const std::string& name : t.channels) {
            const int ca = a.find_channel(name);
            const int cb = b.find_channel(name);
            if (ca < 0 || cb < 0)
                return Error{"channel \"" + name + "\" is missing from the " +
                             std::string(ca < 0 ? "first" : "second") + " image"};
            pairs.emplace_back(ca, cb);
            names.push_back(name);
        }
    }
    return Status::success();
}

struct NoiseChannels {
    const FloatImage* image = nullptr;
    int var = -1;
    int count = -1;
};

Status resolve_noise(const NoiseImage& noise, const FloatImage& like, const char* which,
                     NoiseChannels& out) {
    if (!noise.stats) return Status::success();
    const FloatImage& s = *noise.stats;
    if (s.width != like.width || s.height != like.height)
        return Error{std::string("noise image of the ") + which + " render is " +
                     size_text(s) + ", not " + size_text(like)};
    out.image = &s;
    out.var = s.find_channel("variance.Y");
    out.count = s.find_channel("samples.N");
    if (out.var < 0 || out.count < 0)
        return Error{std::string("noise image of the ") + which +
                     " render lacks variance.Y or samples.N"};
    return Status::success();
}

// Variance of a pixel's mean estimate, var / n (0 without noise data or samples).
double mean_variance(const NoiseChannels& n, int x, int y) {
    if (!n.image) return 0.0;
    const double count = n.image->at(x, y, n.count);
    const double var = n.image->at(x, y, n.var);
    if (!(count > 0.0) || !(var > 0.0) || !std::isfinite(var)) return 0.0;
    return var / count;
}

}  // namespace

Result<DiffReport> compare_images(const FloatImage& a, const FloatImage& b,
                                  const DiffThresholds& t, NoiseImage noise_a,
                                  NoiseImage noise_b) {
    std::vector<std::pair<int, int>> pairs;
    DiffReport report;
    if (Status s = match_channels(a, b, t, pairs, report.channels); !s) return s.error();
    NoiseChannels na, nb;
    if (Status s = resolve_noise(noise_a, a, "first", na); !s) return s.error();
    if (Status s = resolve_noise(noise_b, b, "second", nb); !s) return s.error();

    report.width = a.width;
    report.height = a.height;
    double sum_abs = 0.0;
    double sum_sq = 0.0;
    uint64_t finite_values = 0;
    for (int y = 0; y < a.height; ++y) {
        for (int x = 0; x < a.width; ++x) {
            const double sigma = std::sqrt(mean_variance(na, x, y) + mean_variance(nb, x, y));
            const double tolerance = double(t.k) * sigma + double(t.absolute_floor);
            bool changed = false;
            for (const auto& [ca, cb] : pairs) {
                const double va = a.at(x, y, ca);
                const double vb = b.at(x, y, cb);
                if (!std::isfinite(va) || !std::isfinite(vb)) {
                    // Identical infinities are equal; anything else non-finite differs.
                    if (!(va == vb)) {
                        ++report.nonfinite_values;
                        changed = true;
                    }
                    continue;
                }
                const double d = std::abs(va - vb);
                sum_abs += d;
                sum_sq += d * d;
                ++finite_values;
                report.max_abs_error = std::max(report.max_abs_error, d);
                if (d > tolerance) changed = true;
            }
            if (changed) {
                ++report.changed_pixels;
                if (report.changed_x0 < 0) {
                    report.changed_x0 = report.changed_x1 = x;
                    report.changed_y0 = report.changed_y1 = y;
                } else {
                    report.changed_x0 = std::min(report.changed_x0, x);
                    report.changed_x1 = std::max(report.changed_x1, x);
                    report.changed_y0 = std::min(report.changed_y0, y);
                    report.changed_y1 = std::max(report.changed_y1, y);
                }
            }
        }
    }
    if (finite_values > 0) {
        report.mean_abs_error = sum_abs / double(finite_values);
        report.rmse = std::sqrt(sum_sq / double(finite_values));
    }
    const double mse = report.rmse * report.rmse;
    report.psnr_db = mse > 0.0 ? 10.0 * std::log10(double(t.psnr_peak) * t.psnr_peak / mse)
                               : std::numeric_limits<double>::infinity();
    report.changed_fraction =
        double(report.changed_pixels) / (double(a.width) * double(a.height));
    return report;
}

Result<FloatImage> compute_abs_error_map(const FloatImage& a, const FloatImage& b,
                                         const DiffThresholds& t) {
    std::vector<std::pair<int, int>> pairs;
    std::vector<std::string> names;
    if (Status s = match_channels(a, b, t, pairs, names); !s) return s.error();
    FloatImage map(a.width, a.height, {"error"});
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            float e = 0.0f;
            for (const auto& [ca, cb] : pairs) {
                const float d = std::abs(a.at(x, y, ca) - b.at(x, y, cb));
                // A NaN difference shows as the hottest value.
                e = std::isnan(d) ? std::numeric_limits<float>::infinity() : std::max(e, d);
            }
            map.at(x, y, 0) = e;
        }
    return map;
}

std::vector<uint8_t> make_diff_image(const FloatImage& error_map, float max_value) {
    // A magma-like ramp: nine sRGB control points approximating matplotlib's "magma"
    // at evenly spaced positions (perceptually ordered, dark = no error), linearly
    // interpolated. Approximate by design: only the ordering matters for a heatmap.
    static const float kRamp[9][3] = {
        {0.001f, 0.000f, 0.014f}, {0.107f, 0.067f, 0.270f}, {0.316f, 0.071f, 0.485f},
        {0.513f, 0.148f, 0.508f}, {0.716f, 0.215f, 0.475f}, {0.904f, 0.312f, 0.392f},
        {0.987f, 0.536f, 0.382f}, {0.996f, 0.765f, 0.527f}, {0.987f, 0.991f, 0.749f}};
    std::vector<uint8_t> out(size_t(std::max(error_map.width, 0)) *
                             size_t(std::max(error_map.height, 0)) * 4);
    if (error_map.empty()) return out;
    float scale_max = max_value;
    if (!(scale_max > 0.0f)) {
        scale_max = 0.0f;
        for (int y = 0; y < error_map.height; ++y)
            for (int x = 0; x < error_map.width; ++x) {
                const float v = error_map.at(x, y, 0);
                if (std::isfinite(v)) scale_max = std::max(scale_max, v);
            }
    }
    for (int y = 0; y < error_map.height; ++y)
        for (int x = 0; x < error_map.width; ++x) {
            const float v = error_map.at(x, y, 0);
            float t = 0.0f;
            if (std::isnan(v) || std::isinf(v)) t = 1.0f;
            else if (scale_max > 0.0f) t = std::min(std::max(v / scale_max, 0.0f), 1.0f);
            const float pos = t * 8.0f;
            const int i = std::min(static_cast<int>(pos), 7);
            const float f = pos - float(i);
            uint8_t* px = &out[(size_t(y) * size_t(error_map.width) + size_t(x)) * 4];
            for (int c = 0; c < 3; ++c) {
                const float value = kRamp[i][c] + f * (kRamp[i + 1][c] - kRamp[i][c]);
                px[c] = static_cast<uint8_t>(std::min(value, 1.0f) * 255.0f + 0.5f);
            }
            px[3] = 255;
        }
    return out;
}

}  // namespace glint
