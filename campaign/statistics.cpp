#include "campaign/statistics.h"

#include <algorithm>
#include <cmath>

#include "core/check.h"

namespace heli::campaign {
namespace {

// The p in [0, 1] where `tail(p)` (monotonic) crosses `target`, by bisection to 1e-12.
template <class F>
double Solve(F tail, double target, bool increasing) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((tail(mid) < target) == increasing ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double BinomialCdf(long k, long n, double p) {
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  if (p <= 0.0) return 1.0;
  if (p >= 1.0) return 0.0;
  // Terms in logs (lgamma): exact enough for any n a campaign runs.
  const double log_p = std::log(p), log_q = std::log1p(-p);
  double sum = 0.0;
  for (long i = 0; i <= k; ++i) {
    const double log_term = std::lgamma(static_cast<double>(n) + 1) - std::lgamma(static_cast<double>(i) + 1) -
                            std::lgamma(static_cast<double>(n - i) + 1) + static_cast<double>(i) * log_p +
                            static_cast<double>(n - i) * log_q;
    sum += std::exp(log_term);
  }
  return std::min(sum, 1.0);
}

Interval ClopperPearson(long successes, long trials, double confidence) {
  HELI_CHECK(trials >= 1 && successes >= 0 && successes <= trials,
             "a proportion of " << successes << " in " << trials << " trials");
  HELI_CHECK(confidence > 0 && confidence < 1, "confidence " << confidence << " must be in (0, 1)");
  const double alpha = 1.0 - confidence;
  Interval out;
  // low: P(X >= k | p) = alpha / 2, i.e. 1 - P(X <= k - 1 | p), rising with p.
  if (successes > 0) {
    out.low = Solve([&](double p) { return 1.0 - BinomialCdf(successes - 1, trials, p); }, 0.5 * alpha, true);
  }
  // high: P(X <= k | p) = alpha / 2, falling with p.
  if (successes < trials) {
    out.high = Solve([&](double p) { return BinomialCdf(successes, trials, p); }, 0.5 * alpha, false);
  }
  return out;
}

MetricStatistics Summarize(const std::string& metric, const std::vector<std::optional<double>>& values,
                           const std::optional<hil::Criterion>& criterion) {
  MetricStatistics s;
  s.metric = metric;
  s.criterion = criterion;
  s.low_side = criterion && criterion->min && !criterion->max;
  std::vector<double> measured;
  for (const std::optional<double>& value : values) {
    if (!value) {
      ++s.unmeasured;
      continue;
    }
    const double v = *value;
    measured.push_back(v);
    if (criterion) s.passed += (!criterion->max || v <= *criterion->max) && (!criterion->min || v >= *criterion->min) ? 1 : 0;
  }
  s.runs = static_cast<long>(measured.size());
  if (measured.empty()) return s;
  const double n = static_cast<double>(measured.size());
  double sum = 0, sq = 0;
  for (const double v : measured) sum += v;
  s.mean = sum / n;
  for (const double v : measured) sq += (v - s.mean) * (v - s.mean);
  s.sd = measured.size() > 1 ? std::sqrt(sq / (n - 1)) : 0.0;
  const auto percentile = [&](double p) { return hil::NearestRankPercentile(measured, s.low_side ? 100.0 - p : p); };
  s.p50 = percentile(50);
  s.p95 = percentile(95);
  s.p99 = percentile(99);
  s.worst = s.low_side ? *std::min_element(measured.begin(), measured.end())
                       : *std::max_element(measured.begin(), measured.end());
  return s;
}

}  // namespace heli::campaign
