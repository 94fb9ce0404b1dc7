#include "analysis/margins.h"

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>

#include "control/position_hold.h"
#include "core/config.h"
#include "core/rotation.h"
#include "core/units.h"
#include "hil/design_point.h"
#include "hil/run_config.h"
#include "sim/atmosphere.h"
#include "sim/linearize.h"
#include "sim/loads.h"
#include "sim/trim.h"

namespace heli::analysis {

using hil::DataDir;
using hil::DesignPointAt;
using hil::MixingJacobian;
using hil::Rates;
using hil::RunConfig;
namespace {

using Complex = std::complex<double>;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kLoops[] = {"collective", "lon_cyclic", "lat_cyclic", "pedal"};

// The measurements the controller uses, as rows of y: position, ground velocity, height and
// its rate (the vision estimate's: delayed), attitude (AHRS) and body rates (IMU).
// The accelerometers' rows: the ground acceleration north and east (the controller turns the
// specific force to NED with the AHRS attitude and adds gravity).
enum Measurement { kN, kE, kVn, kVe, kH, kHdot, kPhi, kTheta, kPsi, kP, kQ, kR, kAn, kAe, kMeasurements };
constexpr int kNavRows = kHdot + 1;  // kN..kHdot come through the vision estimate

// Phase in (-360, 0] for the margin conventions.
// The phase margin at a gain crossover: the angle from L to -1, whichever way round.
double PhaseMarginDeg(Complex l) { return 180.0 - std::abs(Deg(std::arg(l))); }

// The root of f on [lo, hi] (log-frequency bisection), f(lo) and f(hi) of opposite signs.
double Bisect(const std::function<double(double)>& f, double lo, double hi) {
  double f_lo = f(lo);
  for (int i = 0; i < 60; ++i) {
    const double mid = std::sqrt(lo * hi);
    const double f_mid = f(mid);
    if ((f_mid < 0) == (f_lo < 0)) lo = mid, f_lo = f_mid;
    else hi = mid;
  }
  return std::sqrt(lo * hi);
}

// The plant about the trim: the full model with the kinematics of north, east, height and
// heading appended, its inputs the normalized servo positions (the mixing's Jacobian), and
// the measurement rows y = C x + D u (D: the accelerometers feel the controls at once).
struct PlantModel {
  Eigen::MatrixXd a, b, c, d;
};

PlantModel MakePlant(const sim::PlantParams& params, const sim::TrimResult& trim, double rho) {
  const sim::FullLinearModel full = sim::LinearizeTrimFull(params, trim, rho);
  const int n = static_cast<int>(full.a.rows()), m = n + 4;  // + north, east, height, heading
  PlantModel p;
  p.a = Eigen::MatrixXd::Zero(m, m);
  p.a.topLeftCorner(n, n) = full.a;
  // Padfield order [u w q theta v p phi r]: ground velocity = R(psi, theta, phi) v_air + wind.
  // Its perturbation: R at the trim times the air-velocity states, plus the trim air velocity
  // turned by the attitude perturbations (in a wind the helicopter faces an airspeed while
  // holding still: tilting or turning it makes it move).
  const auto rotation = [&](double psi, double theta, double phi) {
    return QuatFromEuler321({psi, theta, phi}).toRotationMatrix();
  };
  const Eigen::Matrix3d r = rotation(0.0, trim.theta, trim.phi);
  const int body[3] = {0, 4, 1};  // u, v, w
  Eigen::MatrixXd velocity = Eigen::MatrixXd::Zero(3, m);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) velocity(i, body[j]) = r(i, j);
  }
  constexpr double kTurn = 1e-6;
  const Eigen::Vector3d& v0 = trim.v_body;
  velocity.col(3) = (rotation(0, trim.theta + kTurn, trim.phi) - rotation(0, trim.theta - kTurn, trim.phi)) * v0 / (2 * kTurn);
  velocity.col(6) = (rotation(0, trim.theta, trim.phi + kTurn) - rotation(0, trim.theta, trim.phi - kTurn)) * v0 / (2 * kTurn);
  velocity.col(n + 3) = (rotation(kTurn, trim.theta, trim.phi) - rotation(-kTurn, trim.theta, trim.phi)) * v0 / (2 * kTurn);
  p.a.row(n + 0) = velocity.row(0);   // north
  p.a.row(n + 1) = velocity.row(1);   // east
  p.a.row(n + 2) = -velocity.row(2);  // height (up)
  p.a(n + 3, 2) = std::sin(trim.phi) / std::cos(trim.theta);  // heading rate from q and r
  p.a(n + 3, 7) = std::cos(trim.phi) / std::cos(trim.theta);
  // Servo positions to commanded blade pitch: the mixing's Jacobian.
  const Eigen::Matrix4d mix = MixingJacobian(params, trim.servo);
  p.b = Eigen::MatrixXd::Zero(m, 4);
  p.b.topRows(n) = full.b * mix;
  p.c = Eigen::MatrixXd::Zero(kMeasurements, m);
  p.c(kN, n) = p.c(kE, n + 1) = p.c(kH, n + 2) = p.c(kPsi, n + 3) = 1.0;
  p.c.row(kVn) = velocity.row(0);
  p.c.row(kVe) = velocity.row(1);
  p.c.row(kHdot) = -velocity.row(2);
  p.c(kPhi, 6) = p.c(kTheta, 3) = 1.0;
  p.c(kP, 5) = p.c(kQ, 2) = p.c(kR, 7) = 1.0;
  p.d = Eigen::MatrixXd::Zero(kMeasurements, 4);
  p.c.row(kAn) = velocity.row(0) * p.a;
  p.c.row(kAe) = velocity.row(1) * p.a;
  p.d.row(kAn) = velocity.row(0) * p.b;
  p.d.row(kAe) = velocity.row(1) * p.b;
  return p;
}

