#include "world/boat_motion.h"

#include <cmath>

#include "core/config.h"
#include "core/rotation.h"

namespace heli::world {

std::vector<std::string> BoatModeParams::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(natural_period_s) && natural_period_s >= 0.5 && natural_period_s <= 60, "natural_period_s",
            "must be in 0.5..60 s");
  p.Require(std::isfinite(damping_ratio) && damping_ratio > 0 && damping_ratio <= 2, "damping_ratio",
            "must be in (0, 2]");
  return p.Take();
}

std::vector<std::string> BoatSeakeepingParams::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(waterline_length_m) && waterline_length_m > 0 && waterline_length_m <= 400,
            "waterline_length_m", "must be in (0, 400] m");
  p.Require(std::isfinite(waterline_beam_m) && waterline_beam_m > 0 && waterline_beam_m <= 100, "waterline_beam_m",
            "must be in (0, 100] m");
  p.Nest("heave", heave.Validate());
  p.Nest("roll", roll.Validate());
  p.Nest("pitch", pitch.Validate());
  return p.Take();
}

std::complex<double> ModeResponse(const BoatModeParams& mode, double omega) {
  const double wn = 2.0 * kPi / mode.natural_period_s;
  return wn * wn / std::complex<double>(wn * wn - omega * omega, 2.0 * mode.damping_ratio * wn * omega);
}

namespace {

// The mean of cos(k x) over x in -L/2..L/2, u = k L / 2: sin(u) / u.
double MeanFactor(double u) { return std::abs(u) < 1e-4 ? 1.0 - u * u / 6.0 : std::sin(u) / u; }

// The least-squares slope of cos/sin(k x) over x in -L/2..L/2, per unit k: 3 (sin u - u cos u) / u^3.
double SlopeFactor(double u) {
  return std::abs(u) < 1e-3 ? 1.0 - u * u / 10.0 : 3.0 * (std::sin(u) - u * std::cos(u)) / (u * u * u);
}

}  // namespace

WaterplaneExcitation Excitation(double kx, double ky, double length_m, double beam_m) {
  const double ux = 0.5 * kx * length_m, uy = 0.5 * ky * beam_m;
  WaterplaneExcitation e;
  e.heave = MeanFactor(ux) * MeanFactor(uy);
  e.slope_x_per_m = kx * SlopeFactor(ux) * MeanFactor(uy);
  e.slope_y_per_m = ky * SlopeFactor(uy) * MeanFactor(ux);
  return e;
}

BoatMotion BoatResponse(const SeaSurface& sea, const BoatSeakeepingParams& boat, const BoatPlacement& at, double t_s) {
  const double ch = std::cos(at.heading_rad), sh = std::sin(at.heading_rad);
  std::complex<double> heave, roll, pitch, heave_rate, roll_rate, pitch_rate;
  for (const WaveComponent& c : sea.components()) {
    // The component in the boat's axes, its phase at the waterplane's centre, its encounter frequency.
    const double kx = c.k_ne.x() * ch + c.k_ne.y() * sh;
    const double ky = -c.k_ne.x() * sh + c.k_ne.y() * ch;
    const double omega_e = c.omega_rad_s - c.k_ne.dot(at.v_ne);
    const std::complex<double> wave = c.amplitude_m * std::polar(1.0, c.k_ne.dot(at.p_ne) - c.omega_rad_s * t_s + c.phase_rad);
    const WaterplaneExcitation e = Excitation(kx, ky, boat.waterline_length_m, boat.waterline_beam_m);
    // The phase turns at -omega_e: forcing e^{-i omega_e t}, answered by H(-omega_e), differentiated by -i omega_e.
    const std::complex<double> d_dt(0.0, -omega_e);
    const std::complex<double> h = ModeResponse(boat.heave, -omega_e) * e.heave * wave;
    // d(a cos phase)/dx = Re(i kx a e^{i phase}): bow up for water rising ahead, starboard down for water rising to port.
    const std::complex<double> p = ModeResponse(boat.pitch, -omega_e) * std::complex<double>(0, e.slope_x_per_m) * wave;
    const std::complex<double> r = -ModeResponse(boat.roll, -omega_e) * std::complex<double>(0, e.slope_y_per_m) * wave;
    heave += h; pitch += p; roll += r;
    heave_rate += d_dt * h; pitch_rate += d_dt * p; roll_rate += d_dt * r;
  }
  BoatMotion m;
  m.heave_m = heave.real(); m.heave_rate_mps = heave_rate.real();
  m.roll_rad = roll.real(); m.roll_rate_rad_s = roll_rate.real();
  m.pitch_rad = pitch.real(); m.pitch_rate_rad_s = pitch_rate.real();
  return m;
}

}  // namespace heli::world
