#include "sim/wind.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace heli::sim {
namespace {

constexpr double kDt = 0.01;  // the filters' time constants are seconds: 10 ms steps resolve them
constexpr double kHeightM = 20.0;
constexpr double kW20Kt = 15.0;

struct Samples {
  std::vector<double> u, v, w;  // along, across, down
};

Samples Record(const Eigen::Vector3d& steady, double seconds) {
  TurbulenceParams turbulence;
  turbulence.w20_kt = kW20Kt;
  WindModel wind(steady, turbulence, {}, 11);
  Samples s;
  const long n = static_cast<long>(seconds / kDt);
  const Eigen::Vector2d along = steady.head<2>().normalized();
  for (long k = 1; k <= n; ++k) {
    const Eigen::Vector3d gust = wind.Step(k * 10'000, kDt, kHeightM) - steady;
    s.u.push_back(gust.head<2>().dot(along));
    s.v.push_back(gust.x() * -along.y() + gust.y() * along.x());
    s.w.push_back(gust.z());
  }
  return s;
}

double Variance(const std::vector<double>& x) {
  double sum = 0, sum_sq = 0;
  for (double v : x) {
    sum += v;
    sum_sq += v * v;
  }
  const double mean = sum / x.size();
  return sum_sq / x.size() - mean * mean;
}

double Autocorrelation(const std::vector<double>& x, long lag) {
  double c = 0;
  for (size_t i = 0; i + lag < x.size(); ++i) c += x[i] * x[i + lag];
  return c / (x.size() - lag) / Variance(x);
}

TEST(DrydenTest, LowAltitudeScalesFollowMilF8785C) {
  // 20 m = 65.6 ft: L_w = h, L_u = h / (0.177 + 0.000823 h)^1.2, sigma_u / sigma_w = 1 / (...)^0.4
  const DrydenScales d = DrydenLowAltitude(kW20Kt, kHeightM);
  constexpr double kTol = 1e-9;  // closed form
  const double shape = 0.177 + 0.000823 * (kHeightM / 0.3048);
  EXPECT_NEAR(d.length_w, kHeightM, kTol);
  EXPECT_NEAR(d.length_u, kHeightM / std::pow(shape, 1.2), kTol);
  EXPECT_NEAR(d.sigma_w, 0.1 * kW20Kt * 1852.0 / 3600.0, kTol);
  EXPECT_NEAR(d.sigma_u / d.sigma_w, 1.0 / std::pow(shape, 0.4), kTol);
}

TEST(DrydenTest, SpectraHaveTheirVarianceAndCorrelationLength) {
  // GIVEN 15 kt steady wind from the west (blowing east) and a long record at 20 m
  const Eigen::Vector3d steady(0.0, 15.0 * 1852.0 / 3600.0, 0.0);
  const double speed = steady.norm();
  const Samples s = Record(steady, 40000.0);
  const DrydenScales d = DrydenLowAltitude(kW20Kt, kHeightM);
  // THEN each component has its variance within 10 %
  constexpr double kTol = 0.10;  // the band; 2600 correlation times of v give ~3 %
  EXPECT_NEAR(Variance(s.u) / (d.sigma_u * d.sigma_u), 1.0, kTol);
  EXPECT_NEAR(Variance(s.v) / (d.sigma_v * d.sigma_v), 1.0, kTol);
  EXPECT_NEAR(Variance(s.w) / (d.sigma_w * d.sigma_w), 1.0, kTol);
  // and its correlation at one scale length: exp(-1) for u (first order), (1 - 1/2) exp(-1) for
  // the transverse v and w (Dryden's transverse correlation (1 - x / 2L) exp(-x / L))
  const long lag_u = static_cast<long>(d.length_u / speed / kDt);
  const long lag_w = static_cast<long>(d.length_w / speed / kDt);
  const long lag_v = static_cast<long>(d.length_v / speed / kDt);
  constexpr double kCorrelationTol = 0.05;  // absolute, sampling error of a long record
  EXPECT_NEAR(Autocorrelation(s.u, lag_u), std::exp(-1.0), kCorrelationTol);
  EXPECT_NEAR(Autocorrelation(s.v, lag_v), 0.5 * std::exp(-1.0), kCorrelationTol);
  EXPECT_NEAR(Autocorrelation(s.w, lag_w), 0.5 * std::exp(-1.0), kCorrelationTol);
  // and the transverse correlation crosses zero at two scale lengths
  EXPECT_NEAR(Autocorrelation(s.w, 2 * lag_w), 0.0, kCorrelationTol);
}

TEST(GustTest, OneMinusCosineShapeAndDirection) {
  // GIVEN a 10 m/s gust from the north over 2 s starting at 1 s, in calm air
  GustParams g;
  g.start_s = 1.0;
  g.duration_s = 2.0;
  g.amplitude_mps = 10.0;
  g.from_deg = 0.0;
  WindModel wind(Eigen::Vector3d::Zero(), TurbulenceParams{}, {g}, 1);
  constexpr double kTol = 1e-9;  // closed form
  // THEN it is zero before, peaks at the middle blowing south, and is back to zero at the end
  EXPECT_NEAR(wind.Step(500'000, kDt, kHeightM).norm(), 0.0, kTol);
  const Eigen::Vector3d peak = wind.Step(2'000'000, kDt, kHeightM);
  EXPECT_NEAR(peak.x(), -10.0, kTol);
  EXPECT_NEAR(peak.y(), 0.0, 1e-6);
  EXPECT_NEAR(wind.Step(1'500'000, kDt, kHeightM).x(), -5.0, kTol);
  EXPECT_NEAR(wind.Step(3'000'000, kDt, kHeightM).norm(), 0.0, kTol);
}

}  // namespace
}  // namespace heli::sim
