#include "hil/realtime.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <thread>

#include <pthread.h>
#include <sched.h>

namespace heli::hil {
namespace {

double Us(RealtimePacer::Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

double Mean(const std::vector<float>& x) {
  return x.empty() ? 0.0 : std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

double Max(const std::vector<float>& x) { return x.empty() ? 0.0 : *std::max_element(x.begin(), x.end()); }

// All CPUs' time and the part of it stolen (/proc/stat's first line: user nice system idle
// iowait irq softirq steal, in jiffies); none where it cannot be read.
std::optional<std::array<long long, 2>> HostCpuTimes() {
  std::ifstream stat("/proc/stat");
  std::string cpu;
  long long fields[8] = {};
  if (!(stat >> cpu) || cpu != "cpu") return std::nullopt;
  for (long long& f : fields) {
    if (!(stat >> f)) return std::nullopt;
  }
  return std::array<long long, 2>{std::accumulate(std::begin(fields), std::end(fields), 0LL), fields[7]};
}

}  // namespace

const char* RealtimePacer::StageName(StageId id) {
  static constexpr const char* kNames[] = {"sensors", "control", "link", "dynamics", "telemetry", "vision_wait"};
  return kNames[id];
}

void RealtimePacer::Stage::Record(Clock::time_point start, Clock::time_point end) {
  duration_us_.push_back(static_cast<float>(Us(end - start)));
  if (start <= pacer_->deadline() && end > pacer_->deadline()) ++misses_;  // this stage took the tick past it
}

bool RealtimePacer::RaiseCallingThread() {
  // A low real-time priority: above every normal thread, below the kernel's own. The loop
  // sleeps between its ticks, so it cannot starve the others.
  sched_param param{};
  param.sched_priority = 10;
  raised_ = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  return raised_;
}

RealtimePacer::~RealtimePacer() {
  if (!raised_) return;
  sched_param param{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
}

RealtimePacer::RealtimePacer(TimeUs tick_us)
    : tick_(std::chrono::microseconds(tick_us)),
      stages_{Stage(this), Stage(this), Stage(this), Stage(this), Stage(this), Stage(this)} {}

void RealtimePacer::BeginTick(long k) {
  const auto now = Clock::now();
  if (!started_) start_ = now, started_ = true, cpu_at_start_ = HostCpuTimes();
  const Clock::time_point scheduled = start_ + k * tick_;
  if (now < scheduled) std::this_thread::sleep_until(scheduled);
  lateness_us_.push_back(static_cast<float>(std::max(0.0, Us(Clock::now() - scheduled))));
  deadline_ = scheduled + tick_;
}

void RealtimePacer::EndTick() {
  if (Clock::now() > deadline_) ++misses_;
}

Metrics RealtimePacer::ToMetrics() const {
  const auto ticks = static_cast<double>(lateness_us_.size());
  Metrics m = {{"realtime_ticks", ticks},
               {"realtime_deadline_misses", static_cast<double>(misses_)},
               {"realtime_deadline_miss_percent", ticks > 0 ? 100.0 * misses_ / ticks : 0.0},
               {"realtime_lateness_mean_ms", Mean(lateness_us_) * 1e-3},
               {"realtime_lateness_p99_ms", NearestRankPercentile(lateness_us_, 99) * 1e-3},
               {"realtime_lateness_max_ms", Max(lateness_us_) * 1e-3}};
  for (int i = 0; i < kStages; ++i) {
    const std::string name = std::string("realtime_") + StageName(static_cast<StageId>(i));
    m[name + "_misses"] = static_cast<double>(stages_[i].misses());
    m[name + "_p99_ms"] = NearestRankPercentile(stages_[i].duration_us(), 99) * 1e-3;
  }
  const auto now = HostCpuTimes();
  const bool measured = cpu_at_start_ && now && (*now)[0] > (*cpu_at_start_)[0];
  m["realtime_host_steal_percent"] =
      measured ? std::optional(100.0 * static_cast<double>((*now)[1] - (*cpu_at_start_)[1]) /
                               static_cast<double>((*now)[0] - (*cpu_at_start_)[0]))
               : std::nullopt;
  return m;
}

std::vector<std::string> RealtimePacer::MetricNames() {
  std::vector<std::string> names;
  const RealtimePacer none(1000);
  for (const auto& [name, value] : none.ToMetrics()) names.push_back(name);
  return names;
}

std::string RealtimePacer::StagesJson() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (int i = 0; i < kStages; ++i) {
    const Stage& s = stages_[i];
    j[StageName(static_cast<StageId>(i))] = {{"calls", s.calls()},
                                             {"mean_ms", Mean(s.duration_us()) * 1e-3},
                                             {"p99_ms", NearestRankPercentile(s.duration_us(), 99) * 1e-3},
                                             {"max_ms", Max(s.duration_us()) * 1e-3},
                                             {"misses", s.misses()}};
  }
  return j.dump();
}

std::optional<double> HostStealExplainingFailures(const Metrics& metrics, const std::vector<Verdict>& verdicts) {
  constexpr double kStolenPercent = 10.0;
  const auto steal = metrics.find("realtime_host_steal_percent");
  if (steal == metrics.end() || !steal->second || *steal->second <= kStolenPercent) return std::nullopt;
  bool failed = false;
  for (const Verdict& v : verdicts) {
    if (v.pass) continue;
    const std::string& m = v.criterion.metric;
    if (m.rfind("realtime_", 0) != 0 && m.rfind("link_latency_", 0) != 0) return std::nullopt;  // the loop's own
    failed = true;
  }
  return failed ? steal->second : std::nullopt;
}

}  // namespace heli::hil