// The controller about the trim, by finite differences of its own step: commands
// u = D y + E xi and state rates xi' = F y + G xi (integrals and command models).
struct ControllerModel {
  Eigen::MatrixXd d, e, f, g;
};

ControllerModel MakeController(const control::PositionHoldParams& k, const control::DesignPoint& design,
                               const Rates& rates) {
  constexpr TimeUs kNowUs = 10'000'000, kStepUs = 1000;
  const control::Reference ref{0, 0, 20, 0};
  const auto inputs = [&](const Eigen::VectorXd& y) {
    control::ControlInputs in;
    in.t_us = kNowUs;
    in.nav.t_us = kNowUs - UsFromSeconds(rates.vision_latency_ms * 1e-3);  // carried forward by the controller
    in.nav.status = NavStatus::kTracking;
    in.nav.aided = true;
    in.nav.covariance *= 1e-4;  // a tracking estimate's (1 cm, 1 cm/s)
    in.nav.integrity = Integrity::kUsable;  // its protection level within the alert limit
    in.nav.hpl_m = 0.1;
    in.nav.integrity_reasons = 0;
    in.nav.p_ne = Eigen::Vector2d(y[kN], y[kE]);
    in.nav.v_ne = Eigen::Vector2d(y[kVn], y[kVe]);
    in.nav.height = ref.height_m + y[kH];
    in.nav.height_rate = y[kHdot];
    in.nav.psi = y[kPsi];
    in.ahrs = {kNowUs, design.trim_phi + y[kPhi], design.trim_theta + y[kTheta], y[kPsi], true};
    in.imu.omega_body = Eigen::Vector3d(y[kP], y[kQ], y[kR]);
    // The specific force that, turned by the attitude the AHRS gives, is this acceleration.
    const Eigen::Quaterniond q_body_to_ned = QuatFromEuler321({in.ahrs.psi, in.ahrs.theta, in.ahrs.phi});
    in.imu.f_body = q_body_to_ned.conjugate() * (Eigen::Vector3d(y[kAn], y[kAe], 0) - Eigen::Vector3d(0, 0, control::kStandardGravity));
    in.imu.valid = true;
    return in;
  };
  // The equilibrium: the models at the trim attitude, the held heading and height, at rest.
  control::PositionHoldState rest;
  Eigen::VectorXd x0 = control::StateVector(rest);
  x0[2 + 3 * control::kRoll] = design.trim_phi;
  x0[2 + 3 * control::kPitch] = design.trim_theta;
  x0[2 + 3 * control::kYaw] = ref.psi;
  x0[2 + 3 * control::kHeave] = ref.height_m;
  const int nx = static_cast<int>(x0.size());
  // Commands and state rates at y and x0 + dx.
  const auto step = [&](const Eigen::VectorXd& y, const Eigen::VectorXd& dx, Eigen::VectorXd& rate) {
    control::PositionHoldState s;
    control::SetStateVector(x0 + dx, s);
    s.last_t_us = kNowUs - kStepUs;
    const Command c = control::StepPositionHold(k, design, ref, inputs(y), s);
    rate = (control::StateVector(s) - (x0 + dx)) / SecondsFromUs(kStepUs);
    return c.Sticks();
  };
  ControllerModel model;
  model.d.resize(4, kMeasurements);
  model.f.resize(nx, kMeasurements);
  model.e.resize(4, nx);
  model.g.resize(nx, nx);
  constexpr double h = 1e-6;
  Eigen::VectorXd rate_plus, rate_minus;
  const Eigen::VectorXd no_dx = Eigen::VectorXd::Zero(nx);
  for (int j = 0; j < kMeasurements; ++j) {
    const Eigen::VectorXd dy = h * Eigen::VectorXd::Unit(kMeasurements, j);
    model.d.col(j) = (step(dy, no_dx, rate_plus) - step(-dy, no_dx, rate_minus)) / (2 * h);
    model.f.col(j) = (rate_plus - rate_minus) / (2 * h);
  }
  const Eigen::VectorXd y0 = Eigen::VectorXd::Zero(kMeasurements);
  for (int j = 0; j < nx; ++j) {
    const Eigen::VectorXd dx = h * Eigen::VectorXd::Unit(nx, j);
    model.e.col(j) = (step(y0, dx, rate_plus) - step(y0, -dx, rate_minus)) / (2 * h);
    model.g.col(j) = (rate_plus - rate_minus) / (2 * h);
  }
  return model;
}

