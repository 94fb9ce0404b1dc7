#include "sim/rotor_system.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "core/check.h"
#include "sim/actuators.h"
#include "sim/divergence.h"

namespace heli::sim {
namespace {

// CVODE's tolerances: relative, and absolute per state group at ~1e-6 of each one's scale
// (servo travel 1, flapping 0.05 rad, flap rates 1 rad/s, inflow 0.05, Omega 44 rad/s, torque
// 8000 N m).
constexpr double kRelativeTol = 1e-7;
constexpr double kServoTol = 1e-10, kFlapTol = 1e-9, kFlapRateTol = 1e-7, kInflowTol = 1e-10;
constexpr double kSpeedTol = 1e-7, kTorqueTol = 1e-4;
constexpr int kMaxStepsPerTick = 5000;
constexpr int kFixedPointAcceleration = 0;  // plain fixed-point iteration (Adams' corrector)

void CheckFlag(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed, flag " + std::to_string(flag));
}

// CVODE could not integrate the rotor, servo and engine states across a tick (its error test
// or corrector failing at the smallest step, or too much work), or could not start again from
// them: they have blown up, which is the simulation diverging, not an internal error.
void CheckIntegration(int flag, double t_s) {
  if (flag >= 0) return;
  char* name = CVodeGetReturnFlagName(flag);
  const std::string reason = name ? name : std::to_string(flag);
  std::free(name);
  throw DivergenceError("the rotor system's integration (CVODE) failed at t = " + std::to_string(t_s) + " s: " + reason);
}

}  // namespace

Eigen::Vector4d RotorSystemState::ServoPosition() const { return servo_piston.unaryExpr(&ServoOutput); }

RotorSystemState::Vector RotorSystemState::AsVector() const {
  Vector x;
  x << servo_piston, servo_rate, rotor.beta, rotor.beta_rate, rotor.inflow, engine.AsVector();
  return x;
}

RotorSystemState RotorSystemState::FromVector(const Vector& x) {
  RotorSystemState s;
  s.servo_piston = x.segment<4>(0);
  s.servo_rate = x.segment<4>(4);
  s.rotor.beta = x.segment<3>(8);
  s.rotor.beta_rate = x.segment<3>(11);
  s.rotor.inflow = x.segment<3>(14);
  s.engine = EngineState::FromVector(x.segment<3>(17));
  return s;
}

RotorSystemState::Vector RotorSystemDerivative(const PlantParams& p, const RotorSystemState& x,
                                               const Eigen::Vector4d& servo_command, const AirRelativeMotion& air,
                                               const ServoHealths& servos) {
  RotorSystemState::Vector d;
  for (int i = 0; i < 4; ++i) {
    const auto n = static_cast<size_t>(i);
    const Eigen::Vector2d s =
        ServoDerivative(p.actuators, servo_command[i], x.servo_piston[i], x.servo_rate[i], servos[n]);
    d[i] = s[0];
    d[4 + i] = s[1];
  }
  const BladePitch pitch = MixControls(p.mixing, x.ServoPosition());
  MainRotorRates rates;
  const double omega = x.engine.rotor_speed;
  const MainRotorLoads main = EvaluateMainRotor(p.main_rotor, pitch, air, x.rotor, omega, &rates);
  const double tail_speed = p.tail_rotor.omega * omega / p.main_rotor.omega;
  const TailRotorLoads tail = ComputeTailRotor(p.tail_rotor, pitch.theta0_tail, air, tail_speed);
  // Both rotors' load on the main shaft: the tail rotor's torque through the gear ratio.
  const double load_torque = main.torque + tail.torque * tail_speed / omega;
  d.segment<3>(8) = rates.beta;
  d.segment<3>(11) = rates.beta_rate;
  d.segment<3>(14) = rates.inflow;
  d.segment<3>(17) = EngineDerivative(p.engine, p.main_rotor.omega, x.engine, load_torque);
  return d;
}

RotorSystemState SteadyRotorSystem(const PlantParams& p, const Eigen::Vector4d& servo, const AirRelativeMotion& air) {
  RotorSystemState x;
  x.servo_piston = servo;
  const double omega = p.main_rotor.omega;
  x.rotor = QuasiSteadyMainRotor(p.main_rotor, MixControls(p.mixing, servo), air, omega);
  const Loads loads = ComputeLoads(p, MixControls(p.mixing, servo), air, x.rotor, omega);
  x.engine = TrimEngine(p.engine, omega, loads.RotorPower(omega) / omega);
  return x;
}

Loads ComputeLoads(const PlantParams& p, const RotorSystemState& x, const AirRelativeMotion& air) {
  return ComputeLoads(p, MixControls(p.mixing, x.ServoPosition()), air, x.rotor, x.engine.rotor_speed);
}

struct RotorSystem::Solver {
  SUNContext context{nullptr};
  N_Vector y{nullptr};
  N_Vector abstol{nullptr};
  SUNNonlinearSolver nonlinear{nullptr};
  void* cvode{nullptr};
  bool started{false};
  const PlantParams* params{nullptr};
  Eigen::Vector4d command{Eigen::Vector4d::Zero()};  ///< held over the current interval
  ServoHealths servos;                                ///< the servos' faults
  bool restart{false};                                ///< the servos' faults changed: start afresh
  AirRelativeMotion air_from, air_to;                 ///< the body's motion at the interval's ends
  double t_from{0}, t_to{0};                          ///< the interval [s]
  long steps{0}, evaluations{0};                      ///< CVODE's counts before its last start

