#pragma once
// The vision sensor's integrity: with every estimate a horizontal protection level (HPL), a
// bound that the true horizontal error exceeds, undetected, with at most the stated integrity
// risk, and a status (usable, degraded, unusable) with its reasons.
//
// The method is solution separation, as advanced RAIM (Blanch et al., "Advanced RAIM user
// algorithm description", ION GNSS 2012) and its Kalman-filter form (Brenner, "Integrated
// GPS/inertial fault detection availability", Navigation 43(2), 1996). Each fault hypothesis
// has a sub-solution that the fault does not reach. The full solution's separation from it is
// tested against the separation's own covariance (beyond the test: the fault is found), and
// the test's threshold plus the sub-solution's own spread bounds the error the fault can cause
// while it stays below the test. The HPL is the largest bound over the fault-free case and the
// hypotheses. It was chosen over a residual (chi-square) test because it gives the protection
// level and the exclusion from the same numbers, and because the fault that matters most here,
// the whole scene moving (water), leaves the features' residuals consistent among themselves:
// only a solution that does not see the scene, the IMU's, can tell.
//
// The hypotheses:
//  - one feature wrongly matched: this cycle's update without it (a snapshot, same prediction);
//  - the features in one half of the image moving together (a vehicle, a shadow, a wave): the
//    update without that half's;
//  - the whole scene moving: the position coasted from the estimate a window ago by the
//    accelerometers alone (specific force turned to NED, gravity added, integrated twice).
// A feature or an image half found is left out of the update (exclusion): the estimate is then
// degraded. A scene found moving makes it unusable, and stays found (latched on the reference
// from before) until the inertial solution from that reference agrees again while it is still
// tight: once the scene has moved the features' own motion is the only velocity they show.
//
// Each 2-D bound uses the error's larger axis: for a 2-D normal error e of covariance P,
// P(|e| > k sqrt(lambda_max(P))) <= P(chi2_2 > k^2) = exp(-k^2 / 2), so k = sqrt(-2 ln p).
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/signals.h"
#include "vision/observer.h"

namespace heli::vision {

/// vision/vision.yaml, `integrity`.
struct IntegrityParams {
  double alert_limit_m{0.91};  ///< horizontal alert limit: ADS-33E's desired hover box [m]
  /// Probability per estimate that the error exceeds the HPL undetected; split equally between
  /// the fault-free case and the three kinds of fault, and within a kind over its hypotheses.
  double integrity_risk{1e-7};
  double false_alarm_probability{1e-5};  ///< of each separation test, per estimate
  /// Prior probability per estimate: a feature wrongly matched (past the innovation gate and
  /// the correlation tests); an image half's features moving together; the scene moving.
  double feature_fault_probability{1e-4};
  double region_fault_probability{1e-4};
  /// ... a feature wrongly matched whose match the photometric monitor found unstable
  /// (vision/photometric.h): it is used, its hypothesis bounded as the more likely one.
  double unstable_feature_fault_probability{1e-2};
  double scene_fault_probability{1e-3};
  int region_min_features{2};  ///< an image half with fewer is covered by the single-feature tests
  /// The inertial solution starts from the newest tracked estimate at least this old.
  double inertial_window_s{1.0};
  double inertial_reference_max_s{3.0};  ///< a reference older than this (a long outage) is not used
  /// The scene counts as rigid when no feature or image half was excluded for this long (the
  /// accelerometers' and the scene's findings arbitrated on it).
  double rigid_window_s{3.0};
  /// The hover the hold is engaged in: its velocity known this well (the first reference's;
  /// a scenario starts in a trimmed hover, at rest).
  double engage_velocity_sigma_mps{0.05};
  /// The accelerometers' horizontal error as the inertial solution sees it: a constant (bias
  /// and the AHRS's tilt bias times g, 1-sigma) and white noise.
  double accel_bias_sigma_mps2{0.03};
  double accel_noise{0.01};  ///< [m/s^2/sqrt(Hz)]

