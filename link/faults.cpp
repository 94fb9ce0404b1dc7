#include "link/faults.h"

#include <algorithm>
#include <cmath>

#include "core/config.h"

namespace heli::link {

std::vector<std::string> OutageWindow::Validate() const {
  config::Problems p;
  p.Require(std::isfinite(from_s) && from_s >= 0, "from_s", "must be >= 0");
  p.Require(std::isfinite(to_s) && to_s > from_s, "to_s", "must be after from_s");
  return p.Take();
}

std::vector<std::string> LinkFaultParams::Validate() const {
  config::Problems p;
  for (const auto& [key, value] : {std::pair{"loss_percent", loss_percent}, {"duplicate_percent", duplicate_percent},
                                   {"corrupt_percent", corrupt_percent}}) {
    p.Require(std::isfinite(value) && value >= 0 && value <= 100, key, "must be 0..100");
  }
  p.Require(std::isfinite(delay_ms) && delay_ms >= 0 && delay_ms <= 10'000, "delay_ms", "must be 0..10000");
  p.Require(std::isfinite(jitter_ms) && jitter_ms >= 0 && jitter_ms <= 10'000, "jitter_ms", "must be 0..10000");
  for (std::size_t i = 0; i < outages.size(); ++i) p.Nest("outages." + std::to_string(i), outages[i].Validate());
  return p.Take();
}

std::vector<std::string> LinkParams::Validate() const {
  config::Problems p;
  p.Nest("faults", faults.Validate());
  p.Require(std::isfinite(connect_timeout_s) && connect_timeout_s > 0, "connect_timeout_s", "must be > 0");
  p.Require(std::isfinite(lockstep_timeout_ms) && lockstep_timeout_ms >= 1, "lockstep_timeout_ms", "must be >= 1");
  p.Require(lockstep_retries >= 1, "lockstep_retries", "must be >= 1");
  p.Require(std::isfinite(estimate_timeout_ms) && estimate_timeout_ms > 0, "estimate_timeout_ms", "must be > 0");
  p.Require(std::isfinite(aiding_height_rate_smoothing_s) && aiding_height_rate_smoothing_s > 0,
            "aiding_height_rate_smoothing_s", "must be > 0");
  p.Require(std::isfinite(field_wait_ms) && field_wait_ms >= 0, "field_wait_ms", "must be >= 0");
  return p.Take();
}

FaultInjector::FaultInjector(const LinkFaultParams& params, Rng rng, bool datagrams, bool outages, bool fields)
    : params_(params), rng_(rng), datagrams_(datagrams), outages_(outages), fields_(fields) {}

void FaultInjector::Offer(std::vector<std::uint8_t> bytes, double sim_s, double wall_s) {
  ++counters_.offered;
  if (outages_) {
    for (const OutageWindow& w : params_.outages) {
      if (sim_s >= w.from_s && sim_s < w.to_s && (fields_ || !w.fields_only)) {
        ++counters_.in_outage;
        return;
      }
    }
  }
  if (Chance(params_.loss_percent)) {
    ++counters_.lost;
    return;
  }
  if (datagrams_ && !bytes.empty() && Chance(params_.corrupt_percent)) {
    ++counters_.corrupted;
    const std::size_t at = rng_.Bits() % bytes.size();
    bytes[at] ^= static_cast<std::uint8_t>(1 + rng_.Bits() % 255);  // never XOR 0: always a change
  }
  if (Chance(params_.duplicate_percent)) {
    ++counters_.duplicated;
    Queue(bytes, wall_s);
  }
  Queue(std::move(bytes), wall_s);
}

void FaultInjector::Queue(std::vector<std::uint8_t> bytes, double wall_s) {
  const double delay_s = (params_.delay_ms + params_.jitter_ms * rng_.Uniform()) * 1e-3;
  double release_s = wall_s + delay_s;
  if (!datagrams_) release_s = std::max(release_s, last_release_s_);  // a stream keeps its order
  last_release_s_ = release_s;
  Queued q{release_s, next_order_++, std::move(bytes)};
  const auto at = std::upper_bound(queue_.begin(), queue_.end(), q, [](const Queued& a, const Queued& b) {
    return a.release_s < b.release_s || (a.release_s == b.release_s && a.order < b.order);
  });
  queue_.insert(at, std::move(q));
}

std::vector<std::vector<std::uint8_t>> FaultInjector::Due(double wall_s) {
  std::vector<std::vector<std::uint8_t>> due;
  while (!queue_.empty() && queue_.front().release_s <= wall_s) {
    due.push_back(std::move(queue_.front().bytes));
    queue_.pop_front();
  }
  return due;
}

std::optional<double> FaultInjector::NextRelease() const {
  if (queue_.empty()) return std::nullopt;
  return queue_.front().release_s;
}

}  // namespace heli::link
