// Golden-image tests: each golden of tests/render/goldens.json is rendered at 128 x 128
// in a few independent batches and compared with reference_images/<name>.exr, a
// high-sample reference stored as per-channel batch means and batch variances, by
// two-sample t-tests per pixel (Holm-corrected, a minimum pass fraction) and on image
// and block means (all must pass); first-hit AOVs are compared tightly. Run with
// GLINT_UPDATE_REFERENCES=1 (the glint_update_references target) to rewrite references.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glint/film.h"
#include "glint/gltf_import.h"
#include "glint/image_diff.h"
#include "glint/image_io.h"
#include "glint/pose.h"
#include "glint/render.h"

namespace glint {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------
// Configuration (goldens.json)

struct AovThresholds {
    float albedo = 0.002f, normal = 0.002f, depth_relative = 1e-4f, alpha = 0.002f;
    double max_fail_fraction = 0.002;
};

struct GoldenSpec {
    std::string name;
    std::string source;  // "scenes" (GLINT_SOURCE_DIR) or "assets" (GLINT_SHARED_ASSETS)
    std::string path;
    int32_t animation = kRestPose;
    float time_s = 0.0f;
};

// gtest prints parameters by name instead of as raw bytes.
inline void PrintTo(const GoldenSpec& spec, std::ostream* os) { *os << spec.name; }

struct GoldenConfig {
    int width = 128, height = 128;
    uint32_t spp_per_batch = 8;
    int reference_batches = 64, test_batches = 4;
    uint32_t reference_seed = 100000, test_seed = 1;
    double pixel_alpha = 0.01, aggregate_alpha = 1e-4, min_pixel_pass_fraction = 0.999;
    AovThresholds aov;
    std::vector<GoldenSpec> goldens;
    std::string error;  // non-empty when goldens.json could not be read
};

const GoldenConfig& config() {
    static const GoldenConfig cfg = [] {
        GoldenConfig c;
        std::ifstream in(std::string(GLINT_SOURCE_DIR) + "/tests/render/goldens.json");
        const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
        if (j.is_discarded() || !j.is_object()) {
            c.error = "tests/render/goldens.json is missing or not valid JSON";
            return c;
        }
        const nlohmann::json s = j.value("settings", nlohmann::json::object());
        c.width = s.value("width", c.width);
        c.height = s.value("height", c.height);
        c.spp_per_batch = s.value("spp_per_batch", c.spp_per_batch);
        c.reference_batches = s.value("reference_batches", c.reference_batches);
        c.test_batches = s.value("test_batches", c.test_batches);
        c.reference_seed = s.value("reference_seed", c.reference_seed);
        c.test_seed = s.value("test_seed", c.test_seed);
        c.pixel_alpha = s.value("pixel_alpha", c.pixel_alpha);
        c.aggregate_alpha = s.value("aggregate_alpha", c.aggregate_alpha);
        c.min_pixel_pass_fraction = s.value("min_pixel_pass_fraction", c.min_pixel_pass_fraction);
        const nlohmann::json a = s.value("aov_thresholds", nlohmann::json::object());
        c.aov.albedo = a.value("albedo", c.aov.albedo);
        c.aov.normal = a.value("normal", c.aov.normal);
        c.aov.depth_relative = a.value("depth_relative", c.aov.depth_relative);
        c.aov.alpha = a.value("alpha", c.aov.alpha);
        c.aov.max_fail_fraction = a.value("max_fail_fraction", c.aov.max_fail_fraction);
        for (const nlohmann::json& g : j.value("goldens", nlohmann::json::array())) {
            GoldenSpec spec;
            spec.name = g.value("name", "");
            spec.source = g.value("source", "assets");
            spec.path = g.value("path", "");
            spec.animation = g.value("animation", kRestPose);
            spec.time_s = g.value("time_s", 0.0f);
            c.goldens.push_back(spec);
        }
        return c;
    }();
    return cfg;
}

std::string output_dir() {
    const std::string dir = std::string(GLINT_TEST_OUTPUT_DIR) + "/golden";
    std::error_code ec;
    fs::create_directories(dir, ec);
    return dir;
}

std::string reference_path(const std::string& name) {
    return std::string(GLINT_SOURCE_DIR) + "/reference_images/" + name + ".exr";
}

bool update_mode() {
    const char* v = std::getenv("GLINT_UPDATE_REFERENCES");
    return v && std::string(v) == "1";
}

// ---------------------------------------------------------------------------------------
// Statistics

// Regularised incomplete beta I_x(a, b) by its continued fraction (DLMF 8.17.22),
// evaluated with the modified Lentz method; the symmetry I_x(a,b) = 1 - I_{1-x}(b,a)
// keeps x in the fast-converging range x < (a + 1) / (a + b + 2).
double incomplete_beta(double a, double b, double x) {
    if (x <= 0.0) return 0.0;
    if (x >= 1.0) return 1.0;
    if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - incomplete_beta(b, a, 1.0 - x);
    const double log_front =
        std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
    // 1e-300 stands in for zero denominators (Lentz); 1e-15 is double precision.
    constexpr double kTiny = 1e-300, kEps = 1e-15;
    double f = kTiny, c = f, d = 0.0;
    for (int i = 0; i <= 400; ++i) {
        const int m = i / 2;
        double num;
        if (i == 0) num = 1.0;
        else if (i % 2 == 0) num = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
        else num = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
        d = 1.0 + num * d;
        d = std::fabs(d) < kTiny ? kTiny : d;
        c = 1.0 + num / c;
        c = std::fabs(c) < kTiny ? kTiny : c;
        d = 1.0 / d;
        const double delta = c * d;
        f *= delta;
        if (std::fabs(delta - 1.0) < kEps) break;
    }
    return std::exp(log_front) * f / a;
}

// Two-sided p-value of Student's t with `dof` degrees of freedom.
double student_t_two_sided_p(double t, double dof) {
    if (!std::isfinite(t)) return 0.0;
    return incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
}

// Number of hypotheses Holm's step-down procedure rejects at family-wise level alpha.
size_t holm_rejections(std::vector<double> p, double alpha) {
    std::sort(p.begin(), p.end());
    const size_t n = p.size();
    for (size_t k = 0; k < n; ++k)
        if (p[k] > alpha / static_cast<double>(n - k)) return k;
    return n;
}

// Per-pixel, per-channel mean and variance over independent batches (seeds differ):
// under the null hypothesis every batch mean, reference or test, is an independent
// draw from the same distribution, which is what makes the two-sample t-test exact.
constexpr int kBeautyChannels = 4;  // R, G, B, A
const char* const kBeautyNames[kBeautyChannels] = {"R", "G", "B", "A"};
const char* const kVarianceNames[kBeautyChannels] = {"batchvar.R", "batchvar.G", "batchvar.B",
                                                     "batchvar.A"};
// First-hit AOVs, averaged over the test's batches ("aov.A" is that coverage).
const char* const kAovNames[8] = {"albedo.R", "albedo.G", "albedo.B", "normal.X",
                                  "normal.Y", "normal.Z", "depth.Z",  "aov.A"};

struct BatchStats {
    int width = 0, height = 0, batches = 0;
    std::vector<double> mean, var;  // kBeautyChannels per pixel; var: of one batch mean
    FloatImage aov;                 // kAovNames, mean over batches
};

struct Loaded {
    Scene scene;
    Pose pose;
};

Result<Loaded> load_golden(const GoldenSpec& spec, const std::string& file) {
    Diagnostics diagnostics;
    Result<Scene> scene = import_gltf(file, ImportOptions{}, diagnostics);
    if (!scene) return scene.error();
    Loaded out;
    out.scene = std::move(*scene);
    decode_images(out.scene, ImageDecodeOptions{}, diagnostics);
    PoseOptions po;
    po.animation = spec.animation;
    po.time_s = spec.time_s;
    out.pose = evaluate_pose(out.scene, po, diagnostics);
    return out;
}

RenderSettings golden_settings(const GoldenConfig& c) {
    // Everything else is glint's default: auto camera, built-in studio environment.
    RenderSettings s;
    s.width = c.width;
    s.height = c.height;
    s.spp = c.spp_per_batch;
    s.threads = 0;
    return s;
}

Result<BatchStats> render_batches(const Loaded& loaded, const GoldenConfig& c, uint32_t seed0,
                                  int batches) {
    BatchStats st;
    st.width = c.width;
    st.height = c.height;
    st.batches = batches;
    const size_t px = static_cast<size_t>(c.width) * static_cast<size_t>(c.height);
    std::vector<double> m2(px * kBeautyChannels, 0.0), aov_sum(px * 8, 0.0);
    st.mean.assign(px * kBeautyChannels, 0.0);
    RenderSettings s = golden_settings(c);
    for (int b = 0; b < batches; ++b) {
        s.seed = seed0 + static_cast<uint32_t>(b);
        Diagnostics diagnostics;
        Result<RenderResult> r = render_frame(loaded.scene, loaded.pose, s, diagnostics);
        if (!r) return r.error();
        const FloatImage& im = r->image;
        int beauty[kBeautyChannels], aov[8];
        for (int k = 0; k < kBeautyChannels; ++k) beauty[k] = im.find_channel(kBeautyNames[k]);
        for (int k = 0; k < 7; ++k) aov[k] = im.find_channel(kAovNames[k]);
        aov[7] = beauty[3];
        for (int k = 0; k < 8; ++k)
            if (aov[k] < 0 || (k < kBeautyChannels && beauty[k] < 0))
                return Error{"film channel missing"};
        for (int y = 0; y < c.height; ++y)
            for (int x = 0; x < c.width; ++x) {
                const size_t p = static_cast<size_t>(y) * static_cast<size_t>(c.width) +
                                 static_cast<size_t>(x);
                // Welford's running mean and sum of squared deviations over batches.
                for (int k = 0; k < kBeautyChannels; ++k) {
                    const double v = im.at(x, y, beauty[k]);
                    double& mean = st.mean[p * kBeautyChannels + static_cast<size_t>(k)];
                    const double delta = v - mean;
                    mean += delta / (b + 1);
                    m2[p * kBeautyChannels + static_cast<size_t>(k)] += delta * (v - mean);
                }
                for (int k = 0; k < 8; ++k) aov_sum[p * 8 + static_cast<size_t>(k)] += im.at(x, y, aov[k]);
            }
    }
    st.var.resize(m2.size());
    for (size_t i = 0; i < m2.size(); ++i) st.var[i] = batches > 1 ? m2[i] / (batches - 1) : 0.0;
    st.aov = FloatImage(c.width, c.height, std::vector<std::string>(kAovNames, kAovNames + 8));
    for (size_t i = 0; i < aov_sum.size(); ++i)
        st.aov.data[i] = static_cast<float>(aov_sum[i] / batches);
    return st;
}

// Keeps `bits` mantissa bits (round to nearest): reference noise is far above 2^-14
// relative, and the shorter mantissa lets ZIP shrink the EXR files about twofold.
float round_mantissa(float v, int bits) {
    if (!std::isfinite(v) || v == 0.0f) return v;
    uint32_t u;
    std::memcpy(&u, &v, 4);
    const uint32_t drop = 23u - static_cast<uint32_t>(bits);
    u = (u + (1u << (drop - 1))) & ~((1u << drop) - 1u);
    std::memcpy(&v, &u, 4);
    return v;
}
constexpr int kBeautyMantissaBits = 14;  // 6e-5 relative: well below reference noise
constexpr int kAovMantissaBits = 18;     // 4e-6 relative: far below the AOV thresholds
// Rounding of the stored reference mean, added to the t-test's variance so that
// zero-noise pixels (a constant colour) do not fail on the stored precision.
constexpr double kStoredRelativeError = 1.0 / (1 << (kBeautyMantissaBits + 1));

FloatImage to_reference_image(const BatchStats& st) {
    std::vector<std::string> names;
    for (const char* n : kBeautyNames) names.push_back(n);
    for (const char* n : kVarianceNames) names.push_back(n);
    for (const char* n : kAovNames) names.push_back(n);
    FloatImage im(st.width, st.height, names);
    for (int y = 0; y < st.height; ++y)
        for (int x = 0; x < st.width; ++x) {
            const size_t p = static_cast<size_t>(y) * static_cast<size_t>(st.width) + static_cast<size_t>(x);
            for (int k = 0; k < kBeautyChannels; ++k) {
                im.at(x, y, k) = round_mantissa(static_cast<float>(st.mean[p * 4 + static_cast<size_t>(k)]),
                                                kBeautyMantissaBits);
                im.at(x, y, 4 + k) = round_mantissa(static_cast<float>(st.var[p * 4 + static_cast<size_t>(k)]),
                                                    kBeautyMantissaBits);
            }
            for (int k = 0; k < 8; ++k)
                im.at(x, y, 8 + k) = round_mantissa(st.aov.at(x, y, k), kAovMantissaBits);
        }
    return im;
}

// The reference as BatchStats (from the EXR), checked for size and channels.
Result<BatchStats> from_reference_image(const FloatImage& im, const ImageMetadata& meta) {
    BatchStats st;
    st.width = im.width;
    st.height = im.height;
    const std::string* batches = meta.find("glint:reference_batches");
    st.batches = batches ? std::atoi(batches->c_str()) : 0;
    if (st.batches < 2) return Error{"reference lacks glint:reference_batches"};
    int beauty[4], var[4], aov[8];
    for (int k = 0; k < 4; ++k) {
        beauty[k] = im.find_channel(kBeautyNames[k]);
        var[k] = im.find_channel(kVarianceNames[k]);
        if (beauty[k] < 0 || var[k] < 0) return Error{"reference lacks beauty or batch variance"};
    }
    for (int k = 0; k < 8; ++k)
        if ((aov[k] = im.find_channel(kAovNames[k])) < 0)
            return Error{std::string("reference lacks ") + kAovNames[k]};
    const size_t px = static_cast<size_t>(im.width) * static_cast<size_t>(im.height);
    st.mean.resize(px * 4);
    st.var.resize(px * 4);
    st.aov = FloatImage(im.width, im.height, std::vector<std::string>(kAovNames, kAovNames + 8));
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            const size_t p = static_cast<size_t>(y) * static_cast<size_t>(im.width) + static_cast<size_t>(x);
            for (int k = 0; k < 4; ++k) {
                st.mean[p * 4 + static_cast<size_t>(k)] = im.at(x, y, beauty[k]);
                st.var[p * 4 + static_cast<size_t>(k)] = im.at(x, y, var[k]);
            }
            for (int k = 0; k < 8; ++k) st.aov.at(x, y, k) = im.at(x, y, aov[k]);
        }
    return st;
}

