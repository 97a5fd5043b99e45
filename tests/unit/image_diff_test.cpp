// Image comparison: metrics on tiny images computed by hand, the noise-aware changed
// test, the changed-region box, LDR-FLIP on cases with a closed-form answer, and the
// heatmap's ramp ends.
#include <gtest/gtest.h>

#include <cmath>

#include "glint/image_diff.h"

namespace glint {
namespace {

FloatImage constant(int w, int h, std::vector<std::string> channels, float v) {
    FloatImage image(w, h, std::move(channels));
    std::fill(image.data.begin(), image.data.end(), v);
    return image;
}

TEST(CompareImages, IdenticalImagesGiveZero) {
    FloatImage a = constant(5, 3, {"R", "G", "B"}, 0.3f);
    const auto report = compare_images(a, a);
    ASSERT_TRUE(report.ok()) << report.error().message;
    EXPECT_EQ(report->mean_abs_error, 0.0);
    EXPECT_EQ(report->max_abs_error, 0.0);
    EXPECT_TRUE(std::isinf(report->psnr_db));
    EXPECT_EQ(report->changed_pixels, 0u);
    EXPECT_EQ(report->changed_fraction, 0.0);
    EXPECT_EQ(report->changed_x0, -1);
    EXPECT_EQ(report->changed_y1, -1);
}

TEST(CompareImages, HandComputedMetrics) {
    // 4x4 single channel, two pixels differ: (1,2) by 0.5 and (2,3) by 0.25.
    FloatImage a = constant(4, 4, {"Y"}, 0.0f);
    FloatImage b = a;
    b.at(1, 2, 0) = 0.5f;
    b.at(2, 3, 0) = 0.25f;
    const auto r = compare_images(a, b);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_DOUBLE_EQ(r->mean_abs_error, 0.75 / 16.0);
    EXPECT_DOUBLE_EQ(r->max_abs_error, 0.5);
    // MSE = (0.25 + 0.0625) / 16 = 0.01953125; PSNR = 10 log10(1 / MSE) = 17.0927 dB.
    EXPECT_NEAR(r->psnr_db, 17.0926996, 1e-6);
    EXPECT_EQ(r->changed_pixels, 2u);
    EXPECT_DOUBLE_EQ(r->changed_fraction, 2.0 / 16.0);
    EXPECT_EQ(r->changed_x0, 1);
    EXPECT_EQ(r->changed_x1, 2);
    EXPECT_EQ(r->changed_y0, 2);
    EXPECT_EQ(r->changed_y1, 3);
}

TEST(CompareImages, KnownChangedBoxIsFound) {
    FloatImage a = constant(64, 48, {"R", "G", "B", "A"}, 0.2f);
    FloatImage b = a;
    for (int y = 10; y <= 19; ++y)
        for (int x = 30; x <= 44; ++x) b.at(x, y, 1) = 0.9f;
    const auto r = compare_images(a, b);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->changed_pixels, 15u * 10u);
    EXPECT_EQ(r->changed_x0, 30);
    EXPECT_EQ(r->changed_x1, 44);
    EXPECT_EQ(r->changed_y0, 10);
    EXPECT_EQ(r->changed_y1, 19);
}

TEST(CompareImages, FloorIgnoresSubQuantisationDifferences) {
    FloatImage a = constant(2, 2, {"Y"}, 0.5f);
    FloatImage b = a;
    b.at(0, 0, 0) += 0.001f;  // below 0.5/255 = 0.00196
    const auto r = compare_images(a, b);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->changed_pixels, 0u);
    EXPECT_GT(r->max_abs_error, 0.0);
}