  template <class V>
  void Visit(V& v) {
    v("alert_limit_m", alert_limit_m); v("integrity_risk", integrity_risk);
    v("false_alarm_probability", false_alarm_probability);
    v("feature_fault_probability", feature_fault_probability);
    v("region_fault_probability", region_fault_probability);
    v("scene_fault_probability", scene_fault_probability); v("region_min_features", region_min_features);
    v("unstable_feature_fault_probability", unstable_feature_fault_probability);
    v("inertial_window_s", inertial_window_s); v("inertial_reference_max_s", inertial_reference_max_s);
    v("rigid_window_s", rigid_window_s); v("engage_velocity_sigma_mps", engage_velocity_sigma_mps);
    v("accel_bias_sigma_mps2", accel_bias_sigma_mps2); v("accel_noise", accel_noise);
  }
  std::vector<std::string> Validate() const;
};

/// sqrt(-2 ln p): the multiple of a 2-D error's larger axis exceeded with probability <= p.
double AxisMultiple(double p);
/// The larger eigenvalue's square root of a 2 x 2 covariance.
double MajorSigma(const Eigen::Matrix2d& p);

/// One separation: the full solution's from a sub-solution, tested and bounded.
struct Separation {
  double statistic{0};  ///< s' S^-1 s (2 dof)
  bool found{false};    ///< beyond the test
  double bound_m{0};    ///< the HPL this hypothesis asks for
};

/// Tests the separation `s` (covariance `s_cov`) of a sub-solution whose own covariance is
/// `sub_cov`; `k_md`: the missed detection's axis multiple.
Separation Separate(const Eigen::Vector2d& s, const Eigen::Matrix2d& s_cov, const Eigen::Matrix2d& sub_cov,
                    double false_alarm_probability, double k_md);

/// The snapshot check of one cycle's accepted features, before they update the estimate.
struct SnapshotCheck {
  std::vector<size_t> excluded;  ///< measurements found faulty: left out of the update
  std::uint32_t reasons{0};      ///< kIntegrityFeatureExcluded, kIntegrityRegionExcluded
  double hpl_m{0};               ///< the largest hypothesis bound over what is kept
};

/// Solution separation over one feature at a time and over each image half, with one round of
/// exclusion (the hypothesis most beyond its test); `unstable`: per measurement, its match
/// photometrically unstable (its prior the higher; empty: none); `image_centre_px`: where the halves meet;
/// `map_cov`: the estimate's error from its map, common to every sub-solution (it widens their
/// bounds, not their separations).
SnapshotCheck CheckSnapshot(const Observer& observer, const std::vector<FeatureMeasurement>& measurements,
                            const std::vector<bool>& unstable, const Eigen::Vector2d& image_centre_px,
                            const Eigen::Matrix2d& map_cov, const IntegrityParams& params);

/// The estimate's integrity at a vision cycle.
struct IntegrityFinding {
  double hpl_m{0};
  Integrity status{Integrity::kUnusable};
  std::uint32_t reasons{0};  ///< IntegrityReason bits
};

/// The status the reasons and the HPL give (an HPL beyond the alert limit adds its reason):
/// unusable on a moving scene, no position, or the alert limit; degraded on any other reason.
Integrity StatusOf(std::uint32_t& reasons, double hpl_m, double alert_limit_m);

/// The moving target's relative fix (vision/target_tracker.h), checked before it updates the
/// relative filter. Two hypotheses share the risk: fault-free, and the fix a wrong detection
/// (another dark spot in the search window, past the mask's score and contrast tests), whose
/// sub-solution is the prediction the fix would update. `systematic`: the fix's error common
/// to every fix (the attitude reference's tilt bias, the height, the heading), which the
/// filter does not average down.
struct TargetFixCheck {
  Separation wrong_detection;
  double hpl_m{0};  ///< the larger of the fault-free bound and the hypothesis's
};
TargetFixCheck CheckTargetFix(const Eigen::Vector2d& shift_ne, const Eigen::Matrix2d& p_predicted,
                              const Eigen::Matrix2d& p_updated, const Eigen::Matrix2d& systematic,
                              double fault_probability, const IntegrityParams& params);
/// The fault-free bound of the relative position alone (a field without a fix: coasting).
double TargetFaultFreeHpl(const Eigen::Matrix2d& p_position, const Eigen::Matrix2d& systematic,
                          const IntegrityParams& params);

/// The accelerometers' integrals over an interval: the velocity change and the position change
/// from rest [m/s, m].
struct InertialIntegral {
  Eigen::Vector2d dv_ne{Eigen::Vector2d::Zero()};
  Eigen::Vector2d dp_ne{Eigen::Vector2d::Zero()};
};

/// The inertial solution and the verdict of each cycle.
///
/// The inertial solution at t starts from a tracked estimate's position at b, at least a window
/// before t, with a velocity at b that does not come from the features' velocity (the seed
/// observer's is a constant-velocity filter's, 0.19 m/s 1-sigma in hover): from two tracked
/// positions a window apart and the accelerometers between them, v(b) = (p(b) - p(a) -
/// D(a, b)) / (b - a) + A(a, b); or, in the first seconds, from the engaged hover's and the
/// accelerometers since. It is then coasted on the accelerometers alone. The separation is a
/// second difference of positions: the map's slow errors, common to all three, cancel; a scene
/// that starts to move, or moves otherwise than the IMU says, does not.
class IntegrityMonitor {
 public:
  /// `imu_gap_ms`: samples further apart break the inertial solution (the aiding monitor's).
  IntegrityMonitor(const IntegrityParams& params, double imu_gap_ms);