// ---------------------------------------------------------------------------------------
// Comparison

struct Comparison {
    size_t pixels = 0;
    size_t failed_pixels = 0;       // beauty: any channel rejected by Holm
    double pass_fraction = 1.0;
    std::vector<std::string> aggregate_failures;  // image / block means rejected
    size_t aov_failed_pixels = 0;
    double aov_worst[4] = {0, 0, 0, 0};  // albedo, normal, depth (relative), alpha
    FloatImage p_image;                   // -log10 of the smallest channel p-value
    FloatImage error_image;               // |test - reference| beauty, max over RGB
};

// Pooled two-sample t statistic of one channel: under the null hypothesis the batch
// means of both sides share one variance, so pooling gives the test side (few batches)
// the reference's degrees of freedom.
struct TStat {
    double diff = 0.0, var_of_diff = 0.0;
};

TStat t_parts(const BatchStats& ref, const BatchStats& test, size_t i) {
    const double n1 = ref.batches, n2 = test.batches;
    const double pooled = ((n1 - 1.0) * ref.var[i] + (n2 - 1.0) * test.var[i]) / (n1 + n2 - 2.0);
    const double stored = kStoredRelativeError * std::fabs(ref.mean[i]);
    TStat t;
    t.diff = test.mean[i] - ref.mean[i];
    t.var_of_diff = pooled * (1.0 / n1 + 1.0 / n2) + stored * stored;
    return t;
}

