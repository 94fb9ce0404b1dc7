#include "world/sea_state.h"

#include <cmath>
#include <set>

#include "core/config.h"

namespace heli::world {
namespace {

// A table's rows under `key`: at least one, each valid, no name twice.
template <class Row>
void RequireNamedRows(config::Problems& p, const std::string& key, const std::vector<Row>& rows) {
  p.Require(!rows.empty(), key, "must list at least one");
  std::set<std::string> names;
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string item = key + "." + std::to_string(i);
    p.Nest(item, rows[i].Validate());
    p.Require(names.insert(rows[i].name).second, item + ".name", "'" + rows[i].name + "' is named twice");
  }
}

// The names of a table's rows, for a message.
template <class Row>
std::string NamesOf(const std::vector<Row>& rows) {
  std::string names;
  for (const Row& row : rows) names += (names.empty() ? "" : ", ") + row.name;
  return names;
}

}  // namespace

std::vector<std::string> SeaStateRow::Validate() const {
  SeaSpectrumParams probe;
  probe.significant_height_m = significant_height_m;
  probe.peak_period_s = peak_period_s;
  config::Problems p;
  p.Require(!name.empty(), "name", "must not be empty");
  p.Include(probe.Validate());
  return p.Take();
}

std::vector<std::string> SeaStateTable::Validate() const {
  config::Problems p;
  p.Require(!source.empty(), "source", "must name where the table's figures come from");
  p.Nest("spectrum", spectrum.Validate());
  RequireNamedRows(p, "states", states);
  return p.Take();
}

std::optional<SeaSpectrumParams> SeaStateTable::Spectrum(const std::string& name) const {
  for (const SeaStateRow& row : states) {
    if (row.name != name) continue;
    SeaSpectrumParams s = spectrum;
    s.significant_height_m = row.significant_height_m;
    s.peak_period_s = row.peak_period_s;
    return s;
  }
  return std::nullopt;
}

std::vector<std::string> BoatEntry::Validate() const {
  config::Problems p;
  p.Require(!name.empty(), "name", "must not be empty");
  p.Nest("seakeeping", seakeeping.Validate());
  return p.Take();
}

std::vector<std::string> DeckMotionLimits::Validate() const {
  config::Problems p;
  p.Require(!source.empty(), "source", "must name where the limits come from");
  p.Require(std::isfinite(roll_rms_deg) && roll_rms_deg > 0 && roll_rms_deg < 45, "roll_rms_deg", "must be in (0, 45) deg");
  p.Require(std::isfinite(pitch_rms_deg) && pitch_rms_deg > 0 && pitch_rms_deg < 45, "pitch_rms_deg",
            "must be in (0, 45) deg");
  p.Require(std::isfinite(vertical_velocity_rms_mps) && vertical_velocity_rms_mps > 0 && vertical_velocity_rms_mps < 20,
            "vertical_velocity_rms_mps", "must be in (0, 20) m/s");
  return p.Take();
}

std::vector<std::string> BoatTable::Validate() const {
  config::Problems p;
  p.Nest("deck_limits", deck_limits.Validate());
  RequireNamedRows(p, "boats", boats);
  return p.Take();
}

const BoatEntry* BoatTable::Find(const std::string& name) const {
  for (const BoatEntry& b : boats) {
    if (b.name == name) return &b;
  }
  return nullptr;
}

std::vector<std::string> SeaWavesParams::Validate() const {
  config::Problems p;
  p.Include(Spectrum().Validate());  // each figure given (the rest at harmless defaults)
  if (calm()) return p.Take();
  const bool resolved = significant_height_m && peak_period_s && peak_enhancement && direction_deg &&
                        spreading_exponent && components && max_frequency_ratio;
  p.Require(resolved, "sea_state",
            "must name a sea state of world/sea.yaml, or significant_height_m and peak_period_s be given (the "
            "rest is filled from the table when the scene is loaded)");
  return p.Take();
}

SeaSpectrumParams SeaWavesParams::Spectrum() const {
  SeaSpectrumParams s;
  s.significant_height_m = significant_height_m.value_or(0.0);
  s.peak_period_s = peak_period_s.value_or(s.peak_period_s);
  s.peak_enhancement = peak_enhancement.value_or(s.peak_enhancement);
  s.direction_deg = direction_deg.value_or(s.direction_deg);
  s.spreading_exponent = spreading_exponent.value_or(s.spreading_exponent);
  s.components = components.value_or(s.components);
  s.max_frequency_ratio = max_frequency_ratio.value_or(s.max_frequency_ratio);
  return s;
}

std::vector<std::string> ResolveWaves(SeaWavesParams& w, const SeaStateTable& table) {
  config::Problems p;
  if (w.calm()) return p.Take();
  SeaSpectrumParams base = table.spectrum;
  if (!w.sea_state.empty()) {
    const std::optional<SeaSpectrumParams> named = table.Spectrum(w.sea_state);
    p.Require(named.has_value(), "sea_state",
              "'" + w.sea_state + "' is not a sea state of world/sea.yaml (" + NamesOf(table.states) + ")");
    if (named) base = *named;
  } else {
    p.Require(w.peak_period_s.has_value(), "peak_period_s", "a sea given by its significant_height_m needs its peak_period_s");
  }
  if (!w.significant_height_m) w.significant_height_m = base.significant_height_m;
  if (!w.peak_period_s) w.peak_period_s = base.peak_period_s;
  if (!w.peak_enhancement) w.peak_enhancement = base.peak_enhancement;
  if (!w.direction_deg) w.direction_deg = base.direction_deg;
  if (!w.spreading_exponent) w.spreading_exponent = base.spreading_exponent;
  if (!w.components) w.components = base.components;
  if (!w.max_frequency_ratio) w.max_frequency_ratio = base.max_frequency_ratio;
  return p.Take();
}

std::vector<std::string> ResolveBoat(TrajectoryParams& trajectory, const BoatTable& table) {
  config::Problems p;
  if (trajectory.boat.empty() || trajectory.seakeeping) return p.Take();
  const BoatEntry* boat = table.Find(trajectory.boat);
  p.Require(boat != nullptr, "boat",
            "'" + trajectory.boat + "' is not a boat of world/boats.yaml (" + NamesOf(table.boats) + ")");
  if (boat) trajectory.seakeeping = boat->seakeeping;
  return p.Take();
}

SeaSurface MakeSea(const SeaWavesParams& waves, std::uint64_t seed) {
  if (waves.calm()) return SeaSurface();
  return SeaSurface(waves.Spectrum(), seed);
}

SeaStateTable LoadSeaStateTable(const std::string& path) {
  SeaStateTable t;
  config::Load(config::Document::Load(path), t);
  return t;
}

BoatTable LoadBoatTable(const std::string& path) {
  BoatTable t;
  config::Load(config::Document::Load(path), t);
  return t;
}

}  // namespace heli::world
