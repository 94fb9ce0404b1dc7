#include "hil/integrity_tally.h"

#include <algorithm>

#include "core/time.h"

namespace heli::hil {

namespace {
constexpr const char* kMetrics[] = {"availability",         "misleading", "misleading_share",
                                    "hazardous",            "misleading_error_max_m",
                                    "time_to_alert_max_s",  "hpl_median_m", "hpl_max_m", "estimates"};
}  // namespace

std::vector<std::string> IntegrityTally::MetricNames(const std::string& prefix) {
  std::vector<std::string> names;
  for (const char* name : kMetrics) names.push_back(prefix + name);
  return names;
}

void IntegrityTally::OnEstimate(TimeUs t_us, double hpl_m, Integrity integrity, bool measured,
                                double horizontal_error_m, bool airborne) {
  captured_ = captured_ || measured;
  if (!captured_) return;
  const double t_s = SecondsFromUs(t_us);
  ++estimates_;
  const bool available = integrity != Integrity::kUnusable;
  in_flight_ += airborne;
  available_in_flight_ += airborne && available;
  if (available) {
    hpl_available_m_.push_back(hpl_m);
    if (horizontal_error_m > hpl_m) {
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

void IntegrityTally::AddTo(std::map<std::string, std::optional<double>>& m, double end_s) const {

  std::vector<double> hpl = hpl_available_m_;
  std::sort(hpl.begin(), hpl.end());
  const double pending_s = alert_pending_since_s_ ? end_s - *alert_pending_since_s_ : 0.0;
  const auto share = [](long part, long whole) {
    return whole ? std::optional(static_cast<double>(part) / static_cast<double>(whole)) : std::nullopt;
  };
  m[prefix_ + "availability"] = share(available_in_flight_, in_flight_);
  m[prefix_ + "misleading"] = static_cast<double>(misleading_);
  m[prefix_ + "misleading_share"] = share(misleading_, estimates_);
  m[prefix_ + "hazardous"] = static_cast<double>(hazardous_);
  m[prefix_ + "misleading_error_max_m"] = misleading_error_max_m_;
  m[prefix_ + "time_to_alert_max_s"] = std::max(time_to_alert_max_s_, pending_s);
  m[prefix_ + "hpl_median_m"] = hpl.empty() ? std::nullopt : std::optional(hpl[hpl.size() / 2]);
  m[prefix_ + "hpl_max_m"] = hpl.empty() ? std::nullopt : std::optional(hpl.back());
  m[prefix_ + "estimates"] = static_cast<double>(estimates_);
}

}  // namespace heli::hil
