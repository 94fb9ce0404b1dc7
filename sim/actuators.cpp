#include "sim/actuators.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "core/check.h"

namespace heli::sim {

struct ServoBank::Solver {
  SUNContext context{nullptr};
  N_Vector y{nullptr};
  SUNMatrix jacobian{nullptr};
  SUNLinearSolver linear{nullptr};
  void* cvode{nullptr};
  bool started{false};
  Eigen::Vector4d command{Eigen::Vector4d::Zero()};  ///< held over the current interval
  ActuatorParams params;

  ~Solver() {
    if (cvode) CVodeFree(&cvode);
    if (linear) SUNLinSolFree(linear);
    if (jacobian) SUNMatDestroy(jacobian);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }
};

namespace {

// States per channel: position x and the servo's internal rate v. The position moves at v
// clipped to the rate limit, and stops at the travel limits.
int ServoRhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
  const auto* solver = static_cast<const ServoBank::Solver*>(user);
  const ActuatorParams& p = solver->params;
  const sunrealtype* s = N_VGetArrayPointer(y);
  sunrealtype* ds = N_VGetArrayPointer(ydot);
  const double w2 = p.natural_frequency_rad_s * p.natural_frequency_rad_s;
  for (int i = 0; i < 4; ++i) {
    const double x = s[2 * i], v = s[2 * i + 1];
    const double x_dot = std::clamp(v, -p.rate_limit_per_s, p.rate_limit_per_s);
    const bool at_stop = (x >= 1.0 && x_dot > 0) || (x <= -1.0 && x_dot < 0);
    ds[2 * i] = at_stop ? 0.0 : x_dot;
    ds[2 * i + 1] = w2 * (solver->command[i] - x) - 2.0 * p.damping_ratio * p.natural_frequency_rad_s * v;
  }
  return 0;
}

void CheckFlag(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed, flag " + std::to_string(flag));
}

}  // namespace

ServoBank::ServoBank(const ActuatorParams& params, const Eigen::Vector4d& initial_position)
    : position_(initial_position), solver_(std::make_unique<Solver>()) {
  CheckFlag(SUNContext_Create(nullptr, &solver_->context), "SUNContext_Create");
  solver_->y = N_VNew_Serial(8, solver_->context);
  solver_->jacobian = SUNDenseMatrix(8, 8, solver_->context);
  solver_->linear = SUNLinSol_Dense(solver_->y, solver_->jacobian, solver_->context);
  solver_->params = params;
  solver_->cvode = CVodeCreate(CV_BDF, solver_->context);
  HELI_CHECK(solver_->cvode != nullptr, "CVodeCreate");
}

ServoBank::~ServoBank() = default;

void ServoBank::Advance(TimeUs t_from_us, TimeUs t_to_us, const Eigen::Vector4d& command) {
  const Eigen::Vector4d clamped = command.cwiseMax(-1.0).cwiseMin(1.0);
  const double t0 = SecondsFromUs(t_from_us);
  const double t1 = SecondsFromUs(t_to_us);
  sunrealtype* y = N_VGetArrayPointer(solver_->y);
  if (!solver_->started || clamped != solver_->command) {
    solver_->command = clamped;
    for (int i = 0; i < 4; ++i) {
      y[2 * i] = position_[i];
      y[2 * i + 1] = rate_[i];
    }
    if (!solver_->started) {
      CheckFlag(CVodeInit(solver_->cvode, ServoRhs, t0, solver_->y), "CVodeInit");
      CheckFlag(CVodeSetLinearSolver(solver_->cvode, solver_->linear, solver_->jacobian),
                "CVodeSetLinearSolver");
      CheckFlag(CVodeSStolerances(solver_->cvode, 1e-8, 1e-10), "CVodeSStolerances");
      CheckFlag(CVodeSetMaxNumSteps(solver_->cvode, 5000), "CVodeSetMaxNumSteps");
      CheckFlag(CVodeSetUserData(solver_->cvode, solver_.get()), "CVodeSetUserData");
      solver_->started = true;
    } else {
      CheckFlag(CVodeReInit(solver_->cvode, t0, solver_->y), "CVodeReInit");
    }
  }
  CheckFlag(CVodeSetStopTime(solver_->cvode, t1), "CVodeSetStopTime");
  sunrealtype t_reached = t0;
  CheckFlag(CVode(solver_->cvode, t1, solver_->y, &t_reached, CV_NORMAL), "CVode");
  for (int i = 0; i < 4; ++i) {
    position_[i] = y[2 * i];
    rate_[i] = y[2 * i + 1];
  }
}

}  // namespace heli::sim
