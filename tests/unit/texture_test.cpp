// Tests of src/material/texture.h: sRGB decode table, wrap modes, nearest and bilinear
// sampling on small hand-made images, KHR_texture_transform (the extension's own
// example), texCoord set selection and the fallbacks for missing data.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <vector>

#include "material/texture.h"

namespace glint {
namespace {

// A w x h RGBA image whose texel (x, y) has R = 10 x + 1, G = 10 y + 1, B = 7, A = 255.
Image make_image(int w, int h) {
    Image img;
    img.width = w;
    img.height = h;
    img.pixels.resize(static_cast<size_t>(w * h * 4));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t* p = img.pixels.data() + (y * w + x) * 4;
            p[0] = static_cast<uint8_t>(10 * x + 1);
            p[1] = static_cast<uint8_t>(10 * y + 1);
            p[2] = 7;
            p[3] = 255;
        }
    return img;
}

float code(int v) { return static_cast<float>(v) / 255.0f; }

TEST(Srgb, DecodeTableKnownValues) {
    const auto& t = srgb_decode_table();
    EXPECT_EQ(t[0], 0.0f);
    EXPECT_NEAR(t[255], 1.0f, 1e-6f);
    // Linear segment: 10/255 / 12.92.
    EXPECT_NEAR(t[10], 10.0f / 255.0f / 12.92f, 1e-7f);
    // Published values of the sRGB EOTF: code 188 -> 0.5029, code 128 -> 0.2159.
    EXPECT_NEAR(t[188], 0.5029f, 2e-4f);
    EXPECT_NEAR(t[128], 0.2159f, 2e-4f);
    for (int i = 1; i < 256; ++i) EXPECT_GT(t[i], t[i - 1]);
}

// floor_exact replaces std::floor in texture lookups, so it must give the same bits for
// every float: signed zeros, NaN, infinities, huge and tiny values, halves and
// neighbours of integers, and a random sample of all bit patterns.
TEST(FloorExact, SameBitsAsStdFloor) {
    const auto bits = [](float v) {
        uint32_t b;
        std::memcpy(&b, &v, sizeof b);
        return b;
    };
    std::vector<float> values = {0.0f, -0.0f, 0.5f, -0.5f, 1.0f, -1.0f, 1.5f, -1.5f,
                                 2.0f, -2.0f, 1e-30f, -1e-30f, 8388607.5f, -8388607.5f,
                                 8388608.0f, -8388608.0f, 16777217.0f, 3e38f, -3e38f,
                                 std::numeric_limits<float>::denorm_min(),
                                 -std::numeric_limits<float>::denorm_min(),
                                 std::numeric_limits<float>::infinity(),
                                 -std::numeric_limits<float>::infinity()};
    for (int i = -2050; i <= 2050; ++i) {
        const float f = static_cast<float>(i);
        values.insert(values.end(), {f, std::nextafter(f, 1e9f), std::nextafter(f, -1e9f),
                                     f + 0.5f, f * 0.001f});
    }
    std::mt19937 rng(7);
    for (int i = 0; i < 200000; ++i) {
        const uint32_t b = static_cast<uint32_t>(rng());
        float v;
        std::memcpy(&v, &b, sizeof v);
        values.push_back(v);
    }
    for (const float v : values) {
        if (std::isnan(v)) {
            EXPECT_TRUE(std::isnan(floor_exact(v)));
            continue;
        }
        ASSERT_EQ(bits(floor_exact(v)), bits(std::floor(v))) << "x = " << v;
    }
}

TEST(Wrap, ModesMatchTheSpec) {
    // REPEAT: modulo; CLAMP_TO_EDGE: clamp; MIRRORED_REPEAT: 0 1 2 3 3 2 1 0 0 1 ...
    EXPECT_EQ(wrap_texel(-1, 4, WrapMode::Repeat), 3);
    EXPECT_EQ(wrap_texel(4, 4, WrapMode::Repeat), 0);
    EXPECT_EQ(wrap_texel(9, 4, WrapMode::Repeat), 1);
    EXPECT_EQ(wrap_texel(-1, 4, WrapMode::ClampToEdge), 0);
    EXPECT_EQ(wrap_texel(7, 4, WrapMode::ClampToEdge), 3);
    const int mirrored[] = {0, 1, 2, 3, 3, 2, 1, 0, 0, 1};
    for (int i = 0; i < 10; ++i) EXPECT_EQ(wrap_texel(i, 4, WrapMode::MirroredRepeat), mirrored[i]);
    EXPECT_EQ(wrap_texel(-1, 4, WrapMode::MirroredRepeat), 0);
    EXPECT_EQ(wrap_texel(-2, 4, WrapMode::MirroredRepeat), 1);
    EXPECT_EQ(wrap_texel(-5, 4, WrapMode::MirroredRepeat), 3);
}

TEST(SampleImage, NearestAndBilinear) {
    const Image img = make_image(4, 2);
    const auto R = WrapMode::Repeat;
    // Texel centres: (x + 0.5) / 4, (y + 0.5) / 2. Row 0 is the top (v near 0).
    const vec4 n = sample_image(img, R, R, true, vec2(2.5f / 4, 0.5f / 2), ColorSpace::Linear);
    EXPECT_NEAR(n.x, code(21), 1e-6f);
    EXPECT_NEAR(n.y, code(1), 1e-6f);
    EXPECT_NEAR(n.w, 1.0f, 1e-6f);
    // Bilinear at a texel centre returns that texel.
    const vec4 c = sample_image(img, R, R, false, vec2(1.5f / 4, 1.5f / 2), ColorSpace::Linear);
    EXPECT_NEAR(c.x, code(11), 1e-6f);
    EXPECT_NEAR(c.y, code(11), 1e-6f);
    // Halfway between texels 1 and 2 of row 0, a quarter of the way toward row 1.
    const vec4 b = sample_image(img, R, R, false, vec2(2.0f / 4, 0.75f / 2), ColorSpace::Linear);
    EXPECT_NEAR(b.x, 0.5f * (code(11) + code(21)), 1e-6f);
    EXPECT_NEAR(b.y, 0.75f * code(1) + 0.25f * code(11), 1e-6f);
}

TEST(SampleImage, WrapModesAtTheBorder) {
    const Image img = make_image(4, 2);
    const float u = 0.0f;  // left edge: halfway between texel -1 and texel 0
    const float v = 0.5f / 2;
    const vec4 rep = sample_image(img, WrapMode::Repeat, WrapMode::Repeat, false, vec2(u, v),
                                  ColorSpace::Linear);
    EXPECT_NEAR(rep.x, 0.5f * (code(31) + code(1)), 1e-6f);  // blends with column 3
    const vec4 cl = sample_image(img, WrapMode::ClampToEdge, WrapMode::Repeat, false,
                                 vec2(u, v), ColorSpace::Linear);
    EXPECT_NEAR(cl.x, code(1), 1e-6f);
    const vec4 mi = sample_image(img, WrapMode::MirroredRepeat, WrapMode::Repeat, false,
                                 vec2(u, v), ColorSpace::Linear);
    EXPECT_NEAR(mi.x, code(1), 1e-6f);  // the mirror of column 0 is column 0
    // Far outside [0,1]: u = 5.375 repeats to 0.375 (texel 1's centre); mirrored, 5.375
    // mod 2 = 1.375 reflects to 2 - 1.375 = 0.625 (texel 2's centre).
    const vec4 far_rep = sample_image(img, WrapMode::Repeat, WrapMode::Repeat, true,
                                      vec2(5.375f, v), ColorSpace::Linear);
    EXPECT_NEAR(far_rep.x, code(11), 1e-6f);
    const vec4 far_mir = sample_image(img, WrapMode::MirroredRepeat, WrapMode::Repeat, true,
                                      vec2(5.375f, v), ColorSpace::Linear);
    EXPECT_NEAR(far_mir.x, code(21), 1e-6f);
    const vec4 far_cl = sample_image(img, WrapMode::ClampToEdge, WrapMode::Repeat, true,
                                     vec2(-7.0f, v), ColorSpace::Linear);
    EXPECT_NEAR(far_cl.x, code(1), 1e-6f);
    // Non-finite coordinates do not crash and give a texel of the image.
    const vec4 nan = sample_image(img, WrapMode::Repeat, WrapMode::Repeat, false,
                                  vec2(NAN, INFINITY), ColorSpace::Linear);
    EXPECT_TRUE(is_finite(nan));
}

// The bilinear blend (SSE2 on x86-64) must give exactly the scalar formula: texels
// decoded by table (sRGB) or as i / 255 (linear), then glm::mix along x, then y.
TEST(SampleImage, BilinearIsBitExactToTheScalarFormula) {
    Image img;
    img.width = 7;
    img.height = 5;
    img.pixels.resize(7 * 5 * 4);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = static_cast<uint8_t>((i * 37u + 11u) % 256u);
    const auto& srgb = srgb_decode_table();
    auto texel = [&](int x, int y, bool s) {
        const uint8_t* p = &img.pixels[static_cast<size_t>((y * 7 + x) * 4)];
        auto lin = [](uint8_t v) { return static_cast<float>(v) * (1.0f / 255.0f); };
        return s ? vec4(srgb[p[0]], srgb[p[1]], srgb[p[2]], lin(p[3]))
                 : vec4(lin(p[0]), lin(p[1]), lin(p[2]), lin(p[3]));
    };
    for (int i = 0; i < 400; ++i) {
        // Inside the image, away from the wrap, so the four texels are plain neighbours.
        const vec2 uv(0.1f + 0.8f * static_cast<float>((i * 7919) % 1000) / 1000.0f,
                      0.15f + 0.7f * static_cast<float>((i * 104729) % 1000) / 1000.0f);
        const float fx = uv.x * 7.0f - 0.5f, fy = uv.y * 5.0f - 0.5f;
        const int x0 = static_cast<int>(std::floor(fx)), y0 = static_cast<int>(std::floor(fy));
        const float tx = fx - std::floor(fx), ty = fy - std::floor(fy);
        for (const bool s : {false, true}) {
            const vec4 top = glm::mix(texel(x0, y0, s), texel(x0 + 1, y0, s), tx);
            const vec4 bottom = glm::mix(texel(x0, y0 + 1, s), texel(x0 + 1, y0 + 1, s), tx);
            const vec4 expected = glm::mix(top, bottom, ty);
            const vec4 got = sample_image(img, WrapMode::Repeat, WrapMode::Repeat, false, uv,
                                          s ? ColorSpace::Srgb : ColorSpace::Linear);
            for (int c = 0; c < 4; ++c) ASSERT_EQ(got[c], expected[c]) << i << " " << c;
        }
    }
}

TEST(SampleImage, SrgbDecodesRgbButNotAlpha) {
    Image img;
    img.width = 1;
    img.height = 1;
    img.pixels = {188, 128, 10, 128};
    const vec4 s = sample_image(img, WrapMode::Repeat, WrapMode::Repeat, false, vec2(0.3f),
                                ColorSpace::Srgb);
    EXPECT_NEAR(s.x, 0.5029f, 2e-4f);
    EXPECT_NEAR(s.y, 0.2159f, 2e-4f);
    EXPECT_NEAR(s.w, 128.0f / 255.0f, 1e-6f);  // alpha is linear (glTF 2.0, 3.9.2)
    const vec4 l = sample_image(img, WrapMode::Repeat, WrapMode::Repeat, false, vec2(0.3f),
                                ColorSpace::Linear);
    EXPECT_NEAR(l.x, 188.0f / 255.0f, 1e-6f);
}

TEST(TextureTransform, ExtensionExample) {
    // KHR_texture_transform README: offset [0, 1], rotation pi/2, scale [0.5, 0.5]
    // "utilizes only the lower left quadrant of the source image, rotated clockwise 90".
    TextureTransform t;
    t.present = true;
    t.offset = vec2(0.0f, 1.0f);
    t.rotation = 1.57079632679f;
    t.scale = vec2(0.5f);
    const vec2 corners[] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    const vec2 expected[] = {{0.0f, 1.0f}, {0.0f, 0.5f}, {0.5f, 1.0f}, {0.5f, 0.5f}};
    for (int i = 0; i < 4; ++i) {
        const vec2 r = apply_texture_transform(t, corners[i]);
        EXPECT_NEAR(r.x, expected[i].x, 1e-6f) << i;
        EXPECT_NEAR(r.y, expected[i].y, 1e-6f) << i;
        // Inside the lower-left quadrant [0, 0.5] x [0.5, 1] (v down).
        EXPECT_LE(r.x, 0.5f + 1e-6f);
        EXPECT_GE(r.y, 0.5f - 1e-6f);
    }
    // The second README example flips T: offset [0, 1], scale [1, -1].
    TextureTransform flip;
    flip.present = true;
    flip.offset = vec2(0.0f, 1.0f);
    flip.scale = vec2(1.0f, -1.0f);
    const vec2 f = apply_texture_transform(flip, vec2(0.25f, 0.2f));
    EXPECT_NEAR(f.x, 0.25f, 1e-6f);
    EXPECT_NEAR(f.y, 0.8f, 1e-6f);
    // Not present: identity, whatever the fields hold.
    TextureTransform none = t;
    none.present = false;
    EXPECT_EQ(apply_texture_transform(none, vec2(0.3f, 0.7f)), vec2(0.3f, 0.7f));
}

Scene make_scene() {
    Scene s;
    s.images.push_back(make_image(4, 2));
    Sampler nearest;
    nearest.mag_filter = FilterMode::Nearest;
    nearest.wrap_s = WrapMode::ClampToEdge;
    s.samplers.push_back(nearest);
    Texture t0;
    t0.image = 0;  // default sampler
    Texture t1;
    t1.image = 0;
    t1.sampler = 0;
    Texture t2;  // no image
    s.textures = {t0, t1, t2};
    return s;
}

TEST(EvalTexture, SamplerUvSetAndFallbacks) {
    const Scene scene = make_scene();
    const vec2 uvs[2] = {vec2(0.5f / 4, 0.5f / 2), vec2(3.5f / 4, 1.5f / 2)};
    TextureRef ref;
    ref.texture = 0;
    ref.tex_coord = 1;
    const vec4 a = eval_texture(scene, ref, uvs, 2, ColorSpace::Linear);
    EXPECT_NEAR(a.x, code(31), 1e-6f);  // UV set 1 chosen
    EXPECT_NEAR(a.y, code(11), 1e-6f);
    // The sampler's NEAREST mag filter and CLAMP_TO_EDGE: u beyond 1 clamps to column 3.
    TextureRef r1;
    r1.texture = 1;
    const vec2 out[1] = {vec2(1.3f, 0.2f)};
    EXPECT_NEAR(eval_texture(scene, r1, out, 1, ColorSpace::Linear).x, code(31), 1e-6f);
    // Default sampler (REPEAT, linear) at the same uv wraps to 0.3 and blends.
    TextureRef r0;
    r0.texture = 0;
    const float repeat_x = eval_texture(scene, r0, out, 1, ColorSpace::Linear).x;
    // u = 0.3 -> x = 1.2 - 0.5 = 0.7 between columns 0 and 1, weight 0.7 on column 1.
    EXPECT_NEAR(repeat_x, 0.3f * code(1) + 0.7f * code(11), 1e-6f);
    // Texture transform applies before sampling: offset 0.25 moves column 0 to column 1.
    TextureRef moved = r1;
    moved.transform.present = true;
    moved.transform.offset = vec2(0.25f, 0.0f);
    const vec2 c0[1] = {vec2(0.5f / 4, 0.25f)};
    EXPECT_NEAR(eval_texture(scene, moved, c0, 1, ColorSpace::Linear).x, code(11), 1e-6f);
    // Fallbacks: invalid index, texture without image, missing UV set, undecoded image.
    TextureRef bad;
    bad.texture = 7;
    EXPECT_EQ(eval_texture(scene, bad, uvs, 2, ColorSpace::Srgb), vec4(1.0f));
    TextureRef no_image;
    no_image.texture = 2;
    EXPECT_EQ(eval_texture(scene, no_image, uvs, 2, ColorSpace::Srgb), vec4(1.0f));
    TextureRef missing_set = r0;
    missing_set.tex_coord = 3;
    EXPECT_EQ(eval_texture(scene, missing_set, uvs, 2, ColorSpace::Srgb), vec4(1.0f));
    Scene undecoded = scene;
    undecoded.images[0].pixels.clear();
    EXPECT_EQ(eval_texture(undecoded, r0, uvs, 2, ColorSpace::Srgb), vec4(1.0f));
}

// Textures that differ from texture 0 in exactly one footprint input each, and
// references to all of them (and to invalid ones) on three UV sets, with and without a
// transform.
struct LookupFixture {
    Scene scene;
    std::vector<TextureRef> refs;
};
LookupFixture make_lookup_fixture() {
    LookupFixture f;
    Scene& scene = f.scene;
    std::vector<TextureRef>& refs = f.refs;
    // Images that differ from image 0 in exactly one footprint input: their texels
    // (image 1), width only (2), height only (3); image 4 is undecoded.
    scene.images = {make_image(4, 4), make_image(4, 4), make_image(5, 4), make_image(4, 5),
                    make_image(4, 4)};
    for (size_t i = 0; i < scene.images[1].pixels.size(); ++i)
        scene.images[1].pixels[i] = static_cast<uint8_t>(255 - scene.images[1].pixels[i]);
    scene.images[4].pixels.clear();
    // Samplers that differ from the default in exactly one field each.
    Sampler nearest;
    nearest.mag_filter = FilterMode::Nearest;
    Sampler clamp_s;
    clamp_s.wrap_s = WrapMode::ClampToEdge;
    Sampler mirror_t;
    mirror_t.wrap_t = WrapMode::MirroredRepeat;
    scene.samplers = {nearest, clamp_s, mirror_t};
    const int texture_image[] = {0, 1, 2, 3, 0, 0, 0, 4, -1};
    const int texture_sampler[] = {-1, -1, -1, -1, 0, 1, 2, -1, -1};
    for (size_t i = 0; i < std::size(texture_image); ++i) {
        Texture t;
        t.image = texture_image[i];
        t.sampler = texture_sampler[i];
        scene.textures.push_back(t);
    }
    for (int t = -1; t <= static_cast<int>(std::size(texture_image)); ++t)
        for (int set = 0; set < 3; ++set) {
            TextureRef r;
            r.texture = t;
            r.tex_coord = set;
            refs.push_back(r);
            r.transform.present = true;
            r.transform.offset = vec2(0.3f, -0.2f);
            r.transform.rotation = 0.5f;
            refs.push_back(r);
        }
    return f;
}

std::array<uint32_t, 4> vec4_bits(const vec4& v) {
    std::array<uint32_t, 4> b;
    std::memcpy(b.data(), &v, sizeof v);
    return b;
}

// TextureLookup reuses the previous lookup's footprint when the image size, sampler
// modes and transformed UV agree. A shading point's sequence of lookups must give
// exactly what separate eval_texture calls (each a fresh lookup, nothing reused) give,
// whether the footprint is shared (same-size images, same sampler) or not (another
// size, another sampler, another UV set, a transform, a missing image in between).
TEST(TextureLookup, SameBitsAsSeparateLookups) {
    const LookupFixture f = make_lookup_fixture();
    const Scene& scene = f.scene;
    const std::vector<TextureRef>& refs = f.refs;
    const auto bits = vec4_bits;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> coord(-1.5f, 2.5f);
    std::uniform_int_distribution<size_t> pick(0, refs.size() - 1);
    for (int point = 0; point < 4000; ++point) {
        // Two UV sets: equal, sharing only u, sharing only v, or independent.
        vec2 uvs[2] = {vec2(coord(rng), coord(rng)), vec2(coord(rng), coord(rng))};
        if (point % 4 == 0) uvs[1] = uvs[0];
        if (point % 4 == 1) uvs[1].x = uvs[0].x;
        if (point % 4 == 2) uvs[1].y = uvs[0].y;
        TextureLookup lookup(scene, uvs, 2);
        for (int k = 0; k < 8; ++k) {
            const TextureRef& ref = refs[pick(rng)];
            const ColorSpace cs = (k % 2) ? ColorSpace::Srgb : ColorSpace::Linear;
            ASSERT_EQ(bits(lookup.eval(ref, cs)), bits(eval_texture(scene, ref, uvs, 2, cs)))
                << "point " << point << " lookup " << k << " texture " << ref.texture;
        }
    }
}

// Textures bound together (bind_textures, as the renderer binds a material's) give the
// bits of separate lookups of their references, in any order and with repeats, although
// the lookup then reuses footprints by number without comparing UVs.
TEST(TextureLookup, BoundTexturesSameBitsAsReferences) {
    const LookupFixture f = make_lookup_fixture();
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> coord(-1.5f, 2.5f);
    std::uniform_int_distribution<size_t> pick(0, f.refs.size() - 1);
    std::uniform_int_distribution<int> slot(0, 3);
    size_t shared = 0;
    for (int point = 0; point < 4000; ++point) {
        const TextureRef* chosen[4];
        for (const TextureRef*& r : chosen) r = &f.refs[pick(rng)];
        if (point % 2 == 0) chosen[2] = chosen[0];  // equal references share a number
        BoundTexture bound[4];
        bind_textures(f.scene, chosen, bound, 4);
        for (int i = 1; i < 4; ++i) shared += bound[i].image && bound[i].footprint < i;
        vec2 uvs[2] = {vec2(coord(rng), coord(rng)), vec2(coord(rng), coord(rng))};
        if (point % 3 == 0) uvs[1] = uvs[0];
        TextureLookup lookup(f.scene, uvs, 2);
        for (int k = 0; k < 8; ++k) {
            const int i = slot(rng);
            const ColorSpace cs = (k % 2) ? ColorSpace::Srgb : ColorSpace::Linear;
            ASSERT_EQ(vec4_bits(lookup.eval(bound[i], cs)),
                      vec4_bits(eval_texture(f.scene, *chosen[i], uvs, 2, cs)))
                << "point " << point << " lookup " << k << " texture " << chosen[i]->texture;
        }
    }
    EXPECT_GT(shared, 1000u);  // footprints really were shared by number
}

// Footprint numbers repeat in every binding (0..3 for each material); one lookup that
// sees textures of two bindings, or mixes them with references, must not reuse a
// footprint across them.
TEST(TextureLookup, MixedBindingsAndReferencesSameBits) {
    const LookupFixture f = make_lookup_fixture();
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> coord(-1.5f, 2.5f);
    std::uniform_int_distribution<size_t> pick(0, f.refs.size() - 1);
    std::uniform_int_distribution<int> slot(0, 3), source(0, 2);
    for (int point = 0; point < 2000; ++point) {
        const TextureRef* first[4];
        const TextureRef* second[4];
        for (int i = 0; i < 4; ++i) {
            first[i] = &f.refs[pick(rng)];
            second[i] = &f.refs[pick(rng)];
        }
        BoundTexture a[4], b[4];
        bind_textures(f.scene, first, a, 4);
        bind_textures(f.scene, second, b, 4);
        vec2 uvs[2] = {vec2(coord(rng), coord(rng)), vec2(coord(rng), coord(rng))};
        TextureLookup lookup(f.scene, uvs, 2);
        for (int k = 0; k < 8; ++k) {
            const int i = slot(rng), from = source(rng);
            const TextureRef& ref = from == 0 ? *first[i] : *second[i];
            const vec4 got = from == 0   ? lookup.eval(a[i], ColorSpace::Linear)
                             : from == 1 ? lookup.eval(b[i], ColorSpace::Linear)
                                         : lookup.eval(ref, ColorSpace::Linear);
            ASSERT_EQ(vec4_bits(got), vec4_bits(eval_texture(f.scene, ref, uvs, 2,
                                                             ColorSpace::Linear)))
                << "point " << point << " lookup " << k;
        }
    }
}

}  // namespace
}  // namespace glint
