#pragma once
// A campaign's dispersions: each names a configuration key (as `--set` does) and how its value
// is drawn for a run. A run's values come from the campaign's seed, the run's index and the
// key alone (one random stream for each), so a run is the same bits whatever the backend, the
// order or the number of workers, and adding a dispersion changes no other's values.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace heli::campaign {

/// Gaussian, cut to [low, high] where given (redrawn outside: the truncated normal).
struct NormalDraw {
  double mean{0};
  double sigma{0};
  std::optional<double> low, high;
  template <class V>
  void Visit(V& v) {
    v("mean", mean); v("sigma", sigma); v("low", low); v("high", high);
  }
  std::vector<std::string> Validate() const;
};

/// Uniform on [low, high).
struct UniformDraw {
  double low{0};
  double high{0};
  template <class V>
  void Visit(V& v) {
    v("low", low); v("high", high);
  }
  std::vector<std::string> Validate() const;
};

/// One of `values` (YAML scalars, set as written: numbers, names, files), with `weights`
/// (equal when none are given).
struct ChoiceDraw {
  std::vector<std::string> values;
  std::vector<double> weights;
  template <class V>
  void Visit(V& v) {
    v("values", values); v("weights", weights);
  }
  std::vector<std::string> Validate() const;
};

/// A number drawn by one of the distributions.
struct ScalarDraw {
  std::optional<NormalDraw> normal;
  std::optional<UniformDraw> uniform;
  template <class V>
  void Visit(V& v) {
    v("normal", normal); v("uniform", uniform);
  }
  std::vector<std::string> Validate() const;
};

/// A horizontal wind as a speed and the direction it blows from (0 north, 90 east): the NED
/// vector -speed (cos from, sin from, 0).
struct WindDraw {
  ScalarDraw speed_mps;
  ScalarDraw from_deg;
  template <class V>
  void Visit(V& v) {
    v("speed_mps", speed_mps); v("from_deg", from_deg);
  }
  std::vector<std::string> Validate() const;
};

/// One dispersed key: exactly one of the forms.
struct Dispersion {
  std::string key;  ///< a configuration path, as `--set` takes it (plant.environment.turbulence.w20_kt)
  std::optional<NormalDraw> normal;
  std::optional<UniformDraw> uniform;
  std::optional<ChoiceDraw> choice;
  std::optional<WindDraw> wind;
  template <class V>
  void Visit(V& v) {
    v("key", key); v("normal", normal); v("uniform", uniform); v("choice", choice); v("wind", wind);
  }
  std::vector<std::string> Validate() const;
};

/// A key and the value drawn for it, as YAML text (a number that reads back as the same double,
/// a chosen scalar, a wind's [n, e, d]).
struct DrawnValue {
  std::string key;
  std::string text;
  /// The `--set` override of a run: key=text.
  std::string Override() const { return key + "=" + text; }
};

/// Run `index`'s values of `dispersions` under `campaign_seed`, in their order.
std::vector<DrawnValue> DrawRun(const std::vector<Dispersion>& dispersions, std::uint64_t campaign_seed,
                                long index);

/// Run `index`'s scenario seed under `campaign_seed` (its noise streams differ from run to run).
std::uint64_t RunSeed(std::uint64_t campaign_seed, long index);

}  // namespace heli::campaign
