#include "sim/trim.h"

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <Eigen/Geometry>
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
  double speed_mps;
  double cg_height_m;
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
      FlightResidual(*problem->params, problem->air_density, problem->speed_mps, x, problem->cg_height_m);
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

Eigen::Matrix<double, 6, 1> FlightResidual(const PlantParams& params, double air_density, double speed_mps,
                                           const Eigen::Matrix<double, 6, 1>& x, double cg_height_m) {
  const Eigen::Quaterniond q_body_to_ned = QuatFromEuler321({0.0, x[4], x[5]});
  AirRelativeMotion air;
  air.air_density = air_density;
  air.v_air_body = LevelFlightVelocityBody(speed_mps, x[4], x[5]);
  air.hub_height_m = HubHeight(params.main_rotor, cg_height_m, q_body_to_ned);
  const Loads loads = ComputeLoads(params, x.head<4>(), air);
  const double weight = params.mass.mass * params.environment.gravity;
  const Eigen::Vector3d g_body = q_body_to_ned.conjugate() * Eigen::Vector3d(0, 0, weight);
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = (loads.f_body + g_body) / weight;
  r.tail<3>() = loads.tau_body / weight;  // per metre of arm
  return r;
}

Eigen::Matrix<double, 6, 1> HoverResidual(const PlantParams& params, double air_density,
                                          const Eigen::Matrix<double, 6, 1>& x) {
  return FlightResidual(params, air_density, 0.0, x);
}

namespace {

// One KINSOL solve at `speed_mps` from `x`; x holds the solution on return.
void SolveAt(const PlantParams& params, double air_density, double speed_mps, double cg_height_m,
             Eigen::Matrix<double, 6, 1>& x) {
  Problem problem{&params, air_density, speed_mps, cg_height_m, ""};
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

TrimResult TrimFlight(const PlantParams& params, double air_density, double speed_mps, double cg_height_m) {
  if (!(speed_mps >= 0.0) || !std::isfinite(speed_mps)) {
    throw TrimError("airspeed " + std::to_string(speed_mps) + " m/s: expected a finite value >= 0");
  }
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  const int steps = static_cast<int>(std::ceil(speed_mps / kContinuationStepMps));
  for (int i = 0; i <= steps; ++i) {
    const double v = i == steps ? speed_mps : i * kContinuationStepMps;
    try {
      SolveAt(params, air_density, v, cg_height_m, x);
    } catch (const TrimError& e) {
      throw TrimError("no level-flight trim at " + std::to_string(v) + " m/s (" + e.what() + ")");
    }
  }

  TrimResult result;
  result.servo = x.head<4>();
  result.theta = x[4];
  result.phi = x[5];
  AirRelativeMotion air;
  air.air_density = air_density;
  air.v_air_body = LevelFlightVelocityBody(speed_mps, result.theta, result.phi);
  air.hub_height_m = HubHeight(params.main_rotor, cg_height_m, QuatFromEuler321({0.0, result.theta, result.phi}));
  result.v_body = air.v_air_body;
  result.cg_height_m = cg_height_m;
  result.rotor = QuasiSteadyMainRotor(params.main_rotor, MixControls(params.mixing, result.servo), air,
                                      params.main_rotor.omega);
  result.loads = ComputeLoads(params, MixControls(params.mixing, result.servo), air, result.rotor, params.main_rotor.omega);
  result.residual_norm = FlightResidual(params, air_density, speed_mps, x, cg_height_m).cwiseAbs().maxCoeff();
  if (result.servo.cwiseAbs().maxCoeff() > 1.0) {
    throw TrimError("trim at " + std::to_string(speed_mps) + " m/s needs servo positions beyond their travel (mass " +
                    std::to_string(params.mass.mass) + " kg, air density " + std::to_string(air_density) + ")");
  }
  return result;
}

TrimResult TrimHover(const PlantParams& params, double air_density, double cg_height_m) {
  return TrimFlight(params, air_density, 0.0, cg_height_m);
}

}  // namespace heli::sim
