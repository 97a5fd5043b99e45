// The display transform: exposure, background compositing, un-premultiply, a tone
// curve (Khronos PBR Neutral, ACES fit, AgX approximation or clamp), sRGB encode and
// 8-bit quantisation with straight alpha. Sources of each curve are cited at the curve.
#include "film/tonemap.h"

#include <algorithm>
#include <cmath>

#include "core/srgb.h"

namespace glint {
namespace {

float max3(const vec3& c) { return std::max(c.x, std::max(c.y, c.z)); }
float min3(const vec3& c) { return std::min(c.x, std::min(c.y, c.z)); }

// Row-major 3x3 matrix times a column vector.
vec3 mul_rows(const float m[3][3], const vec3& v) {
    return vec3(m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
                m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z);
}

// Integer hash for the optional dither (Wellons' "lowbias32" mixer constants).
uint32_t hash32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

uint8_t quantize(float v, float dither) {
    const float scaled = std::min(std::max(v, 0.0f), 1.0f) * 255.0f + 0.5f + dither;
    return static_cast<uint8_t>(std::min(std::max(scaled, 0.0f), 255.0f));
}

}  // namespace

vec3 tonemap_neutral(const vec3& in) {
    // Specification constants: F90 = 0.04 (IoR 1.5 Fresnel at normal incidence),
    // Ks = 0.8 - F90 where compression starts, Kd = 0.15 desaturation speed.
    const float f90 = 0.04f;
    const float ks = 0.8f - f90;
    const float kd = 0.15f;
    const vec3 c = glm::max(in, vec3(0.0f));
    // Toe: subtract f, a smooth offset that removes the F90 floor from dark colours.
    const float x = min3(c);
    const float f = x <= 2.0f * f90 ? x - x * x / (4.0f * f90) : f90;
    const vec3 shifted = c - f;
    const float p = max3(shifted);
    if (p <= ks) return shifted;
    // Shoulder: compress the peak to p_n < 1 and desaturate toward white by g.
    const float pn = 1.0f - (1.0f - ks) * (1.0f - ks) / (p + 1.0f - 2.0f * ks);
    const float g = 1.0f / (kd * (p - pn) + 1.0f);
    return shifted * (pn / p) * g + vec3(pn) * (1.0f - g);
}

vec3 tonemap_aces(const vec3& in) {
    // sRGB -> ACES AP1 with the RRT's saturation folded in (Hill's ACESInputMat).
    static const float kInput[3][3] = {{0.59719f, 0.35458f, 0.04823f},
                                       {0.07600f, 0.90834f, 0.01566f},
                                       {0.02840f, 0.13383f, 0.83777f}};
    // ODT saturation and AP1 -> sRGB (Hill's ACESOutputMat).
    static const float kOutput[3][3] = {{1.60475f, -0.53108f, -0.07367f},
                                        {-0.10208f, 1.10813f, -0.00605f},
                                        {-0.00327f, -0.07276f, 1.07602f}};
    const vec3 v = mul_rows(kInput, glm::max(in, vec3(0.0f)));
    // Rational fit of RRT + ODT per channel.
    const vec3 a = v * (v + 0.0245786f) - 0.000090537f;
    const vec3 b = v * (0.983729f * v + 0.4329510f) + 0.238081f;
    return glm::clamp(mul_rows(kOutput, a / b), vec3(0.0f), vec3(1.0f));
}

vec3 tonemap_agx(const vec3& in) {
    // AgX inset (input) matrix and its inverse (outset), rows of the published
    // column-major GLSL matrices.
    static const float kInset[3][3] = {
        {0.842479062253094f, 0.0784335999999992f, 0.0792237451477643f},
        {0.0423282422610123f, 0.878468636469772f, 0.0791661274605434f},
        {0.0423756549057051f, 0.0784336f, 0.879142973793104f}};
    static const float kOutset[3][3] = {
        {1.19687900512017f, -0.0980208811401368f, -0.0990297440797205f},
        {-0.0528968517574562f, 1.15190312990417f, -0.0989611768448433f},
        {-0.0529716355144438f, -0.0980434501171241f, 1.15107367264116f}};
    // Log2 encoding over the AgX range [-12.47393, 4.026069] EV around 0.18 grey.
    const float min_ev = -12.47393f;
    const float max_ev = 4.026069f;
    vec3 v = mul_rows(kInset, glm::max(in, vec3(0.0f)));
    for (int i = 0; i < 3; ++i) {
        // 1e-10 keeps log2 finite for black; it lies far below min_ev anyway.
        const float ev = std::log2(std::max(v[i], 1e-10f));
        const float t = (std::min(std::max(ev, min_ev), max_ev) - min_ev) / (max_ev - min_ev);
        // Sixth-order polynomial fit of the AgX default contrast sigmoid.
        const float t2 = t * t;
        const float t4 = t2 * t2;
        v[i] = 15.5f * t4 * t2 - 40.14f * t4 * t + 31.96f * t4 - 6.868f * t2 * t +
               0.4298f * t2 + 0.1191f * t - 0.00232f;
    }
    // Back to Rec. 709 display values, then to display-linear with the 2.2 power the
    // sigmoid's output encoding assumes.
    v = glm::clamp(mul_rows(kOutset, v), vec3(0.0f), vec3(1.0f));
    return vec3(std::pow(v.x, 2.2f), std::pow(v.y, 2.2f), std::pow(v.z, 2.2f));
}

vec3 tonemap_clamp(const vec3& c) { return glm::clamp(c, vec3(0.0f), vec3(1.0f)); }

vec3 apply_tone_mapper(ToneMapper mapper, const vec3& c) {
    switch (mapper) {
        case ToneMapper::Neutral: return glm::clamp(tonemap_neutral(c), vec3(0.0f), vec3(1.0f));
        case ToneMapper::Aces: return tonemap_aces(c);
        case ToneMapper::Agx: return tonemap_agx(c);
        case ToneMapper::None: return tonemap_clamp(c);
    }
    return tonemap_clamp(c);
}

std::optional<ToneMapper> parse_tone_mapper(const std::string& name) {
    if (name == "neutral") return ToneMapper::Neutral;
    if (name == "aces") return ToneMapper::Aces;
    if (name == "agx") return ToneMapper::Agx;
    if (name == "none") return ToneMapper::None;
    return std::nullopt;
}

const char* tone_mapper_name(ToneMapper mapper) {
    switch (mapper) {
        case ToneMapper::Neutral: return "neutral";
        case ToneMapper::Aces: return "aces";
        case ToneMapper::Agx: return "agx";
        case ToneMapper::None: return "none";
    }
    return "none";
}

Result<std::vector<uint8_t>> tonemap_to_rgba8(const FloatImage& beauty,
                                              const ToneMapOptions& options) {
    const int ri = beauty.find_channel("R");
    const int gi = beauty.find_channel("G");
    const int bi = beauty.find_channel("B");
    const int ai = beauty.find_channel("A");
    if (beauty.empty() || ri < 0 || gi < 0 || bi < 0)
        return Error{"tone mapping: the image has no R, G, B channels"};
    const FloatImage* env = options.background_radiance;
    int er = -1, eg = -1, eb = -1;
    if (options.background == BackgroundMode::Environment) {
        if (!env || env->width != beauty.width || env->height != beauty.height)
            return Error{"tone mapping: the environment background image is missing or "
                         "not the size of the render"};
        er = env->find_channel("R");
        eg = env->find_channel("G");
        eb = env->find_channel("B");
        if (er < 0 || eg < 0 || eb < 0)
            return Error{"tone mapping: the environment background has no R, G, B"};
    }
    const float scale = std::exp2(options.exposure_ev);
    const vec3 background_linear(srgb_decode(options.background_srgb.x),
                                 srgb_decode(options.background_srgb.y),
                                 srgb_decode(options.background_srgb.z));

    std::vector<uint8_t> out(size_t(beauty.width) * size_t(beauty.height) * 4);
    for (int y = 0; y < beauty.height; ++y) {
        for (int x = 0; x < beauty.width; ++x) {
            vec3 rgb(beauty.at(x, y, ri), beauty.at(x, y, gi), beauty.at(x, y, bi));
            float a = ai >= 0 ? beauty.at(x, y, ai) : 1.0f;
            if (!is_finite(rgb)) rgb = vec3(0.0f);
            a = is_finite(a) ? std::min(std::max(a, 0.0f), 1.0f) : 0.0f;
            // 1. Environment seen through uncovered parts of the pixel.
            if (options.background == BackgroundMode::Environment) {
                const vec3 bg(env->at(x, y, er), env->at(x, y, eg), env->at(x, y, eb));
                if (is_finite(bg)) rgb += (1.0f - a) * bg;
                a = 1.0f;
            }
            // 2-3. Exposure, then straight colour. A pixel with no coverage carries no
            // colour (with a transparent background its RGB is 0 anyway).
            rgb *= scale;
            vec3 c = a > 0.0f ? rgb / a : vec3(0.0f);
            // 4. Tone curve to display-linear [0, 1].
            c = apply_tone_mapper(options.mapper, c);
            // 5. Solid background in display-linear light.
            if (options.background == BackgroundMode::Color) {
                c = c * a + background_linear * (1.0f - a);
                a = 1.0f;
            }
            // 6. Encode and quantise. Dither spans +-0.5 LSB (uniform), from a hash of
            // pixel and channel only, so output never depends on threads or time.
            uint8_t* px = &out[(size_t(y) * size_t(beauty.width) + size_t(x)) * 4];
            for (int ch = 0; ch < 3; ++ch) {
                float dither = 0.0f;
                if (options.dither) {
                    const uint32_t h = hash32(uint32_t(x) * 0x9E3779B1U ^
                                              hash32(uint32_t(y) * 3U + uint32_t(ch)));
                    dither = float(h >> 8) * (1.0f / 16777216.0f) - 0.5f;
                }
                px[ch] = quantize(srgb_encode(c[ch]), dither);
            }
            px[3] = quantize(a, 0.0f);
        }
    }
    return out;
}

}  // namespace glint