TEST(CompareImages, NoiseAwareTestScalesWithVariance) {
    FloatImage a = constant(2, 1, {"Y"}, 0.0f);
    FloatImage b = a;
    b.at(0, 0, 0) = 0.5f;
    b.at(1, 0, 0) = 0.8f;
    // var = 0.04, n = 4 in both renders: sigma = sqrt(0.01 + 0.01) = 0.1414;
    // k sigma + floor = 0.7071 + 0.00196 = 0.7091. 0.5 is noise, 0.8 is a change.
    FloatImage noise = constant(2, 1, {"variance.Y", "samples.N"}, 0.0f);
    for (int x = 0; x < 2; ++x) {
        noise.at(x, 0, 0) = 0.04f;
        noise.at(x, 0, 1) = 4.0f;
    }
    const auto noisy = compare_images(a, b, DiffThresholds{}, NoiseImage{&noise},
                                      NoiseImage{&noise});
    ASSERT_TRUE(noisy.ok()) << noisy.error().message;
    EXPECT_EQ(noisy->changed_pixels, 1u);
    EXPECT_EQ(noisy->changed_x0, 1);
    // Without noise information both count.
    const auto plain = compare_images(a, b);
    ASSERT_TRUE(plain.ok());
    EXPECT_EQ(plain->changed_pixels, 2u);
}

TEST(CompareImages, ChannelSelectionAndErrors) {
    FloatImage a = constant(2, 2, {"R", "G", "B", "A"}, 0.0f);
    FloatImage b = a;
    b.at(0, 0, 3) = 1.0f;  // only alpha differs
    DiffThresholds rgb_only;
    rgb_only.channels = {"R", "G", "B"};
    const auto r = compare_images(a, b, rgb_only);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->changed_pixels, 0u);
    EXPECT_EQ(r->channels.size(), 3u);

    DiffThresholds missing;
    missing.channels = {"depth.Z"};
    EXPECT_FALSE(compare_images(a, b, missing).ok());

    const auto size_mismatch = compare_images(a, constant(3, 2, {"R"}, 0.0f));
    ASSERT_FALSE(size_mismatch.ok());
    EXPECT_NE(size_mismatch.error().message.find("2x2 vs 3x2"), std::string::npos);
    EXPECT_FALSE(compare_images(a, constant(2, 2, {"Z"}, 0.0f)).ok());
}

TEST(CompareImages, NonFiniteValuesCountAsChanged) {
    FloatImage a = constant(2, 1, {"Y"}, 0.0f);
    FloatImage b = a;
    b.at(1, 0, 0) = NAN;
    const auto r = compare_images(a, b);
    ASSERT_TRUE(r.ok());
    EXPECT_EQ(r->nonfinite_values, 1u);
    EXPECT_EQ(r->changed_pixels, 1u);
    EXPECT_EQ(r->max_abs_error, 0.0);
}

TEST(AbsErrorMap, MaxOverChannels) {
    FloatImage a = constant(2, 1, {"R", "G"}, 0.0f);
    FloatImage b = a;
    b.at(0, 0, 0) = 0.25f;
    b.at(0, 0, 1) = -0.5f;
    const auto map = compute_abs_error_map(a, b);
    ASSERT_TRUE(map.ok());
    EXPECT_FLOAT_EQ(map->at(0, 0, 0), 0.5f);
    EXPECT_FLOAT_EQ(map->at(1, 0, 0), 0.0f);
}

TEST(Flip, IdenticalImagesGiveZero) {
    FloatImage a(24, 16, {"R", "G", "B"});
    for (size_t i = 0; i < a.data.size(); ++i) a.data[i] = float(i % 7) / 6.0f;
    const auto flip = compute_flip(a, a);
    ASSERT_TRUE(flip.ok()) << flip.error().message;
    for (float v : flip->data) EXPECT_EQ(v, 0.0f);
}