double p_value(const TStat& t, double dof) {
    if (t.var_of_diff <= 0.0) return t.diff == 0.0 ? 1.0 : 0.0;
    return student_t_two_sided_p(t.diff / std::sqrt(t.var_of_diff), dof);
}

Comparison compare(const BatchStats& ref, const BatchStats& test, const GoldenConfig& c) {
    Comparison out;
    const int w = ref.width, h = ref.height;
    const size_t px = static_cast<size_t>(w) * static_cast<size_t>(h);
    out.pixels = px;
    const double dof = ref.batches + test.batches - 2.0;

    // Per pixel and channel, Holm over all of them.
    std::vector<double> p(px * 4);
    for (size_t i = 0; i < p.size(); ++i) p[i] = p_value(t_parts(ref, test, i), dof);
    const size_t rejected = holm_rejections(p, c.pixel_alpha);
    std::vector<double> sorted = p;
    std::sort(sorted.begin(), sorted.end());
    // Every p-value at or below the last rejected one is rejected.
    const double cutoff = rejected > 0 ? sorted[rejected - 1] : -1.0;
    out.p_image = FloatImage(w, h, {"neglog10p"});
    out.error_image = FloatImage(w, h, {"error"});
    for (size_t q = 0; q < px; ++q) {
        double pmin = 1.0, err = 0.0;
        for (size_t k = 0; k < 4; ++k) {
            pmin = std::min(pmin, p[q * 4 + k]);
            if (k < 3) err = std::max(err, std::fabs(test.mean[q * 4 + k] - ref.mean[q * 4 + k]));
        }
        if (pmin <= cutoff) ++out.failed_pixels;
        out.p_image.data[q] = static_cast<float>(-std::log10(std::max(pmin, 1e-300)));
        out.error_image.data[q] = static_cast<float>(err);
    }
    out.pass_fraction = 1.0 - static_cast<double>(out.failed_pixels) / static_cast<double>(px);

    // Image and 16 x 16 block means: pixels are independent estimates (seeded per
    // pixel), so the variance of a region's mean difference is the sum of the pixels'.
    struct Region {
        std::string name;
        int x0, y0, x1, y1;
    };
    std::vector<Region> regions = {{"image", 0, 0, w, h}};
    constexpr int kBlock = 16;
    for (int by = 0; by < h; by += kBlock)
        for (int bx = 0; bx < w; bx += kBlock)
            regions.push_back({"block at " + std::to_string(bx) + "," + std::to_string(by), bx, by,
                               std::min(w, bx + kBlock), std::min(h, by + kBlock)});
    std::vector<double> region_p;
    std::vector<std::string> region_what;
    for (const Region& r : regions)
        for (size_t k = 0; k < 4; ++k) {
            TStat sum;
            double count = 0.0, ref_mean = 0.0, test_mean = 0.0;
            for (int y = r.y0; y < r.y1; ++y)
                for (int x = r.x0; x < r.x1; ++x) {
                    const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(w) + static_cast<size_t>(x)) * 4 + k;
                    const TStat t = t_parts(ref, test, i);
                    sum.diff += t.diff;
                    sum.var_of_diff += t.var_of_diff;
                    ref_mean += ref.mean[i];
                    test_mean += test.mean[i];
                    count += 1.0;
                }
            region_p.push_back(p_value(sum, dof));
            char buf[200];
            std::snprintf(buf, sizeof buf, "%s channel %s: reference mean %.5g, test mean %.5g",
                          r.name.c_str(), kBeautyNames[k], ref_mean / count, test_mean / count);
            region_what.emplace_back(buf);
        }
    const size_t region_rejected = holm_rejections(region_p, c.aggregate_alpha);
    if (region_rejected > 0) {
        std::vector<size_t> order(region_p.size());
        std::iota(order.begin(), order.end(), 0);
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return region_p[a] < region_p[b]; });
        for (size_t k = 0; k < region_rejected && k < 8; ++k) {
            char buf[40];
            std::snprintf(buf, sizeof buf, " (p = %.3g)", region_p[order[k]]);
            out.aggregate_failures.push_back(region_what[order[k]] + buf);
        }
    }

    // First-hit AOVs, recorded with the test's own seeds: tight absolute thresholds.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const FloatImage& a = ref.aov;
            const FloatImage& b = test.aov;
            double e_albedo = 0.0, e_normal = 0.0;
            for (int k = 0; k < 3; ++k) {
                e_albedo = std::max(e_albedo, static_cast<double>(std::fabs(a.at(x, y, k) - b.at(x, y, k))));
                e_normal = std::max(e_normal, static_cast<double>(std::fabs(a.at(x, y, 3 + k) - b.at(x, y, 3 + k))));
            }
            const double depth_scale = std::max(1e-6f, std::fabs(a.at(x, y, 6)));
            const double e_depth = std::fabs(a.at(x, y, 6) - b.at(x, y, 6)) / depth_scale;
            const double e_alpha = std::fabs(a.at(x, y, 7) - b.at(x, y, 7));
            const double e[4] = {e_albedo, e_normal, e_depth, e_alpha};
            for (int k = 0; k < 4; ++k) out.aov_worst[k] = std::max(out.aov_worst[k], e[k]);
            if (e_albedo > c.aov.albedo || e_normal > c.aov.normal ||
                e_depth > c.aov.depth_relative || e_alpha > c.aov.alpha)
                ++out.aov_failed_pixels;
        }
    return out;
}

