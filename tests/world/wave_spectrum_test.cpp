#include "world/wave_spectrum.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/rotation.h"

namespace heli::world {
namespace {

// Simpson's rule of f over a..b on n (even) intervals.
template <class F>
double Integrate(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = f(a) + f(b);
  for (int i = 1; i < n; ++i) sum += f(a + h * i) * (i % 2 ? 4.0 : 2.0);
  return sum * h / 3.0;
}

constexpr double kQuadrature = 1e-4;  // relative: Simpson on 20000 intervals of a smooth density

TEST(WaveSpectrumTest, PiersonMoskowitzHoldsHsSquaredOverSixteenAndPeaksAtTp) {
  // GIVEN SS4's Hs and Tp. THEN m0 = Hs^2 / 16 and the density's maximum is at 2 pi / Tp.
  const double hs = 1.88, tp = 8.8, wp = 2 * kPi / tp;
  const double m0 = Integrate([&](double w) { return PiersonMoskowitzDensity(w, hs, tp); }, 0.2 * wp, 40 * wp, 20000);
  EXPECT_NEAR(m0, hs * hs / 16, kQuadrature * m0 + hs * hs / 16 * std::pow(40.0, -4));
  EXPECT_GT(PiersonMoskowitzDensity(wp, hs, tp), PiersonMoskowitzDensity(0.99 * wp, hs, tp));
  EXPECT_GT(PiersonMoskowitzDensity(wp, hs, tp), PiersonMoskowitzDensity(1.01 * wp, hs, tp));
}

TEST(WaveSpectrumTest, JonswapWithGammaOneIsPiersonMoskowitz) {
  for (const double x : {0.6, 0.9, 1.0, 1.1, 2.0, 5.0}) {
    const double w = x * 2 * kPi / 7.5;
    EXPECT_NEAR(JonswapDensity(w, 0.88, 7.5, 1.0), PiersonMoskowitzDensity(w, 0.88, 7.5),
                1e-6 * PiersonMoskowitzDensity(w, 0.88, 7.5));
  }
}

TEST(WaveSpectrumTest, JonswapHoldsHsSquaredOverSixteenWithDnvsNormalizationAndPeaksAtTp) {
  // GIVEN gamma 3.3 (and 7). THEN m0 = Hs^2/16, the normalization is DNV-RP-C205's fit
  // 1 - 0.287 ln(gamma) to its stated accuracy, and the peak is at 2 pi / Tp.
  constexpr double kDnvFitAccuracy = 0.03;  // the fit's own error at gamma <= 7
  const double hs = 3.25, tp = 9.7, wp = 2 * kPi / tp;
  for (const double gamma : {3.3, 7.0}) {
    const double m0 = Integrate([&](double w) { return JonswapDensity(w, hs, tp, gamma); }, 0.2 * wp, 40 * wp, 20000);
    EXPECT_NEAR(m0, hs * hs / 16, 1e-3 * m0) << gamma;
    const double factor = JonswapDensity(wp, hs, tp, gamma) / (PiersonMoskowitzDensity(wp, hs, tp) * gamma);
    EXPECT_NEAR(factor, 1 - 0.287 * std::log(gamma), kDnvFitAccuracy) << gamma;
    EXPECT_GT(JonswapDensity(wp, hs, tp, gamma), JonswapDensity(0.995 * wp, hs, tp, gamma));
    EXPECT_GT(JonswapDensity(wp, hs, tp, gamma), JonswapDensity(1.005 * wp, hs, tp, gamma));
  }
}

TEST(WaveSpectrumTest, SpreadingIntegratesToOneAndNarrowsWithItsExponent) {
  for (const double s : {1.0, 10.0, 25.0}) {
    EXPECT_NEAR(Integrate([&](double d) { return SpreadingDensity(d, s); }, -kPi, kPi, 2000), 1.0, kQuadrature) << s;
  }
  // Its closed form at the mean: Gamma(s+1) / (2 sqrt(pi) Gamma(s+1/2)); s = 1 gives 1 / pi.
  EXPECT_NEAR(SpreadingDensity(0.0, 1.0), 1.0 / kPi, 1e-12);
  EXPECT_GT(SpreadingDensity(0.0, 25.0), SpreadingDensity(0.0, 10.0));
  EXPECT_NEAR(SpreadingDensity(2 * kPi + 0.3, 10.0), SpreadingDensity(0.3, 10.0), 1e-12);  // periodic
}

TEST(WaveSpectrumTest, ComponentsCarryTheStatesEnergyAndAreTheSameBitsForTheSameSeed) {
  SeaSpectrumParams p;
  p.significant_height_m = 1.88;
  p.peak_period_s = 8.8;
  const std::vector<WaveComponent> a = SynthesizeComponents(p, 7), b = SynthesizeComponents(p, 7),
                                   c = SynthesizeComponents(p, 8);
  ASSERT_EQ(a.size(), static_cast<size_t>(p.components));
  double energy = 0;
  Eigen::Vector2d mean_direction(0, 0);
  for (size_t i = 0; i < a.size(); ++i) {
    energy += 0.5 * a[i].amplitude_m * a[i].amplitude_m;
    mean_direction += Eigen::Vector2d(std::cos(a[i].direction_rad), std::sin(a[i].direction_rad));
    EXPECT_EQ(a[i].phase_rad, b[i].phase_rad);
    EXPECT_EQ(a[i].omega_rad_s, b[i].omega_rad_s);
    EXPECT_NEAR(a[i].k_ne.norm(), a[i].omega_rad_s * a[i].omega_rad_s / kGravity, 1e-12);  // deep water
    if (i > 0) {
      EXPECT_GT(a[i].omega_rad_s, a[i - 1].omega_rad_s);  // one per band, bands in order
    }
  }
  EXPECT_NEAR(energy, 1.88 * 1.88 / 16, 1e-12);
  EXPECT_NE(a[0].phase_rad, c[0].phase_rad);
  // The mean direction, within the spread of 96 draws from cos^20(d/2) (~0.23 rad each).
  const double kMeanDirectionTolerance = Rad(8.0);  // ~3.5 standard errors
  EXPECT_NEAR(std::atan2(mean_direction.y(), mean_direction.x()), Rad(p.direction_deg), kMeanDirectionTolerance);
}

TEST(WaveSpectrumTest, ACalmSeaHasNoComponentsAndBadParametersAreNamed) {
  SeaSpectrumParams p;
  p.significant_height_m = 0;
  EXPECT_TRUE(SynthesizeComponents(p, 1).empty());
  p.peak_period_s = 0.2;
  p.components = 3;
  const std::vector<std::string> problems = p.Validate();
  ASSERT_EQ(problems.size(), 2u);
  EXPECT_NE(problems[0].find("peak_period_s"), std::string::npos);
  EXPECT_NE(problems[1].find("components"), std::string::npos);
}

}  // namespace
}  // namespace heli::world
