#pragma once
// Photometric stability of a tracked feature: each match's correlation peak, and its margin
// over the second peak, against the feature's own history. A template that is partly covered
// (a vehicle, the image's edge), crossed by a shadow, or lit by a glint still correlates above
// the tracker's fixed floor (tracking.min_peak) while its peak falls well below what that
// feature usually gives; a repeated texture coming into its window narrows the margin over the
// second peak before the fixed ambiguity test (tracking.max_second_peak_ratio) trips. Such a
// match may be pulled off the feature, or may not: on scenarios it was found mostly as an
// image cover crept over a template, its innovations no larger than the others', and leaving
// it out made the estimate worse. So it is used, and the integrity monitor bounds its wrong-
// match hypothesis with a higher prior (integrity.unstable_feature_fault_probability): a
// larger protection level, and the estimate degraded (IntegrityReason kIntegrityPhotometric)
// unless the snapshot check excludes it. Each feature is its own reference because the peak
// depends on its texture: 0.99 on a sharp corner, 0.9 on a soft one.
#include <string>
#include <vector>

namespace heli::vision {

/// vision/vision.yaml, `photometric`.
struct PhotometricParams {
  /// The history: exponentially weighted, its memory this many matches (the plain mean over
  /// the first ones); a feature is judged once it has this many.
  double memory_cycles{20};
  int min_matches{5};
  /// A match is unstable when its peak is below the history's mean by this many of its
  /// standard deviations and by at least `peak_drop_min`, or its margin over the second peak is
  /// below the margin's mean likewise.
  double peak_drop_sigmas{5};
  double peak_drop_min{0.04};
  double margin_drop_sigmas{8};
  double margin_drop_min{0.08};

  template <class V>
  void Visit(V& v) {
    v("memory_cycles", memory_cycles); v("min_matches", min_matches); v("peak_drop_sigmas", peak_drop_sigmas);
    v("peak_drop_min", peak_drop_min); v("margin_drop_sigmas", margin_drop_sigmas);
    v("margin_drop_min", margin_drop_min);
  }
  std::vector<std::string> Validate() const;
};

/// One feature's correlation history, of its stable matches only: a lasting change stays
/// found (its matches bounded as the likelier wrong ones) until the feature is dropped.
class PeakHistory {
 public:
  /// Whether a match (`second_peak` < -0.5: no other local maximum) is unlike the history.
  bool Unstable(const PhotometricParams& p, double peak, double second_peak) const;
  /// A stable match joins the history.
  void Add(const PhotometricParams& p, double peak, double second_peak);

 private:
  /// An exponentially weighted mean and variance.
  struct Moments {
    int n{0};
    double mean{0}, variance{0};
    void Add(double x, double memory);
    bool Below(double x, double sigmas, double min_drop) const;
  };
  Moments peak_, margin_;
};

}  // namespace heli::vision