bool comparison_passes(const Comparison& cmp, const GoldenConfig& c) {
    return cmp.pass_fraction >= c.min_pixel_pass_fraction && cmp.aggregate_failures.empty() &&
           static_cast<double>(cmp.aov_failed_pixels) <=
               c.aov.max_fail_fraction * static_cast<double>(cmp.pixels);
}

// ---------------------------------------------------------------------------------------
// Images for people: tonemapped previews, diff and p-value heat maps, contact sheet

FloatImage beauty_image(const BatchStats& st) {
    FloatImage im(st.width, st.height, {"R", "G", "B", "A"});
    for (size_t i = 0; i < st.mean.size(); ++i) im.data[i] = static_cast<float>(st.mean[i]);
    return im;
}

// RGBA8 preview over a grey checkerboard (so that coverage shows), opaque.
std::vector<uint8_t> preview_rgba8(const BatchStats& st) {
    ToneMapOptions o;
    Result<std::vector<uint8_t>> rgba = tonemap_to_rgba8(beauty_image(st), o);
    std::vector<uint8_t> out = rgba ? std::move(*rgba) : std::vector<uint8_t>();
    out.resize(static_cast<size_t>(st.width) * static_cast<size_t>(st.height) * 4, 0);
    for (int y = 0; y < st.height; ++y)
        for (int x = 0; x < st.width; ++x) {
            uint8_t* p = &out[(static_cast<size_t>(y) * static_cast<size_t>(st.width) + static_cast<size_t>(x)) * 4];
            const float checker = ((x / 8 + y / 8) % 2) ? 0.55f : 0.4f;  // sRGB-encoded grey
            const float a = p[3] / 255.0f;
            for (int k = 0; k < 3; ++k)
                p[k] = static_cast<uint8_t>(std::lround(p[k] * a + 255.0f * checker * (1.0f - a)));
            p[3] = 255;
        }
    return out;
}

