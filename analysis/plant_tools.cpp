#include "analysis/plant_tools.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <filesystem>
#include <optional>

#include "analysis/validation.h"
#include "core/config.h"
#include "core/rotation.h"
#include "report/plot.h"
#include "hil/run_config.h"
#include "hil/telemetry.h"
#include "sim/atmosphere.h"
#include "sim/linearize.h"
#include "sim/trim.h"

namespace heli::analysis {

using hil::DataDir;
using report::Series;
using report::WritePng;
using hil::WriteTextFile;
namespace {

constexpr double kMaxSpeedKt = 140.0;  // the published data's last speed (mu 0.33, below the BO 105's 145 kt VNE)

// The flight condition of the options at `speed_kt`; the CG height for the ground effect out of
// it unless --height-agl-m is given.
sim::FlightCondition Condition(const PlantToolOptions& o, double speed_kt) {
  sim::FlightCondition c;
  c.speed_mps = speed_kt * kMpsPerKt;
  c.climb_rate_mps = o.climb_mps;
  c.sideslip_rad = Rad(o.sideslip_deg);
  c.cg_height_m = o.height_agl_m > 0 ? o.height_agl_m : sim::kOutOfGroundEffect;
  return c;
}

}  // namespace

sim::PlantParams LoadPlantFile(const std::vector<std::string>& sets) {
  const std::string path = (std::filesystem::path(DataDir()) / "sim/bo105.yaml").string();
  config::Document doc = config::Document::Load(path);
  doc.SetAll(sets);
  sim::PlantParams params;
  config::Load(doc, params);
  return params;
}

namespace {

sim::PlantParams LoadPlant(const PlantToolOptions& o) {
  sim::PlantParams params = LoadPlantFile(o.sets);
  if (o.mass_kg != 0) params.mass.mass = o.mass_kg;
  config::ThrowIfAny("--mass-kg", params.mass.Validate());
  params = sim::ReferredToCg(params);
  if (!(o.speed_kt >= 0 && o.speed_kt <= kMaxSpeedKt)) {
    // The rotor model (uniform inflow, linear lift, no stall or compressibility) holds to mu ~ 0.3.
    throw config::ConfigError({"--speed-kt " + std::to_string(o.speed_kt) + ": expected 0..140 kt (level flight)"});
  }
  std::vector<std::string> flight = Condition(o, o.speed_kt).Validate();
  for (std::string& p : flight) p = "--climb-mps/--sideslip-deg: " + p;
  config::ThrowIfAny("command line", flight);
  if (o.format != "text" && o.format != "json") {
    throw config::ConfigError({"--format " + o.format + ": expected text or json"});
  }
  return params;
}

double Density(const sim::PlantParams& params, const PlantToolOptions& o) {
  return sim::IsaDensity(params.environment.ground_elevation_m + o.altitude_m);
}

nlohmann::ordered_json TrimJson(const sim::PlantParams& params, const sim::TrimResult& t) {
  const sim::BladePitch b = sim::MixControls(params.mixing, t.servo);
  const sim::MainRotorLoads& r = t.loads.main_rotor;
  nlohmann::ordered_json j;
  j["collective_deg"] = Deg(b.theta0);
  j["lon_cyclic_deg"] = Deg(b.theta1s);
  j["lat_cyclic_deg"] = Deg(b.theta1c);
  j["tail_collective_deg"] = Deg(b.theta0_tail);
  j["pitch_deg"] = Deg(t.theta);
  j["roll_deg"] = Deg(t.phi);
  j["power_kw"] = r.torque * params.main_rotor.omega / 1000.0;
  j["tail_power_kw"] = t.loads.tail_torque * t.loads.tail_rotor_speed / 1000.0;
  j["thrust_n"] = r.thrust;
  j["tail_thrust_n"] = t.loads.tail_thrust;
  j["rotor"] = {{"inflow", r.inflow}, {"nu0", t.rotor.inflow[0]}, {"nu1c", t.rotor.inflow[1]},
                {"nu1s", t.rotor.inflow[2]}, {"coning_deg", Deg(r.beta0)}, {"beta_1c_deg", Deg(r.beta1c)},
                {"beta_1s_deg", Deg(r.beta1s)}, {"omega_rad_s", params.main_rotor.omega},
                {"engine_torque_n_m", t.loads.RotorPower(params.main_rotor.omega) / params.main_rotor.omega}};
  j["servo"] = {{"collective", t.servo[0]}, {"lon_cyclic", t.servo[1]}, {"lat_cyclic", t.servo[2]},
                {"pedal", t.servo[3]}};
  j["residual"] = t.residual_norm;
  return j;
}

template <class Matrix>
nlohmann::json Rows(const Matrix& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < m.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

int TrimCommand(const PlantToolOptions& o) {
  const sim::PlantParams params = LoadPlant(o);
  const sim::TrimResult trim = sim::TrimFlight(params, Density(params, o), Condition(o, o.speed_kt));
  const nlohmann::ordered_json j = TrimJson(params, trim);
  if (o.format == "json") {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("trim, %.0f kt, climb %.1f m/s, sideslip %.1f deg, %.0f m, %.0f kg\n", o.speed_kt, o.climb_mps,
              o.sideslip_deg, o.altitude_m, params.mass.mass);
  for (const char* key : {"collective_deg", "lon_cyclic_deg", "lat_cyclic_deg", "tail_collective_deg", "pitch_deg",
                          "roll_deg", "power_kw", "tail_power_kw"}) {
    std::printf("  %-20s %10.3f\n", key, j[key].get<double>());
  }
  return 0;
}

int TrimSweepCommand(const PlantToolOptions& o) {
  const sim::PlantParams params = LoadPlant(o);
  if (!(o.step_kt > 0) || o.to_kt < o.speed_kt || o.to_kt > kMaxSpeedKt) {
    throw config::ConfigError({"--to-kt/--step-kt: expected speed_kt <= to_kt <= 140 kt and step_kt > 0"});
  }
  static constexpr const char* kColumns[] = {"collective_deg", "lon_cyclic_deg", "lat_cyclic_deg",
                                             "tail_collective_deg", "pitch_deg", "roll_deg", "power_kw"};
  std::vector<double> speeds;
  std::vector<std::vector<double>> columns(std::size(kColumns));
  const int n = static_cast<int>(std::floor((o.to_kt - o.speed_kt) / o.step_kt + 1e-9)) + 1;
  std::string table = "speed_kt";
  for (const char* c : kColumns) table += std::string(",") + c;
  table += "\n";
  for (int i = 0; i < n; ++i) {
    const double kt = o.speed_kt + i * o.step_kt;  // derived from the index, never accumulated
    const nlohmann::ordered_json j = TrimJson(params, sim::TrimFlight(params, Density(params, o), Condition(o, kt)));
    speeds.push_back(kt);
    char line[64];
    std::snprintf(line, sizeof line, "%g", kt);
    table += line;
    for (size_t c = 0; c < std::size(kColumns); ++c) {
      columns[c].push_back(j[kColumns[c]].get<double>());
      std::snprintf(line, sizeof line, ",%.4f", columns[c].back());
      table += line;
    }
    table += "\n";
  }
  std::printf("%s", table.c_str());
  if (!o.csv.empty()) {
    WriteTextFile(o.csv, table);
  }
  if (!o.plot.empty()) {
    auto series = [&](const char* label, int c) { return Series{label, speeds, columns[c]}; };
    const std::string x = "true airspeed [kt]";
    WritePng({{"Collective and tail-rotor collective", x, "[deg]", {series("theta0", 0), series("theta0T", 3)}},
              {"Cyclic (Padfield signs)", x, "[deg]", {series("theta1s", 1), series("theta1c", 2)}},
              {"Attitude", x, "[deg]", {series("pitch", 4), series("roll", 5)}},
              {"Main-rotor power", x, "[kW]", {series("power", 6)}}},
             o.plot);
  }
  return 0;
}

namespace {

nlohmann::json EigenvaluesJson(const std::vector<std::complex<double>>& eigenvalues) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& e : eigenvalues) j.push_back({e.real(), e.imag()});
  return j;
}

void PrintMatrix(const char* name, const Eigen::MatrixXd& m) {
  std::printf("%s =\n", name);
  for (int i = 0; i < m.rows(); ++i) {
    for (int k = 0; k < m.cols(); ++k) std::printf(" %10.4g", m(i, k));
    std::printf("\n");
  }
}

void PrintEigenvalues(const std::vector<std::complex<double>>& eigenvalues) {
  std::printf("eigenvalues:\n");
  for (const auto& e : eigenvalues) std::printf("  %9.4f %+9.4fi\n", e.real(), e.imag());
}

nlohmann::ordered_json PartsJson(const sim::PartShares& shares) {
  nlohmann::ordered_json j;
  for (int k = 0; k < sim::kParts; ++k) j[sim::kPartNames[k]] = {{"A", Rows(shares.a[k])}, {"B", Rows(shares.b[k])}};
  j["gravity_and_kinematics"] = {{"A", Rows(shares.a_rest)}};
  return j;
}

// One line per derivative: the total and each part's share.
void PrintParts(const sim::LinearModel& model, const sim::PartShares& shares) {
  std::printf("\nderivatives by part (moment rows through the inertia tensor, as A's)\n%-12s %10s", "", "total");
  for (const char* name : sim::kPartNames) std::printf(" %10s", name);
  std::printf(" %10s\n", "grav+kin");
  for (int i = 0; i < 6; ++i) {
    for (int c = 0; c < 12; ++c) {
      std::printf("%-12s %10.4g", DerivativeName(i, c).c_str(), ModelDerivative(model.a, model.b, i, c));
      for (int k = 0; k < sim::kParts; ++k) std::printf(" %10.4g", ModelDerivative(shares.a[k], shares.b[k], i, c));
      std::printf(" %10.4g\n", c < 8 ? shares.a_rest(kLoadRows[i], c) : 0.0);
    }
  }
}

}  // namespace

int LinearizeCommand(const PlantToolOptions& o) {
  const sim::PlantParams params = LoadPlant(o);
  const double rho = Density(params, o);
  const sim::TrimResult trim = sim::TrimFlight(params, rho, Condition(o, o.speed_kt));
  const sim::LinearModel model = sim::LinearizeTrim(params, trim, rho);
  nlohmann::ordered_json j;
  j["speed_kt"] = o.speed_kt;
  j["states"] = {"u", "w", "q", "theta", "v", "p", "phi", "r"};
  j["controls"] = {"theta0", "theta1s", "theta1c", "theta0T"};
  j["A"] = Rows(model.a);
  j["B"] = Rows(model.b);
  j["eigenvalues"] = EigenvaluesJson(model.eigenvalues);
  std::optional<sim::FullLinearModel> full;
  if (o.full) {
    full = sim::LinearizeTrimFull(params, trim, rho);
    j["full"] = {{"states", full->states}, {"controls", {"theta0_command", "theta1s_command", "theta1c_command", "theta0T_command"}},
                 {"A", Rows(full->a)}, {"B", Rows(full->b)}, {"eigenvalues", EigenvaluesJson(full->eigenvalues)}};
  }
  std::optional<sim::PartShares> parts;
  if (o.parts) {
    parts = sim::LinearizeParts(params, trim, rho);
    j["parts"] = PartsJson(*parts);
  }
  j["trim"] = TrimJson(params, trim);
  if (o.format == "json") {
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("linearization at %.0f kt: states [u w q theta v p phi r], controls [theta0 theta1s theta1c theta0T]\n", o.speed_kt);
  PrintMatrix("A", model.a);
  PrintMatrix("B", model.b);
  PrintEigenvalues(model.eigenvalues);
  if (full) {
    std::printf("\nfull model, states:");
    for (const std::string& s : full->states) std::printf(" %s", s.c_str());
    std::printf("\ncontrols: commanded theta0 theta1s theta1c theta0T\n");
    PrintMatrix("A", full->a);
    PrintMatrix("B", full->b);
    PrintEigenvalues(full->eigenvalues);
  }
  if (parts) PrintParts(model, *parts);
  return 0;
}

}  // namespace heli::analysis
