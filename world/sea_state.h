#pragma once
// Sea states by name (world/sea.yaml): a table of significant height and peak period with its
// source, and the spectrum's defaults; and boats' seakeeping by name (world/boats.yaml).
#include <optional>
#include <string>
#include <vector>

#include "world/boat_motion.h"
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

/// The tables from their files (a ConfigError naming the file and key for any problem).
SeaStateTable LoadSeaStateTable(const std::string& path);
BoatTable LoadBoatTable(const std::string& path);

}  // namespace heli::world