void write_failure_images(const std::string& name, const BatchStats& test, const Comparison& cmp) {
    const std::string dir = output_dir();
    ImageMetadata meta;
    FloatImage actual = to_reference_image(test);
    (void)write_exr(dir + "/" + name + ".actual.exr", actual, meta);
    (void)write_png(dir + "/" + name + ".actual.png", preview_rgba8(test), test.width, test.height, meta);
    (void)write_png(dir + "/" + name + ".diff.png", make_diff_image(cmp.error_image, 0.0f), test.width,
                    test.height, meta);
    (void)write_exr(dir + "/" + name + ".pvalue.exr", cmp.p_image, meta);
    // -log10 p up to 8 (p = 1e-8, about where Holm rejects among 65536 tests at 0.01).
    (void)write_png(dir + "/" + name + ".pvalue.png", make_diff_image(cmp.p_image, 8.0f), test.width,
                    test.height, meta);
}

// reference_images/contact_sheet.png: every reference's preview, 5 per row in the order
// of goldens.json (empty tiles for goldens without a reference).
void write_contact_sheet(const GoldenConfig& c) {
    constexpr int kColumns = 5;
    const int n = static_cast<int>(c.goldens.size());
    const int rows = (n + kColumns - 1) / kColumns;
    const int w = kColumns * c.width, h = rows * c.height;
    std::vector<uint8_t> sheet(static_cast<size_t>(w) * static_cast<size_t>(h) * 4, 0);
    for (size_t i = 3; i < sheet.size(); i += 4) sheet[i] = 255;
    for (int g = 0; g < n; ++g) {
        const std::string file = reference_path(c.goldens[static_cast<size_t>(g)].name);
        ImageFileInfo info;
        Result<FloatImage> im = read_image(file, &info);
        if (!im) continue;
        Result<BatchStats> st = from_reference_image(*im, info.metadata);
        if (!st || st->width != c.width || st->height != c.height) continue;
        const std::vector<uint8_t> tile = preview_rgba8(*st);
        const int ox = (g % kColumns) * c.width, oy = (g / kColumns) * c.height;
        for (int y = 0; y < c.height; ++y)
            std::memcpy(&sheet[((static_cast<size_t>(oy + y)) * static_cast<size_t>(w) + static_cast<size_t>(ox)) * 4],
                        &tile[static_cast<size_t>(y) * static_cast<size_t>(c.width) * 4],
                        static_cast<size_t>(c.width) * 4);
    }
    const Status st = write_png(std::string(GLINT_SOURCE_DIR) + "/reference_images/contact_sheet.png",
                                sheet, w, h, {});
    if (!st.ok()) std::printf("contact sheet: %s\n", st.error().message.c_str());
}