  void OnImu(const ImuSample& s);
  void OnAhrs(const AhrsSample& s);
  /// A cycle's estimate after its update (`x`, `p`: the filter's, relative to its map;
  /// `map_cov`: the map's own error; `status`), its snapshot check, and whether the
  /// accelerometers may be trusted (not found biased).
  IntegrityFinding Judge(TimeUs t_us, const StateVector& x, const StateMatrix& p, const Eigen::Matrix2d& map_cov,
                         NavStatus status, const SnapshotCheck& snapshot, bool accelerometers_trusted);
  /// Whether the scene is found moving at t_us, and not as one rigid body (a feature or an image
  /// half left out within rigid_window_s: water, a boat rocking on it). The estimate's
  /// differences from the inertial sensors and the AHRS heading are then the scene's, not
  /// theirs: their monitors do not judge them by it.
  bool SceneMovesAmongItself(TimeUs t_us) const;

 private:
  /// A tracked estimate's horizontal position, its filter's covariance and its map's.
  struct Fix {
    TimeUs t_us;
    Eigen::Vector2d p_ne;
    Eigen::Matrix2d p;
    Eigen::Matrix2d map_cov;
  };
  /// Where the inertial solution starts: position and velocity at t_us, their joint covariance
  /// (north, east, their rates), and the velocity's error per unit of a constant acceleration
  /// error [s].
  struct Reference {
    TimeUs t_us;
    Eigen::Vector4d x;
    Eigen::Matrix4d p;
    double velocity_bias_s{0};
    /// The map's error at t_us: the inertial solution carries it (the separation does not: the
    /// estimate stands on the same map).
    Eigen::Matrix2d map_cov{Eigen::Matrix2d::Zero()};
  };
  struct Acceleration {
    TimeUs t_us;
    Eigen::Vector2d a_ne;  ///< [m/s^2]
  };
  /// The integrals over (t0, t1]; none across a gap in the samples or before they cover t0.
  std::optional<InertialIntegral> Integrate(TimeUs t0_us, TimeUs t1_us) const;
  /// The inertial solution's position at t_us from `r` and its covariance; none across a gap.
  std::optional<std::pair<Eigen::Vector2d, Eigen::Matrix2d>> Coast(const Reference& r, TimeUs t_us) const;
  /// The reference a window back from t_us, built from the fixes (none: too old, a gap).
  std::optional<Reference> WindowReference(TimeUs t_us) const;
  /// The estimate's separation from the inertial solution from `r`; none across a gap.
  std::optional<Separation> SeparationFrom(const Reference& r, TimeUs t_us, const Eigen::Vector2d& p_ne,
                                           const Eigen::Matrix2d& p_cov) const;
  /// The scene-moving hypothesis at a tracked estimate: its bound into f.hpl_m, the latch kept
  /// or cleared, and whether the check could be made into f.reasons.
  void JudgeScene(TimeUs t_us, const Eigen::Vector2d& p_ne, const Eigen::Matrix2d& p_cov, bool accelerometers_trusted,
                  IntegrityFinding& f);
  /// The newest fix at or before t_us (the oldest if none is).
  const Fix* FixAtOrBefore(TimeUs t_us) const;
  void Record(TimeUs t_us, const StateVector& x, const StateMatrix& p, const Eigen::Matrix2d& map_cov);

  IntegrityParams p_;
  TimeUs max_gap_us_;
  std::optional<Fix> engaged_;  ///< the first estimate's: the hover the hold is engaged in
  std::deque<Fix> fixes_;       ///< tracked estimates', over the references' span
  std::optional<Reference> latched_;  ///< the reference from before the scene was found moving
  std::optional<TimeUs> last_exclusion_us_;  ///< the snapshot check's last (the scene not rigid)
  std::deque<Acceleration> accel_;
  AhrsSample tilt_;
  double psi_{0};  ///< the estimate's heading, turning the specific force
};

}  // namespace heli::vision
