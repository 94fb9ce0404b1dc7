#pragma once
// The link's parameters and its fault injector: loss, duplication, corruption, delay with
// jitter (which reorders) and outage windows, applied to each message the simulation side
// sends or takes, each direction with its own seeded stream.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "core/rng.h"

namespace heli::link {

/// No message passes in [from_s, to_s) of simulated time (real-time runs).
struct OutageWindow {
  double from_s{0};
  double to_s{0};
  bool fields_only{false};  ///< only the camera's fields are out (the sensor frames and commands pass)

  template <class V>
  void Visit(V& v) { v("from_s", from_s); v("to_s", to_s); v("fields_only", fields_only); }
  std::vector<std::string> Validate() const;
};

/// Faults on every message in each direction (scenario key link.faults).
struct LinkFaultParams {
  double loss_percent{0};       ///< messages dropped
  double duplicate_percent{0};  ///< messages sent twice
  double corrupt_percent{0};    ///< datagrams with one byte changed (the receiver's checksum catches it)
  double delay_ms{0};           ///< added to every message
  double jitter_ms{0};          ///< a further delay, uniform in [0, jitter]: messages overtake each other
  std::vector<OutageWindow> outages;

  template <class V>
  void Visit(V& v) {
    v("loss_percent", loss_percent); v("duplicate_percent", duplicate_percent);
    v("corrupt_percent", corrupt_percent); v("delay_ms", delay_ms); v("jitter_ms", jitter_ms);
    v("outages", outages);
  }
  std::vector<std::string> Validate() const;
};

/// The link between the simulation and a separate on-board computer (scenario key link).
struct LinkParams {
  LinkFaultParams faults;
  double connect_timeout_s{20};     ///< for the on-board computer to connect and answer its hello
  double lockstep_timeout_ms{200};  ///< lockstep: a frame not answered in this time is sent again ...
  int lockstep_retries{25};         ///< ... this often, before the link is given up
  /// On board: the controller holds attitude and height on the aiding sensors once its latest
  /// estimate's image is this old (no fields, or their estimates lost on the link).
  double estimate_timeout_ms{250};
  /// Then its height rate is the radio height's change, smoothed over this time constant [s].
  double aiding_height_rate_smoothing_s{0.3};
  /// On board, real time: a field waits this long at most for the samples of its time (a
  /// frame of its tick or later), so that the vision sensor's aiding is of the image's time.
  double field_wait_ms{100};

  template <class V>
  void Visit(V& v) {
    v("faults", faults); v("connect_timeout_s", connect_timeout_s);
    v("lockstep_timeout_ms", lockstep_timeout_ms); v("lockstep_retries", lockstep_retries);
    v("estimate_timeout_ms", estimate_timeout_ms);
    v("aiding_height_rate_smoothing_s", aiding_height_rate_smoothing_s); v("field_wait_ms", field_wait_ms);
  }
  std::vector<std::string> Validate() const;
  /// How long lockstep waits for anything before it gives the link up [ms]: a frame's answer
  /// sent lockstep_retries times, a field, a vision cycle.
  double LockstepGiveUpMs() const { return lockstep_timeout_ms * lockstep_retries; }
};

/// What the injector did.
struct FaultCounters {
  std::uint64_t offered{0}, lost{0}, duplicated{0}, corrupted{0}, in_outage{0};
};

class FaultInjector {
 public:
  /// `datagrams`: corruption applies and jitter reorders; else (a stream, checksummed and kept
  /// in order by TCP) a message delayed holds up those behind it. `outages`: whether outage
  /// windows apply at all, `fields`: whether those of the fields alone do (the camera's channel).
  FaultInjector(const LinkFaultParams& params, Rng rng, bool datagrams, bool outages, bool fields = false);
  /// A message offered at simulated time `sim_s` and wall time `wall_s`: queued to leave at
  /// its release time (twice if duplicated), or dropped.
  void Offer(std::vector<std::uint8_t> bytes, double sim_s, double wall_s);
  /// The messages whose time has come, in the order of their release times.
  std::vector<std::vector<std::uint8_t>> Due(double wall_s);
  /// When the next queued message is due (wall time), if one is queued.
  std::optional<double> NextRelease() const;
  const FaultCounters& counters() const { return counters_; }

 private:
  struct Queued {
    double release_s;
    std::uint64_t order;
    std::vector<std::uint8_t> bytes;
  };
  void Queue(std::vector<std::uint8_t> bytes, double wall_s);
  bool Chance(double percent) { return percent > 0 && rng_.Uniform() * 100.0 < percent; }

  LinkFaultParams params_;
  Rng rng_;
  bool datagrams_, outages_, fields_;
  double last_release_s_{0};
  std::deque<Queued> queue_;  ///< by release time
  std::uint64_t next_order_{0};
  FaultCounters counters_;
};

}  // namespace heli::link
