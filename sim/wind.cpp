#include "sim/wind.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"
#include "core/rotation.h"
#include "core/units.h"

namespace heli::sim {
namespace {

constexpr double kFeetPerMetre = 1.0 / 0.3048;

// Second-order Dryden filter (1 + sqrt(3) T s) / (1 + T s)^2, T = L / V, driven by unit white
// noise over one tick and scaled so its output has unit variance in steady state. States are
// z and z' of (1 + T s)^2 z = noise; output z + sqrt(3) T z'.
double StepSecondOrder(Eigen::Vector2d& x, double t, double dt, double noise) {
  // Semi-implicit Euler with the noise of a unit-PSD process over dt.
  const double z_ddot = (noise / std::sqrt(dt) - x[0] - 2.0 * t * x[1]) / (t * t);
  x[1] += dt * z_ddot;
  x[0] += dt * x[1];
  // Steady-state variance of z + sqrt(3) T z' for unit-PSD input: (1 + 3) / (8 T)... computed
  // in closed form: var(z) = 1 / (4 T), var(z') = 1 / (4 T^3), cov = 0.
  const double variance = 1.0 / (4.0 * t) + 3.0 * t * t / (4.0 * t * t * t);
  return (x[0] + std::sqrt(3.0) * t * x[1]) / std::sqrt(variance);
}

}  // namespace

std::vector<std::string> TurbulenceParams::Validate() const {
  config::Problems p;
  p.Require(w20_kt >= 0 && w20_kt < 100, "w20_kt", "must be in 0..100 kt");
  p.Require(min_advection_mps > 0, "min_advection_mps", "must be > 0");
  p.Require(min_height_m > 0, "min_height_m", "must be > 0");
  return p.Take();
}

std::vector<std::string> GustParams::Validate() const {
  config::Problems p;
  p.Require(start_s >= 0, "start_s", "must be >= 0");
  p.Require(duration_s > 0, "duration_s", "must be > 0");
  p.Require(std::abs(amplitude_mps) < 40, "amplitude_mps", "must be within +-40 m/s");
  p.Require(std::abs(vertical_mps) < 20, "vertical_mps", "must be within +-20 m/s");
  return p.Take();
}

DrydenScales DrydenLowAltitude(double w20_kt, double height_m) {
  const double h_ft = std::clamp(height_m * kFeetPerMetre, 1.0, 1000.0);
  const double shape = 0.177 + 0.000823 * h_ft;
  DrydenScales s;
  s.sigma_w = 0.1 * w20_kt * kMpsPerKt;
  s.sigma_u = s.sigma_v = s.sigma_w / std::pow(shape, 0.4);
  s.length_w = h_ft / kFeetPerMetre;
  s.length_u = s.length_v = h_ft / std::pow(shape, 1.2) / kFeetPerMetre;
  return s;
}

WindModel::WindModel(const Eigen::Vector3d& steady_ned, const TurbulenceParams& turbulence,
                     const std::vector<GustParams>& gusts, std::uint64_t seed)
    : steady_ned_(steady_ned), turbulence_(turbulence), gusts_(gusts),
      rng_(Rng::ForStream(seed, "sim.wind.turbulence")) {
  wind_ned_ = steady_ned_;
}

Eigen::Vector3d WindModel::Step(TimeUs t_us, double dt_s, double height_m) {
  Eigen::Vector3d wind = steady_ned_;
  if (turbulence_.w20_kt > 0) {
    const DrydenScales d = DrydenLowAltitude(turbulence_.w20_kt, std::max(height_m, turbulence_.min_height_m));
    const double speed = std::max(steady_ned_.head<2>().norm(), turbulence_.min_advection_mps);
    // Longitudinal: first order, exact AR(1) with correlation time L/V.
    const double a = std::exp(-speed * dt_s / d.length_u);
    const double n_u = rng_.Gaussian();
    const double n_v = rng_.Gaussian();
    const double n_w = rng_.Gaussian();
    u_ = a * u_ + std::sqrt(1.0 - a * a) * n_u;
    const double v = StepSecondOrder(v_state_, d.length_v / speed, dt_s, n_v);
    const double w = StepSecondOrder(w_state_, d.length_w / speed, dt_s, n_w);
    // Turbulence axes: u along the mean wind (north when calm), v to its right, w down.
    const Eigen::Vector2d along = steady_ned_.head<2>().norm() > 1e-6 ? steady_ned_.head<2>().normalized()
                                                                       : Eigen::Vector2d(1, 0);
    const Eigen::Vector2d right(-along.y(), along.x());
    wind.head<2>() += d.sigma_u * u_ * along + d.sigma_v * v * right;
    wind.z() += d.sigma_w * w;
  }
  const double t_s = SecondsFromUs(t_us);
  for (const GustParams& g : gusts_) {
    if (t_s < g.start_s || t_s > g.start_s + g.duration_s) continue;
    const double shape = 0.5 * (1.0 - std::cos(2.0 * kPi * (t_s - g.start_s) / g.duration_s));
    // Blowing from `from_deg` means moving towards from_deg + 180.
    const double towards = Rad(g.from_deg) + kPi;
    wind += shape * Eigen::Vector3d(g.amplitude_mps * std::cos(towards), g.amplitude_mps * std::sin(towards), g.vertical_mps);
  }
  wind_ned_ = wind;
  return wind;
}

}  // namespace heli::sim
