// The polynomial atan2 / acos / sincos of core/fast_math.h against libm (computed in
// double, so the reference is the correctly rounded value): the error bounds the
// environment mapping relies on, the octant and quadrant folding, and the edge values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "core/fast_math.h"

namespace glint {
namespace {

// Absolute error bounds: two float ulps of the largest result, pi (ulp 2.4e-7) for the
// angles and 1 (ulp 1.2e-7 just below it) for sin and cos. The environment mapping
// scales angles by at most 2048 / (2 pi), so 4.8e-7 rad is 1.6e-4 of a texel. A
// coefficient off by 1e-6 fails them.
constexpr double kAngleTolerance = 4.8e-7;
constexpr double kUnitTolerance = 2.4e-7;

TEST(FastMath, Atan2IsAccurateInEveryOctant) {
    double worst = 0.0;
    constexpr int kSteps = 200000;
    for (int i = 0; i < kSteps; ++i) {
        // Points around the unit circle plus radial scaling, all octants and both axes.
        const double angle = -M_PI + 2.0 * M_PI * (i + 0.5) / kSteps;
        const double radius = 1e-3 + static_cast<double>(i % 7) * 3.0;
        const float y = static_cast<float>(radius * std::sin(angle));
        const float x = static_cast<float>(radius * std::cos(angle));
        const double exact = std::atan2(static_cast<double>(y), static_cast<double>(x));
        const double err = std::fabs(static_cast<double>(fast_atan2(y, x)) - exact);
        worst = std::max(worst, err);
        ASSERT_LE(err, kAngleTolerance) << "y " << y << " x " << x;
    }
    EXPECT_GT(worst, 0.0);
    // Axes and diagonals exactly.
    EXPECT_NEAR(fast_atan2(0.0f, 1.0f), 0.0, 1e-9);
    EXPECT_NEAR(fast_atan2(1.0f, 0.0f), M_PI / 2, kAngleTolerance);
    EXPECT_NEAR(fast_atan2(0.0f, -1.0f), M_PI, kAngleTolerance);
    EXPECT_NEAR(fast_atan2(-1.0f, 0.0f), -M_PI / 2, kAngleTolerance);
    EXPECT_NEAR(fast_atan2(1.0f, 1.0f), M_PI / 4, kAngleTolerance);
    EXPECT_NEAR(fast_atan2(-1.0f, -1.0f), -3 * M_PI / 4, kAngleTolerance);
    EXPECT_EQ(fast_atan2(0.0f, 0.0f), 0.0f);  // no azimuth: documented as 0
}

TEST(FastMath, AcosIsAccurateOnTheWholeRange) {
    for (int i = 0; i <= 200000; ++i) {
        const float x = static_cast<float>(-1.0 + 2.0 * i / 200000.0);
        const double err =
            std::fabs(static_cast<double>(fast_acos(x)) - std::acos(static_cast<double>(x)));
        ASSERT_LE(err, kAngleTolerance) << "x " << x;
    }
    // Near +-1, where acos is steepest: every float in the last 2^-12.
    for (float x = 1.0f; x > 1.0f - 0x1p-12f; x = std::nextafter(x, 0.0f)) {
        ASSERT_LE(std::fabs(static_cast<double>(fast_acos(x)) - std::acos(static_cast<double>(x))),
                  kAngleTolerance) << x;
        ASSERT_LE(std::fabs(static_cast<double>(fast_acos(-x)) -
                            std::acos(-static_cast<double>(x))),
                  kAngleTolerance) << -x;
    }
    EXPECT_EQ(fast_acos(1.0f), 0.0f);
    EXPECT_NEAR(fast_acos(-1.0f), M_PI, kAngleTolerance);
    EXPECT_NEAR(fast_acos(0.0f), M_PI / 2, kAngleTolerance);
    EXPECT_EQ(fast_acos(1.5f), 0.0f);  // clamped
    EXPECT_TRUE(std::isnan(fast_acos(std::nanf(""))));  // as documented
    EXPECT_NEAR(fast_acos(-7.0f), M_PI, kAngleTolerance);
}

TEST(FastMath, SincosIsAccurateOverTheEquirectangularAngles) {
    for (int i = 0; i <= 400000; ++i) {
        const float a = static_cast<float>(-2.0 * M_PI + 4.0 * M_PI * i / 400000.0);
        float s = 0.0f, c = 0.0f;
        fast_sincos(a, &s, &c);
        ASSERT_LE(std::fabs(static_cast<double>(s) - std::sin(static_cast<double>(a))),
                  kUnitTolerance) << a;
        ASSERT_LE(std::fabs(static_cast<double>(c) - std::cos(static_cast<double>(a))),
                  kUnitTolerance) << a;
    }
    // The quadrant boundaries and their float neighbours (where k changes).
    for (int k = -4; k <= 4; ++k) {
        const float b = static_cast<float>(k * M_PI / 2);
        for (float a : {std::nextafter(b, -10.0f), b, std::nextafter(b, 10.0f)}) {
            float s = 0.0f, c = 0.0f;
            fast_sincos(a, &s, &c);
            EXPECT_NEAR(s, std::sin(static_cast<double>(a)), kUnitTolerance) << a;
            EXPECT_NEAR(c, std::cos(static_cast<double>(a)), kUnitTolerance) << a;
        }
    }
}

TEST(FastMath, SincosFallsBackOutsideItsRange) {
    for (float a : {20.0f, -100.0f, 1e6f}) {
        float s = 0.0f, c = 0.0f;
        fast_sincos(a, &s, &c);
        EXPECT_EQ(s, std::sin(a));
        EXPECT_EQ(c, std::cos(a));
    }
    float s = 0.0f, c = 0.0f;
    fast_sincos(std::nanf(""), &s, &c);
    EXPECT_TRUE(std::isnan(s));
    EXPECT_TRUE(std::isnan(c));
}

}  // namespace
}  // namespace glint
