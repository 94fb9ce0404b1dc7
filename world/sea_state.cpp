#include "world/sea_state.h"

#include <cmath>
#include <set>

#include "core/config.h"

namespace heli::world {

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
  p.Require(!states.empty(), "states", "must list at least one sea state");
  std::set<std::string> names;
  for (size_t i = 0; i < states.size(); ++i) {
    p.Nest("states." + std::to_string(i), states[i].Validate());
    p.Require(names.insert(states[i].name).second, "states." + std::to_string(i) + ".name",
              "'" + states[i].name + "' is named twice");
  }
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
  p.Require(!boats.empty(), "boats", "must list at least one boat");
  std::set<std::string> names;
  for (size_t i = 0; i < boats.size(); ++i) {
    p.Nest("boats." + std::to_string(i), boats[i].Validate());
    p.Require(names.insert(boats[i].name).second, "boats." + std::to_string(i) + ".name",
              "'" + boats[i].name + "' is named twice");
  }
  return p.Take();
}

const BoatEntry* BoatTable::Find(const std::string& name) const {
  for (const BoatEntry& b : boats) {
    if (b.name == name) return &b;
  }
  return nullptr;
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
