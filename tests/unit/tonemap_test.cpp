// The display transform: sRGB encode at known points, Khronos PBR Neutral against
// values worked out by hand from the published specification, and the straight-alpha,
// exposure and background rules of tonemap_to_rgba8().
#include <gtest/gtest.h>

#include "core/srgb.h"
#include "film/tonemap.h"
#include "glint/film.h"

namespace glint {
namespace {

// Hand-computed references carry ~7 significant digits; float evaluation of pow and
// division agrees to a few ulps, so 1e-5 absolute is ample.
constexpr float kTol = 1e-5f;

TEST(Srgb, EncodeKnownValues) {
    EXPECT_FLOAT_EQ(srgb_encode(0.0f), 0.0f);
    EXPECT_NEAR(srgb_encode(1.0f), 1.0f, kTol);
    // Linear segment: 12.92 x.
    EXPECT_NEAR(srgb_encode(0.001f), 0.01292f, kTol);
    // The segment boundary 0.0031308 encodes to 0.04045 on both sides.
    EXPECT_NEAR(srgb_encode(0.0031308f), 0.04045f, kTol);
    // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7353570; 0.18 -> 0.4613561.
    EXPECT_NEAR(srgb_encode(0.5f), 0.7353570f, kTol);
    EXPECT_NEAR(srgb_encode(0.18f), 0.4613561f, kTol);
    // Out of range input is clamped.
    EXPECT_NEAR(srgb_encode(4.0f), 1.0f, kTol);
    EXPECT_FLOAT_EQ(srgb_encode(-1.0f), 0.0f);
}

TEST(Srgb, DecodeInvertsEncode) {
    for (float v = 0.0f; v <= 1.0f; v += 0.0625f)
        EXPECT_NEAR(srgb_decode(srgb_encode(v)), v, 1e-5f);
}

TEST(NeutralToneMapper, ToeAndLinearRange) {
    // x = 0.5 > 2 F90: f = 0.04; peak 0.46 <= Ks = 0.76, so output = input - 0.04.
    const vec3 mid = tonemap_neutral(vec3(0.5f));
    EXPECT_NEAR(mid.x, 0.46f, kTol);
    EXPECT_NEAR(mid.z, 0.46f, kTol);
    // x = 0.05 <= 0.08: f = 0.05 - 0.05^2 / 0.16 = 0.034375, output 0.015625.
    EXPECT_NEAR(tonemap_neutral(vec3(0.05f)).y, 0.015625f, kTol);
    EXPECT_NEAR(tonemap_neutral(vec3(0.0f)).x, 0.0f, kTol);
}

TEST(NeutralToneMapper, HighlightCompression) {
    // Grey 2: p = 1.96, p_n = 1 - 0.24^2 / (1.96 + 1 - 1.52) = 0.96; grey stays grey.
    const vec3 grey = tonemap_neutral(vec3(2.0f));
    EXPECT_NEAR(grey.x, 0.96f, kTol);
    EXPECT_NEAR(grey.y, 0.96f, kTol);
    // (1, 0.5, 0.2): f = 0.04, p = 0.96, p_n = 1 - 0.0576 / 0.44 = 0.8690909,
    // g = 1 / (0.15 (0.96 - p_n) + 1) = 0.9865471;
    // out = (c - f) p_n / p g + p_n (1 - g) = (0.8690909, 0.4225289, 0.1545917).
    const vec3 c = tonemap_neutral(vec3(1.0f, 0.5f, 0.2f));
    EXPECT_NEAR(c.x, 0.8690909f, kTol);
    EXPECT_NEAR(c.y, 0.4225289f, kTol);
    EXPECT_NEAR(c.z, 0.1545917f, kTol);
    // Very bright input approaches but never exceeds 1.
    const vec3 hot = tonemap_neutral(vec3(1000.0f, 10.0f, 1.0f));
    EXPECT_LE(hot.x, 1.0f);
    EXPECT_GT(hot.x, 0.99f);
}

TEST(ToneMappers, StayInDisplayRangeAndAreMonotonicForGrey) {
    for (ToneMapper m : {ToneMapper::Neutral, ToneMapper::Aces, ToneMapper::Agx,
                         ToneMapper::None}) {
        float previous = -1.0f;
        for (float v = 0.0f; v < 64.0f; v = v * 1.5f + 0.01f) {
            const vec3 out = apply_tone_mapper(m, vec3(v));
            EXPECT_GE(out.x, 0.0f) << tone_mapper_name(m);
            EXPECT_LE(out.x, 1.0f) << tone_mapper_name(m);
            // Non-decreasing, allowing float noise of 1e-6.
            EXPECT_GE(out.x, previous - 1e-6f) << tone_mapper_name(m) << " at " << v;
            previous = out.x;
        }
    }
}

TEST(ToneMappers, ParseNames) {
    EXPECT_EQ(parse_tone_mapper("neutral"), ToneMapper::Neutral);
    EXPECT_EQ(parse_tone_mapper("aces"), ToneMapper::Aces);
    EXPECT_EQ(parse_tone_mapper("agx"), ToneMapper::Agx);
    EXPECT_EQ(parse_tone_mapper("none"), ToneMapper::None);
    EXPECT_FALSE(parse_tone_mapper("filmic").has_value());
    EXPECT_STREQ(tone_mapper_name(ToneMapper::Agx), "agx");
}

FloatImage one_pixel(float premultiplied, float alpha) {
    FloatImage image(1, 1, {"R", "G", "B", "A"});
    image.data = {premultiplied, premultiplied, premultiplied, alpha};
    return image;
}

TEST(TonemapToRgba8, StraightAlphaOutput) {
    // Premultiplied 0.25 at coverage 0.5 is straight 0.5: sRGB 0.735357 * 255 = 187.5
    // -> 188; alpha 0.5 * 255 = 127.5 -> 128.
    ToneMapOptions options;
    options.mapper = ToneMapper::None;
    const auto rgba = tonemap_to_rgba8(one_pixel(0.25f, 0.5f), options);
    ASSERT_TRUE(rgba.ok()) << rgba.error().message;
    EXPECT_EQ((*rgba)[0], 188);
    EXPECT_EQ((*rgba)[2], 188);
    EXPECT_EQ((*rgba)[3], 128);
}

TEST(TonemapToRgba8, EmptyPixelStaysTransparentBlack) {
    ToneMapOptions options;
    const auto rgba = tonemap_to_rgba8(one_pixel(0.0f, 0.0f), options);
    ASSERT_TRUE(rgba.ok());
    EXPECT_EQ(*rgba, (std::vector<uint8_t>{0, 0, 0, 0}));
}

TEST(TonemapToRgba8, ExposureDoublesPerStop) {
    // +1 EV: 0.25 premultiplied at A = 0.5 -> straight 1.0 -> 255.
    ToneMapOptions options;
    options.mapper = ToneMapper::None;
    options.exposure_ev = 1.0f;
    const auto rgba = tonemap_to_rgba8(one_pixel(0.25f, 0.5f), options);
    ASSERT_TRUE(rgba.ok());
    EXPECT_EQ((*rgba)[1], 255);
    EXPECT_EQ((*rgba)[3], 128);
}

TEST(TonemapToRgba8, SolidBackgroundBlendsInDisplayLinearLight) {
    // Straight 0.5 at A = 0.5 over white: 0.5 * 0.5 + 1 * 0.5 = 0.75 linear;
    // sRGB(0.75) * 255 = 224.6 -> 225; output opaque.
    ToneMapOptions options;
    options.mapper = ToneMapper::None;
    options.background = BackgroundMode::Color;
    options.background_srgb = vec3(1.0f);
    const auto rgba = tonemap_to_rgba8(one_pixel(0.25f, 0.5f), options);
    ASSERT_TRUE(rgba.ok());
    EXPECT_EQ((*rgba)[0], 225);
    EXPECT_EQ((*rgba)[3], 255);
}

TEST(TonemapToRgba8, EnvironmentBackgroundAddsUncoveredRadiance) {
    // 0.25 + (1 - 0.5) * 0.5 = 0.5 linear, opaque: 188.
    FloatImage env(1, 1, {"R", "G", "B"});
    env.data = {0.5f, 0.5f, 0.5f};
    ToneMapOptions options;
    options.mapper = ToneMapper::None;
    options.background = BackgroundMode::Environment;
    options.background_radiance = &env;
    const auto rgba = tonemap_to_rgba8(one_pixel(0.25f, 0.5f), options);
    ASSERT_TRUE(rgba.ok());
    EXPECT_EQ((*rgba)[0], 188);
    EXPECT_EQ((*rgba)[3], 255);

    FloatImage wrong(2, 1, {"R", "G", "B"});
    options.background_radiance = &wrong;
    EXPECT_FALSE(tonemap_to_rgba8(one_pixel(0.25f, 0.5f), options).ok());
}

TEST(TonemapToRgba8, NeutralIsTheDefaultCurve) {
    // Opaque grey 0.5 -> neutral 0.46 -> sRGB 0.708366 * 255 = 180.6 -> 181.
    ToneMapOptions options;
    const auto rgba = tonemap_to_rgba8(one_pixel(0.5f, 1.0f), options);
    ASSERT_TRUE(rgba.ok());
    EXPECT_EQ((*rgba)[0], 181);
}

TEST(TonemapToRgba8, DitherIsDeterministicAndSmall) {
    FloatImage image(16, 16, {"R", "G", "B", "A"});
    for (size_t i = 0; i < image.data.size(); ++i)
        image.data[i] = (i % 4 == 3) ? 1.0f : 0.2f;
    ToneMapOptions options;
    options.mapper = ToneMapper::None;
    const auto plain = tonemap_to_rgba8(image, options);
    options.dither = true;
    const auto first = tonemap_to_rgba8(image, options);
    const auto second = tonemap_to_rgba8(image, options);
    ASSERT_TRUE(plain.ok() && first.ok() && second.ok());
    EXPECT_EQ(*first, *second);
    for (size_t i = 0; i < first->size(); ++i)
        EXPECT_LE(std::abs(int((*first)[i]) - int((*plain)[i])), 1);
}

TEST(TonemapToRgba8, MissingChannelsIsAnError) {
    FloatImage image(1, 1, {"Y"});
    EXPECT_FALSE(tonemap_to_rgba8(image, ToneMapOptions{}).ok());
}

}  // namespace
}  // namespace glint