TEST(Flip, UniformBlackVersusWhiteMatchesClosedForm) {
    // Uniform images have no features (the edge and point detectors sum to zero on a
    // constant), and CSF filtering leaves a constant unchanged, so FLIP is the
    // redistributed colour error alone. Hunt-adjusted L*a*b*: black (0,0,0), white
    // (100, ~0, ~0): HyAB = 100, 100^0.7 = 25.1203. cmax = HyAB(green, blue)^0.7 =
    // 41.2752, pc cmax = 16.5101; 25.1203 > 16.5101 so
    // 0.95 + (25.1203 - 16.5101) / (41.2752 - 16.5101) * 0.05 = 0.967384.
    const FloatImage black = constant(16, 16, {"R", "G", "B"}, 0.0f);
    const FloatImage white = constant(16, 16, {"R", "G", "B"}, 1.0f);
    const auto flip = compute_flip(black, white);
    ASSERT_TRUE(flip.ok());
    // Float evaluation of the colour transforms agrees with the double-precision
    // hand computation to ~1e-5.
    for (float v : flip->data) EXPECT_NEAR(v, 0.967384f, 1e-4f);
}

TEST(Flip, UniformGreysLinearInput) {
    // Linear 0.25 vs 0.5: HyAB ~ |L(0.5) - L(0.25)| = 76.0693 - 57.0754 = 18.994
    // (a, b ~ 0 for greys), ^0.7 = 7.8535 < pc cmax, so 0.95 / 16.5101 * 7.8535 =
    // 0.451894 (computed in double precision with the same sRGB/D65 matrices).
    const FloatImage a = constant(8, 8, {"R", "G", "B"}, 0.25f);
    const FloatImage b = constant(8, 8, {"R", "G", "B"}, 0.5f);
    FlipOptions options;
    options.inputs_linear = true;
    const auto flip = compute_flip(a, b, options);
    ASSERT_TRUE(flip.ok());
    for (float v : flip->data) EXPECT_NEAR(v, 0.451894f, 1e-4f);
}

TEST(Flip, LocalChangeIsLocalised) {
    FloatImage a = constant(96, 96, {"R", "G", "B"}, 0.5f);
    FloatImage b = a;
    for (int y = 40; y < 56; ++y)
        for (int x = 40; x < 56; ++x)
            for (int c = 0; c < 3; ++c) b.at(x, y, c) = 0.9f;
    const auto flip = compute_flip(a, b);
    ASSERT_TRUE(flip.ok());
    // Far from the box (beyond both filter radii, ~10 pixels) FLIP is 0; inside it
    // is large.
    EXPECT_EQ(flip->at(5, 5, 0), 0.0f);
    EXPECT_EQ(flip->at(90, 90, 0), 0.0f);
    EXPECT_GT(flip->at(48, 48, 0), 0.3f);
    for (float v : flip->data) {
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(v, 1.0f);
    }
}

TEST(Flip, Errors) {
    const FloatImage a = constant(4, 4, {"R", "G", "B"}, 0.0f);
    EXPECT_FALSE(compute_flip(a, constant(4, 5, {"R", "G", "B"}, 0.0f)).ok());
    EXPECT_FALSE(compute_flip(a, constant(4, 4, {"Y"}, 0.0f)).ok());
}

TEST(DiffImage, RampEndsAndBrightnessOrder) {
    FloatImage map(3, 1, {"error"});
    map.data = {0.0f, 0.5f, 1.0f};
    const std::vector<uint8_t> rgba = make_diff_image(map, 1.0f);
    ASSERT_EQ(rgba.size(), 12u);
    // Zero error is near-black, full error pale yellow; all opaque.
    EXPECT_LE(rgba[0] + rgba[1] + rgba[2], 10);
    EXPECT_GE(rgba[8], 240);
    EXPECT_GE(rgba[9], 240);
    auto brightness = [&](int i) { return rgba[i * 4] + rgba[i * 4 + 1] + rgba[i * 4 + 2]; };
    EXPECT_LT(brightness(0), brightness(1));
    EXPECT_LT(brightness(1), brightness(2));
    for (int i = 0; i < 3; ++i) EXPECT_EQ(rgba[size_t(i) * 4 + 3], 255);
    // Automatic scale: the map's maximum maps to the top of the ramp.
    map.data = {0.0f, 0.1f, 0.2f};
    const std::vector<uint8_t> automatic = make_diff_image(map, 0.0f);
    EXPECT_EQ(automatic[8], rgba[8]);
}

}  // namespace
}  // namespace glint
