#pragma once
// Sea states by name (world/sea.yaml): a table of significant height and peak period with its
// source, and the spectrum's defaults; and boats' seakeeping by name (world/boats.yaml).
#include <optional>
#include <string>
#include <vector>

#include "world/boat_motion.h"
#include "world/sea_surface.h"
#include "world/trajectory.h"
#include "world/wave_spectrum.h"

namespace heli::world {

/// One row of the table.
struct SeaStateRow {
  std::string name;
  double significant_height_m{0};
  double peak_period_s{0};

  template <class V>
  void Visit(V& v) { v("name", name); v("significant_height_m", significant_height_m); v("peak_period_s", peak_period_s); }
  std::vector<std::string> Validate() const;
};

/// world/sea.yaml: the spectrum's defaults and the named sea states.
struct SeaStateTable {
  std::string source;
  SeaSpectrumParams spectrum;      ///< shape and summation; Hs and Tp come from a row
  std::vector<SeaStateRow> states;

  template <class V>
  void Visit(V& v) { v("source", source); v("spectrum", spectrum); v("states", states); }
  std::vector<std::string> Validate() const;

  /// The spectrum of the state named `name` (nullopt when there is none).
  std::optional<SeaSpectrumParams> Spectrum(const std::string& name) const;
};

/// A boat of world/boats.yaml.
struct BoatEntry {
  std::string name;
  std::string description;
  BoatSeakeepingParams seakeeping;

  template <class V>
  void Visit(V& v) { v("name", name); v("description", description); v("seakeeping", seakeeping); }
  std::vector<std::string> Validate() const;
};

/// The deck motion a helicopter may operate within (RMS over a record).
struct DeckMotionLimits {
  std::string source;
  double roll_rms_deg{2.5};
  double pitch_rms_deg{1.5};
  double vertical_velocity_rms_mps{1.0};

  template <class V>
  void Visit(V& v) {
    v("source", source); v("roll_rms_deg", roll_rms_deg); v("pitch_rms_deg", pitch_rms_deg);
    v("vertical_velocity_rms_mps", vertical_velocity_rms_mps);
  }
  std::vector<std::string> Validate() const;
};

/// world/boats.yaml: the boats and the deck motion limits they are judged by.
struct BoatTable {
  DeckMotionLimits deck_limits;
  std::vector<BoatEntry> boats;

  template <class V>
  void Visit(V& v) { v("deck_limits", deck_limits); v("boats", boats); }
  std::vector<std::string> Validate() const;

  const BoatEntry* Find(const std::string& name) const;
};

/// A scene's waves: a sea state of world/sea.yaml by name, any of its figures given here instead.
/// Resolved when the scene is loaded (ResolveWaves): every figure is then set, so a run's
/// config.yaml says the sea it flew. Calm (no waves) when no state is named and no Hs given.
struct SeaWavesParams {
  std::string sea_state;  ///< a row of world/sea.yaml ("" none)
  std::optional<double> significant_height_m, peak_period_s, peak_enhancement, direction_deg, spreading_exponent,
      max_frequency_ratio;
  std::optional<int> components;

  template <class V>
  void Visit(V& v) {
    v("sea_state", sea_state); v("significant_height_m", significant_height_m); v("peak_period_s", peak_period_s);
    v("peak_enhancement", peak_enhancement); v("direction_deg", direction_deg);
    v("spreading_exponent", spreading_exponent); v("components", components);
    v("max_frequency_ratio", max_frequency_ratio);
  }
  std::vector<std::string> Validate() const;

  bool calm() const { return sea_state.empty() && !significant_height_m; }
  /// The resolved spectrum (every figure set: a ConfigError-worthy bug otherwise; Validate says so).
  SeaSpectrumParams Spectrum() const;
};

/// Fills what `waves` does not give from the table: its spectrum's shape, the named state's Hs and
/// Tp. Problems (an unknown state, a custom sea without its Tp) are returned, keyed as in `waves`.
std::vector<std::string> ResolveWaves(SeaWavesParams& waves, const SeaStateTable& table);
/// The riding boat's seakeeping from the table unless given; problems keyed as in `trajectory`.
std::vector<std::string> ResolveBoat(TrajectoryParams& trajectory, const BoatTable& table);

/// The scene's sea for a run of `seed` (calm: no components).
SeaSurface MakeSea(const SeaWavesParams& waves, std::uint64_t seed);

/// The tables from their files (a ConfigError naming the file and key for any problem).
SeaStateTable LoadSeaStateTable(const std::string& path);
BoatTable LoadBoatTable(const std::string& path);

}  // namespace heli::world
