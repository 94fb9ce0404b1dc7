#include "hil/metrics.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "core/config.h"
#include "core/rotation.h"
#include "hil/realtime.h"
#include "hil/remote_onboard.h"

namespace heli::hil {

const std::vector<std::string>& KnownMetrics() {
  static const std::vector<std::string> names = {
      "horizontal_estimate_error_rms_m", "horizontal_estimate_error_max_m",
      "horizontal_estimate_error_max_not_lost_m",
      "height_estimate_error_rms_m",     "height_estimate_error_max_m",
      "heading_estimate_error_rms_deg",  "heading_estimate_error_max_deg",
      "horizontal_estimate_error_coasting_rms_m", "horizontal_estimate_error_coasting_max_m",
      "height_estimate_error_coasting_rms_m", "height_estimate_error_coasting_max_m",
      "heading_estimate_error_coasting_rms_deg", "heading_estimate_error_coasting_max_deg",
      "horizontal_estimate_error_lost_rms_m", "horizontal_estimate_error_lost_max_m",
      "height_estimate_error_lost_rms_m", "height_estimate_error_lost_max_m",
      "heading_estimate_error_lost_rms_deg", "heading_estimate_error_lost_max_deg",
      "estimate_tracking_share",         "estimate_coasting_share",
      "estimate_lost_share",
      "hold_horizontal_error_rms_m",     "hold_horizontal_error_max_m",
      "hold_height_error_max_m",         "hold_heading_error_max_deg",
      "capture_time_s",                  "min_features_tracked",
      "mean_features_tracked",
      "min_features_used",               "time_without_features_s",
      "longest_outage_s",                "reacquisition_time_max_s",
      "total_covers",
      "target_relative_error_rms_m",     "target_relative_error_max_m",
      "target_tracked_share",            "target_hold_error_rms_m",
      "target_hold_error_max_m",
      "horizontal_estimate_error_rms_first_60s_m", "horizontal_estimate_error_rms_last_60s_m",
      "horizontal_estimate_drift_ratio",  "heading_settling_time_s",
      "stick_rate_rms_per_s",            "attitude_hold_s",
      "touchdown_speed_mps",             "touchdown_hold_error_m",
      "landed",
      "horizontal_estimate_error_final_m", "height_estimate_error_final_m",
      "heading_estimate_error_final_deg", "horizontal_estimate_drift_rate_m_per_min",
      "reacquisitions",
      "ads33_hover_desired",             "ads33_hover_adequate",
      "ads33_hover_judged_s",            "ads33_hover_position_max_m",
      "ads33_hover_height_max_m",        "ads33_hover_heading_max_deg",
      "vision_cycles",                   "simulated_s",
      "diverged",
      "fault_detection_time_max_s",      "faults_undetected",
      "fault_false_alarms"};
  // A run with heli-hil-onboard has the link's figures, one paced to the wall clock its deadlines'.
  static const std::vector<std::string> all = [] {
    std::vector<std::string> all = names;
    for (const auto& [name, value] : LinkMetricsOf({}, {}, 0)) all.push_back(name);
    for (const std::string& name : RealtimePacer::MetricNames()) all.push_back(name);
    for (const std::string& name : IntegrityTally::MetricNames()) all.push_back(name);
    for (const std::string& name : IntegrityTally::MetricNames(IntegrityTally::kTarget)) all.push_back(name);
    return all;
  }();
  return all;
}

void MetricsAccumulator::Stat::Add(double x) {
  sum_sq += x * x;
  max_abs = std::max(max_abs, std::abs(x));
  ++n;
}

std::optional<double> MetricsAccumulator::Stat::Rms() const {
  return n ? std::optional(std::sqrt(sum_sq / static_cast<double>(n))) : std::nullopt;
}

std::optional<double> MetricsAccumulator::Stat::Max() const { return n ? std::optional(max_abs) : std::nullopt; }

MetricsAccumulator::MetricsAccumulator(const RunConfig& config)
    : settle_s_(config.metrics.settle_s), cycle_s_(1.0 / config.rates.vision_hz),
      control_cycle_s_(1.0 / config.rates.control_hz),
      occluders_(config.scene_params.image_occluders), field_width_px_(config.camera.geometry.frame_width_px),
      field_height_px_(config.camera.geometry.frame_height_px / 2), ads33_(config.metrics.ads33_hover),
      faults_(config.faults), integrity_(config.vision.integrity.alert_limit_m),
      target_integrity_(config.vision.integrity.alert_limit_m, IntegrityTally::kTarget) {
  sea_ = world::MakeSea(config.scene_params.waves, config.seed);
  if (!config.vision.target.enabled) return;
  for (const scenes::FlatObjectParams& o : config.scene_params.objects) {
    if (o.name == "target") target_ = o;
  }
}

void MetricsAccumulator::TrackOutage(double t_s, int used) {
  if (used > 0) {
    if (in_outage_) {
      reacquisition_max_s_ = std::max(reacquisition_max_s_, t_s - reacquire_from_s_);
      outage_max_s_ = std::max(outage_max_s_, t_s - outage_start_s_);
      total_covers_ += covered_in_outage_;
      ++reacquisitions_;
    }
    in_outage_ = false;
    return;
  }
  if (!in_outage_) {
    in_outage_ = true;
    covered_in_outage_ = false;
    outage_start_s_ = reacquire_from_s_ = t_s;
  }
  // Wholly covered at this image: the clock starts again once it is not.
  if (scenes::OpenShare(occluders_, t_s, field_width_px_, field_height_px_) == 0.0) {
    covered_in_outage_ = true;
    reacquire_from_s_ = t_s + cycle_s_;
  }
}

void MetricsAccumulator::OnEstimate(const NavEstimate& nav, const TruthState& truth) {
  ++cycles_;
  faults_.OnEstimate(nav);
  if (capture_s_ < 0 && nav.features_used > 0) capture_s_ = SecondsFromUs(nav.t_us);
  if (capture_s_ >= 0) {
    min_tracked_ = std::min(min_tracked_, nav.features_tracked);
    min_used_ = std::min(min_used_, nav.features_used);
    TrackOutage(SecondsFromUs(nav.t_us), nav.features_used);
  }
  sum_tracked_ += nav.features_tracked;
  if (nav.features_used == 0) no_feature_s_ += cycle_s_;
  const double horizontal_error_m = (nav.p_ne - truth.p_ned.head<2>()).norm();
  const double height_error_m = nav.height - (-truth.p_ned.z());
  const double heading_error_deg = Deg(WrapPi(nav.psi - Euler321FromQuat(truth.q_body_to_ned).psi));
  EstimateErrors& errors = by_status_[static_cast<std::size_t>(nav.status)];
  errors.horizontal.Add(horizontal_error_m);
  errors.height.Add(height_error_m);
  errors.heading_deg.Add(heading_error_deg);
  integrity_.OnEstimate(nav, horizontal_error_m, truth.skid_contacts == 0);
  if (nav.status != NavStatus::kLost) est_horizontal_not_lost_.Add(horizontal_error_m);
  if (nav.status == NavStatus::kTracking) {
    horizontal_errors_.emplace_back(SecondsFromUs(nav.t_us), horizontal_error_m);
    final_errors_ = {horizontal_error_m, std::abs(height_error_m), std::abs(heading_error_deg)};
  }
  if (target_) {
    // The helicopter's position relative to the target, estimated and true, at the image time.
    const Eigen::Vector3d target_ned = scenes::PoseAt(*target_, sea_, SecondsFromUs(nav.t_us)).p_ned;
    const double error_m = (nav.target.p_ne_from_target - (truth.p_ned - target_ned).head<2>()).norm();
    const bool fix = nav.target.status == TargetStatus::kTracking;
    target_integrity_.OnEstimate(nav.t_us, nav.target.hpl_m, nav.target.integrity, fix, error_m,
                                 truth.skid_contacts == 0);
    if (fix) {
      target_relative_.Add(error_m);
      ++target_fixes_;
    }
  }
}

void MetricsAccumulator::Tally(const Ads33Box& box, double lon_m, double lat_m, double height_m, double heading_deg,
                               double cycle_s, Ads33Tally& tally) {
  tally.judged_s += cycle_s;
  tally.longest_s = std::max(tally.longest_s, tally.judged_s);
  tally.position_max_m = std::max({tally.position_max_m, std::abs(lon_m), std::abs(lat_m)});
  tally.height_max_m = std::max(tally.height_max_m, std::abs(height_m));
  tally.heading_max_deg = std::max(tally.heading_max_deg, std::abs(heading_deg));
  tally.inside = tally.inside && std::abs(lon_m) <= box.position_m && std::abs(lat_m) <= box.position_m &&
                 std::abs(height_m) <= box.height_m && std::abs(heading_deg) <= box.heading_deg;
}

void MetricsAccumulator::JudgeAds33(double t_s, const TruthState& truth, const control::Reference& ref, bool flying,
                                    bool at_rest) {
  // The clock of a stabilized hover starts again when the hold point, height or heading
  // changes, while the command models still fly to it, and when flight (after a takeoff) begins.
  const bool same = held_ && held_->north_m == ref.north_m && held_->east_m == ref.east_m &&
                    held_->height_m == ref.height_m && held_->psi == ref.psi &&
                    held_->follow_target == ref.follow_target;
  if (!same || !at_rest || (flying && !was_flying_)) {
    held_ = ref;
    held_since_s_ = t_s;
    ads33_desired_.judged_s = ads33_adequate_.judged_s = 0;
  }
  was_flying_ = flying;
  if (!flying || ref.follow_target) return;  // a point over the ground, held in flight
  const double since_s = t_s - held_since_s_;
  const double dn = truth.p_ned.x() - ref.north_m, de = truth.p_ned.y() - ref.east_m;
  const double lon_m = std::cos(ref.psi) * dn + std::sin(ref.psi) * de;
  const double lat_m = -std::sin(ref.psi) * dn + std::cos(ref.psi) * de;
  const double height_m = -truth.p_ned.z() - ref.height_m;
  const double heading_deg = Deg(WrapPi(Euler321FromQuat(truth.q_body_to_ned).psi - ref.psi));
  if (since_s >= ads33_.desired.stabilize_s) {
    Tally(ads33_.desired, lon_m, lat_m, height_m, heading_deg, control_cycle_s_, ads33_desired_);
  }
  if (since_s >= ads33_.adequate.stabilize_s) {
    Tally(ads33_.adequate, lon_m, lat_m, height_m, heading_deg, control_cycle_s_, ads33_adequate_);
  }
}

void MetricsAccumulator::OnControl(TimeUs t_us, const TruthState& truth, const control::Reference& ref,
                                   const Command& command, control::ControlMode mode, control::FlightPhase phase,
                                   bool commanded_at_rest) {
  const double t_s = SecondsFromUs(t_us);
  // Touchdown: the first skid contact after being airborne, clear of the ground for a second
  // (not a skid's bounce at liftoff), seen a cycle's 20 ms after it at most; its strike as the
  // plant had it at the contact's first step (read a cycle later, a 1.78 m/s strike read 1.34).
  clear_s_ = truth.skid_contacts == 0 ? clear_s_ + control_cycle_s_ : 0.0;
  if (clear_s_ >= 1.0) airborne_seen_ = true;
  if (airborne_seen_ && truth.skid_contacts > 0 && !touchdown_speed_mps_) {
    touchdown_speed_mps_ = truth.contact_sink_rate_mps;
    touchdown_hold_error_m_ = std::hypot(truth.p_ned.x() - ref.north_m, truth.p_ned.y() - ref.east_m);
  }
  landed_ = truth.skid_contacts > 0 && phase == control::FlightPhase::kOnGround;
  // How hard the sticks work (the servos' rate limit is 2/s): what noise in the loop costs.
  const double dt = last_command_ ? SecondsFromUs(command.t_us - last_command_->t_us) : 0.0;
  if (dt > 0 && t_s >= settle_s_) {
    const Eigen::Vector4d rate = (command.Sticks() - last_command_->Sticks()) / dt;
    for (int i = 0; i < 4; ++i) stick_rate_[i].Add(rate[i]);
  }
  last_command_ = command;
  // What the hold is judged on: flying (not on the skids, lifting off, or landing, where height
  // is not held).
  const bool flying = phase == control::FlightPhase::kFlying;
  const bool airborne = flying || phase == control::FlightPhase::kLanding;
  JudgeAds33(t_s, truth, ref, flying, commanded_at_rest);
  if (mode == control::ControlMode::kAttitudeHold && airborne && t_s >= settle_s_) attitude_hold_s_ += control_cycle_s_;
  if (ref_psi_ && *ref_psi_ != ref.psi) {
    if (heading_change_s_) heading_settling_max_s_ = std::max(heading_settling_max_s_, heading_last_off_s_ - *heading_change_s_);
    heading_change_s_ = heading_last_off_s_ = t_s;
  }
  ref_psi_ = ref.psi;
  const double heading_error_deg = Deg(WrapPi(Euler321FromQuat(truth.q_body_to_ned).psi - ref.psi));
  if (heading_change_s_ && std::abs(heading_error_deg) > kHeadingToleranceDeg) heading_last_off_s_ = t_s;
  if (t_s < settle_s_ || !airborne) return;
  if (ref.follow_target && target_ && target_fixes_ > 0) {
    // Horizontally the offset from the target is held, not the point over the ground.
    const Eigen::Vector3d target_ned = scenes::PoseAt(*target_, sea_, t_s).p_ned;
    target_hold_.Add(((truth.p_ned - target_ned).head<2>() - ref.offset_from_target_ne).norm());
  } else {
    hold_horizontal_.Add(std::hypot(truth.p_ned.x() - ref.north_m, truth.p_ned.y() - ref.east_m));
  }
  if (flying) hold_height_.Add(-truth.p_ned.z() - ref.height_m);
  hold_heading_deg_.Add(heading_error_deg);
}

namespace {

// RMS of the errors with image times in [from_s, to_s); none when there are none.
std::optional<double> RmsBetween(const std::vector<std::pair<double, double>>& errors, double from_s, double to_s) {
  double sum_sq = 0;
  long n = 0;
  for (const auto& [t, e] : errors) {
    if (t < from_s || t >= to_s) continue;
    sum_sq += e * e;
    ++n;
  }
  return n ? std::optional(std::sqrt(sum_sq / static_cast<double>(n))) : std::nullopt;
}

// The least-squares slope of the errors against time from `from_s` on [per minute]; none with
// fewer than two at different times.
std::optional<double> SlopePerMinute(const std::vector<std::pair<double, double>>& errors, double from_s) {
  double n = 0, st = 0, se = 0, stt = 0, ste = 0;
  for (const auto& [t, e] : errors) {
    if (t < from_s) continue;
    n += 1, st += t, se += e, stt += t * t, ste += t * e;
  }
  const double denominator = n * stt - st * st;
  if (n < 2 || denominator <= 0) return std::nullopt;
  return 60.0 * (n * ste - st * se) / denominator;
}

// A share of the whole; none of nothing.
std::optional<double> Share(long part, long whole) {
  return whole ? std::optional(static_cast<double>(part) / static_cast<double>(whole)) : std::nullopt;
}

}  // namespace

// The estimate metrics of one status: `infix` between the error's name and its statistic
// ("" for the tracking estimates, the ones the on-board side offered as usable).
void MetricsAccumulator::AddEstimateErrors(Metrics& m, const std::string& infix, const EstimateErrors& e) {
  m["horizontal_estimate_error" + infix + "_rms_m"] = e.horizontal.Rms();
  m["horizontal_estimate_error" + infix + "_max_m"] = e.horizontal.Max();
  m["height_estimate_error" + infix + "_rms_m"] = e.height.Rms();
  m["height_estimate_error" + infix + "_max_m"] = e.height.Max();
  m["heading_estimate_error" + infix + "_rms_deg"] = e.heading_deg.Rms();
  m["heading_estimate_error" + infix + "_max_deg"] = e.heading_deg.Max();
}

Metrics MetricsAccumulator::Finish(bool diverged, TimeUs end_us) const {
  Metrics m;
  // Drift: the first minute after capture against the last (they overlap in runs under 2 min).
  const double from_s = std::max(capture_s_, 0.0), end_s = SecondsFromUs(end_us);
  const std::optional<double> first = RmsBetween(horizontal_errors_, from_s, from_s + 60.0);
  const std::optional<double> last = RmsBetween(horizontal_errors_, end_s - 60.0, end_s + 1.0);
  m["horizontal_estimate_error_rms_first_60s_m"] = first;
  m["horizontal_estimate_error_rms_last_60s_m"] = last;
  m["horizontal_estimate_drift_ratio"] = first && last && *first > 0 ? std::optional(*last / *first) : std::nullopt;
  m["horizontal_estimate_drift_rate_m_per_min"] = SlopePerMinute(horizontal_errors_, from_s);
  m["horizontal_estimate_error_final_m"] = final_errors_ ? std::optional((*final_errors_)[0]) : std::nullopt;
  m["height_estimate_error_final_m"] = final_errors_ ? std::optional((*final_errors_)[1]) : std::nullopt;
  m["heading_estimate_error_final_deg"] = final_errors_ ? std::optional((*final_errors_)[2]) : std::nullopt;
  // ADS-33E verdicts: 1 met, 0 not met, -1 not judged (no stabilized hover of min_hover_s).
  auto verdict = [&](const Ads33Tally& tally) {
    return tally.longest_s + 1e-9 < ads33_.min_hover_s ? -1.0 : tally.inside ? 1.0 : 0.0;
  };
  m["ads33_hover_desired"] = verdict(ads33_desired_);
  m["ads33_hover_adequate"] = verdict(ads33_adequate_);
  m["ads33_hover_judged_s"] = ads33_desired_.longest_s;
  const bool judged = ads33_desired_.longest_s > 0;
  const auto when_judged = [judged](double v) { return judged ? std::optional(v) : std::nullopt; };
  m["ads33_hover_position_max_m"] = when_judged(ads33_desired_.position_max_m);
  m["ads33_hover_height_max_m"] = when_judged(ads33_desired_.height_max_m);
  m["ads33_hover_heading_max_deg"] = when_judged(ads33_desired_.heading_max_deg);
  // The estimates the on-board side offered as usable (tracking); the coasted and lost apart.
  AddEstimateErrors(m, "", by_status_[static_cast<std::size_t>(NavStatus::kTracking)]);
  AddEstimateErrors(m, "_coasting", by_status_[static_cast<std::size_t>(NavStatus::kCoasting)]);
  AddEstimateErrors(m, "_lost", by_status_[static_cast<std::size_t>(NavStatus::kLost)]);
  for (const NavStatus status : {NavStatus::kTracking, NavStatus::kCoasting, NavStatus::kLost}) {
    static constexpr const char* kNames[] = {"tracking", "coasting", "lost"};
    const auto i = static_cast<std::size_t>(status);
    m[std::string("estimate_") + kNames[i] + "_share"] = Share(by_status_[i].horizontal.n, cycles_);
  }
  m["horizontal_estimate_error_max_not_lost_m"] = est_horizontal_not_lost_.Max();
  m["hold_horizontal_error_rms_m"] = hold_horizontal_.Rms();
  m["hold_horizontal_error_max_m"] = hold_horizontal_.Max();
  m["hold_height_error_max_m"] = hold_height_.Max();
  m["hold_heading_error_max_deg"] = hold_heading_deg_.Max();
  std::optional<double> stick_rate;
  for (const Stat& st : stick_rate_) {
    if (const std::optional<double> rms = st.Rms()) stick_rate = std::max(stick_rate.value_or(0.0), *rms);
  }
  m["stick_rate_rms_per_s"] = stick_rate;
  m["attitude_hold_s"] = attitude_hold_s_;
  m["touchdown_speed_mps"] = touchdown_speed_mps_;
  m["touchdown_hold_error_m"] = touchdown_hold_error_m_;
  m["landed"] = landed_ ? 1 : 0;
  const bool captured = capture_s_ >= 0;
  m["capture_time_s"] = captured ? std::optional(capture_s_) : std::nullopt;
  m["min_features_tracked"] = captured ? min_tracked_ : 0;
  m["mean_features_tracked"] = cycles_ ? sum_tracked_ / cycles_ : 0;
  m["min_features_used"] = captured ? min_used_ : 0;
  m["time_without_features_s"] = no_feature_s_;
  // An outage still open at the end counts up to the end (its re-acquisition clock from the end
  // of a cover, so 0 while the image is still covered); a run never captured, as all outage.
  m["longest_outage_s"] =
      captured ? std::max(outage_max_s_, in_outage_ ? end_s - outage_start_s_ : 0.0) : end_s;
  m["reacquisition_time_max_s"] =
      captured ? std::max({reacquisition_max_s_, in_outage_ ? end_s - reacquire_from_s_ : 0.0, 0.0}) : end_s;
  // A turn not settled by the end counts to the end.
  m["heading_settling_time_s"] =
      heading_change_s_ ? std::optional(std::max(heading_settling_max_s_, heading_last_off_s_ - *heading_change_s_))
                        : std::nullopt;
  m["total_covers"] = total_covers_ + (in_outage_ && covered_in_outage_);
  m["reacquisitions"] = reacquisitions_;
  m["target_relative_error_rms_m"] = target_relative_.Rms();
  m["target_relative_error_max_m"] = target_relative_.Max();
  m["target_hold_error_rms_m"] = target_hold_.Rms();
  m["target_hold_error_max_m"] = target_hold_.Max();
  m["target_tracked_share"] = target_ ? Share(target_fixes_, cycles_) : std::nullopt;
  m["vision_cycles"] = static_cast<double>(cycles_);
  m["simulated_s"] = SecondsFromUs(end_us);
  m["diverged"] = diverged ? 1.0 : 0.0;
  faults_.AddTo(m, end_s);
  integrity_.AddTo(m, end_s);
  if (target_) {
    target_integrity_.AddTo(m, end_s);
  } else {
    for (const std::string& name : IntegrityTally::MetricNames(IntegrityTally::kTarget)) m[name] = std::nullopt;
  }
  return m;
}

void CheckCriteriaNames(const std::vector<Criterion>& criteria, const std::string& file) {
  std::vector<std::string> problems;
  const auto& known = KnownMetrics();
  for (size_t i = 0; i < criteria.size(); ++i) {
    const std::string& name = criteria[i].metric;
    if (std::find(known.begin(), known.end(), name) == known.end()) {
      problems.push_back("criteria." + std::to_string(i) + ".metric: unknown metric '" + name + "'");
    }
  }
  config::ThrowIfAny(file, problems);
}

std::vector<Verdict> Judge(const std::vector<Criterion>& criteria, const Metrics& metrics) {
  std::vector<Verdict> verdicts;
  for (const Criterion& c : criteria) {
    Verdict v;
    v.criterion = c;
    const auto it = metrics.find(c.metric);
    v.found = it != metrics.end();
    if (v.found) v.value = it->second;
    v.pass = v.value && (!c.max || *v.value <= *c.max) && (!c.min || *v.value >= *c.min);
    verdicts.push_back(v);
  }
  return verdicts;
}

std::string MetricsJson(const Metrics& metrics, const std::vector<Verdict>& verdicts, const RunEnding& ending) {
  nlohmann::ordered_json j;
  j["metrics"] = nlohmann::ordered_json::object();
  for (const auto& [name, value] : metrics) j["metrics"][name] = value ? nlohmann::ordered_json(*value) : nullptr;
  j["criteria"] = nlohmann::ordered_json::array();
  bool all = true;
  for (const Verdict& v : verdicts) {
    nlohmann::ordered_json c;
    c["metric"] = v.criterion.metric;
    if (v.criterion.max) c["max"] = *v.criterion.max;
    if (v.criterion.min) c["min"] = *v.criterion.min;
    c["value"] = v.value ? nlohmann::ordered_json(*v.value) : nullptr;
    c["pass"] = v.pass;
    all = all && v.pass;
    j["criteria"].push_back(c);
  }
  j["pass"] = all;
  j["complete"] = ending.Complete();
  if (!ending.Complete()) {
    j["ended"] = ending.ended;
    j["reason"] = ending.reason;
  }
  return j.dump(2) + "\n";
}

nlohmann::json ReadMetricsJson(const std::filesystem::path& run_dir) {
  const std::filesystem::path path = run_dir / "metrics.json";
  std::ifstream file(path);
  if (!file) throw std::runtime_error(path.string() + ": cannot be read");
  nlohmann::json j = nlohmann::json::parse(file, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw std::runtime_error(path.string() + ": not valid JSON");
  if (!j.is_object() || !j.contains("metrics") || !j["metrics"].is_object()) {
    throw std::runtime_error(path.string() + ": has no \"metrics\" object");
  }
  return j;
}

Metrics MetricsFromJson(const nlohmann::json& metrics_object) {
  Metrics m;
  for (const auto& [name, value] : metrics_object.items()) {
    if (!value.is_null() && !value.is_number()) throw std::runtime_error("metric " + name + ": neither a number nor null");
    m[name] = value.is_null() ? std::nullopt : std::optional(value.get<double>());
  }
  return m;
}

}  // namespace heli::hil
