// Image comparison for `glint diff` and the golden-image tests: error metrics between
// two float images of the same size (mean/max absolute error, PSNR, a noise-aware
// changed-pixel test with the bounding box of the change), LDR-FLIP (Andersson et al.
// 2020) and a false-colour heatmap of an error map.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "glint/image.h"
#include "glint/status.h"

namespace glint {

// Per-pixel noise of a render: an image with channels "variance.Y" (per-sample
// variance of luminance) and "samples.N" (sample count), as Film::to_float_image()
// writes with include_variance. Borrowed for the call only.
struct NoiseImage {
    const FloatImage* stats = nullptr;
};

struct DiffThresholds {
    // Channels to compare, looked up by name in both images. Empty: every channel of
    // `a` that `b` also has.
    std::vector<std::string> channels;
    // A pixel is "changed" when, for any compared channel,
    //   |a - b| > k * sqrt(var_a / n_a + var_b / n_b) + absolute_floor.
    // The variance terms are present only when noise images are given (the luminance
    // variance stands in for every channel). k = 5: for a Gaussian-distributed error
    // the two-sided tail beyond 5 sigma is 5.7e-7, i.e. ~0.15 false positives in a
    // 512x512 image; Monte Carlo error has heavier tails than a Gaussian, which the
    // margin over the usual 3 sigma absorbs.
    float k = 5.0f;
    // Half an 8-bit display step (0.5 / 255): differences below it cannot show in a
    // PNG, and it keeps float round-off in noise-free channels from counting.
    float absolute_floor = 0.5f / 255.0f;
    // Peak signal for PSNR (1 for [0, 1] images).
    float psnr_peak = 1.0f;
};

struct DiffReport {
    int width = 0;
    int height = 0;
    std::vector<std::string> channels;  // channels compared
    double mean_abs_error = 0.0;        // over all compared values
    double max_abs_error = 0.0;
    double rmse = 0.0;
    double psnr_db = 0.0;               // +infinity when the images are identical
    uint64_t changed_pixels = 0;
    double changed_fraction = 0.0;      // changed_pixels / (width * height)
    // Inclusive bounding box of changed pixels; all -1 when none changed.
    int changed_x0 = -1, changed_y0 = -1, changed_x1 = -1, changed_y1 = -1;
    // Skipped values where either image is NaN or infinite (counted as changed).
    uint64_t nonfinite_values = 0;
};

// Compares `a` and `b`. Errors: different sizes (the message gives both), no common
// channel, a requested channel missing, or a noise image of the wrong size or without
// variance.Y/samples.N.
Result<DiffReport> compare_images(const FloatImage& a, const FloatImage& b,
                                  const DiffThresholds& thresholds = {},
                                  NoiseImage noise_a = {}, NoiseImage noise_b = {});

// Viewing conditions of FLIP: pixels per degree of visual angle. The paper's default,
// 67.02, is a 0.7 m wide 3840-pixel monitor seen from 0.7 m.
struct FlipOptions {
    float pixels_per_degree = 67.0206f;
    // true: R, G, B are linear values, clamped to [0, 1] and used as display-linear
    // (e.g. an EXR beauty; tone map first for HDR content). false: sRGB-encoded [0, 1]
    // values, as read from PNG, decoded with the sRGB transfer function.
    bool inputs_linear = false;
};

// LDR-FLIP error map of `test` against `reference` (channels R, G, B by name, same
// size): one channel "flip" in [0, 1] per pixel. The mean is the usual FLIP score.
// Errors: size mismatch or missing colour channels.
Result<FloatImage> compute_flip(const FloatImage& reference, const FloatImage& test,
                                const FlipOptions& options = {});

// Per-pixel maximum absolute difference over the compared channels, one channel
// "error". Same errors as compare_images().
Result<FloatImage> compute_abs_error_map(const FloatImage& a, const FloatImage& b,
                                         const DiffThresholds& thresholds = {});

// False-colour heatmap of channel 0 of `error_map`, values mapped linearly from
// [0, max_value] onto a magma-like ramp (black - purple - orange - pale yellow), as
// w * h * 4 RGBA8 bytes (sRGB, opaque), ready for write_png(). max_value <= 0 uses
// the map's own maximum (all black when it is 0).
std::vector<uint8_t> make_diff_image(const FloatImage& error_map, float max_value = 1.0f);

}  // namespace glint
