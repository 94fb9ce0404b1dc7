#include "sim/actuators.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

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
  double time_constant_s{0};

  ~Solver() {
    if (cvode) CVodeFree(&cvode);
    if (linear) SUNLinSolFree(linear);
    if (jacobian) SUNMatDestroy(jacobian);
    if (y) N_VDestroy(y);
    if (context) SUNContext_Free(&context);
  }
};

namespace {

int ServoRhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
  const auto* solver = static_cast<const ServoBank::Solver*>(user);
  const sunrealtype* x = N_VGetArrayPointer(y);
  sunrealtype* dx = N_VGetArrayPointer(ydot);
  for (int i = 0; i < 4; ++i) dx[i] = (solver->command[i] - x[i]) / solver->time_constant_s;
  return 0;
}

void CheckFlag(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed, flag " + std::to_string(flag));
}

}  // namespace

ServoBank::ServoBank(const ActuatorParams& params, const Eigen::Vector4d& initial_position)
    : position_(initial_position), solver_(std::make_unique<Solver>()) {
  CheckFlag(SUNContext_Create(nullptr, &solver_->context), "SUNContext_Create");
  solver_->y = N_VNew_Serial(4, solver_->context);
  solver_->jacobian = SUNDenseMatrix(4, 4, solver_->context);
  solver_->linear = SUNLinSol_Dense(solver_->y, solver_->jacobian, solver_->context);
  solver_->time_constant_s = params.time_constant_s;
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
    for (int i = 0; i < 4; ++i) y[i] = position_[i];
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
  for (int i = 0; i < 4; ++i) position_[i] = y[i];
}

}  // namespace heli::sim
