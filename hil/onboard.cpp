#include "hil/onboard.h"

namespace heli::hil {

Onboard::Onboard(const vision::VisionParams& vision, const CameraGeometry& camera,
                 const control::PositionHoldParams& control, const control::DesignPoint& design,
                 const control::Reference& reference)
    : vision_(vision, camera, Eigen::Vector2d(reference.north_m, reference.east_m)),
      control_(control), design_(design), reference_(reference) {}

void Onboard::OnAhrs(const AhrsSample& s) {
  ahrs_ = s;
  vision_.OnAhrs(s);
}

Command Onboard::Control(TimeUs t_us) {
  return control::StepPositionHold(control_, design_, reference_, {t_us, nav_, imu_, ahrs_}, control_state_);
}

}  // namespace heli::hil