// H(jw): the commands the controller answers plant-input perturbations with, through the
// plant, the measurements' delays and its own.
Eigen::MatrixXcd LoopResponse(const PlantModel& plant, const ControllerModel& ctrl, double w, double nav_delay_s,
                              double control_delay_s) {
  const Complex jw(0.0, w);
  const int n = static_cast<int>(plant.a.rows());
  const Eigen::MatrixXcd resolvent = (jw * Eigen::MatrixXcd::Identity(n, n) - plant.a.cast<Complex>())
                                         .partialPivLu()
                                         .solve(plant.b.cast<Complex>());
  Eigen::MatrixXcd y = plant.c.cast<Complex>() * resolvent + plant.d.cast<Complex>();  // per plant input
  y.topRows(kNavRows) *= std::exp(-jw * nav_delay_s);
  const int nx = static_cast<int>(ctrl.g.rows());
  const Eigen::MatrixXcd k =
      ctrl.d.cast<Complex>() +
      ctrl.e.cast<Complex>() *
          (jw * Eigen::MatrixXcd::Identity(nx, nx) - ctrl.g.cast<Complex>()).partialPivLu().solve(ctrl.f.cast<Complex>());
  return std::exp(-jw * control_delay_s) * k * y;
}

// The closed loop's state matrix, each delay as a first-order Pade section
// (e^-s tau ~ (1 - s tau/2) / (1 + s tau/2): z' = (2/tau)(in - z), out = 2 z - in). States:
// plant, the delayed estimate rows, controller, the delayed commands.
Eigen::MatrixXd ClosedLoopMatrix(const PlantModel& plant, const ControllerModel& ctrl, double nav_delay_s,
                                 double control_delay_s) {
  const int nx = static_cast<int>(plant.a.rows()), nk = static_cast<int>(ctrl.g.rows());
  const int nz = kNavRows, nw = 4, n = nx + nz + nk + nw;
  // y_c = m1 y + m2 z: the estimate rows through their delay, the others as measured.
  Eigen::MatrixXd m1 = Eigen::MatrixXd::Identity(kMeasurements, kMeasurements);
  Eigen::MatrixXd m2 = Eigen::MatrixXd::Zero(kMeasurements, nz);
  for (int i = 0; i < nz; ++i) m1(i, i) = -1, m2(i, i) = 2;
  // The plant's inputs u_p = 2 w - u_c, u_c = D y_c + E xi, y = C x + D_p u_p: solved for u_p
  // (the accelerometers close an algebraic loop through the controller's direct feedthrough).
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nw, n);
  rhs.leftCols(nx) = -ctrl.d * m1 * plant.c;
  rhs.middleCols(nx, nz) = -ctrl.d * m2;
  rhs.middleCols(nx + nz, nk) = -ctrl.e;
  rhs.rightCols(nw) = 2 * Eigen::MatrixXd::Identity(nw, nw);
  const Eigen::MatrixXd up =
      (Eigen::MatrixXd::Identity(nw, nw) + ctrl.d * m1 * plant.d).partialPivLu().solve(rhs);
  Eigen::MatrixXd y = plant.d * up;  // rows over the whole state [x z xi w]
  y.leftCols(nx) += plant.c;
  Eigen::MatrixXd yc = m1 * y;
  yc.middleCols(nx, nz) += m2;
  Eigen::MatrixXd uc = ctrl.d * yc;
  uc.middleCols(nx + nz, nk) += ctrl.e;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  a.topRows(nx) = plant.b * up;
  a.topLeftCorner(nx, nx) += plant.a;
  a.middleRows(nx, nz) = (2 / nav_delay_s) * y.topRows(nz);
  a.block(nx, nx, nz, nz) -= (2 / nav_delay_s) * Eigen::MatrixXd::Identity(nz, nz);
  a.middleRows(nx + nz, nk) = ctrl.f * yc;
  a.block(nx + nz, nx + nz, nk, nk) += ctrl.g;
  a.bottomRows(nw) = (2 / control_delay_s) * uc;
  a.bottomRightCorner(nw, nw) -= (2 / control_delay_s) * Eigen::MatrixXd::Identity(nw, nw);
  return a;
}

