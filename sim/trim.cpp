#include "sim/trim.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "core/rotation.h"

namespace heli::sim {
namespace {

// Continuation in airspeed: each KINSOL solve starts from the trim 5 m/s (~10 kt) slower, close
// enough for Newton's basin at every speed up to 120 kt.
constexpr double kContinuationStepMps = 5.0;

struct Problem {
  const PlantParams* params;
  double air_density;
  FlightCondition condition;
  std::string solver_message;  ///< KINSOL's last error text, for our exception
};

void KeepKinsolMessage(int /*error_code*/, const char* /*module*/, const char* /*function*/, char* message,
                       void* user) {
  static_cast<Problem*>(user)->solver_message = message;
}

int KinsolResidual(N_Vector u, N_Vector f, void* user) {
  const auto* problem = static_cast<const Problem*>(user);
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> x(N_VGetArrayPointer(u));
  Eigen::Map<Eigen::Matrix<double, 6, 1>>(N_VGetArrayPointer(f)) =
      FlightResidual(*problem->params, problem->air_density, problem->condition, x);
  return 0;
}

// RAII for the SUNDIALS objects of one solve.
struct Kinsol {
  SUNContext context{nullptr};
  N_Vector u{nullptr}, scale{nullptr};
  SUNMatrix jacobian{nullptr};
  SUNLinearSolver linear{nullptr};
  void* mem{nullptr};
  ~Kinsol() {
    if (mem) KINFree(&mem);
    if (linear) SUNLinSolFree(linear);
    if (jacobian) SUNMatDestroy(jacobian);
    if (scale) N_VDestroy(scale);
    if (u) N_VDestroy(u);
    if (context) SUNContext_Free(&context);
  }
};

void Check(int flag, const char* what, const std::string& detail = "") {
  if (flag < 0) {
    throw TrimError(std::string("KINSOL ") + what + " failed (flag " + std::to_string(flag) + ")" +
                    (detail.empty() ? "" : ": " + detail));
  }
}

}  // namespace

Eigen::Vector3d LevelFlightVelocityBody(double speed_mps, double theta, double phi) {
  const double slope = std::tan(theta) / std::cos(phi);
  const double u = speed_mps / std::sqrt(1.0 + slope * slope);
  return {u, 0.0, u * slope};
}

namespace {

// The track t (horizontal air velocity's direction from the nose) that gives the sideslip: the
// body y axis is (sin phi sin theta, cos phi, sin phi cos theta) in the heading frame, so
// v . y = V_h (cos t sin theta sin phi + sin t cos phi) - V_c cos theta sin phi = |v| sin beta,
// A cos t + B sin t = C; the root nearest the nose.
double TrackForSideslip(const FlightCondition& c, double theta, double phi) {
  const double v_total = std::hypot(c.speed_mps, c.climb_rate_mps);
  const double a = c.speed_mps * std::sin(theta) * std::sin(phi);
  const double b = c.speed_mps * std::cos(phi);
  const double rhs = v_total * std::sin(c.sideslip_rad) + c.climb_rate_mps * std::cos(theta) * std::sin(phi);
  const double r = std::hypot(a, b);
  const double delta = std::atan2(b, a);
  const double spread = std::acos(std::clamp(rhs / r, -1.0, 1.0));
  const double t1 = std::remainder(delta - spread, 2.0 * kPi), t2 = std::remainder(delta + spread, 2.0 * kPi);
  return std::abs(t1) < std::abs(t2) ? t1 : t2;
}

}  // namespace

std::vector<std::string> FlightCondition::Validate() const {
  std::vector<std::string> problems;
  if (!(speed_mps >= 0) || !std::isfinite(speed_mps)) problems.push_back("speed: expected a finite value >= 0 m/s");
  // Momentum theory has no answer in the vortex-ring state (descent near the induced velocity,
  // ~10 m/s here); above 15 m/s of climb the BO 105 runs out of power.
  if (!(climb_rate_mps >= -5 && climb_rate_mps <= 15)) problems.push_back("climb rate: expected -5..15 m/s");
  if (!(std::abs(sideslip_rad) <= Rad(30))) problems.push_back("sideslip: expected within +-30 deg");
  return problems;
}

Eigen::Vector3d FlightVelocityBody(const FlightCondition& c, double theta, double phi) {
  double track = 0.0;
  if (c.track_from_heading_rad) {
    track = *c.track_from_heading_rad;
  } else if (c.speed_mps > 0.0) {
    track = TrackForSideslip(c, theta, phi);
  }
  const Eigen::Vector3d v_heading_frame(c.speed_mps * std::cos(track), c.speed_mps * std::sin(track), -c.climb_rate_mps);
  return QuatFromEuler321({0.0, theta, phi}).conjugate() * v_heading_frame;
}

Eigen::Matrix<double, 6, 1> FlightResidual(const PlantParams& params, double air_density,
                                           const FlightCondition& condition, const Eigen::Matrix<double, 6, 1>& x) {
  const Eigen::Quaterniond q_body_to_ned = QuatFromEuler321({0.0, x[4], x[5]});
  AirRelativeMotion air;
  air.air_density = air_density;
  air.v_air_body = FlightVelocityBody(condition, x[4], x[5]);
  air.hub_height_m = HubHeight(params.main_rotor, condition.cg_height_m, q_body_to_ned);
  const Loads loads = ComputeLoads(params, x.head<4>(), air);
  const double weight = params.mass.mass * params.environment.gravity;
  const Eigen::Vector3d g_body = q_body_to_ned.conjugate() * Eigen::Vector3d(0, 0, weight);
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = (loads.f_body + g_body) / weight;
  r.tail<3>() = loads.tau_body / weight;  // per metre of arm
  return r;
}

namespace {

// One KINSOL solve at `speed_mps` from `x`; x holds the solution on return.
void SolveAt(const PlantParams& params, double air_density, const FlightCondition& condition,
             Eigen::Matrix<double, 6, 1>& x) {
  Problem problem{&params, air_density, condition, ""};
  Kinsol k;
  Check(SUNContext_Create(nullptr, &k.context), "SUNContext_Create");
  k.u = N_VNew_Serial(6, k.context);
  k.scale = N_VNew_Serial(6, k.context);
  Eigen::Map<Eigen::Matrix<double, 6, 1>>(N_VGetArrayPointer(k.u)) = x;
  N_VConst(1.0, k.scale);
  k.mem = KINCreate(k.context);
  Check(KINInit(k.mem, KinsolResidual, k.u), "KINInit");
  Check(KINSetUserData(k.mem, &problem), "KINSetUserData");
  Check(KINSetErrHandlerFn(k.mem, KeepKinsolMessage, &problem), "KINSetErrHandlerFn");
  Check(KINSetFuncNormTol(k.mem, 1e-12), "KINSetFuncNormTol");
  Check(KINSetScaledStepTol(k.mem, 1e-14), "KINSetScaledStepTol");
  Check(KINSetNumMaxIters(k.mem, 200), "KINSetNumMaxIters");
  k.jacobian = SUNDenseMatrix(6, 6, k.context);
  k.linear = SUNLinSol_Dense(k.u, k.jacobian, k.context);
  Check(KINSetLinearSolver(k.mem, k.linear, k.jacobian), "KINSetLinearSolver");
  Check(KINSol(k.mem, k.u, KIN_LINESEARCH, k.scale, k.scale), "KINSol", problem.solver_message);
  x = Eigen::Map<const Eigen::Matrix<double, 6, 1>>(N_VGetArrayPointer(k.u));
}

}  // namespace

TrimResult TrimFlight(const PlantParams& params, double air_density, const FlightCondition& condition) {
  const std::vector<std::string> problems = condition.Validate();
  if (!problems.empty()) throw TrimError(problems.front());
  // Continuation from hover: the whole condition scaled up in steps of at most 5 m/s of speed
  // or climb and 5 deg of sideslip.
  const int steps = static_cast<int>(std::ceil(std::max({condition.speed_mps / kContinuationStepMps,
                                                          std::abs(condition.climb_rate_mps) / kContinuationStepMps,
                                                          std::abs(condition.sideslip_rad) / Rad(5.0)})));
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  for (int i = 0; i <= steps; ++i) {
    const double f = steps == 0 ? 1.0 : static_cast<double>(i) / steps;
    FlightCondition c = condition;
    c.speed_mps *= f;
    c.climb_rate_mps *= f;
    c.sideslip_rad *= f;
    try {
      SolveAt(params, air_density, c, x);
    } catch (const TrimError& e) {
      throw TrimError("no trim at " + std::to_string(c.speed_mps) + " m/s, climb " + std::to_string(c.climb_rate_mps) +
                      " m/s, sideslip " + std::to_string(Deg(c.sideslip_rad)) + " deg (" + e.what() + ")");
    }
  }

  TrimResult result;
  result.servo = x.head<4>();
  result.theta = x[4];
  result.phi = x[5];
  AirRelativeMotion air;
  air.air_density = air_density;
  air.v_air_body = FlightVelocityBody(condition, result.theta, result.phi);
  air.hub_height_m = HubHeight(params.main_rotor, condition.cg_height_m, QuatFromEuler321({0.0, result.theta, result.phi}));
  result.v_body = air.v_air_body;
  result.cg_height_m = condition.cg_height_m;
  result.rotor = QuasiSteadyMainRotor(params.main_rotor, MixControls(params.mixing, result.servo), air,
                                      params.main_rotor.omega);
  result.loads = ComputeLoads(params, MixControls(params.mixing, result.servo), air, result.rotor, params.main_rotor.omega);
  result.residual_norm = FlightResidual(params, air_density, condition, x).cwiseAbs().maxCoeff();
  if (result.servo.cwiseAbs().maxCoeff() > 1.0) {
    throw TrimError("trim at " + std::to_string(condition.speed_mps) + " m/s needs servo positions beyond their travel (mass " +
                    std::to_string(params.mass.mass) + " kg, air density " + std::to_string(air_density) + ")");
  }
  return result;
}

TrimResult TrimFlight(const PlantParams& params, double air_density, double speed_mps, double cg_height_m) {
  FlightCondition c;
  c.speed_mps = speed_mps;
  c.cg_height_m = cg_height_m;
  return TrimFlight(params, air_density, c);
}

TrimResult TrimHover(const PlantParams& params, double air_density, double cg_height_m) {
  return TrimFlight(params, air_density, 0.0, cg_height_m);
}

TrimResult TrimHoverInWind(const PlantParams& params, double air_density, const Eigen::Vector3d& wind_ned,
                           double heading_rad, double cg_height_m) {
  // Still over the ground: the air moves past at -wind; in the heading frame (NED turned by the heading).
  const Eigen::Vector3d v_air_heading_frame =
      Eigen::AngleAxisd(-heading_rad, Eigen::Vector3d::UnitZ()) * (-wind_ned);
  FlightCondition c;
  c.speed_mps = v_air_heading_frame.head<2>().norm();
  c.climb_rate_mps = -v_air_heading_frame.z();
  if (c.speed_mps > 0.0) c.track_from_heading_rad = std::atan2(v_air_heading_frame.y(), v_air_heading_frame.x());
  c.cg_height_m = cg_height_m;
  return TrimFlight(params, air_density, c);
}

}  // namespace heli::sim
