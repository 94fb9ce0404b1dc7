#include "world/boat_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>

#include "core/rotation.h"
#include "sea_test_util.h"

namespace heli::world {
namespace {

using test_util::SeaState;

TEST(BoatMotionTest, AModeFollowsLongWavesAndResonatesAtItsNaturalPeriod) {
  const BoatModeParams roll{3.0, 0.08};
  const double wn = 2 * kPi / 3.0;
  EXPECT_NEAR(std::abs(ModeResponse(roll, 0.0)), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(ModeResponse(roll, wn)), 1.0 / (2 * 0.08), 1e-9);  // 1 / (2 zeta)
  EXPECT_NEAR(std::arg(ModeResponse(roll, wn)), -0.5 * kPi, 1e-12);       // a quarter period behind
  EXPECT_LT(std::abs(ModeResponse(roll, 4 * wn)), 1.0 / 14.0);           // ~1 / (r^2 - 1)
  EXPECT_EQ(ModeResponse(roll, -wn), std::conj(ModeResponse(roll, wn)));
}

// The waterplane's mean elevation and best-fit slopes of one unit component, by a fine grid.
WaterplaneExcitation NumericExcitation(double kx, double ky, double length, double beam) {
  constexpr int kN = 400;
  std::complex<double> mean, sx, sy;
  double xx = 0, yy = 0;
  for (int i = 0; i < kN; ++i) {
    for (int j = 0; j < kN; ++j) {
      const double x = length * ((i + 0.5) / kN - 0.5), y = beam * ((j + 0.5) / kN - 0.5);
      const std::complex<double> eta = std::polar(1.0, kx * x + ky * y);
      mean += eta;
      sx += x * eta;
      sy += y * eta;
      xx += x * x;
      yy += y * y;
    }
  }
  // The phase at the centre is 0: the heave share is real, the slopes imaginary (i k for a long wave).
  return {mean.real() / (kN * kN), sx.imag() / xx, sy.imag() / yy};
}

TEST(BoatMotionTest, TheWaterplanesViewOfAWaveIsItsMeanAndBestFitPlane) {
  constexpr double kGrid = 1e-4;  // midpoint rule on 400 x 400 points
  for (const auto& [kx, ky] : std::array<std::pair<double, double>, 4>{{{0.01, 0.0}, {0.5, 0.2}, {-0.9, 1.1}, {1.2, -2.0}}}) {
    const WaterplaneExcitation e = Excitation(kx, ky, 7.0, 2.5), n = NumericExcitation(kx, ky, 7.0, 2.5);
    EXPECT_NEAR(e.heave, n.heave, kGrid) << kx << " " << ky;
    EXPECT_NEAR(e.slope_x_per_m, n.slope_x_per_m, kGrid) << kx << " " << ky;
    EXPECT_NEAR(e.slope_y_per_m, n.slope_y_per_m, kGrid) << kx << " " << ky;
  }
  const WaterplaneExcitation tiny = Excitation(1e-6, 2e-6, 7.0, 2.5);  // long waves: the surface itself
  EXPECT_NEAR(tiny.heave, 1.0, 1e-10);
  EXPECT_NEAR(tiny.slope_x_per_m, 1e-6, 1e-15);
  EXPECT_NEAR(tiny.slope_y_per_m, 2e-6, 1e-15);
}

TEST(BoatMotionTest, AWaterSurfaceRisingToStarboardRollsTheBoatToPort) {
  // GIVEN one long, slow wave travelling east under a boat heading north, its crest a quarter
  // wavelength to the east (the water rises to starboard). THEN roll is negative (port down),
  // pitch and heave ~0.
  WaveComponent c;
  c.amplitude_m = 1.0;
  c.omega_rad_s = 0.05;  // a 25 km wave: the boat rides it as the surface itself
  c.k_ne = {0.0, 0.05 * 0.05 / kGravity};
  c.phase_rad = -0.5 * kPi;  // cos(k e - pi/2) = sin(k e): zero at the centre, rising to the east
  const BoatMotion m = BoatResponse(SeaSurface({c}), BoatSeakeepingParams{}, BoatPlacement{}, 0.0);
  EXPECT_NEAR(m.roll_rad, -c.k_ne.y(), 0.001 * c.k_ne.y());  // the slope itself: |H| - 1 ~ (omega / wn)^2
  EXPECT_NEAR(m.heave_m, 0.0, 0.01);  // the heave's lag: 2 zeta omega / wn of the amplitude
  EXPECT_NEAR(m.pitch_rad, 0.0, 1e-12);
}

// The boat's three modes integrated in time (RK4) from rest, each driven by the surface as
// sampled over its moving waterplane: an independent model of BoatResponse's steady state.
struct Modes {
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();  // heave, rate, roll, rate, pitch, rate
};

Eigen::Vector3d SampledForcing(const SeaSurface& sea, const BoatSeakeepingParams& b, const BoatPlacement& at0, double t) {
  constexpr int kNx = 16, kNy = 8;
  const Eigen::Vector2d centre = at0.p_ne + at0.v_ne * t;
  const Eigen::Vector2d fwd(std::cos(at0.heading_rad), std::sin(at0.heading_rad)), stbd(-fwd.y(), fwd.x());
  Eigen::Matrix<double, kNx * kNy, 3> a;
  Eigen::Matrix<double, kNx * kNy, 1> eta;
  for (int i = 0; i < kNx; ++i) {
    for (int j = 0; j < kNy; ++j) {
      const double x = b.waterline_length_m * ((i + 0.5) / kNx - 0.5), y = b.waterline_beam_m * ((j + 0.5) / kNy - 0.5);
      a.row(i * kNy + j) << 1.0, x, y;
      eta(i * kNy + j) = sea.Elevation(centre + x * fwd + y * stbd, t);
    }
  }
  const Eigen::Vector3d plane = a.colPivHouseholderQr().solve(eta);  // mean, slope along, slope across
  return {plane(0), -plane(2), plane(1)};                             // heave, roll (starboard down), pitch
}

TEST(BoatMotionTest, TheSteadyStateIsWhatTheModesIntegratedInTimeSettleTo) {
  // GIVEN SS4 (24 components) and the lifeboat drifting at 0.4 m/s, heading 60 deg.
  // WHEN its modes are integrated for 150 s from rest against the surface sampled over the waterplane.
  // THEN after 100 s (transients decay as exp(-zeta wn t): roll's in ~6 s) they are BoatResponse's.
  const SeaSurface sea(SeaState(1.88, 8.8, 3.3, 24), 11);
  const BoatSeakeepingParams boat;
  const BoatPlacement at{{10.0, -5.0}, Rad(60.0), {0.2, 0.35}};
  const std::array<const BoatModeParams*, 3> modes{&boat.heave, &boat.roll, &boat.pitch};
  auto derivative = [&](const Eigen::Matrix<double, 6, 1>& x, double t) {
    const Eigen::Vector3d f = SampledForcing(sea, boat, at, t);
    Eigen::Matrix<double, 6, 1> d;
    for (int m = 0; m < 3; ++m) {
      const double wn = 2 * kPi / modes[m]->natural_period_s, z = modes[m]->damping_ratio;
      d(2 * m) = x(2 * m + 1);
      d(2 * m + 1) = wn * wn * (f(m) - x(2 * m)) - 2 * z * wn * x(2 * m + 1);
    }
    return d;
  };
  constexpr double kDt = 0.02;  // RK4: (omega dt)^4 ~ 2e-5 at the highest forcing, 3.4 rad/s
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  double worst[6] = {0}, rms[6] = {0};
  int samples = 0;
  for (int i = 0; i < 7500; ++i) {
    const double t = i * kDt;
    if (t >= 100.0) {
      BoatPlacement now = at;
      now.p_ne = at.p_ne + at.v_ne * t;
      const BoatMotion m = BoatResponse(sea, boat, now, t);
      const double expected[6] = {m.heave_m, m.heave_rate_mps, m.roll_rad, m.roll_rate_rad_s, m.pitch_rad, m.pitch_rate_rad_s};
      for (int k = 0; k < 6; ++k) {
        worst[k] = std::max(worst[k], std::abs(x(k) - expected[k]));
        rms[k] += expected[k] * expected[k];
      }
      ++samples;
    }
    const auto k1 = derivative(x, t), k2 = derivative(x + 0.5 * kDt * k1, t + 0.5 * kDt);
    const auto k3 = derivative(x + 0.5 * kDt * k2, t + 0.5 * kDt), k4 = derivative(x + kDt * k3, t + kDt);
    x += kDt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  // The 16 x 8 sampled plane fit and what is left of the start's transient (heave and pitch's
  // decay in ~3 s; roll's exp(-0.17 * 100)).
  constexpr double kAgreement = 0.02;  // of each signal's RMS
  const char* names[6] = {"heave", "heave rate", "roll", "roll rate", "pitch", "pitch rate"};
  for (int k = 0; k < 6; ++k) {
    const double r = std::sqrt(rms[k] / samples);
    EXPECT_GT(r, 0.0) << names[k];
    EXPECT_LT(worst[k], kAgreement * r) << names[k] << ": worst " << worst[k] << " of RMS " << r;
  }
}

// The response's variance from the continuous spectrum: the double integral over frequency and
// direction of |H(omega_e)|^2 |waterplane factor|^2 S(omega) D(theta).
double SpectralRollVariance(const SeaSpectrumParams& p, const BoatSeakeepingParams& b, double heading_rad) {
  const double wp = 2 * kPi / p.peak_period_s;
  constexpr int kNw = 1200, kNd = 360;
  double sum = 0;
  for (int i = 0; i < kNw; ++i) {
    const double w = wp * (0.3 + (p.max_frequency_ratio - 0.3) * (i + 0.5) / kNw), dw = wp * (p.max_frequency_ratio - 0.3) / kNw;
    const double k = w * w / kGravity;
    for (int j = 0; j < kNd; ++j) {
      const double d = 2 * kPi * ((j + 0.5) / kNd - 0.5), dd = 2 * kPi / kNd;
      const double rel = Rad(p.direction_deg) + d - heading_rad;
      const WaterplaneExcitation e = Excitation(k * std::cos(rel), k * std::sin(rel), b.waterline_length_m, b.waterline_beam_m);
      sum += std::norm(ModeResponse(b.roll, w) * e.slope_y_per_m) *
             JonswapDensity(w, p.significant_height_m, p.peak_period_s, p.peak_enhancement) *
             SpreadingDensity(d, p.spreading_exponent) * dw * dd;
    }
  }
  // The components carry the whole m0, the tail beyond the band's top shared out over it.
  const double band_m0 = [&] {
    double m = 0;
    for (int i = 0; i < 20 * kNw; ++i) {
      const double w = wp * (0.3 + (p.max_frequency_ratio - 0.3) * (i + 0.5) / (20 * kNw));
      m += JonswapDensity(w, p.significant_height_m, p.peak_period_s, p.peak_enhancement) * wp * (p.max_frequency_ratio - 0.3) / (20 * kNw);
    }
    return m;
  }();
  return sum * (p.significant_height_m * p.significant_height_m / 16) / band_m0;
}

TEST(BoatMotionTest, TheRollOfTheSummedSeaIsTheSpectrumsOnAverageOverSeeds) {
  // GIVEN SS4 beam on (waves travelling 90 deg across the boat). WHEN the roll variance of the
  // summed components (sum of a^2 |G|^2 / 2, what a long record gives) is averaged over 100
  // seeds. THEN it is the continuous spectrum's integral: the stratified draw is unbiased.
  const SeaSpectrumParams p = SeaState(1.88, 8.8);
  const BoatSeakeepingParams boat;
  const double heading = Rad(p.direction_deg) - 0.5 * kPi;
  double mean = 0;
  constexpr int kSeeds = 100;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    double v = 0;
    for (const WaveComponent& c : SynthesizeComponents(p, seed)) {
      const double rel = c.direction_rad - heading, k = c.k_ne.norm();
      const WaterplaneExcitation e = Excitation(k * std::cos(rel), k * std::sin(rel), boat.waterline_length_m, boat.waterline_beam_m);
      v += 0.5 * c.amplitude_m * c.amplitude_m * std::norm(ModeResponse(boat.roll, c.omega_rad_s) * e.slope_y_per_m);
    }
    mean += v / kSeeds;
  }
  const double spectral = SpectralRollVariance(p, boat, heading);
  // One seed's roll variance is 7 % off the mean (1 sigma, measured over 400 seeds); over 100
  // the mean's standard error is 0.7 %: 4 of them.
  constexpr double kSeedAverage = 0.03;
  EXPECT_NEAR(mean, spectral, kSeedAverage * spectral);
  EXPECT_GT(std::sqrt(spectral), Rad(1.0));  // SS4 beam on rolls a lifeboat by degrees
}

}  // namespace
}  // namespace heli::world
