#pragma once
// The statistics a batch of runs reports: each metric's spread on the side its criterion
// bounds, and a pass rate's exact (Clopper-Pearson) confidence interval.
#include <optional>
#include <string>
#include <vector>

#include "hil/metrics.h"

namespace heli::campaign {

/// A proportion's interval.
struct Interval {
  double low{0};
  double high{1};
};

/// The Clopper-Pearson interval of a proportion seen `successes` times in `trials` (>= 1) at
/// `confidence` (0.95: the 95 % interval): the p whose binomial tail beyond the count is
/// (1 - confidence) / 2 on each side, 0 and 1 at the ends. Conservative: it covers the true
/// proportion at least as often as it says, however few the trials.
Interval ClopperPearson(long successes, long trials, double confidence = 0.95);

/// P(X <= k) for X ~ Binomial(n, p).
double BinomialCdf(long k, long n, double p);

/// One metric over a batch's runs. The percentiles (nearest rank) and the worst are taken on
/// the side its criterion bounds: the low side for a `min` bound, else the high side, so p95
/// is the value 95 % of the runs are better than. Runs that could not measure it (null in their
/// metrics.json, or no metrics) are counted apart; under a criterion they did not pass.
struct MetricStatistics {
  std::string metric;
  long runs{0}, unmeasured{0};
  double mean{0}, sd{0}, p50{0}, p95{0}, p99{0}, worst{0};  ///< over the measured runs (sd: n - 1)
  bool low_side{false};
  std::optional<hil::Criterion> criterion;
  long passed{0};  ///< runs within the criterion's bound
  long Judged() const { return runs + unmeasured; }
  Interval PassInterval() const { return ClopperPearson(passed, Judged()); }  ///< Judged() >= 1
};

/// The statistics of `metric` from each run's value (none where it has none).
MetricStatistics Summarize(const std::string& metric, const std::vector<std::optional<double>>& values,
                           const std::optional<hil::Criterion>& criterion);

}  // namespace heli::campaign
