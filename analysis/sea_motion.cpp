#include "analysis/sea_motion.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/config.h"
#include "core/rotation.h"
#include "hil/run_config.h"
#include "world/sea_state.h"

namespace heli::analysis {
namespace {

// The RMS of a record's samples.
struct Rms {
  double sum2{0};
  int n{0};
  void Add(double x) { sum2 += x * x; ++n; }
  double Value() const { return n ? std::sqrt(sum2 / n) : 0.0; }
};

// The boat at rest at the origin, heading `heading_rad`, over `seconds`: its roll, pitch and
// heave rate RMS, and the record of the sea's elevation there.
struct Record {
  Rms roll, pitch, heave_rate, elevation;
  int up_crossings{0};
};

Record Fly(const world::SeaSurface& sea, const world::BoatSeakeepingParams& boat, double heading_rad,
           const SeaMotionOptions& o) {
  Record r;
  const world::BoatPlacement at{{0.0, 0.0}, heading_rad, {0.0, 0.0}};
  const auto samples = static_cast<long>(o.duration_s * o.sample_hz);
  double previous = 0.0;
  for (long i = 0; i < samples; ++i) {
    const double t_s = static_cast<double>(i) / o.sample_hz;
    const world::BoatMotion m = world::BoatResponse(sea, boat, at, t_s);
    const double eta = sea.Elevation(at.p_ne, t_s);
    r.roll.Add(Deg(m.roll_rad));
    r.pitch.Add(Deg(m.pitch_rad));
    r.heave_rate.Add(m.heave_rate_mps);
    r.elevation.Add(eta);
    if (i > 0 && previous < 0.0 && eta >= 0.0) ++r.up_crossings;
    previous = eta;
  }
  return r;
}

void Require(const SeaMotionOptions& o) {
  config::Problems p;
  p.Require(std::isfinite(o.duration_s) && o.duration_s >= 60 && o.duration_s <= 86400, "--duration-s",
            "must be in 60..86400 s");
  p.Require(std::isfinite(o.sample_hz) && o.sample_hz >= 2 && o.sample_hz <= 100, "--sample-hz", "must be in 2..100 Hz");
  p.Require(o.format == "text" || o.format == "json", "--format", "must be text or json");
  config::ThrowIfAny("heli-hil sea-motion", p.Take());
}

}  // namespace

std::vector<SeaMotionRow> SeaMotionTable(const SeaMotionOptions& o) {
  Require(o);
  const std::filesystem::path data(hil::DataDir());
  const world::SeaStateTable states = world::LoadSeaStateTable((data / "world" / "sea.yaml").string());
  const world::BoatTable boats = world::LoadBoatTable((data / "world" / "boats.yaml").string());
  const world::BoatEntry* boat = boats.Find(o.boat);
  if (!boat) {
    throw config::ConfigError({(data / "world" / "boats.yaml").string() + ": no boat named '" + o.boat + "' (--boat)"});
  }
  std::vector<SeaMotionRow> rows;
  for (const world::SeaStateRow& state : states.states) {
    const world::SeaSpectrumParams spectrum = *states.Spectrum(state.name);
    const world::SeaSurface sea(spectrum, o.seed);
    double m0 = 0, m2 = 0;
    for (const world::WaveComponent& c : sea.components()) {
      m0 += 0.5 * c.amplitude_m * c.amplitude_m;
      m2 += 0.5 * c.amplitude_m * c.amplitude_m * c.omega_rad_s * c.omega_rad_s;
    }
    // Beam on: the waves travel across the boat from port; head on: against its heading.
    const double waves = Rad(spectrum.direction_deg);
    const Record beam = Fly(sea, boat->seakeeping, waves - 0.5 * kPi, o);
    const Record head = Fly(sea, boat->seakeeping, waves + kPi, o);
    SeaMotionRow row;
    row.state = state.name;
    row.hs_m = spectrum.significant_height_m;
    row.tp_s = spectrum.peak_period_s;
    row.record_hs_m = 4.0 * beam.elevation.Value();
    row.record_tz_s = beam.up_crossings > 0 ? o.duration_s / beam.up_crossings : 0.0;
    row.spectrum_tz_s = m2 > 0 ? 2.0 * kPi * std::sqrt(m0 / m2) : 0.0;
    row.roll_rms_beam_deg = beam.roll.Value();
    row.roll_rms_head_deg = head.roll.Value();
    row.pitch_rms_beam_deg = beam.pitch.Value();
    row.pitch_rms_head_deg = head.pitch.Value();
    row.heave_rate_rms_beam_mps = beam.heave_rate.Value();
    row.heave_rate_rms_head_mps = head.heave_rate.Value();
    rows.push_back(row);
  }
  return rows;
}

int SeaMotionCommand(const SeaMotionOptions& o) {
  const std::vector<SeaMotionRow> rows = SeaMotionTable(o);
  const world::BoatTable boats = world::LoadBoatTable((std::filesystem::path(hil::DataDir()) / "world" / "boats.yaml").string());
  const world::DeckMotionLimits& limit = boats.deck_limits;
  if (o.format == "json") {
    nlohmann::ordered_json j;
    j["boat"] = o.boat;
    j["seed"] = o.seed;
    j["duration_s"] = o.duration_s;
    j["limits"] = {{"source", limit.source}, {"roll_rms_deg", limit.roll_rms_deg}, {"pitch_rms_deg", limit.pitch_rms_deg},
                   {"vertical_velocity_rms_mps", limit.vertical_velocity_rms_mps}};
    for (const SeaMotionRow& r : rows) {
      j["states"].push_back({{"state", r.state}, {"hs_m", r.hs_m}, {"tp_s", r.tp_s}, {"record_hs_m", r.record_hs_m},
                             {"record_tz_s", r.record_tz_s}, {"spectrum_tz_s", r.spectrum_tz_s},
                             {"roll_rms_beam_deg", r.roll_rms_beam_deg}, {"roll_rms_head_deg", r.roll_rms_head_deg},
                             {"pitch_rms_beam_deg", r.pitch_rms_beam_deg}, {"pitch_rms_head_deg", r.pitch_rms_head_deg},
                             {"heave_rate_rms_beam_mps", r.heave_rate_rms_beam_mps},
                             {"heave_rate_rms_head_mps", r.heave_rate_rms_head_mps}});
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s in the sea states of world/sea.yaml: at rest, beam on and head on to the waves; seed %llu, "
              "%.0f s records at %.0f Hz\n", o.boat.c_str(), static_cast<unsigned long long>(o.seed), o.duration_s,
              o.sample_hz);
  std::printf("limits: roll %.1f deg, pitch %.1f deg, deck vertical velocity %.1f m/s RMS (%s); * = over\n\n",
              limit.roll_rms_deg, limit.pitch_rms_deg, limit.vertical_velocity_rms_mps, limit.source.c_str());
  std::printf("%-6s %6s %6s | %9s %9s %9s | %16s | %16s | %18s\n", "state", "Hs[m]", "Tp[s]", "record Hs", "record Tz",
              "sum's Tz", "roll RMS [deg]", "pitch RMS [deg]", "heave rate [m/s]");
  std::printf("%-6s %6s %6s | %9s %9s %9s | %7s %8s | %7s %8s | %8s %9s\n", "", "", "", "[m]", "[s]", "[s]", "beam",
              "head", "beam", "head", "beam", "head");
  const auto flag = [](double value, double max) { return value > max ? '*' : ' '; };
  for (const SeaMotionRow& r : rows) {
    std::printf("%-6s %6.2f %6.1f | %9.2f %9.2f %9.2f | %6.2f%c %7.2f%c | %6.2f%c %7.2f%c | %7.2f%c %8.2f%c\n",
                r.state.c_str(), r.hs_m, r.tp_s, r.record_hs_m, r.record_tz_s, r.spectrum_tz_s, r.roll_rms_beam_deg,
                flag(r.roll_rms_beam_deg, limit.roll_rms_deg), r.roll_rms_head_deg,
                flag(r.roll_rms_head_deg, limit.roll_rms_deg), r.pitch_rms_beam_deg,
                flag(r.pitch_rms_beam_deg, limit.pitch_rms_deg), r.pitch_rms_head_deg,
                flag(r.pitch_rms_head_deg, limit.pitch_rms_deg), r.heave_rate_rms_beam_mps,
                flag(r.heave_rate_rms_beam_mps, limit.vertical_velocity_rms_mps), r.heave_rate_rms_head_mps,
                flag(r.heave_rate_rms_head_mps, limit.vertical_velocity_rms_mps));
  }
  return 0;
}

}  // namespace heli::analysis