// In update mode, the contact sheet is rebuilt after all goldens ran (from the files on
// disk, so a filtered update keeps the other tiles).
class ContactSheetEnvironment : public ::testing::Environment {
public:
    void TearDown() override {
        if (update_mode() && config().error.empty()) write_contact_sheet(config());
    }
};
::testing::Environment* const contact_sheet_environment =
    ::testing::AddGlobalTestEnvironment(new ContactSheetEnvironment);

// ---------------------------------------------------------------------------------------
// The tests

std::string golden_file(const GoldenSpec& spec) {
    return spec.source == "scenes" ? std::string(GLINT_SOURCE_DIR) + "/" + spec.path
                                   : std::string(GLINT_SHARED_ASSETS) + "/" + spec.path;
}

class Golden : public ::testing::TestWithParam<GoldenSpec> {};

void report(const std::string& name, const char* status, const std::string& detail) {
    std::printf("GOLDEN %-28s %-14s %s\n", name.c_str(), status, detail.c_str());
    std::fflush(stdout);
}

TEST_P(Golden, MatchesReference) {
    const GoldenConfig& c = config();
    const GoldenSpec& spec = GetParam();
    const std::string file = golden_file(spec);
    if (!fs::exists(file)) {
        report(spec.name, "MISSING", file + " not found");
        if (spec.source == "assets") GTEST_SKIP() << "shared assets absent: " << file;
        FAIL() << "bundled scene missing: " << file;
    }
    Result<Loaded> loaded = load_golden(spec, file);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;

    if (update_mode()) {
        Result<BatchStats> ref = render_batches(*loaded, c, c.reference_seed, c.reference_batches);
        ASSERT_TRUE(ref.ok()) << ref.error().message;
        // AOVs come from the test's own procedure (seeds, batches): pixel-jittered
        // first-hit AOVs depend on the sample positions, so only these are comparable
        // exactly. The beauty is the high-sample estimate.
        Result<BatchStats> aov = render_batches(*loaded, c, c.test_seed, c.test_batches);
        ASSERT_TRUE(aov.ok()) << aov.error().message;
        ref->aov = aov->aov;
        ImageMetadata meta;
        meta.set("glint:golden", spec.name);
        meta.set("glint:source", spec.path);
        meta.set("glint:reference_batches", std::to_string(c.reference_batches));
        meta.set("glint:spp_per_batch", std::to_string(c.spp_per_batch));
        meta.set("glint:reference_seed", std::to_string(c.reference_seed));
        meta.set("glint:aov_seed", std::to_string(c.test_seed));
        meta.set("glint:aov_batches", std::to_string(c.test_batches));
        const Status st = write_exr(reference_path(spec.name), to_reference_image(*ref), meta);
        ASSERT_TRUE(st.ok()) << st.error().message;
        (void)write_png(output_dir() + "/" + spec.name + ".reference.png", preview_rgba8(*ref), ref->width,
                        ref->height, {});
        report(spec.name, "UPDATED", reference_path(spec.name));
        return;
    }

    const std::string ref_file = reference_path(spec.name);
    if (!fs::exists(ref_file)) {
        report(spec.name, "GOLDEN_MISSING", ref_file);
        FAIL() << "no reference " << ref_file << ": build the glint_update_references target";
    }
    ImageFileInfo info;
    Result<FloatImage> ref_image = read_image(ref_file, &info);
    ASSERT_TRUE(ref_image.ok()) << ref_image.error().message;
    Result<BatchStats> ref = from_reference_image(*ref_image, info.metadata);
    ASSERT_TRUE(ref.ok()) << ref_file << ": " << ref.error().message;
    ASSERT_EQ(ref->width, c.width);
    ASSERT_EQ(ref->height, c.height);

    Result<BatchStats> test = render_batches(*loaded, c, c.test_seed, c.test_batches);
    ASSERT_TRUE(test.ok()) << test.error().message;
    const Comparison cmp = compare(*ref, *test, c);
    char detail[300];
    std::snprintf(detail, sizeof detail,
                  "pixels passing %.5f (min %.4f), aggregate failures %zu, AOV pixels over "
                  "threshold %zu (worst albedo %.2g normal %.2g depth %.2g alpha %.2g)",
                  cmp.pass_fraction, c.min_pixel_pass_fraction, cmp.aggregate_failures.size(),
                  cmp.aov_failed_pixels, cmp.aov_worst[0], cmp.aov_worst[1], cmp.aov_worst[2],
                  cmp.aov_worst[3]);
    const bool ok = comparison_passes(cmp, c);
    report(spec.name, ok ? "OK" : "FAILED", detail);
    if (!ok) {
        write_failure_images(spec.name, *test, cmp);
        std::string agg;
        for (const std::string& s : cmp.aggregate_failures) agg += "\n  " + s;
        ADD_FAILURE() << spec.name << ": " << detail << agg << "\nimages in " << output_dir();
    }
}

