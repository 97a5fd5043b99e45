// Texture lookups for shading: the decoded 8-bit RGBA glint::Image, its glTF sampler
// (wrap modes per axis, nearest or bilinear) and KHR_texture_transform, returning linear
// RGBA. Colour textures (base colour, emissive) are sRGB-decoded through a 256-entry
// table; data textures (metallic-roughness, normal) are read linearly.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "glint/math.h"
#include "glint/scene.h"

namespace glint {

enum class ColorSpace { Linear, Srgb };

// The piecewise sRGB EOTF (IEC 61966-2-1) for each 8-bit code value.
const std::array<float, 256>& srgb_decode_table();
float srgb_to_linear(float encoded);

// KHR_texture_transform: uv' = T * R * S * uv, i.e.
//   u' = cos(r) sx u + sin(r) sy v + ox,   v' = -sin(r) sx u + cos(r) sy v + oy.
// This is the extension's matrix read row by row, the reading its own example confirms
// (offset [0, 1], rotation pi/2, scale 0.5 selects the lower-left quadrant).
vec2 apply_texture_transform(const TextureTransform& t, const vec2& uv);

// std::floor with the same result for every finite float and infinity (signed zeros
// included; a NaN stays a NaN, a signalling one is not quieted), branch-free and always
// inline: GCC inlines std::floor in an ordinary build, but the LTO-linked glint called
// libm's floorf up to four times per texture lookup (seen in perf), and clang always
// does. Floats of magnitude 2^23 and above are already integers.
inline float floor_exact(float x) {
    if (!(std::fabs(x) < 8388608.0f)) return x;
    const float t = static_cast<float>(static_cast<int32_t>(x));  // truncated toward zero
    // t - 1 below a negative non-integer; copysign keeps the sign of a zero (-0 -> -0).
    return std::copysign(t - (t > x ? 1.0f : 0.0f), x);
}

// Wraps an integer texel coordinate into [0, n) (glTF 2.0, 5.26 "sampler.wrapS").
int wrap_texel(int i, int n, WrapMode mode);

// Samples a decoded image at uv (glTF convention: (0,0) is the top-left corner of the
// image, texel centres at (i + 0.5) / width). `nearest` picks the closest texel instead
// of the bilinear blend. RGB is decoded per `color_space`, alpha is always linear.
// An undecoded image (no pixels) returns (1,1,1,1) so that the factor alone remains.
vec4 sample_image(const Image& image, WrapMode wrap_s, WrapMode wrap_t, bool nearest,
                  const vec2& uv, ColorSpace color_space);

// Where a lookup reads: the texel columns and rows around uv and the bilinear weights
// of the second ones (nearest: xa and ya only), for an image of size w x h sampled with
// the given wrap modes. sample_image() is locate_texels() followed by the filter.
struct TexelFootprint {
    int xa = 0, xb = 0, ya = 0, yb = 0;
    float tx = 0.0f, ty = 0.0f;
    bool nearest = false;
};
TexelFootprint locate_texels(int w, int h, WrapMode wrap_s, WrapMode wrap_t, bool nearest,
                             const vec2& uv);

// A texture reference resolved once (per frame) instead of per lookup: its decoded
// image (null when the reference, the image or its pixels are missing: the factor then
// applies alone), the sampler's modes, and KHR_texture_transform with its cosine and
// sine computed. `footprint` numbers the distinct (image size, wrap, filter, UV set,
// transform) combinations among the textures bound together (bind_textures): two of
// them with the same number read the same texel positions at any surface point; numbers
// of different bind_textures() calls are told apart by `binding`. Borrows the scene's
// image: valid while the scene lives unchanged.
struct BoundTexture {
    const Image* image = nullptr;
    int32_t tex_coord = 0;
    WrapMode wrap_s = WrapMode::Repeat;
    WrapMode wrap_t = WrapMode::Repeat;
    bool nearest = false;
    bool transformed = false;
    float cos_rotation = 1.0f, sin_rotation = 0.0f;
    vec2 scale{1.0f}, offset{0.0f};
    int32_t footprint = -1;  // -1: unknown (compare the UV instead)
    uint32_t binding = 0;    // the bind_textures() call (0: bind_texture alone)
};
BoundTexture bind_texture(const Scene& scene, const TextureRef& ref);
// Binds `count` references together, numbering their footprints.
void bind_textures(const Scene& scene, const TextureRef* const* refs, BoundTexture* out,
                   int count);

// Evaluates the textures of one surface point (eval_texture() is one such lookup),
// computing each distinct footprint once: a lookup at the same transformed UV, with the same wrap and
// filter modes, in an image of the same size as the previous lookup reuses its texel
// indices and weights. glTF materials usually share all of these across their base
// colour, metallic-roughness, normal and emissive maps. Borrows scene and uv_sets.
class TextureLookup {
public:
    TextureLookup(const Scene& scene, const vec2* uv_sets, int uv_count)
        : scene_(scene), uv_sets_(uv_sets), uv_count_(uv_count) {}
    vec4 eval(const TextureRef& ref, ColorSpace color_space);
    // The same value for a bound texture (bind_texture of the same scene), reusing the
    // footprint of the previous lookup by footprint number alone when it has one.
    vec4 eval(const BoundTexture& texture, ColorSpace color_space);

private:
    struct Key {
        int width, height;
        WrapMode wrap_s, wrap_t;
        bool nearest;
        uint32_t u, v;  // the transformed UV's bits
        bool operator==(const Key& o) const {
            return width == o.width && height == o.height && wrap_s == o.wrap_s &&
                   wrap_t == o.wrap_t && nearest == o.nearest && u == o.u && v == o.v;
        }
    };
    const Scene& scene_;
    const vec2* uv_sets_;
    int uv_count_;
    bool has_last_ = false;
    Key last_key_{};
    int32_t last_footprint_ = -1;  // the bound footprint number of last_, or -1
    uint32_t last_binding_ = 0;    // and its binding
    TexelFootprint last_;
};

// Samples texture `ref` of `scene` at the UV set ref.tex_coord (given in uv_sets),
// applying the texture transform and the texture's sampler (the default sampler when it
// has none: REPEAT, linear). Nearest filtering is used when the sampler's mag filter is
// NEAREST (glint has no footprint, so every lookup counts as magnification). Returns
// (1,1,1,1) when the reference is invalid, the image is missing or undecoded, or the
// mesh lacks that UV set: the material factor then applies alone (the importer warns).
vec4 eval_texture(const Scene& scene, const TextureRef& ref, const vec2* uv_sets,
                  int uv_count, ColorSpace color_space);

}  // namespace glint
