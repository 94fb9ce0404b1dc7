#pragma once
// The statistics a campaign reports: a pass rate's exact (Clopper-Pearson) confidence interval.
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

}  // namespace heli::campaign