std::string golden_test_name(const ::testing::TestParamInfo<GoldenSpec>& info) {
    std::string n = info.param.name;
    for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return n;
}

INSTANTIATE_TEST_SUITE_P(All, Golden, ::testing::ValuesIn(config().goldens), golden_test_name);

TEST(GoldenConfigFile, IsReadable) {
    EXPECT_TRUE(config().error.empty()) << config().error;
    EXPECT_FALSE(config().goldens.empty());
}

// The statistics against closed forms: Student's t with 1 dof is Cauchy (P(|t| > 1) =
// 1/2, P(|t| > t) = 1 - 2 atan(t) / pi), with 2 dof P(|t| > t) = 1 - t / sqrt(t^2 + 2),
// and many dof approach the normal (P(|z| > 1.96) = 0.05).
TEST(GoldenStatistics, StudentTTailMatchesClosedForms) {
    const double pi = std::acos(-1.0);  // kPi is a float: 1e-8 off, above this tolerance
    for (double t : {0.1, 1.0, 3.0, 30.0}) {
        EXPECT_NEAR(student_t_two_sided_p(t, 1.0), 1.0 - 2.0 * std::atan(t) / pi, 1e-12) << t;
        EXPECT_NEAR(student_t_two_sided_p(t, 2.0), 1.0 - t / std::sqrt(t * t + 2.0), 1e-12) << t;
    }
    EXPECT_NEAR(student_t_two_sided_p(1.959964, 1e6), 0.05, 1e-5);
    EXPECT_EQ(student_t_two_sided_p(0.0, 10.0), 1.0);
    // Holm: with p = {0.001, 0.01, 0.04} at 0.05 the thresholds are 0.05/3, 0.05/2, 0.05.
    EXPECT_EQ(holm_rejections({0.04, 0.001, 0.01}, 0.05), 3u);
    EXPECT_EQ(holm_rejections({0.04, 0.001, 0.03}, 0.05), 1u);
}