// Its eigenvalues, least damped first; the modes the controller cannot move (the command
// models at rest, their reference fixed) are among them, stable by construction.
std::vector<Complex> ClosedLoopEigenvalues(const Eigen::MatrixXd& a) {
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(a, false).eigenvalues();
  std::vector<Complex> v(ev.data(), ev.data() + ev.size());
  const auto damping = [](Complex l) { return std::abs(l) > 0 ? -l.real() / std::abs(l) : 1.0; };
  std::stable_sort(v.begin(), v.end(), [&](Complex x, Complex y) { return damping(x) < damping(y); });
  return v;
}

}  // namespace

LoopMargins MarginsOf(const std::function<Complex(double)>& l, double w_min, double w_max, int points) {
  LoopMargins m;
  m.gain_margin_db = m.gain_reduction_margin_db = m.phase_margin_deg = kInf;
  const double ratio = std::pow(w_max / w_min, 1.0 / (points - 1));
  double w_prev = w_min;
  Complex l_prev = l(w_prev);
  for (int i = 1; i < points; ++i) {
    const double w = w_min * std::pow(ratio, i);
    const Complex l_now = l(w);
    // Gain crossover: |L| through 1.
    if ((std::abs(l_prev) - 1.0) * (std::abs(l_now) - 1.0) < 0) {
      const double wc = Bisect([&](double x) { return std::abs(l(x)) - 1.0; }, w_prev, w);
      const double pm = PhaseMarginDeg(l(wc));
      if (pm < m.phase_margin_deg) m.phase_margin_deg = pm, m.crossover_rad_s = wc;
    }
    // Phase crossover: L through the negative real axis.
    if (l_prev.imag() * l_now.imag() < 0 && l_prev.real() + l_now.real() < 0) {
      const double wp = Bisect([&](double x) { return l(x).imag(); }, w_prev, w);
      const double gm = -20.0 * std::log10(std::abs(l(wp)));
      if (l(wp).real() < 0 && gm >= 0 && gm < m.gain_margin_db) m.gain_margin_db = gm, m.phase_crossover_rad_s = wp;
      if (l(wp).real() < 0 && gm < 0) m.gain_reduction_margin_db = std::min(m.gain_reduction_margin_db, -gm);
    }
    w_prev = w;
    l_prev = l_now;
  }
  return m;
}

