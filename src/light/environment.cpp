// Environment lights: the equirectangular mapping, uniform / map / procedural studio
// environments, and their importance sampling by a 2D piecewise-constant distribution.
#include "light/environment.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/color.h"
#include "core/fast_math.h"

namespace glint {

// Both mappings run for every light sample and escaped ray of a map-lit render, so
// they use core/fast_math.h's polynomials (within two float ulps of libm's functions:
// a texel boundary moves by at most 1.6e-4 of a texel).
vec2 direction_to_equirect(const vec3& d) {
    const float u = 0.5f + fast_atan2(d.x, -d.z) * (0.5f * kInvPi);
    const float v = fast_acos(std::clamp(d.y, -1.0f, 1.0f)) * kInvPi;
    return vec2(u, v);
}

vec3 equirect_to_direction(const vec2& uv, float* sin_theta) {
    const float phi = (uv.x - 0.5f) * 2.0f * kPi;
    const float theta = uv.y * kPi;
    float sin_t = 0.0f, cos_t = 0.0f, sin_p = 0.0f, cos_p = 0.0f;
    fast_sincos(theta, &sin_t, &cos_t);
    fast_sincos(phi, &sin_p, &cos_p);
    *sin_theta = sin_t;
    return vec3(sin_t * sin_p, cos_t, -sin_t * cos_p);
}

vec3 equirect_to_direction(const vec2& uv) {
    float sin_theta = 0.0f;
    return equirect_to_direction(uv, &sin_theta);
}

Environment Environment::make_uniform(const vec3& radiance) {
    Environment env;
    env.kind_ = Kind::Uniform;
    env.uniform_ = is_finite(radiance) ? glm::max(radiance, vec3(0.0f)) : vec3(0.0f);
    env.luminance_integral_ = 4.0f * kPi * luminance(env.uniform_);
    return env;
}

Environment Environment::make_from_rgb(int width, int height, std::vector<float> rgb,
                                       float rotation_rad, float intensity) {
    Environment env;
    env.kind_ = Kind::Map;
    env.width_ = std::max(width, 0);
    env.height_ = std::max(height, 0);
    env.rgb_ = std::move(rgb);
    env.rgb_.resize(static_cast<size_t>(env.width_) * static_cast<size_t>(env.height_) * 3u,
                    0.0f);
    const float scale = is_finite(intensity) ? std::max(intensity, 0.0f) : 1.0f;
    for (float& v : env.rgb_) v = (is_finite(v) && v > 0.0f) ? v * scale : 0.0f;
    const float rot = is_finite(rotation_rad) ? rotation_rad : 0.0f;
    env.cos_rot_ = std::cos(rot);
    env.sin_rot_ = std::sin(rot);
    env.build_distribution();
    return env;
}

Result<Environment> Environment::make_from_image(const FloatImage& image, float rotation_rad,
                                                 float intensity, Diagnostics& diagnostics) {
    if (image.empty() || image.data.size() < static_cast<size_t>(image.width) *
                                                 static_cast<size_t>(image.height) *
                                                 image.channels.size())
        return Error{"environment image is empty or truncated; no environment light"};
    int cr = image.find_channel("R"), cg = image.find_channel("G"),
        cb = image.find_channel("B");
    if (cr < 0 || cg < 0 || cb < 0) {
        cr = 0;
        cg = image.channel_count() >= 3 ? 1 : 0;
        cb = image.channel_count() >= 3 ? 2 : 0;
    }
    std::vector<float> rgb(static_cast<size_t>(image.width) *
                           static_cast<size_t>(image.height) * 3u);
    size_t bad = 0;
    size_t o = 0;
    for (int y = 0; y < image.height; ++y) {
        for (int x = 0; x < image.width; ++x) {
            for (const int c : {cr, cg, cb}) {
                const float v = image.at(x, y, c);
                if (!is_finite(v) || v < 0.0f) ++bad;
                rgb[o++] = v;
            }
        }
    }
    if (bad > 0)
        diagnostics.warn("environment image: " + std::to_string(bad) +
                         " negative or non-finite channel values; read as 0");
    return make_from_rgb(image.width, image.height, std::move(rgb), rotation_rad, intensity);
}

Environment Environment::make_studio(float rotation_rad, float intensity) {
    // 512 x 256: the lights are soft (tens of degrees), so this resolution resolves them
    // with texels of 0.7 degrees while the map and its tables stay ~2 MB.
    constexpr int kWidth = 512;
    constexpr int kHeight = 256;
    return make_from_rgb(kWidth, kHeight, make_studio_image(kWidth, kHeight), rotation_rad,
                         intensity);
}

void Environment::build_distribution() {
    const auto w = static_cast<size_t>(width_);
    const auto h = static_cast<size_t>(height_);
    // Cells: halve the coarse grid while it is wider than 256 cells, the map divides
    // evenly and cells stay within kMaxBlock: a 1k map gets 256 x 128 cells (coarse
    // tables of ~400 KB with their guides), a 2k map 512 x 256.
    constexpr size_t kMaxCoarseWidth = 256;
    size_t f = 1;
    int shift = 0;
    while (w / f > kMaxCoarseWidth && f < static_cast<size_t>(kMaxBlock) && w % (2 * f) == 0 &&
           h % (2 * f) == 0) {
        f *= 2;
        ++shift;
    }
    block_ = static_cast<int>(f);
    block_shift_ = shift;

    texels_.assign(w * h, vec4(0.0f));
    double sum = 0.0;
    for (size_t y = 0; y < h; ++y) {
        const float sin_theta =
            std::sin(kPi * (static_cast<float>(y) + 0.5f) / static_cast<float>(h));
        const float* row = rgb_.data() + y * w * 3u;
        for (size_t x = 0; x < w; ++x) {
            const vec3 rgb(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
            vec4& out = texels_[texel_index(static_cast<int>(x), static_cast<int>(y))];
            out = vec4(rgb, luminance(rgb) * sin_theta);
            sum += out.w;
        }
    }
    std::vector<float>().swap(rgb_);
    fine_mean_ = w * h > 0 ? static_cast<float>(sum / static_cast<double>(w * h)) : 0.0f;
    // Each texel spans (2 pi / w) (pi / h) sin(theta) steradians, so the integral of the
    // luminance is 2 pi^2 times the mean of the weights.
    luminance_integral_ = 2.0f * kPi * kPi * fine_mean_;

    // The coarse level: each cell's summed weight (its records are contiguous).
    const size_t cw = w / f, ch = h / f, n = f * f;
    std::vector<float> coarse(cw * ch, 0.0f);
    for (size_t c = 0; c < cw * ch; ++c) {
        double acc = 0.0;
        for (size_t k = 0; k < n; ++k) acc += texels_[c * n + k].w;
        coarse[c] = static_cast<float>(acc);
    }
    coarse_.build(coarse.data(), static_cast<int>(cw), static_cast<int>(ch));

    // Cell cones. A direction of row y's cell lies within dtheta / 2 of the centre's
    // latitude and then, along that latitude circle (no shorter than the great circle),
    // within sin(theta) dphi / 2 of its azimuth: the angle to the centre is at most
    // dtheta / 2 + max sin(theta) dphi / 2 over the row. The margin (1e-3 in the
    // cosine) dwarfs the mapping's rounding (about 1e-6, core/fast_math.h).
    constexpr double kMargin = 1e-3;
    constexpr double pi = 3.14159265358979323846;
    const double dtheta = pi / static_cast<double>(ch);
    const double dphi = 2.0 * pi / static_cast<double>(cw);
    cell_rows_.assign(ch, CellRow{});
    for (size_t y = 0; y < ch; ++y) {
        const double t0 = dtheta * static_cast<double>(y), t1 = t0 + dtheta;
        const double tc = 0.5 * (t0 + t1);
        const double max_sin =
            t0 <= 0.5 * pi && t1 >= 0.5 * pi ? 1.0 : std::max(std::sin(t0), std::sin(t1));
        const double angle = 0.5 * dtheta + max_sin * 0.5 * dphi;
        CellRow& row = cell_rows_[y];
        row.sin_theta = static_cast<float>(std::sin(tc));
        row.cos_theta = static_cast<float>(std::cos(tc));
        row.below = angle < 0.5 * pi ? static_cast<float>(std::sin(angle) + kMargin) : 2.0f;
    }
    cell_columns_.assign(cw, vec2(0.0f));
    for (size_t x = 0; x < cw; ++x) {
        // equirect_to_direction at the equator: (sin phi, 0, -cos phi), then rotated.
        const double phi =
            2.0 * pi * ((static_cast<double>(x) + 0.5) / static_cast<double>(cw) - 0.5);
        const vec3 world = to_world(vec3(static_cast<float>(std::sin(phi)), 0.0f,
                                         static_cast<float>(-std::cos(phi))));
        cell_columns_[x] = vec2(world.x, world.z);
    }
}

size_t Environment::texel_index(int x, int y) const {
    const auto ux = static_cast<size_t>(x), uy = static_cast<size_t>(y);
    if (block_shift_ == 0) return uy * static_cast<size_t>(width_) + ux;
    const auto s = static_cast<size_t>(block_shift_);
    const size_t mask = (size_t{1} << s) - 1;
    const size_t cell = (uy >> s) * (static_cast<size_t>(width_) >> s) + (ux >> s);
    return (cell << (2 * s)) + ((uy & mask) << s) + (ux & mask);
}

vec3 Environment::to_local(const vec3& d) const {
    // Inverse rotation R_y(-rot).
    return vec3(cos_rot_ * d.x - sin_rot_ * d.z, d.y, sin_rot_ * d.x + cos_rot_ * d.z);
}

vec3 Environment::to_world(const vec3& d) const {
    return vec3(cos_rot_ * d.x + sin_rot_ * d.z, d.y, -sin_rot_ * d.x + cos_rot_ * d.z);
}

vec3 Environment::eval(const vec3& dir) const {
    float pdf = 0.0f;
    return eval(dir, &pdf);
}

vec3 Environment::eval(const vec3& dir, float* pdf_out) const {
    return eval(locate(dir), pdf_out);
}

EnvironmentTexel Environment::locate(const vec3& dir) const {
    EnvironmentTexel t;
    // A non-finite direction (from a degenerate path) sees nothing and has no density.
    if (kind_ != Kind::Map || width_ == 0 || height_ == 0 || !is_finite(dir)) return t;
    const vec3 local = to_local(dir);
    vec2 uv = direction_to_equirect(local);
    uv.x -= std::floor(uv.x);  // atan2 gives [-pi, pi]; u = 1 wraps to column 0
    uv = glm::min(uv, vec2(kOneMinusEpsilon));
    const int x = std::clamp(static_cast<int>(uv.x * static_cast<float>(width_)), 0, width_ - 1);
    const int y = std::clamp(static_cast<int>(uv.y * static_cast<float>(height_)), 0, height_ - 1);
    t.index = texel_index(x, y);
    // sin(theta) from x and z: exact near the poles, where 1 - y^2 cancels.
    t.sin_theta = std::sqrt(local.x * local.x + local.z * local.z);
    t.valid = true;
    return t;
}

void Environment::prefetch(const EnvironmentTexel& texel) const {
#if defined(__GNUC__)
    if (texel.valid) __builtin_prefetch(texels_.data() + texel.index);
#else
    (void)texel;
#endif
}

vec3 Environment::eval(const EnvironmentTexel& texel, float* pdf_out) const {
    if (kind_ == Kind::Uniform) {
        *pdf_out = uniform_sphere_pdf();
        return uniform_;
    }
    *pdf_out = 0.0f;
    if (!texel.valid) return vec3(0.0f);
    const vec4& record = texels_[texel.index];
    // 2 pi^2 fine_mean_ sin(theta) (see sample_cell); 0 (black map, pole, underflow):
    // no density.
    const float scale = luminance_integral_ * texel.sin_theta;
    if (scale > 0.0f) *pdf_out = record.w / scale;
    return vec3(record);
}

EnvironmentSample Environment::sample(const vec2& u) const {
    return sample_cell(choose_cell(u));
}

EnvironmentCell Environment::choose_cell(const vec2& u) const {
    return choose_cell(u, vec3(0.0f));
}

EnvironmentCell Environment::choose_cell(const vec2& u, const vec3& above) const {
    EnvironmentCell c;
    if (kind_ == Kind::Uniform) {
        c.fx = u.x;
        c.fy = u.y;
        return c;
    }
    if (is_black()) return c;
    // Level 1: a cell of the coarse grid, and the position inside it.
    uint32_t column = 0, row = 0;
    vec2 at(0.0f);
    const bool positive = coarse_.sample_point(u, &at, &column, &row);
    // A non-finite u (never from glint's sampler) gives a non-finite position: no sample.
    if (!positive || !is_finite(at)) return c;
    // The cell is the one the distribution chose, not floor(at * size): rounding in the
    // continuous coordinate can reach the next cell, which may have no weight.
    const int cw = coarse_.width();
    // A cell wholly below the caller's surface: no sample, and no read of its records
    // (an opaque surface rejects about half of a map's samples so).
    const CellRow& cone = cell_rows_[row];
    const vec2& azimuth = cell_columns_[column];
    if (cone.sin_theta * (azimuth.x * above.x + azimuth.y * above.z) +
            cone.cos_theta * above.y <
        -cone.below)
        return c;
    c.cx = static_cast<int>(column);
    c.cy = static_cast<int>(row);
    c.fx = std::clamp(at.x * static_cast<float>(cw) - static_cast<float>(c.cx), 0.0f,
                      kOneMinusEpsilon);
    c.fy = std::clamp(at.y * static_cast<float>(coarse_.height()) - static_cast<float>(c.cy),
                      0.0f, kOneMinusEpsilon);
    const auto n = static_cast<size_t>(block_) * static_cast<size_t>(block_);
    c.records = texels_.data() +
                (static_cast<size_t>(c.cy) * static_cast<size_t>(cw) + static_cast<size_t>(c.cx)) * n;
#if defined(__GNUC__)
    // The cell's records: n x 16 bytes from a 64-byte boundary (texels_ is aligned and a
    // cell of n = 1, 4 or 16 records starts at a multiple of n), i.e. one to four lines.
    for (size_t b = 0; b < n * sizeof(vec4); b += 64)
        __builtin_prefetch(reinterpret_cast<const char*>(c.records) + b);
#endif
    return c;
}

EnvironmentSample Environment::sample_cell(const EnvironmentCell& c) const {
    EnvironmentSample s;
    if (kind_ == Kind::Uniform) {
        s.wi = sample_uniform_sphere(vec2(c.fx, c.fy));
        s.radiance = uniform_;
        s.pdf = uniform_sphere_pdf();
        return s;
    }
    if (!c.records) return s;
    const int cx = c.cx, cy = c.cy, f = block_;
    const float fx = c.fx;
    float fy = c.fy;
    // Level 2: the texel inside the cell, in proportion to its weight. fy picks it and
    // is rescaled to a fresh uniform number inside the texel; fx is kept as the
    // texel's u offset.
    const auto n = static_cast<size_t>(f) * static_cast<size_t>(f);
    const vec4* cell = c.records;
    float prefix[kMaxBlock * kMaxBlock];  // n <= kMaxBlock^2 (build_distribution)
    float total = 0.0f;
    for (size_t k = 0; k < n; ++k) prefix[k] = (total += cell[k].w);
    // The first texel whose inclusive prefix exceeds fy * total (upper_bound); texels of
    // weight 0 are never chosen. Rounding can put the target at the very top: then the
    // last texel with weight is.
    const float target = fy * total;
    size_t k = std::min(upper_bound_index(prefix, n, target), n - 1);
    while (k > 0 && !(cell[k].w > 0.0f)) --k;
    const float lo = k > 0 ? prefix[k - 1] : 0.0f;
    fy = std::clamp(cell[k].w > 0.0f ? (target - lo) / cell[k].w : 0.5f, 0.0f,
                    kOneMinusEpsilon);
    const int tx = cx * f + static_cast<int>(k % static_cast<size_t>(f));
    const int ty = cy * f + static_cast<int>(k / static_cast<size_t>(f));
    const vec4& record = cell[k];
    const float weight = record.w;
    if (!(weight > 0.0f)) return s;
    const vec2 uv(std::min((static_cast<float>(tx) + fx) / static_cast<float>(width_),
                           kOneMinusEpsilon),
                  std::min((static_cast<float>(ty) + fy) / static_cast<float>(height_),
                           kOneMinusEpsilon));
    // sin(theta) comes with the direction, which computes it anyway.
    float sin_theta = 0.0f;
    const vec3 local = equirect_to_direction(uv, &sin_theta);
    // pdf(uv) = weight / fine_mean_, and the Jacobian of (u, v) -> direction is
    // d omega = 2 pi^2 sin(theta) du dv; luminance_integral_ = 2 pi^2 fine_mean_, so one
    // division gives the solid-angle density. 0 (a pole, underflow): no sample.
    const float scale = luminance_integral_ * sin_theta;
    if (!(scale > 0.0f)) return s;
    s.wi = to_world(local);
    s.radiance = vec3(record);
    s.pdf = weight / scale;
    return s;
}

float Environment::pdf(const vec3& dir) const {
    float p = 0.0f;
    eval(dir, &p);
    return p;
}

// ---------------------------------------------------------------------------------------
// The studio map

namespace {

float smoothstep(float e0, float e1, float x) {
    const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
    return t * t * (3.0f - 2.0f * t);
}

struct SoftLight {
    vec3 direction;   // toward the light (unnormalised)
    float inner_deg;  // full radiance inside
    float outer_deg;  // zero outside
    vec3 radiance;
};

vec3 studio_radiance(const vec3& d) {
    // Dome: light grey at the zenith, a little darker at the horizon, then a darker
    // floor; the transition spans ~10 degrees below the horizon so there is no hard line.
    const float up = smoothstep(-0.02f, 1.0f, d.y);
    const vec3 dome = glm::mix(vec3(0.20f), vec3(0.34f), up);
    const vec3 floor_color(0.07f);
    const float above = smoothstep(-0.18f, 0.0f, d.y);
    vec3 l = glm::mix(floor_color, dome, above);

    // Camera on +Z looking at -Z: its left is -X. Radiances chosen so the key dominates
    // (about 4:1 over the fill in irradiance) with a bright, narrow rim for edge highlights.
    static const SoftLight kLights[] = {
        {vec3(-0.55f, 0.60f, 0.60f), 12.0f, 30.0f, vec3(9.0f, 8.8f, 8.5f)},   // key
        {vec3(0.85f, 0.20f, 0.45f), 20.0f, 50.0f, vec3(0.8f, 0.82f, 0.85f)},  // fill
        {vec3(0.30f, 0.50f, -0.80f), 6.0f, 16.0f, vec3(7.0f)},                 // rim
    };
    for (const SoftLight& s : kLights) {
        const float c = glm::dot(d, glm::normalize(s.direction));
        const float w = smoothstep(std::cos(s.outer_deg * kPi / 180.0f),
                                   std::cos(s.inner_deg * kPi / 180.0f), c);
        l += w * s.radiance;
    }
    return l;
}

}  // namespace

std::vector<float> make_studio_image(int width, int height) {
    const auto w = static_cast<size_t>(std::max(width, 1));
    const auto h = static_cast<size_t>(std::max(height, 1));
    std::vector<float> rgb(w * h * 3u);
    const vec3 key_dir = glm::normalize(vec3(-0.55f, 0.60f, 0.60f));
    double key_irradiance = 0.0;
    for (size_t y = 0; y < h; ++y) {
        const float v = (static_cast<float>(y) + 0.5f) / static_cast<float>(h);
        const float solid_angle = 2.0f * kPi * kPi * std::sin(v * kPi) /
                                  static_cast<float>(w * h);
        for (size_t x = 0; x < w; ++x) {
            const float u = (static_cast<float>(x) + 0.5f) / static_cast<float>(w);
            const vec3 d = equirect_to_direction(vec2(u, v));
            const vec3 l = studio_radiance(d);
            float* p = rgb.data() + (y * w + x) * 3u;
            p[0] = l.x;
            p[1] = l.y;
            p[2] = l.z;
            key_irradiance += luminance(l) * std::max(0.0f, glm::dot(d, key_dir)) * solid_angle;
        }
    }
    // Normalise: a white Lambertian surface facing the key reflects radiance E / pi = 1.
    const auto scale = static_cast<float>(kPi / std::max(key_irradiance, 1e-6));
    for (float& c : rgb) c *= scale;
    return rgb;
}

}  // namespace glint
