#include "hil/integrity_tally.h"

#include <algorithm>

#include "core/time.h"

namespace heli::hil {

const std::vector<std::string>& IntegrityTally::MetricNames() {
  static const std::vector<std::string> names = {
      "integrity_availability",     "integrity_misleading",         "integrity_misleading_share",
      "integrity_hazardous",        "integrity_misleading_error_max_m", "integrity_time_to_alert_max_s",
      "integrity_hpl_median_m",     "integrity_hpl_max_m",          "integrity_estimates"};
  return names;
}

void IntegrityTally::OnEstimate(const NavEstimate& nav, double horizontal_error_m, bool airborne) {
  captured_ = captured_ || nav.features_used > 0;
  if (!captured_) return;
  const double t_s = SecondsFromUs(nav.t_us);
  ++estimates_;
  const bool available = nav.integrity != Integrity::kUnusable;
  in_flight_ += airborne;
  available_in_flight_ += airborne && available;
  if (available) {
    hpl_available_m_.push_back(nav.hpl_m);
    if (horizontal_error_m > nav.hpl_m) {
      ++misleading_;
      misleading_error_max_m_ = std::max(misleading_error_max_m_, horizontal_error_m);
    }
    if (horizontal_error_m > alert_limit_m_) ++hazardous_;
  }
  if (horizontal_error_m > alert_limit_m_ && !alert_pending_since_s_) alert_pending_since_s_ = t_s;
  if (alert_pending_since_s_ && !available) {
    time_to_alert_max_s_ = std::max(time_to_alert_max_s_, t_s - *alert_pending_since_s_);
    alert_pending_since_s_.reset();
  }
  if (alert_pending_since_s_ && horizontal_error_m <= alert_limit_m_) alert_pending_since_s_.reset();
}

void IntegrityTally::AddTo(std::map<std::string, double>& m, double end_s) const {
  const double n = static_cast<double>(std::max(estimates_, 1L));
  std::vector<double> hpl = hpl_available_m_;
  std::sort(hpl.begin(), hpl.end());
  const double pending_s = alert_pending_since_s_ ? end_s - *alert_pending_since_s_ : 0.0;
  m["integrity_availability"] =
      in_flight_ ? static_cast<double>(available_in_flight_) / static_cast<double>(in_flight_) : 0.0;
  m["integrity_misleading"] = static_cast<double>(misleading_);
  m["integrity_misleading_share"] = misleading_ / n;
  m["integrity_hazardous"] = static_cast<double>(hazardous_);
  m["integrity_misleading_error_max_m"] = misleading_error_max_m_;
  m["integrity_time_to_alert_max_s"] = std::max(time_to_alert_max_s_, pending_s);
  m["integrity_hpl_median_m"] = hpl.empty() ? 0.0 : hpl[hpl.size() / 2];
  m["integrity_hpl_max_m"] = hpl.empty() ? 0.0 : hpl.back();
  m["integrity_estimates"] = static_cast<double>(estimates_);
}

}  // namespace heli::hil