std::complex<double> BrokenLoopReturnRatio(const Eigen::MatrixXcd& h, int i) {
  const int n = static_cast<int>(h.rows());
  std::vector<int> others;
  for (int j = 0; j < n; ++j) {
    if (j != i) others.push_back(j);
  }
  const int m = static_cast<int>(others.size());
  Eigen::MatrixXcd h_oo(m, m), h_oi(m, 1), h_io(1, m);
  for (int a = 0; a < m; ++a) {
    h_oi(a, 0) = h(others[a], i);
    h_io(0, a) = h(i, others[a]);
    for (int b = 0; b < m; ++b) h_oo(a, b) = h(others[a], others[b]);
  }
  const Complex through_others =
      m ? (h_io * (Eigen::MatrixXcd::Identity(m, m) - h_oo).partialPivLu().solve(h_oi))(0, 0) : Complex(0.0);
  return -(h(i, i) + through_others);
}

namespace {

// One set of gains' margins and closed-loop eigenvalues.
struct MarginsResult {
  double height_m{0};
  std::vector<LoopMargins> loops;
  std::vector<Complex> eigenvalues;
  bool stable{false};
};

MarginsResult MarginsFor(const control::PositionHoldParams& gains, double height_m, const PlantModel& plant,
                         const control::DesignPoint& design, const Rates& rates, double nav_delay_s,
                         double control_delay_s) {
  MarginsResult r;
  r.height_m = height_m;
  const ControllerModel ctrl = MakeController(gains, design, rates);
  r.eigenvalues = ClosedLoopEigenvalues(ClosedLoopMatrix(plant, ctrl, nav_delay_s, control_delay_s));
  // A numerical zero is a state the loop never reads (an integral with zero gain): neutral.
  r.stable = std::all_of(r.eigenvalues.begin(), r.eigenvalues.end(), [](Complex l) { return l.real() < 1e-9; });
  for (int i = 0; i < 4; ++i) {
    LoopMargins m = MarginsOf(
        [&](double w) { return BrokenLoopReturnRatio(LoopResponse(plant, ctrl, w, nav_delay_s, control_delay_s), i); },
        0.01, 100.0);
    m.loop = kLoops[i];
    r.loops.push_back(m);
  }
  return r;
}

nlohmann::ordered_json LoopsJson(const std::vector<LoopMargins>& loops) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  const auto finite = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); };
  for (const LoopMargins& m : loops) {
    j.push_back({{"loop", m.loop}, {"gain_margin_db", finite(m.gain_margin_db)},
                 {"gain_reduction_margin_db", finite(m.gain_reduction_margin_db)},
                 {"phase_margin_deg", finite(m.phase_margin_deg)}, {"crossover_rad_s", m.crossover_rad_s},
                 {"phase_crossover_rad_s", m.phase_crossover_rad_s}});
  }
  return j;
}

void PrintLoops(const std::vector<LoopMargins>& loops) {
  std::printf("  %-11s %8s %12s %9s %12s %14s\n", "loop", "GM [dB]", "GM down [dB]", "PM [deg]", "w_c [rad/s]",
              "w_180 [rad/s]");
  for (const LoopMargins& m : loops) {
    std::printf("  %-11s %8.1f %12.1f %9.1f %12.3f %14.3f\n", m.loop.c_str(), m.gain_margin_db,
                m.gain_reduction_margin_db, m.phase_margin_deg, m.crossover_rad_s, m.phase_crossover_rad_s);
  }
}

void PrintEigenvalues(const MarginsResult& r) {
  std::printf("closed loop (delays as first-order Pade): %s; least damped of %zu eigenvalues:\n",
              r.stable ? "stable" : "UNSTABLE", r.eigenvalues.size());
  std::printf("  %12s %12s %10s %14s\n", "real [1/s]", "imag [rad/s]", "damping", "freq [rad/s]");
  for (size_t i = 0; i < std::min<size_t>(8, r.eigenvalues.size()); ++i) {
    const Complex l = r.eigenvalues[i];
    std::printf("  %12.4f %12.4f %10.3f %14.3f\n", l.real(), l.imag(), -l.real() / std::abs(l), std::abs(l));
  }
}

}  // namespace

