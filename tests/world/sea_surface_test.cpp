#include "world/sea_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/Dense>
#include <algorithm>
#include <opencv2/core.hpp>

#include "core/rotation.h"
#include "sea_test_util.h"

namespace heli::world {
namespace {

using test_util::SeaState;

// What a wave buoy would report from a record of the elevation at one point: Hs = 4 sigma, and
// Tp from the peak of the record's spectrum (the periodogram, summed in bands and smoothed).
struct BuoyRecord {
  double hs_m{0}, tp_s{0};
};

BuoyRecord Measure(const SeaSurface& sea, const Eigen::Vector2d& p_ne, double duration_s, double dt_s) {
  const int n = static_cast<int>(duration_s / dt_s);
  cv::Mat series(1, n, CV_64F);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double eta = sea.Elevation(p_ne, i * dt_s);
    series.at<double>(i) = eta;
    sum += eta;
    sum2 += eta * eta;
  }
  BuoyRecord r;
  r.hs_m = 4.0 * std::sqrt(sum2 / n - (sum / n) * (sum / n));
  cv::Mat spectrum;
  cv::dft(series, spectrum, cv::DFT_COMPLEX_OUTPUT);
  // The periodogram's power in bands 0.01 wide in ln(omega), over omega (a density in omega),
  // smoothed over +-12 bands; the peak is the vertex of the least-squares parabola in ln(omega)
  // through the +-20 bands around the highest. The summed sea is lines, 2.7 % apart: the fit
  // must span many. Its bias is the parabola's on a skewed peak: Pierson-Moskowitz's (flat, 4 %
  // down at 7 % off) is read ~2 % short, JONSWAP's ~1 % (300 seeds: at most 4.5 % and 2.3 % off).
  constexpr double kBand = 0.01, kLogLow = -3.0;  // ln(omega / (1 rad/s)) from omega = 0.05 rad/s
  constexpr int kHalfWidth = 12, kFitHalfWidth = 20;
  const double resolution = 2 * kPi / duration_s;
  std::vector<double> bands(450, 0.0);  // up to omega = 4.5 rad/s
  for (int j = 1; j < n / 2; ++j) {
    const double x = std::log(j * resolution) - kLogLow;
    if (x < 0) continue;
    const auto band = static_cast<size_t>(x / kBand);
    if (band >= bands.size()) break;
    const cv::Vec2d f = spectrum.at<cv::Vec2d>(j);
    bands[band] += (f[0] * f[0] + f[1] * f[1]) / std::exp(kLogLow + (band + 0.5) * kBand);
  }
  std::vector<double> smooth(bands.size(), 0.0);
  for (size_t b = kHalfWidth; b + kHalfWidth < bands.size(); ++b) {
    for (int d = -kHalfWidth; d <= kHalfWidth; ++d) smooth[b] += bands[b + d];
  }
  const auto peak = static_cast<int>(std::max_element(smooth.begin(), smooth.end()) - smooth.begin());
  Eigen::MatrixXd a(2 * kFitHalfWidth + 1, 3);
  Eigen::VectorXd y(2 * kFitHalfWidth + 1);
  for (int d = -kFitHalfWidth; d <= kFitHalfWidth; ++d) {
    a.row(d + kFitHalfWidth) << 1.0, d, d * d;
    y(d + kFitHalfWidth) = smooth[static_cast<size_t>(peak + d)];
  }
  const Eigen::Vector3d c = a.colPivHouseholderQr().solve(y);
  r.tp_s = 2 * kPi / std::exp(kLogLow + (peak + 0.5 - 0.5 * c(1) / c(2)) * kBand);
  return r;
}

constexpr double kSeaStateTolerance = 0.05;  // the issue's: Hs and Tp within 5 %

TEST(SeaSurfaceTest, ALongRecordGivesTheSpectrumsHsAndTp) {
  // GIVEN Bales' SS3 and SS5 (JONSWAP) and SS4 as Pierson-Moskowitz, each with three seeds.
  // WHEN a buoy at a point records 3 hours (sampled at 2 Hz).
  // THEN its Hs and Tp are the state's within 5 %.
  for (const SeaSpectrumParams& p : {SeaState(0.88, 7.5, 3.3), SeaState(3.25, 9.7, 3.3), SeaState(1.88, 8.8, 1.0)}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const BuoyRecord r = Measure(SeaSurface(p, seed), {37.0, -12.0}, 3 * 3600.0, 0.5);
      EXPECT_NEAR(r.hs_m, p.significant_height_m, kSeaStateTolerance * p.significant_height_m)
          << "Hs " << p.significant_height_m << " seed " << seed;
      EXPECT_NEAR(r.tp_s, p.peak_period_s, kSeaStateTolerance * p.peak_period_s)
          << "Tp " << p.peak_period_s << " gamma " << p.peak_enhancement << " seed " << seed;
    }
  }
}