// The comparison must be able to fail. Emulated renderer bugs applied to a fresh test
// render of the first golden: 10% more light everywhere, or one 16 x 16 block 25%
// darker. Both must be rejected, while the unchanged render passes.
TEST(GoldenSensitivity, GlobalAndLocalChangesAreRejected) {
    const GoldenConfig& c = config();
    ASSERT_FALSE(c.goldens.empty());
    const GoldenSpec& spec = c.goldens.front();
    const std::string file = golden_file(spec);
    if (!fs::exists(file) || !fs::exists(reference_path(spec.name)) || update_mode())
        GTEST_SKIP() << "needs " << file << " and its reference";
    Result<Loaded> loaded = load_golden(spec, file);
    ASSERT_TRUE(loaded.ok());
    ImageFileInfo info;
    Result<FloatImage> ref_image = read_image(reference_path(spec.name), &info);
    ASSERT_TRUE(ref_image.ok());
    Result<BatchStats> ref = from_reference_image(*ref_image, info.metadata);
    ASSERT_TRUE(ref.ok());
    Result<BatchStats> test = render_batches(*loaded, c, c.test_seed, c.test_batches);
    ASSERT_TRUE(test.ok());
    EXPECT_TRUE(comparison_passes(compare(*ref, *test, c), c));

    BatchStats brighter = *test;
    for (size_t i = 0; i < brighter.mean.size(); ++i)
        if (i % 4 != 3) {
            brighter.mean[i] *= 1.1;
            brighter.var[i] *= 1.21;
        }
    const Comparison global = compare(*ref, brighter, c);
    EXPECT_FALSE(global.aggregate_failures.empty());
    EXPECT_FALSE(comparison_passes(global, c));

    // The block with the most light, so that a 25% change is far above its noise floor.
    BatchStats darker = *test;
    int best_x = 0, best_y = 0;
    double best = -1.0;
    for (int by = 0; by < c.height; by += 16)
        for (int bx = 0; bx < c.width; bx += 16) {
            double sum = 0.0;
            for (int y = by; y < by + 16; ++y)
                for (int x = bx; x < bx + 16; ++x)
                    sum += ref->mean[(static_cast<size_t>(y) * static_cast<size_t>(c.width) + static_cast<size_t>(x)) * 4 + 1];
            if (sum > best) best = sum, best_x = bx, best_y = by;
        }
    for (int y = best_y; y < best_y + 16; ++y)
        for (int x = best_x; x < best_x + 16; ++x)
            for (size_t k = 0; k < 3; ++k) {
                const size_t i = (static_cast<size_t>(y) * static_cast<size_t>(c.width) + static_cast<size_t>(x)) * 4 + k;
                darker.mean[i] *= 0.75;
                darker.var[i] *= 0.5625;
            }
    const Comparison local = compare(*ref, darker, c);
    EXPECT_FALSE(local.aggregate_failures.empty());
    EXPECT_FALSE(comparison_passes(local, c));
}

}  // namespace
}  // namespace glint
