// Texture sampling: wrap, bilinear / nearest filtering, sRGB decode table and
// KHR_texture_transform, all on the importer's decoded 8-bit RGBA images.
#include "material/texture.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// The texel path is a few instructions per call and runs several times per shading
// point; GCC keeps some of these helpers out of line even under LTO unless told.
#if defined(__GNUC__)
#define GLINT_TEXEL_INLINE inline __attribute__((always_inline))
#else
#define GLINT_TEXEL_INLINE inline
#endif

namespace glint {

float srgb_to_linear(float c) {
    // IEC 61966-2-1: linear segment below 0.04045, 2.4 power above.
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

namespace {

// Both decode tables, built once during static initialisation so that a lookup needs no
// guard: code value -> sRGB EOTF, and code value -> value / 255.
struct DecodeTables {
    std::array<float, 256> srgb{};
    std::array<float, 256> unorm{};
    DecodeTables() {
        for (int i = 0; i < 256; ++i) {
            srgb[static_cast<size_t>(i)] = srgb_to_linear(static_cast<float>(i) / 255.0f);
            unorm[static_cast<size_t>(i)] = static_cast<float>(i) * (1.0f / 255.0f);
        }
    }
};
const DecodeTables kTables;

}  // namespace

const std::array<float, 256>& srgb_decode_table() { return kTables.srgb; }

namespace {

// KHR_texture_transform's matrix applied with its rotation's cosine c and sine s.
GLINT_TEXEL_INLINE vec2 transform_uv(float c, float s, const vec2& scale, const vec2& offset,
                                     const vec2& uv) {
    const float su = scale.x * uv.x;
    const float sv = scale.y * uv.y;
    return vec2(c * su + s * sv + offset.x, -s * su + c * sv + offset.y);
}

}  // namespace

vec2 apply_texture_transform(const TextureTransform& t, const vec2& uv) {
    if (!t.present) return uv;
    return transform_uv(std::cos(t.rotation), std::sin(t.rotation), t.scale, t.offset, uv);
}

int wrap_texel(int i, int n, WrapMode mode) {
    switch (mode) {
        case WrapMode::ClampToEdge:
            return std::clamp(i, 0, n - 1);
        case WrapMode::MirroredRepeat: {
            const int period = 2 * n;
            int k = i % period;
            if (k < 0) k += period;
            return k < n ? k : period - 1 - k;
        }
        case WrapMode::Repeat:
        default: {
            int k = i % n;
            return k < 0 ? k + n : k;
        }
    }
}

namespace {

// Brings a coordinate into a small range with the same wrapped result, so that the
// integer texel index cannot overflow for huge UVs (a repeat period of 1, a mirrored
// period of 2; clamping beyond [-1, 2] changes nothing).
GLINT_TEXEL_INLINE float reduce_coordinate(float x, WrapMode mode) {
    if (!is_finite(x)) return 0.0f;
    switch (mode) {
        case WrapMode::ClampToEdge:
            return std::clamp(x, -1.0f, 2.0f);
        case WrapMode::MirroredRepeat:
            return x - 2.0f * floor_exact(0.5f * x);
        case WrapMode::Repeat:
        default:
            return x - floor_exact(x);
    }
}

// wrap_texel() for the indices sample_image() produces after reduce_coordinate(): within
// one period of the valid range on either side ([-n, 2n) for repeat, [-2n, 4n) for
// mirrored repeat), where a compare and an add give the same result as the integer
// modulo, which costs a division per texel.
GLINT_TEXEL_INLINE int wrap_reduced(int i, int n, WrapMode mode) {
    switch (mode) {
        case WrapMode::ClampToEdge:
            return std::clamp(i, 0, n - 1);
        case WrapMode::MirroredRepeat: {
            const int period = 2 * n;
            int k = i < 0 ? i + period : (i >= period ? i - period : i);
            return k < n ? k : period - 1 - k;
        }
        case WrapMode::Repeat:
        default:
            return i < 0 ? i + n : (i >= n ? i - n : i);
    }
}

// One texel as linear RGBA: RGB through `rgb_table` (sRGB or unorm), alpha unorm.
GLINT_TEXEL_INLINE vec4 fetch(const uint8_t* pixels, int width, int x, int y,
                              const float* rgb_table) {
    const uint8_t* p = pixels + (static_cast<size_t>(y) * static_cast<size_t>(width) +
                                 static_cast<size_t>(x)) * 4u;
    return vec4(rgb_table[p[0]], rgb_table[p[1]], rgb_table[p[2]], kTables.unorm[p[3]]);
}

#if defined(__SSE2__)
// The bilinear blend in SSE2 (part of every x86-64 CPU), the renderer's most frequent
// texture operation: four lanes per texel instead of four scalar lookups and blends.
// Each operation is the one the scalar code does (the unorm table holds exactly
// float(i) * (1 / 255); glm::mix is x (1 - a) + y a), so the results are bit-identical.
GLINT_TEXEL_INLINE __m128 texel_sse(const uint8_t* p, bool srgb) {
    if (srgb) {
        const float* t = kTables.srgb.data();
        return _mm_setr_ps(t[p[0]], t[p[1]], t[p[2]], kTables.unorm[p[3]]);
    }
    uint32_t bits;
    std::memcpy(&bits, p, sizeof bits);
    const __m128i zero = _mm_setzero_si128();
    const __m128i b = _mm_cvtsi32_si128(static_cast<int>(bits));
    const __m128i d = _mm_unpacklo_epi16(_mm_unpacklo_epi8(b, zero), zero);
    return _mm_mul_ps(_mm_cvtepi32_ps(d), _mm_set1_ps(1.0f / 255.0f));
}

GLINT_TEXEL_INLINE __m128 mix_sse(__m128 x, __m128 y, float a) {
    return _mm_add_ps(_mm_mul_ps(x, _mm_set1_ps(1.0f - a)), _mm_mul_ps(y, _mm_set1_ps(a)));
}

GLINT_TEXEL_INLINE vec4 bilinear(const uint8_t* pixels, int w, int xa, int xb, int ya, int yb,
                                 float tx, float ty, bool srgb) {
    const uint8_t* row_a = pixels + static_cast<size_t>(ya) * static_cast<size_t>(w) * 4u;
    const uint8_t* row_b = pixels + static_cast<size_t>(yb) * static_cast<size_t>(w) * 4u;
    const size_t oa = static_cast<size_t>(xa) * 4u, ob = static_cast<size_t>(xb) * 4u;
    const __m128 top = mix_sse(texel_sse(row_a + oa, srgb), texel_sse(row_a + ob, srgb), tx);
    const __m128 bottom =
        mix_sse(texel_sse(row_b + oa, srgb), texel_sse(row_b + ob, srgb), tx);
    alignas(16) float out[4];
    _mm_store_ps(out, mix_sse(top, bottom, ty));
    return vec4(out[0], out[1], out[2], out[3]);
}
#else
GLINT_TEXEL_INLINE vec4 bilinear(const uint8_t* pixels, int w, int xa, int xb, int ya, int yb,
                                 float tx, float ty, bool srgb) {
    const float* table = srgb ? kTables.srgb.data() : kTables.unorm.data();
    const vec4 top =
        glm::mix(fetch(pixels, w, xa, ya, table), fetch(pixels, w, xb, ya, table), tx);
    const vec4 bottom =
        glm::mix(fetch(pixels, w, xa, yb, table), fetch(pixels, w, xb, yb, table), tx);
    return glm::mix(top, bottom, ty);
}
#endif

}  // namespace

TexelFootprint locate_texels(int w, int h, WrapMode wrap_s, WrapMode wrap_t, bool nearest,
                             const vec2& uv) {
    TexelFootprint f;
    f.nearest = nearest;
    const float x = reduce_coordinate(uv.x, wrap_s) * static_cast<float>(w);
    const float y = reduce_coordinate(uv.y, wrap_t) * static_cast<float>(h);
    if (nearest) {
        f.xa = wrap_reduced(static_cast<int>(floor_exact(x)), w, wrap_s);
        f.ya = wrap_reduced(static_cast<int>(floor_exact(y)), h, wrap_t);
        return f;
    }
    // Bilinear between the four texel centres around (x, y).
    const float fx = x - 0.5f;
    const float fy = y - 0.5f;
    const float x0f = floor_exact(fx);
    const float y0f = floor_exact(fy);
    f.tx = fx - x0f;
    f.ty = fy - y0f;
    const int x0 = static_cast<int>(x0f);
    const int y0 = static_cast<int>(y0f);
    f.xa = wrap_reduced(x0, w, wrap_s);
    f.xb = wrap_reduced(x0 + 1, w, wrap_s);
    f.ya = wrap_reduced(y0, h, wrap_t);
    f.yb = wrap_reduced(y0 + 1, h, wrap_t);
    return f;
}

namespace {

bool has_pixels(const Image& image) {
    return image.width > 0 && image.height > 0 &&
           image.pixels.size() >= static_cast<size_t>(image.width) *
                                      static_cast<size_t>(image.height) * 4u;
}

// The footprint's texels of an image with pixels, filtered.
GLINT_TEXEL_INLINE vec4 read_texels(const Image& image, const TexelFootprint& f,
                                    ColorSpace color_space) {
    const uint8_t* pixels = image.pixels.data();
    if (f.nearest)
        return fetch(pixels, image.width, f.xa, f.ya,
                     color_space == ColorSpace::Srgb ? kTables.srgb.data()
                                                     : kTables.unorm.data());
    return bilinear(pixels, image.width, f.xa, f.xb, f.ya, f.yb, f.tx, f.ty,
                    color_space == ColorSpace::Srgb);
}

// glTF 2.0, 5.26: a texture without a sampler uses repeat wrapping and auto filtering.
const Sampler kDefaultSampler{};

// The decoded image and the sampler of texture `ref`, or nullptr when the reference,
// its image or its pixels are missing (the material factor then applies alone).
const Image* resolve_texture(const Scene& scene, const TextureRef& ref,
                             const Sampler** sampler) {
    if (ref.texture < 0 || ref.texture >= static_cast<int32_t>(scene.textures.size()))
        return nullptr;
    const Texture& tex = scene.textures[static_cast<size_t>(ref.texture)];
    if (tex.image < 0 || tex.image >= static_cast<int32_t>(scene.images.size()))
        return nullptr;
    const Image& image = scene.images[static_cast<size_t>(tex.image)];
    if (!image.decoded()) return nullptr;
    const bool has_sampler =
        tex.sampler >= 0 && tex.sampler < static_cast<int32_t>(scene.samplers.size());
    *sampler = has_sampler ? &scene.samplers[static_cast<size_t>(tex.sampler)]
                           : &kDefaultSampler;
    return &image;
}

}  // namespace

vec4 sample_image(const Image& image, WrapMode wrap_s, WrapMode wrap_t, bool nearest,
                  const vec2& uv, ColorSpace color_space) {
    if (!has_pixels(image)) return vec4(1.0f);
    return read_texels(image,
                       locate_texels(image.width, image.height, wrap_s, wrap_t, nearest, uv),
                       color_space);
}

BoundTexture bind_texture(const Scene& scene, const TextureRef& ref) {
    BoundTexture t;
    if (!ref.valid()) return t;
    const Sampler* sampler = nullptr;
    const Image* image = resolve_texture(scene, ref, &sampler);
    if (!image || !has_pixels(*image)) return t;
    t.image = image;
    t.tex_coord = ref.tex_coord;
    t.wrap_s = sampler->wrap_s;
    t.wrap_t = sampler->wrap_t;
    t.nearest = sampler->mag_filter == FilterMode::Nearest;
    // apply_texture_transform, with its cosine and sine computed once here.
    t.transformed = ref.transform.present;
    if (t.transformed) {
        t.cos_rotation = std::cos(ref.transform.rotation);
        t.sin_rotation = std::sin(ref.transform.rotation);
        t.scale = ref.transform.scale;
        t.offset = ref.transform.offset;
    }
    return t;
}

namespace {

bool same_footprint(const BoundTexture& a, const BoundTexture& b) {
    auto bits = [](float x) {
        uint32_t u;
        std::memcpy(&u, &x, sizeof u);
        return u;
    };
    return a.image && b.image && a.image->width == b.image->width &&
           a.image->height == b.image->height && a.tex_coord == b.tex_coord &&
           a.wrap_s == b.wrap_s && a.wrap_t == b.wrap_t && a.nearest == b.nearest &&
           a.transformed == b.transformed &&
           (!a.transformed ||
            (bits(a.cos_rotation) == bits(b.cos_rotation) &&
             bits(a.sin_rotation) == bits(b.sin_rotation) &&
             bits(a.scale.x) == bits(b.scale.x) && bits(a.scale.y) == bits(b.scale.y) &&
             bits(a.offset.x) == bits(b.offset.x) && bits(a.offset.y) == bits(b.offset.y)));
}

}  // namespace

void bind_textures(const Scene& scene, const TextureRef* const* refs, BoundTexture* out,
                   int count) {
    // Only compared for equality, so the numbers' order across threads does not matter.
    static std::atomic<uint32_t> next_binding{1};
    uint32_t binding = next_binding.fetch_add(1, std::memory_order_relaxed);
    if (binding == 0) binding = next_binding.fetch_add(1, std::memory_order_relaxed);
    for (int i = 0; i < count; ++i) {
        out[i] = bind_texture(scene, *refs[i]);
        if (!out[i].image) continue;
        out[i].binding = binding;
        out[i].footprint = i;
        for (int j = 0; j < i; ++j)
            if (same_footprint(out[i], out[j])) {
                out[i].footprint = out[j].footprint;
                break;
            }
    }
}

vec4 TextureLookup::eval(const TextureRef& ref, ColorSpace color_space) {
    if (!ref.valid() || ref.tex_coord < 0 || ref.tex_coord >= uv_count_) return vec4(1.0f);
    return eval(bind_texture(scene_, ref), color_space);
}

vec4 TextureLookup::eval(const BoundTexture& t, ColorSpace color_space) {
    if (!t.image || t.tex_coord < 0 || t.tex_coord >= uv_count_) return vec4(1.0f);
    const Image& image = *t.image;
    if (t.footprint >= 0 && t.footprint == last_footprint_ && t.binding == last_binding_)
        return read_texels(image, last_, color_space);
    const vec2 uv = t.transformed ? transform_uv(t.cos_rotation, t.sin_rotation, t.scale,
                                                 t.offset, uv_sets_[t.tex_coord])
                                  : uv_sets_[t.tex_coord];
    // The footprint depends only on these. Equal bits give the same footprint; the
    // UV is compared bit for bit, so +0 / -0 or two NaN encodings merely recompute it.
    Key key{};
    key.width = image.width;
    key.height = image.height;
    key.wrap_s = t.wrap_s;
    key.wrap_t = t.wrap_t;
    key.nearest = t.nearest;
    std::memcpy(&key.u, &uv.x, sizeof key.u);
    std::memcpy(&key.v, &uv.y, sizeof key.v);
    if (!(has_last_ && key == last_key_)) {
        last_ = locate_texels(image.width, image.height, t.wrap_s, t.wrap_t, t.nearest, uv);
        last_key_ = key;
        has_last_ = true;
    }
    last_footprint_ = t.footprint;
    last_binding_ = t.binding;
    return read_texels(image, last_, color_space);
}

vec4 eval_texture(const Scene& scene, const TextureRef& ref, const vec2* uv_sets,
                  int uv_count, ColorSpace color_space) {
    return TextureLookup(scene, uv_sets, uv_count).eval(ref, color_space);
}

}  // namespace glint