TEST(SeaSurfaceTest, SlopeAndVerticalVelocityAreTheElevationsDerivatives) {
  const SeaSurface sea(SeaState(1.88, 8.8, 3.3), 4);
  constexpr double kStep = 1e-4;        // central differences: truncation ~(k h)^2, rounding ~1e-12 / h
  constexpr double kAgreement = 1e-6;   // [m/m] and [m/s]
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0, 0), Eigen::Vector2d(55.5, -21.0)}) {
    for (const double t : {0.0, 13.7}) {
      const SeaPoint s = sea.At(p, t);
      EXPECT_DOUBLE_EQ(s.elevation_m, sea.Elevation(p, t));
      const double dn = (sea.Elevation(p + Eigen::Vector2d(kStep, 0), t) - sea.Elevation(p - Eigen::Vector2d(kStep, 0), t)) / (2 * kStep);
      const double de = (sea.Elevation(p + Eigen::Vector2d(0, kStep), t) - sea.Elevation(p - Eigen::Vector2d(0, kStep), t)) / (2 * kStep);
      const double dt = (sea.Elevation(p, t + kStep) - sea.Elevation(p, t - kStep)) / (2 * kStep);
      EXPECT_NEAR(s.slope_ne.x(), dn, kAgreement);
      EXPECT_NEAR(s.slope_ne.y(), de, kAgreement);
      EXPECT_NEAR(s.vertical_velocity_mps, dt, kAgreement);
    }
  }
}

TEST(SeaSurfaceTest, AWaveCrestTravelsAtTheDeepWaterPhaseSpeed) {
  // GIVEN one 10 s wave travelling towards 30 deg. THEN its crest moves at c = g / omega = g T / (2 pi), 15.6 m/s.
  WaveComponent c;
  c.amplitude_m = 1.0;
  c.omega_rad_s = 2 * kPi / 10.0;
  c.direction_rad = Rad(30.0);
  const double k = c.omega_rad_s * c.omega_rad_s / kGravity;
  c.k_ne = k * Eigen::Vector2d(std::cos(c.direction_rad), std::sin(c.direction_rad));
  const SeaSurface sea({c});
  const double speed = kGravity * 10.0 / (2 * kPi);
  const Eigen::Vector2d along(std::cos(c.direction_rad), std::sin(c.direction_rad));
  EXPECT_NEAR(sea.Elevation({0, 0}, 0.0), 1.0, 1e-12);
  EXPECT_NEAR(sea.Elevation(3.0 * speed * along, 3.0), 1.0, 1e-9);
  EXPECT_NEAR(sea.Elevation(kPi / k * along, 0.0), -1.0, 1e-9);  // half a wavelength on: the trough
  EXPECT_TRUE(SeaSurface().calm());
  EXPECT_EQ(SeaSurface().Elevation({3, 4}, 5.0), 0.0);
}

}  // namespace
}  // namespace heli::world