  /// The body's motion at t within the interval: linear between its ends.
  AirRelativeMotion AirAt(double t) const {
    const double f = t_to > t_from ? std::clamp((t - t_from) / (t_to - t_from), 0.0, 1.0) : 1.0;
    AirRelativeMotion a;
    a.v_air_body = (1 - f) * air_from.v_air_body + f * air_to.v_air_body;
    a.omega_body = (1 - f) * air_from.omega_body + f * air_to.omega_body;
    a.air_density = (1 - f) * air_from.air_density + f * air_to.air_density;
    a.hub_height_m = (1 - f) * air_from.hub_height_m + f * air_to.hub_height_m;
    return a;
  }
  long CvodeCount(int (*get)(void*, long*)) const {
    long n = 0;
    if (started) get(cvode, &n);
    return n;
  }

  ~Solver() {
    if (cvode) CVodeFree(&cvode);
    if (nonlinear) SUNNonlinSolFree(nonlinear);
    if (abstol) N_VDestroy(abstol);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }
};

namespace {

int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  const auto* solver = static_cast<const RotorSystem::Solver*>(user);
  const Eigen::Map<const RotorSystemState::Vector> x(N_VGetArrayPointer(y));
  const RotorSystemState::Vector d =
      RotorSystemDerivative(*solver->params, RotorSystemState::FromVector(x), solver->command, solver->AirAt(t),
                            solver->servos);
  if (!d.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
  Eigen::Map<RotorSystemState::Vector>(N_VGetArrayPointer(ydot)) = d;
  return 0;
}

}  // namespace

RotorSystem::RotorSystem(const PlantParams& params, const RotorSystemState& initial)
    : state_(initial), solver_(std::make_unique<Solver>()) {
  Solver& s = *solver_;
  CheckFlag(SUNContext_Create(nullptr, &s.context), "SUNContext_Create");
  s.params = &params;
  s.y = N_VNew_Serial(RotorSystemState::kSize, s.context);
  s.abstol = N_VNew_Serial(RotorSystemState::kSize, s.context);
  CheckFlag(N_VEnableFusedOps_Serial(s.y, SUNTRUE), "N_VEnableFusedOps_Serial");  // fewer passes per step
  RotorSystemState tol;
  tol.servo_piston.setConstant(kServoTol);
  tol.servo_rate.setConstant(kServoTol);
  tol.rotor.beta.setConstant(kFlapTol);
  tol.rotor.beta_rate.setConstant(kFlapRateTol);
  tol.rotor.inflow.setConstant(kInflowTol);
  tol.engine = {kSpeedTol, kTorqueTol, kTorqueTol};
  Eigen::Map<RotorSystemState::Vector>(N_VGetArrayPointer(s.abstol)) = tol.AsVector();
  s.cvode = CVodeCreate(CV_ADAMS, s.context);
  HELI_CHECK(s.cvode != nullptr, "CVodeCreate");
  s.nonlinear = SUNNonlinSol_FixedPoint(s.y, kFixedPointAcceleration, s.context);
}

RotorSystem::~RotorSystem() = default;

void RotorSystem::Advance(TimeUs t_from_us, TimeUs t_to_us, const Eigen::Vector4d& command,
                          const AirRelativeMotion& air_from, const AirRelativeMotion& air_to) {
  Solver& s = *solver_;
  const double t0 = SecondsFromUs(t_from_us);
  const double t1 = SecondsFromUs(t_to_us);
  s.air_from = air_from;
  s.air_to = air_to;
  s.t_from = t0;
  s.t_to = t1;
  const Eigen::Vector4d held = command.cwiseMax(-1.0).cwiseMin(1.0);
  if (!s.started) {  // CVODE starts at the first interval's beginning
    Eigen::Map<RotorSystemState::Vector>(N_VGetArrayPointer(s.y)) = state_.AsVector();
    CheckFlag(CVodeInit(s.cvode, Rhs, t0, s.y), "CVodeInit");
    CheckFlag(CVodeSetNonlinearSolver(s.cvode, s.nonlinear), "CVodeSetNonlinearSolver");
    CheckFlag(CVodeSVtolerances(s.cvode, kRelativeTol, s.abstol), "CVodeSVtolerances");
    CheckFlag(CVodeSetMaxNumSteps(s.cvode, kMaxStepsPerTick), "CVodeSetMaxNumSteps");
    CheckFlag(CVodeSetUserData(s.cvode, solver_.get()), "CVodeSetUserData");
    s.started = true;
  } else if (held != s.command || s.restart) {
    // The command (or a servo's health) steps here: the history before it would only fail the
    // error test.
    s.steps += s.CvodeCount(CVodeGetNumSteps);
    s.evaluations += s.CvodeCount(CVodeGetNumRhsEvals);
    CheckIntegration(CVodeReInit(s.cvode, t0, s.y), t0);
  }
  s.command = held;
  s.restart = false;
  CheckIntegration(CVodeSetStopTime(s.cvode, t1), t0);
  sunrealtype t_reached = t0;
  CheckIntegration(CVode(s.cvode, t1, s.y, &t_reached, CV_NORMAL), t_reached);
  state_ = RotorSystemState::FromVector(Eigen::Map<const RotorSystemState::Vector>(N_VGetArrayPointer(s.y)));
}

void RotorSystem::SetServoHealth(const ServoHealths& servos) {
  if (servos == solver_->servos) return;
  solver_->servos = servos;
  solver_->restart = true;
}

long RotorSystem::steps() const { return solver_->steps + solver_->CvodeCount(CVodeGetNumSteps); }

long RotorSystem::evaluations() const { return solver_->evaluations + solver_->CvodeCount(CVodeGetNumRhsEvals); }

}  // namespace heli::sim