int MarginsCommand(const MarginsOptions& o) {
  // Plant and controller parameters as a run has them, with the command line's overrides.
  std::vector<std::string> plant_sets, control_sets;
  for (const std::string& s : o.sets) {
    if (s.rfind("control.", 0) == 0) control_sets.push_back(s.substr(8));
    else plant_sets.push_back(s);
  }
  config::Document plant_doc = config::Document::Load((std::filesystem::path(DataDir()) / "sim/bo105.yaml").string());
  plant_doc.SetAll(plant_sets);
  sim::PlantParams params;
  config::Load(plant_doc, params);
  params = sim::ReferredToCg(params);
  config::Document control_doc =
      config::Document::Load((std::filesystem::path(DataDir()) / "control/control.yaml").string());
  control_doc.SetAll(control_sets);
  control::PositionHoldParams gains;
  config::Load(control_doc, gains);
  if (!(o.speed_kt >= 0 && o.speed_kt <= 40)) {
    throw config::ConfigError({"--speed-kt " + std::to_string(o.speed_kt) + ": expected 0..40 kt (hover in a wind)"});
  }
  if (!(o.height_m >= 0 && o.height_m <= 1000)) {
    throw config::ConfigError({"--height-m " + std::to_string(o.height_m) + ": expected 0..1000 m (the gain schedule's height)"});
  }
  if (o.format != "text" && o.format != "json") throw config::ConfigError({"--format " + o.format + ": expected text or json"});
  const double rho = sim::IsaDensity(params.environment.ground_elevation_m);
  sim::FlightCondition condition;
  condition.speed_mps = o.speed_kt * kMpsPerKt;
  const sim::TrimResult trim = sim::TrimFlight(params, rho, condition);
  const PlantModel plant = MakePlant(params, trim, rho);
  // The loop's rates as a run has them (hil/defaults.yaml).
  RunConfig defaults;
  config::Load(config::Document::Load((std::filesystem::path(DataDir()) / "hil/defaults.yaml").string()), defaults);
  const Rates& rates = defaults.rates;
  const control::DesignPoint design = DesignPointAt(params, trim, rho);
  // The estimate: processing latency, half a vision cycle (held), half the exposure; the
  // command: half a control cycle (held) and the tick before it acts.
  const double nav_delay_s = 1e-3 * rates.vision_latency_ms + 0.5 / rates.vision_hz + 0.5e-3 * rates.exposure_ms;
  const double control_delay_s = 0.5 / rates.control_hz + 1.0 / rates.dynamics_hz;

  // The gains as flown at the height asked, or at each of the schedule's points.
  std::vector<double> heights{o.height_m};
  if (o.schedule) {
    heights.clear();
    for (const control::GainPoint& point : gains.schedule) heights.push_back(point.height_m);
    if (heights.empty()) throw config::ConfigError({"--schedule: control/control.yaml has no schedule"});
  }
  std::vector<MarginsResult> results;
  for (const double h : heights) {
    results.push_back(MarginsFor(gains.At(h), h, plant, design, rates, nav_delay_s, control_delay_s));
  }
  const bool stable = std::all_of(results.begin(), results.end(), [](const MarginsResult& r) { return r.stable; });
  if (o.format == "json") {
    nlohmann::ordered_json j;
    if (!o.schedule) {
      j = LoopsJson(results.front().loops);
    } else {
      j = nlohmann::ordered_json::array();
      for (const MarginsResult& r : results) {
        j.push_back({{"height_m", r.height_m}, {"stable", r.stable}, {"loops", LoopsJson(r.loops)}});
      }
    }
    std::printf("%s\n", j.dump(2).c_str());
    return stable ? 0 : 1;
  }
  std::printf("loop margins at hover in %.0f kt (broken at each actuator, the others closed; delays: estimate %.0f ms, command %.0f ms)\n",
              o.speed_kt, 1e3 * nav_delay_s, 1e3 * control_delay_s);
  for (const MarginsResult& r : results) {
    std::printf("gains as scheduled at %.0f m over the ground:\n", r.height_m);
    PrintLoops(r.loops);
    if (o.schedule) std::printf("  closed loop: %s\n", r.stable ? "stable" : "UNSTABLE");
  }
  std::printf("(GM: gain increase to instability; GM down: gain reduction to instability, where integral action\n"
              " makes the loop conditionally stable; inf: never reached)\n");
  if (!o.schedule) PrintEigenvalues(results.front());
  return stable ? 0 : 1;
}

}  // namespace heli::analysis
