#include "vision/integrity.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "core/config.h"

namespace heli::vision {
namespace {

// The fault-free case and the three kinds of fault share the integrity risk equally.
constexpr int kRiskShares = 4;
// The moving target's fix: fault-free, and a wrong detection.
constexpr int kTargetRiskShares = 2;

// The missed detection's axis multiple of one of `hypotheses` of a kind of fault with this prior:
// its share of the risk (split `shares` ways between the kinds and the fault-free case) over the
// prior (none needed when the prior is below it).
double KMissed(const IntegrityParams& p, double prior, int hypotheses, int shares = kRiskShares) {
  return AxisMultiple(std::min(1.0, p.integrity_risk / shares / hypotheses / prior));
}

enum class Hypothesis : std::uint8_t { kFeature, kRegion };

struct Candidate {
  Hypothesis kind;
  std::vector<size_t> removed;
};

// One feature at a time, then each image half holding enough of them.
std::vector<Candidate> Hypotheses(const std::vector<FeatureMeasurement>& m, const Eigen::Vector2d& centre_px,
                                  int region_min_features) {
  std::vector<Candidate> out;
  for (size_t i = 0; i < m.size(); ++i) out.push_back({Hypothesis::kFeature, {i}});
  for (int axis = 0; axis < 2; ++axis) {
    for (const bool below : {true, false}) {
      Candidate half{Hypothesis::kRegion, {}};
      for (size_t i = 0; i < m.size(); ++i) {
        if ((m[i].uv_px[axis] < centre_px[axis]) == below) half.removed.push_back(i);
      }
      if (static_cast<int>(half.removed.size()) >= region_min_features) out.push_back(std::move(half));
    }
  }
  return out;
}

template <class T>
std::vector<T> Without(const std::vector<T>& m, const std::vector<size_t>& removed) {
  std::vector<T> kept;
  for (size_t i = 0; i < m.size(); ++i) {
    if (std::find(removed.begin(), removed.end(), i) == removed.end()) kept.push_back(m[i]);
  }
  return kept;
}

struct Tested {
  Separation separation;
  Candidate candidate;
};

std::vector<Tested> TestAll(const Observer& observer, const std::vector<FeatureMeasurement>& m,
                            const std::vector<Candidate>& candidates, const Eigen::Matrix2d& map_cov,
                            const IntegrityParams& p, const std::function<double(const Candidate&, int)>& k_md) {
  const HorizontalSolution full = observer.SolveFeatures(m);
  int features = 0, regions = 0;
  for (const Candidate& c : candidates) (c.kind == Hypothesis::kFeature ? features : regions) += 1;
  std::vector<Tested> out;
  for (const Candidate& c : candidates) {
    const HorizontalSolution sub = observer.SolveFeatures(Without(m, c.removed));
    // For a sub-solution from the same prediction on a subset of the measurements, the
    // separation's covariance is the difference of the two solutions' (Brenner 1996).
    const double k = k_md(c, c.kind == Hypothesis::kFeature ? features : regions);
    out.push_back(
        {Separate(full.dp_ne - sub.dp_ne, sub.p_ne - full.p_ne, sub.p_ne + map_cov, p.false_alarm_probability, k), c});
  }
  return out;
}

}  // namespace

std::vector<std::string> IntegrityParams::Validate() const {
  config::Problems p;
  p.Require(alert_limit_m > 0, "alert_limit_m", "must be > 0");
  p.Require(integrity_risk > 0 && integrity_risk < 1, "integrity_risk", "must be in (0, 1)");
  p.Require(false_alarm_probability > 0 && false_alarm_probability < 1, "false_alarm_probability",
            "must be in (0, 1)");
  p.Require(feature_fault_probability > 0 && feature_fault_probability <= 1, "feature_fault_probability",
            "must be in (0, 1]");
  p.Require(region_fault_probability > 0 && region_fault_probability <= 1, "region_fault_probability",
            "must be in (0, 1]");
  p.Require(unstable_feature_fault_probability >= feature_fault_probability && unstable_feature_fault_probability <= 1,
            "unstable_feature_fault_probability", "must be in feature_fault_probability..1");
  p.Require(scene_fault_probability > 0 && scene_fault_probability <= 1, "scene_fault_probability",
            "must be in (0, 1]");
  p.Require(region_min_features >= 1, "region_min_features", "must be >= 1");
  p.Require(inertial_window_s > 0 && inertial_window_s <= 30, "inertial_window_s", "must be in (0, 30] s");
  p.Require(inertial_reference_max_s >= inertial_window_s && inertial_reference_max_s <= 60,
            "inertial_reference_max_s", "must be in inertial_window_s..60 s");
  p.Require(rigid_window_s > 0, "rigid_window_s", "must be > 0");
  p.Require(engage_velocity_sigma_mps > 0, "engage_velocity_sigma_mps", "must be > 0");
  p.Require(accel_bias_sigma_mps2 >= 0, "accel_bias_sigma_mps2", "must be >= 0");
  p.Require(accel_noise >= 0, "accel_noise", "must be >= 0");
  return p.Take();
}

double AxisMultiple(double p) { return p >= 1 ? 0.0 : std::sqrt(-2.0 * std::log(p)); }

double MajorSigma(const Eigen::Matrix2d& p) {
  const double major = 0.5 * (p(0, 0) + p(1, 1)) + std::hypot(0.5 * (p(0, 0) - p(1, 1)), p(0, 1));
  return std::sqrt(std::max(major, 0.0));
}

Separation Separate(const Eigen::Vector2d& s, const Eigen::Matrix2d& s_cov, const Eigen::Matrix2d& sub_cov,
                    double false_alarm_probability, double k_md) {
  // A sub-solution that barely differs (a feature among many) has a separation covariance near
  // zero: a floor of a micrometre keeps the test defined; its bound is then the sub-solution's.
  constexpr double kFloorM2 = 1e-12;
  const Eigen::Matrix2d s_reg = 0.5 * (s_cov + s_cov.transpose()) + kFloorM2 * Eigen::Matrix2d::Identity();
  const double threshold = AxisMultiple(false_alarm_probability);  // chi2_2 quantile: T^2 = -2 ln p
  Separation out;
  out.statistic = s.dot(s_reg.ldlt().solve(s));
  out.found = out.statistic > threshold * threshold;
  out.bound_m = threshold * MajorSigma(s_reg) + k_md * MajorSigma(sub_cov);
  return out;
}

SnapshotCheck CheckSnapshot(const Observer& observer, const std::vector<FeatureMeasurement>& measurements,
                            const std::vector<bool>& unstable, const Eigen::Vector2d& image_centre_px,
                            const Eigen::Matrix2d& map_cov, const IntegrityParams& p) {
  SnapshotCheck check;
  if (measurements.empty()) return check;
  std::vector<bool> flagged = unstable;
  flagged.resize(measurements.size(), false);
  // A feature's prior: higher where its match was photometrically unstable.
  const auto k_md = [&p, &flagged](const Candidate& c, int n) {
    if (c.kind == Hypothesis::kRegion) return KMissed(p, p.region_fault_probability, n);
    return KMissed(p, flagged[c.removed.front()] ? p.unstable_feature_fault_probability : p.feature_fault_probability, n);
  };
  const std::vector<Candidate> candidates = Hypotheses(measurements, image_centre_px, p.region_min_features);
  std::vector<Tested> tested = TestAll(observer, measurements, candidates, map_cov, p, k_md);
  // One round of exclusion: the hypothesis furthest beyond its test is taken as the fault.
  const Tested* worst = nullptr;
  for (const Tested& t : tested) {
    if (t.separation.found && (!worst || t.separation.statistic > worst->separation.statistic)) worst = &t;
  }
  if (worst) {
    check.excluded = worst->candidate.removed;
    check.reasons = worst->candidate.kind == Hypothesis::kFeature ? kIntegrityFeatureExcluded : kIntegrityRegionExcluded;
    const std::vector<FeatureMeasurement> kept = Without(measurements, check.excluded);
    flagged = Without(flagged, check.excluded);
    tested = TestAll(observer, kept, Hypotheses(kept, image_centre_px, p.region_min_features), map_cov, p, k_md);
  }
  for (const Tested& t : tested) check.hpl_m = std::max(check.hpl_m, t.separation.bound_m);
  return check;
}

IntegrityMonitor::IntegrityMonitor(const IntegrityParams& params, double imu_gap_ms)
    : p_(params), max_gap_us_(UsFromSeconds(imu_gap_ms * 1e-3)) {}

void IntegrityMonitor::OnAhrs(const AhrsSample& s) {
  if (s.valid) tilt_ = s;
}

void IntegrityMonitor::OnImu(const ImuSample& s) {
  if (!s.valid) return;
  accel_.push_back({s.t_us, NedAcceleration(s.f_body, psi_, {tilt_.phi, tilt_.theta}).head<2>()});
  const TimeUs keep_from = s.t_us - UsFromSeconds(2 * p_.inertial_reference_max_s + 1.0);
  while (!accel_.empty() && accel_.front().t_us < keep_from) accel_.pop_front();
}

std::optional<InertialIntegral> IntegrityMonitor::Integrate(TimeUs t0_us, TimeUs t1_us) const {
  InertialIntegral out;
  auto s = std::find_if(accel_.begin(), accel_.end(), [t0_us](const Acceleration& x) { return x.t_us > t0_us; });
  if (accel_.empty()) return std::nullopt;
  // The samples must reach back to t0: the one before it (or the first, just after it).
  const Acceleration& before = s == accel_.begin() ? *s : *std::prev(s);
  if (std::abs(before.t_us - t0_us) > max_gap_us_) return std::nullopt;
  TimeUs last_us = t0_us;
  Eigen::Vector2d a = before.a_ne;
  const auto step = [&](TimeUs to_us) {
    const double dt = SecondsFromUs(to_us - last_us);
    out.dp_ne += out.dv_ne * dt + 0.5 * a * dt * dt;
    out.dv_ne += a * dt;
    last_us = to_us;
  };
  for (; s != accel_.end() && s->t_us <= t1_us; ++s) {
    if (s->t_us - last_us > max_gap_us_) return std::nullopt;
    a = s->a_ne;  // a sample stands for the interval it ends (the aiding monitor's convention)
    step(s->t_us);
  }
  if (t1_us - last_us > max_gap_us_) return std::nullopt;
  step(t1_us);
  return out;
}

std::optional<std::pair<Eigen::Vector2d, Eigen::Matrix2d>> IntegrityMonitor::Coast(const Reference& r,
                                                                                   TimeUs t_us) const {
  const auto integral = Integrate(r.t_us, t_us);
  if (!integral) return std::nullopt;
  const double tau = SecondsFromUs(t_us - r.t_us);
  Eigen::Matrix<double, 2, 4> phi;
  phi << Eigen::Matrix2d::Identity(), tau * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d p_ne = r.x.head<2>() + r.x.tail<2>() * tau + integral->dp_ne;
  // The reference's errors carried forward; a constant acceleration error through the
  // velocity's derivation and the coast; white noise integrated twice (three times the span
  // for the velocity's part, roughly).
  const double bias_m = p_.accel_bias_sigma_mps2 * (r.velocity_bias_s * tau + 0.5 * tau * tau);
  const double white_m2 = std::pow(p_.accel_noise, 2) * tau * tau * (tau + r.velocity_bias_s) / 3.0;
  const Eigen::Matrix2d cov = phi * r.p * phi.transpose() + (bias_m * bias_m + white_m2) * Eigen::Matrix2d::Identity();
  return std::make_pair(p_ne, cov);
}

const IntegrityMonitor::Fix* IntegrityMonitor::FixAtOrBefore(TimeUs t_us) const {
  if (fixes_.empty()) return nullptr;
  auto f = fixes_.begin();
  while (std::next(f) != fixes_.end() && std::next(f)->t_us <= t_us) ++f;
  return &*f;
}

std::optional<Separation> IntegrityMonitor::SeparationFrom(const Reference& r, TimeUs t_us,
                                                           const Eigen::Vector2d& p_ne,
                                                           const Eigen::Matrix2d& p_cov) const {
  const auto coasted = Coast(r, t_us);
  if (!coasted) return std::nullopt;
  const auto& [p_inertial, cov_inertial] = *coasted;
  // The two solutions' errors taken as independent (they share the reference's, which only
  // makes the separation's true spread smaller); the inertial one carries the map's error.
  return Separate(p_ne - p_inertial, cov_inertial + p_cov, cov_inertial + r.map_cov, p_.false_alarm_probability,
                  KMissed(p_, p_.scene_fault_probability, 1));
}

void IntegrityMonitor::JudgeScene(TimeUs t_us, const Eigen::Vector2d& p_ne, const Eigen::Matrix2d& p_cov,
                                  bool accelerometers_trusted, IntegrityFinding& f) {
  const auto window = WindowReference(t_us);
  const auto fresh = window ? SeparationFrom(*window, t_us, p_ne, p_cov) : std::nullopt;
  // The accelerometers found biased (their monitor: their velocity against the estimate's over
  // 5 s) while the scene is found moving: one of the two is wrong. If a solution from a window
  // ago no longer sees a difference, the difference was a step, the scene's (their monitor
  // took the step for a ramp). If it still does, it lasts: theirs if the scene has stood still
  // among itself (no feature or image half excluded of late), the scene's if it has not (a
  // boat rocking on the water).
  const bool rigid = !last_exclusion_us_ || t_us - *last_exclusion_us_ > UsFromSeconds(p_.rigid_window_s);
  if (!accelerometers_trusted && latched_ && (!fresh || fresh->found) && rigid) latched_.reset();
  if (!accelerometers_trusted && !latched_) {
    f.reasons |= kIntegrityNoInertialCheck;
    return;
  }
  const std::optional<Reference> reference = latched_ ? latched_ : window;
  const auto s = latched_ ? SeparationFrom(*latched_, t_us, p_ne, p_cov) : fresh;
  if (!s) {
    f.reasons |= kIntegrityNoInertialCheck;
    // The scene found moving, and the solution from before it can no longer be coasted to
    // now: nothing bounds the error.
    if (latched_) f.hpl_m = std::numeric_limits<double>::infinity();
    return;
  }
  f.hpl_m = std::max(f.hpl_m, s->bound_m);
  if (s->found && !latched_) {
    latched_ = *reference;
  } else if (latched_ && !s->found && s->bound_m <= p_.alert_limit_m) {
    latched_.reset();  // agrees again with the solution from before, while that is still tight
  }
}

bool IntegrityMonitor::SceneMovesAmongItself(TimeUs t_us) const {
  return latched_ && last_exclusion_us_ && t_us - *last_exclusion_us_ <= UsFromSeconds(p_.rigid_window_s);
}

std::optional<IntegrityMonitor::Reference> IntegrityMonitor::WindowReference(TimeUs t_us) const {
  const TimeUs window_us = UsFromSeconds(p_.inertial_window_s);
  const Fix* b = FixAtOrBefore(t_us - window_us);
  if (!b || t_us - b->t_us > UsFromSeconds(p_.inertial_reference_max_s)) return std::nullopt;
  std::optional<Reference> best;
  const auto consider = [&best](const Reference& r) {
    if (!best || r.p.bottomRightCorner<2, 2>().trace() < best->p.bottomRightCorner<2, 2>().trace()) best = r;
  };
  // The velocity at b from the engaged hover's and the accelerometers since.
  if (engaged_ && b->t_us - engaged_->t_us <= UsFromSeconds(p_.inertial_reference_max_s)) {
    if (const auto since = Integrate(engaged_->t_us, b->t_us)) {
      const double span = SecondsFromUs(b->t_us - engaged_->t_us);
      Reference r{b->t_us, Eigen::Vector4d::Zero(), Eigen::Matrix4d::Zero(), span, b->map_cov};
      r.x << b->p_ne, since->dv_ne;
      r.p.topLeftCorner<2, 2>() = b->p;
      r.p.bottomRightCorner<2, 2>() = (std::pow(p_.engage_velocity_sigma_mps, 2) +
                                       std::pow(p_.accel_noise, 2) * span) * Eigen::Matrix2d::Identity();
      consider(r);
    }
  }
  // From two fixes a window apart: the mean velocity between them, less the accelerometers'
  // part of it, plus their velocity change to b. A constant acceleration error enters it by
  // half the span.
  const Fix* a = FixAtOrBefore(b->t_us - window_us);
  if (a && a->t_us <= b->t_us - window_us && b->t_us - a->t_us <= 2 * window_us) {
    if (const auto between = Integrate(a->t_us, b->t_us)) {
      const double span = SecondsFromUs(b->t_us - a->t_us);
      // The two fixes stand on one map: its error leaves their difference.
      Reference r{b->t_us, Eigen::Vector4d::Zero(), Eigen::Matrix4d::Zero(), 0.5 * span, b->map_cov};
      r.x << b->p_ne, (b->p_ne - a->p_ne - between->dp_ne) / span + between->dv_ne;
      // [p_b; v_b] = J [p_b; p_a], the two fixes' errors taken as independent.
      Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
      j.topLeftCorner<2, 2>().setIdentity();
      j.bottomLeftCorner<2, 2>() = Eigen::Matrix2d::Identity() / span;
      j.bottomRightCorner<2, 2>() = -Eigen::Matrix2d::Identity() / span;
      Eigen::Matrix4d fixes = Eigen::Matrix4d::Zero();
      fixes.topLeftCorner<2, 2>() = b->p;
      fixes.bottomRightCorner<2, 2>() = a->p;
      r.p = j * fixes * j.transpose();
      consider(r);
    }
  }
  return best;
}

void IntegrityMonitor::Record(TimeUs t_us, const StateVector& x, const StateMatrix& p,
                              const Eigen::Matrix2d& map_cov) {
  const Fix fix{t_us, x.head<2>(), p.topLeftCorner<2, 2>(), map_cov};
  if (!engaged_) engaged_ = fix;
  fixes_.push_back(fix);
  // Two windows back from the oldest reference still usable.
  const TimeUs keep_from = t_us - UsFromSeconds(p_.inertial_reference_max_s + 2 * p_.inertial_window_s);
  while (fixes_.size() >= 2 && fixes_[1].t_us <= keep_from) fixes_.pop_front();
}

IntegrityFinding IntegrityMonitor::Judge(TimeUs t_us, const StateVector& x, const StateMatrix& p,
                                         const Eigen::Matrix2d& map_cov, NavStatus status,
                                         const SnapshotCheck& snapshot, bool accelerometers_trusted) {
  psi_ = x[kHeading];
  const bool tracking = status == NavStatus::kTracking;
  // Engaged at capture: the helicopter in the hover (or on the spot) it started in.
  const bool engaging = !engaged_ && tracking;
  if (engaging) Record(t_us, x, p, map_cov);
  const Eigen::Matrix2d p_ne = p.topLeftCorner<2, 2>();
  IntegrityFinding f;
  f.reasons = snapshot.reasons;
  f.hpl_m = AxisMultiple(p_.integrity_risk / kRiskShares) * MajorSigma(p_ne + map_cov);  // fault-free
  if (tracking) f.hpl_m = std::max(f.hpl_m, snapshot.hpl_m);
  // A feature or a half excluded: the scene not rigid (a photometric miss is the image's, not its motion).
  if (snapshot.reasons & (kIntegrityFeatureExcluded | kIntegrityRegionExcluded)) last_exclusion_us_ = t_us;
  if (tracking) {
    JudgeScene(t_us, x.head<2>(), p_ne, accelerometers_trusted, f);
    if (!engaging) Record(t_us, x, p, map_cov);
  } else if (!accelerometers_trusted && !latched_) {
    f.reasons |= kIntegrityNoInertialCheck;
  }
  if (latched_) f.reasons |= kIntegritySceneMoves;
  if (status == NavStatus::kCoasting) f.reasons |= kIntegrityCoasting;
  if (status == NavStatus::kLost || !engaged_) f.reasons |= kIntegrityLost;  // lost, or not yet captured
  f.status = StatusOf(f.reasons, f.hpl_m, p_.alert_limit_m);
  return f;
}

Integrity StatusOf(std::uint32_t& reasons, double hpl_m, double alert_limit_m) {
  if (hpl_m > alert_limit_m) reasons |= kIntegrityAboveAlertLimit;
  constexpr std::uint32_t kUnusable = kIntegritySceneMoves | kIntegrityLost | kIntegrityAboveAlertLimit;
  return (reasons & kUnusable) ? Integrity::kUnusable : reasons != 0 ? Integrity::kDegraded : Integrity::kUsable;
}

double TargetFaultFreeHpl(const Eigen::Matrix2d& p_position, const Eigen::Matrix2d& systematic,
                          const IntegrityParams& params) {
  return AxisMultiple(params.integrity_risk / kTargetRiskShares) * MajorSigma(p_position + systematic);
}

TargetFixCheck CheckTargetFix(const Eigen::Vector2d& shift_ne, const Eigen::Matrix2d& p_predicted,
                              const Eigen::Matrix2d& p_updated, const Eigen::Matrix2d& systematic,
                              double fault_probability, const IntegrityParams& params) {
  const double k_md = KMissed(params, fault_probability, 1, kTargetRiskShares);
  TargetFixCheck c;
  // The update's shift against the prediction it leaves: the separation's covariance is
  // P_pred - P_upd (the update and its innovation are correlated with the prediction).
  c.wrong_detection = Separate(shift_ne, p_predicted - p_updated, p_predicted + systematic,
                               params.false_alarm_probability, k_md);
  c.hpl_m = std::max(TargetFaultFreeHpl(p_updated, systematic, params), c.wrong_detection.bound_m);
  return c;
}

}  // namespace heli::vision
