// The film: per-pixel accumulation of camera samples (beauty RGBA, running luminance
// variance, first-hit AOVs) and the display transform that turns the linear beauty into
// 8-bit sRGB with straight alpha (exposure, tone mapper, background, sRGB encode).
// Sits after the integrator and before image output (image_io.h).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "glint/image.h"
#include "glint/math.h"
#include "glint/status.h"

namespace glint {

// ---------------------------------------------------------------------------------------
// Accumulation

// One camera sample as the integrator hands it to the film.
struct FilmSample {
    // Linear scene-referred radiance carried by this sample. With a transparent
    // background a ray that escapes contributes 0 here (the environment seen directly
    // adds nothing), so the accumulated RGB is premultiplied by coverage.
    vec3 radiance{0.0f};
    // Coverage of this sample by geometry: 1 when the camera ray hit a surface, 0 when
    // it escaped; fractional values are allowed (e.g. stochastic transparency).
    float alpha = 0.0f;
    // First-hit AOVs, used only when `hit` is true.
    bool hit = false;
    vec3 albedo{0.0f};  // linear base colour at the first hit
    vec3 normal{0.0f};  // world-space shading normal at the first hit (unit length)
    float depth = 0.0f; // distance metric chosen by the renderer (see render.h), > 0
    float weight = 1.0f;  // pixel filter weight, > 0 (1 for a box filter)
};

// Channel layout of Film::to_float_image(); beauty first, then AOV layers.
// R,G,B,A: premultiplied linear beauty, A = coverage. albedo.*, normal.*: weighted means
// over all samples (misses count as 0, so they are premultiplied by coverage like RGB).
// depth.Z: weighted mean over the samples that hit; 0 where no sample hit (A tells).
// With FilmOutputOptions::include_variance two more: variance.Y (unbiased per-sample
// variance of luminance, 0 with fewer than 2 samples) and samples.N (sample count).
inline const std::vector<std::string>& film_channel_names() {
    static const std::vector<std::string> names = {
        "R", "G", "B", "A", "albedo.R", "albedo.G", "albedo.B",
        "normal.X", "normal.Y", "normal.Z", "depth.Z"};
    return names;
}

struct FilmOutputOptions {
    bool include_variance = false;  // append variance.Y and samples.N
};

// Accumulates samples for width x height pixels, row 0 at the top. Threading: calls for
// different pixels may run concurrently without locks (tiles are disjoint); calls for
// one pixel must come from one thread at a time. The result for a pixel depends only on
// the order of its own samples, which the renderer keeps fixed (sample index order), so
// output is independent of the thread count.
class Film {
public:
    Film() = default;
    Film(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }

    // Adds one sample to pixel (x, y). Returns false and adds nothing when any value is
    // non-finite or the weight is not > 0: the caller counts these as dropped samples.
    // (x, y) outside the film is a programmer bug (checked).
    bool add_sample(int x, int y, const FilmSample& sample);
    // Adds n samples equal to FilmSample{} (a camera ray that escaped: no radiance,
    // coverage 0, weight 1): the same result, bit for bit, as n add_sample() calls, and
    // without the n updates while the pixel has had no other kind of sample.
    void add_empty_samples(int x, int y, uint32_t n);

    // Statistics of one pixel, for adaptive sampling and noise estimates.
    uint32_t sample_count(int x, int y) const;
    float mean_luminance(int x, int y) const;
    // Unbiased sample variance of the per-sample luminance (0 with < 2 samples).
    float luminance_variance(int x, int y) const;
    // Variance of the pixel estimate: luminance_variance / sample_count (0 if none).
    float variance_of_mean(int x, int y) const;

    // The accumulated image in the layout of film_channel_names(). Pixels without
    // samples are 0 in every channel.
    FloatImage to_float_image(const FilmOutputOptions& options = {}) const;

private:
    struct Pixel {
        double rgb[3] = {0.0, 0.0, 0.0};  // sums of weight * radiance
        double alpha = 0.0;               // sum of weight * alpha
        double weight = 0.0;              // sum of weights
        double mean_y = 0.0;              // weighted running mean of luminance
        double m2_y = 0.0;                // weighted sum of squared deviations
        float albedo[3] = {0.0f, 0.0f, 0.0f};
        float normal[3] = {0.0f, 0.0f, 0.0f};
        double depth = 0.0;               // sum of weight * depth over hits
        double hit_weight = 0.0;          // sum of weights over hits
        uint32_t count = 0;
    };
    const Pixel& pixel(int x, int y) const;

    int width_ = 0;
    int height_ = 0;
    std::vector<Pixel> pixels_;
};

// ---------------------------------------------------------------------------------------
// Display transform (tone mapping)

enum class ToneMapper {
    Neutral,  // Khronos PBR Neutral (default)
    Aces,     // Stephen Hill's fit of the ACES RRT + sRGB ODT
    Agx,      // AgX base look, Wrensch's polynomial approximation
    None,     // clamp to [0, 1]
};

// "neutral" | "aces" | "agx" | "none" -> ToneMapper; nullopt for anything else.
std::optional<ToneMapper> parse_tone_mapper(const std::string& name);
const char* tone_mapper_name(ToneMapper mapper);

enum class BackgroundMode {
    Transparent,  // keep the film's alpha (default)
    Color,        // solid colour, composited after tone mapping; output alpha = 1
    Environment,  // caller-supplied radiance image, composited before tone mapping
};

struct ToneMapOptions {
    ToneMapper mapper = ToneMapper::Neutral;
    float exposure_ev = 0.0f;  // linear values are multiplied by 2^exposure_ev first
    BackgroundMode background = BackgroundMode::Transparent;
    // BackgroundMode::Color: display-encoded sRGB in [0, 1], as a user types it
    // (1,1,1 is exactly white in the PNG, not pushed through the tone mapper).
    vec3 background_srgb{1.0f};
    // BackgroundMode::Environment: linear radiance seen directly by each camera ray, an
    // image of the film's size with channels R, G, B. Borrowed for the call only.
    const FloatImage* background_radiance = nullptr;
    // Adds a deterministic +-0.5 LSB hash dither (seeded by pixel and channel only)
    // before quantisation, to break up banding in smooth gradients. Off by default.
    bool dither = false;
};

// Turns a linear, premultiplied beauty image (channels R, G, B, A looked up by name; A
// missing means opaque) into w * h * 4 bytes of RGBA8, row 0 at the top:
//   1. Environment background: rgb += (1 - A) * background, A = 1;
//   2. exposure: rgb *= 2^EV;
//   3. un-premultiply: c = rgb / A (c = 0 where A = 0);
//   4. tone map c to display-linear [0, 1];
//   5. Color background: c = c * A + decode(background_srgb) * (1 - A), A = 1;
//   6. sRGB piecewise encode (IEC 61966-2-1), round to 8 bits; alpha = round(255 A).
// The output has straight alpha. Errors: missing R/G/B channels, or an environment
// background image that is absent, of another size or without R/G/B.
Result<std::vector<uint8_t>> tonemap_to_rgba8(const FloatImage& beauty,
                                              const ToneMapOptions& options);

}  // namespace glint
