#include "onboard/wire_convert.h"

#include <stdexcept>

namespace heli::onboard {

link::WireReference ToWire(const control::Reference& r) {
  return {r.north_m, r.east_m, r.height_m, r.psi, r.offset_from_target_ne.x(), r.offset_from_target_ne.y(),
          r.follow_target, r.fly};
}

control::Reference FromWire(const link::WireReference& r) {
  control::Reference out{r.north_m, r.east_m, r.height_m, r.psi};
  out.follow_target = r.follow_target;
  out.fly = r.fly;
  out.offset_from_target_ne = {r.offset_north_m, r.offset_east_m};
  return out;
}

link::ControlStatus ToWire(const control::PositionHoldState& s) {
  link::ControlStatus out;
  out.mode = static_cast<std::uint8_t>(s.mode);
  out.phase = s.phase ? static_cast<std::uint8_t>(*s.phase) : 255;
  out.position_model_running = s.position_model_running;
  out.model_north_m = s.model_p_ne.x(), out.model_east_m = s.model_p_ne.y();
  for (int i = 0; i < control::kAxes; ++i) out.inner_model[i] = s.inner.model[i];
  out.servo_faults = s.servo_faults;
  return out;
}

control::PositionHoldState FromWire(const link::ControlStatus& s) {
  control::PositionHoldState out;
  out.mode = static_cast<control::ControlMode>(s.mode);
  if (s.phase != 255) out.phase = static_cast<control::FlightPhase>(s.phase);
  out.position_model_running = s.position_model_running;
  out.model_p_ne = {s.model_north_m, s.model_east_m};
  for (int i = 0; i < control::kAxes; ++i) out.inner.model[i] = s.inner_model[i];
  out.servo_faults = s.servo_faults;
  return out;
}

link::WireFeature ToWire(const vision::FeatureReport& f) {
  return {f.id,          static_cast<std::uint8_t>(f.status), f.predicted_uv_px.x(), f.predicted_uv_px.y(),
          f.measured_uv_px.x(), f.measured_uv_px.y(),          f.peak,               f.second_peak,
          f.nis,         f.mean_nis};
}

vision::FeatureReport FromWire(const link::WireFeature& f) {
  vision::FeatureReport out;
  out.id = f.id;
  out.status = static_cast<vision::FeatureStatus>(f.status);
  out.predicted_uv_px = {f.predicted_u_px, f.predicted_v_px};
  out.measured_uv_px = {f.measured_u_px, f.measured_v_px};
  out.peak = f.peak, out.second_peak = f.second_peak, out.nis = f.nis, out.mean_nis = f.mean_nis;
  return out;
}

std::vector<link::WireFeature> ToWire(const std::vector<vision::FeatureReport>& reports) {
  std::vector<link::WireFeature> out;
  for (const auto& r : reports) out.push_back(ToWire(r));
  return out;
}

std::vector<vision::FeatureReport> FromWire(const std::vector<link::WireFeature>& features) {
  std::vector<vision::FeatureReport> out;
  for (const auto& f : features) out.push_back(FromWire(f));
  return out;
}

std::vector<double> ToWire(const control::DesignPoint& d) {
  std::vector<double> x = {d.trim.collective, d.trim.lon_cyclic, d.trim.lat_cyclic, d.trim.pedal, d.trim_theta,
                           d.trim_phi};
  for (const Eigen::Matrix4d* m : {&d.response.per_stick, &d.response.per_rate}) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) x.push_back((*m)(i, j));
  }
  return x;
}

control::DesignPoint DesignPointFromWire(const std::vector<double>& x) {
  if (x.size() != 38) throw std::invalid_argument("design point: 38 numbers expected, got " + std::to_string(x.size()));
  control::DesignPoint d;
  d.trim.collective = x[0], d.trim.lon_cyclic = x[1], d.trim.lat_cyclic = x[2], d.trim.pedal = x[3];
  d.trim_theta = x[4], d.trim_phi = x[5];
  std::size_t k = 6;
  for (Eigen::Matrix4d* m : {&d.response.per_stick, &d.response.per_rate}) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) (*m)(i, j) = x[k++];
  }
  return d;
}

}  // namespace heli::onboard
