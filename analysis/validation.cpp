#include "analysis/validation.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "analysis/plant_tools.h"
#include "core/config.h"
#include "core/rotation.h"
#include "hil/run_config.h"
#include "sim/atmosphere.h"
#include "sim/trim.h"

namespace heli::analysis {
namespace {

namespace fs = std::filesystem;

// Oscillatory: damping ratio below this. Helisim's hover heave and yaw subsidences have
// coalesced into a pair of zeta 0.9999, which is two subsidences in kind.
constexpr double kOscillatoryDampingRatio = 0.99;
constexpr const char* kLoadRowNames[6] = {"X", "Z", "M", "Y", "L", "N"};
constexpr const char* kColumnNames[12] = {"u", "w", "q", "theta", "v", "p", "phi", "r",
                                          "theta0", "theta1s", "theta1c", "theta0T"};

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError({path.string() + ": cannot be read"});
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw config::ConfigError({path.string() + ": " + e.what()});
  }
}

template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols> MatrixAt(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array() || j.size() != Rows) throw config::ConfigError({where + ": expected " + std::to_string(Rows) + " rows"});
  Eigen::Matrix<double, Rows, Cols> m;
  for (int i = 0; i < Rows; ++i) {
    if (!j[i].is_array() || j[i].size() != Cols) {
      throw config::ConfigError({where + "." + std::to_string(i) + ": expected " + std::to_string(Cols) + " numbers"});
    }
    for (int k = 0; k < Cols; ++k) {
      if (!j[i][k].is_number()) {
        throw config::ConfigError({where + "." + std::to_string(i) + "." + std::to_string(k) + ": expected a number"});
      }
      m(i, k) = j[i][k].get<double>();
    }
  }
  return m;
}

bool Oscillatory(std::complex<double> e) {
  const double magnitude = std::abs(e);
  return magnitude > 0 && -e.real() / magnitude < kOscillatoryDampingRatio;
}

// The modes of an eigenvalue set: an oscillatory pair once (its upper member), the rest each on
// its own; zero roots (heading) left out.
std::vector<std::complex<double>> Modes(const std::vector<std::complex<double>>& eigenvalues) {
  std::vector<std::complex<double>> modes;
  for (const auto& e : eigenvalues) {
    if (std::abs(e) < 1e-9) continue;
    if (Oscillatory(e) && e.imag() < 0) continue;
    modes.push_back(e);
  }
  return modes;
}

}  // namespace

std::string DerivativeName(int load_row, int column) {
  return std::string(kLoadRowNames[load_row]) + "_" + kColumnNames[column];
}

double ModelDerivative(const Eigen::Matrix<double, 8, 8>& a, const Eigen::Matrix<double, 8, 4>& b, int load_row,
                       int column) {
  const int row = kLoadRows[load_row];
  return column < 8 ? a(row, column) : b(row, column - 8);
}

double ReferenceDerivative(const ReferenceSpeed& reference, int load_row, int column) {
  return column < 8 ? reference.a(kLoadRows[load_row], column) : reference.b(load_row, column - 8);
}

ReferenceData LoadReferenceData() {
  const fs::path folder = fs::path(hil::DataDir()) / "analysis/reference";
  const fs::path helisim_path = folder / "helisim_bo105.json";
  const nlohmann::json j = ReadJson(helisim_path);
  ReferenceData r;
  const std::string file = helisim_path.string();
  try {
    for (size_t k = 0; k < j.at("helisim").size(); ++k) {
      const nlohmann::json& s = j.at("helisim")[k];
      const std::string where = file + ": helisim." + std::to_string(k);
      r.helisim.push_back({s.at("speed_kt").get<double>(), MatrixAt<8, 8>(s.at("A"), where + ".A"),
                           MatrixAt<6, 4>(s.at("B"), where + ".B")});
    }
    for (const auto& [key, curve] : j.at("flight_test_trim").items()) {
      TrimCurve c{curve.at("speed_kt").get<std::vector<double>>(), curve.at("value").get<std::vector<double>>()};
      if (c.speed_kt.size() != c.value.size() || c.speed_kt.empty()) {
        throw config::ConfigError({file + ": flight_test_trim." + key + ": speed_kt and value differ in length"});
      }
      r.flight_test[key] = c;
    }
    for (const auto& [key, value] : j.at("second_reference_hover").items()) {
      if (value.is_number()) r.second_reference_hover[key] = value.get<double>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw config::ConfigError({file + ": " + e.what()});
  }
  for (const char* judged : {"collective_deg", "pitch_deg"}) {
    if (!r.flight_test.count(judged)) throw config::ConfigError({file + ": flight_test_trim." + judged + ": missing"});
  }
  const fs::path differences_path = folder / "differences.json";
  const std::string differences_file = differences_path.string();
  const nlohmann::json d = ReadJson(differences_path);
  for (const auto& [key, value] : d.items()) {
    if (key.rfind("_", 0) == 0) continue;  // "_about": the file's own note
    if (!value.is_object() || !value.contains("model") || !value["model"].is_number() || !value.contains("reason") ||
        !value["reason"].is_string()) {
      throw config::ConfigError({differences_file + ": " + key + ": expected {model: number, reason: text}"});
    }
    r.differences[key] = {value["model"].get<double>(), value["reason"].get<std::string>()};
  }
  return r;
}

std::vector<std::pair<std::string, std::complex<double>>> NameModes(const std::vector<std::complex<double>>& eigenvalues,
                                                                    bool hover) {
  std::vector<std::complex<double>> real, oscillatory;
  for (const auto& m : Modes(eigenvalues)) (Oscillatory(m) ? oscillatory : real).push_back(m);
  // Fastest first: real by real part, oscillatory by frequency.
  std::sort(real.begin(), real.end(), [](auto x, auto y) { return x.real() < y.real(); });
  std::sort(oscillatory.begin(), oscillatory.end(), [](auto x, auto y) { return x.imag() > y.imag(); });
  std::vector<std::pair<std::string, std::complex<double>>> named;
  const char* real_names_hover[] = {"roll subsidence", "pitch subsidence", "heave subsidence", "yaw subsidence"};
  const char* real_names_flight[] = {"roll subsidence", "pitch subsidence", "heave subsidence", "spiral"};
  for (size_t i = 0; i < real.size(); ++i) {
    named.push_back({i < 4 ? (hover ? real_names_hover : real_names_flight)[i] : "real mode " + std::to_string(i + 1), real[i]});
  }
  if (hover) {
    // Both hover phugoids oscillate at about the same frequency: told apart by their stability.
    std::sort(oscillatory.begin(), oscillatory.end(), [](auto x, auto y) { return x.real() < y.real(); });
    const char* names[] = {"lateral phugoid", "longitudinal phugoid"};
    for (size_t i = 0; i < oscillatory.size(); ++i) {
      named.push_back({i < 2 ? names[i] : "oscillation " + std::to_string(i + 1), oscillatory[i]});
    }
  } else {
    const char* names[] = {"Dutch roll", "phugoid"};
    for (size_t i = 0; i < oscillatory.size(); ++i) {
      named.push_back({i < 2 ? names[i] : "oscillation " + std::to_string(i + 1), oscillatory[i]});
    }
  }
  return named;
}

std::vector<ModeComparison> CompareModes(const std::vector<std::complex<double>>& model,
                                         const std::vector<std::pair<std::string, std::complex<double>>>& reference,
                                         bool hover) {
  // Candidates: the model's modes, an oscillatory pair by its upper member; a coalesced or
  // real pair may stand for two reference subsidences, so real-kind roots are listed each.
  const std::vector<std::complex<double>> candidates = Modes(model);
  std::vector<ModeComparison> out(reference.size());
  std::vector<bool> used_ref(reference.size(), false), used_model(candidates.size(), false);
  // Closest pairs first, by the error relative to the reference's magnitude.
  for (size_t n = 0; n < std::min(reference.size(), candidates.size()); ++n) {
    double best = std::numeric_limits<double>::infinity();
    size_t bi = 0, bj = 0;
    for (size_t i = 0; i < reference.size(); ++i) {
      if (used_ref[i]) continue;
      for (size_t j = 0; j < candidates.size(); ++j) {
        if (used_model[j]) continue;
        const double error = std::abs(candidates[j] - reference[i].second) / std::abs(reference[i].second);
        if (error < best) best = error, bi = i, bj = j;
      }
    }
    if (!std::isfinite(best)) break;  // what is left matches nothing (not finite): unmatched
    used_ref[bi] = used_model[bj] = true;
    ModeComparison& c = out[bi];
    c.model = candidates[bj];
    c.error = best;
  }
  for (size_t i = 0; i < reference.size(); ++i) {
    ModeComparison& c = out[i];
    c.mode = reference[i].first;
    c.reference = reference[i].second;
    c.oscillatory_reference = Oscillatory(c.reference);
    c.bounded = hover || c.mode == "roll subsidence" || c.mode == "pitch subsidence" || c.mode == "Dutch roll";
    if (!used_ref[i]) {  // no model mode left for it
      c.model = std::complex<double>(std::nan(""), std::nan(""));
      c.error = std::numeric_limits<double>::infinity();
      continue;
    }
    c.oscillatory_model = Oscillatory(c.model);
    // Unstable where the reference is stable: a divergence or a growing oscillation.
    const bool unstable = c.model.real() > 0 && c.reference.real() <= 0;
    c.pass = c.oscillatory_model == c.oscillatory_reference && !unstable && (!c.bounded || c.error <= kModeBound);
  }
  // A model mode left over that grows (or is not finite) is an instability the reference lacks.
  for (size_t j = 0; j < candidates.size(); ++j) {
    if (used_model[j] || candidates[j].real() <= 0) continue;
    ModeComparison c;
    c.mode = "unmatched model mode";
    c.model = candidates[j];
    c.reference = std::complex<double>(std::nan(""), std::nan(""));
    c.error = std::numeric_limits<double>::infinity();
    c.oscillatory_model = Oscillatory(c.model);
    out.push_back(c);
  }
  return out;
}

bool SpeedComparison::ModesPass() const {
  if (!trimmed) return false;
  return std::all_of(modes.begin(), modes.end(), [](const ModeComparison& m) { return m.pass; });
}

bool SpeedComparison::DerivativesPass() const {
  return stale_reasons.empty() && std::all_of(derivatives.begin(), derivatives.end(), [](const DerivativeComparison& d) {
           return !d.significant || d.within || d.explained;
         });
}

bool Validation::Pass() const {
  for (const SpeedComparison& s : speeds) {
    if (!s.ModesPass()) return false;
    if (s.speed_kt == 0 && !s.DerivativesPass()) return false;
  }
  return std::all_of(trims.begin(), trims.end(), [](const TrimComparison& t) { return t.pass; });
}

namespace {

std::vector<DerivativeComparison> CompareDerivatives(const sim::LinearModel& model, const sim::PartShares& parts,
                                                     const ReferenceSpeed& ref) {
  std::vector<DerivativeComparison> out;
  for (int i = 0; i < 6; ++i) {
    for (int c = 0; c < 12; ++c) {
      const bool state = c < 8;
      DerivativeComparison d;
      d.name = DerivativeName(i, c);
      d.model = ModelDerivative(model.a, model.b, i, c);
      d.reference = ReferenceDerivative(ref, i, c);
      d.error = d.reference != 0 ? std::abs(d.model - d.reference) / std::abs(d.reference)
                                 : std::numeric_limits<double>::infinity();
      d.significant = std::abs(d.reference) > (state ? kSignificantA : kSignificantB);
      d.within = d.error <= kDerivativeBound;
      for (int k = 0; k < sim::kParts; ++k) d.parts[k] = ModelDerivative(parts.a[k], parts.b[k], i, c);
      d.parts[sim::kParts] = state ? parts.a_rest(kLoadRows[i], c) : 0.0;
      out.push_back(d);
    }
  }
  return out;
}

// Hover: each significant entry outside its bound takes its reason, which holds while the model
// stays within the bound of the value it was given for; a reason for an entry inside its bound
// (or not judged) is stale.
void Explain(const std::map<std::string, Difference>& differences, SpeedComparison& s) {
  for (const auto& [name, difference] : differences) {
    const auto d = std::find_if(s.derivatives.begin(), s.derivatives.end(),
                                [&](const DerivativeComparison& x) { return x.name == name; });
    if (d == s.derivatives.end() || !d->significant || d->within) {
      s.stale_reasons.push_back(name);
      continue;
    }
    d->reason = difference.reason;
    d->explained_model = difference.model;
    d->explained = std::abs(d->model - difference.model) <= kDerivativeBound * std::abs(difference.model);
  }
}

// The flight test's value at `speed_kt` (linear between its points; its first point below).
double FlightTestAt(const TrimCurve& c, double speed_kt) {
  if (speed_kt <= c.speed_kt.front()) return c.value.front();
  for (size_t i = 1; i < c.speed_kt.size(); ++i) {
    if (speed_kt <= c.speed_kt[i]) {
      const double f = (speed_kt - c.speed_kt[i - 1]) / (c.speed_kt[i] - c.speed_kt[i - 1]);
      return c.value[i - 1] + f * (c.value[i] - c.value[i - 1]);
    }
  }
  return c.value.back();
}

}  // namespace

Validation Validate(const sim::PlantParams& loaded, const ReferenceData& reference) {
  const sim::PlantParams params = sim::ReferredToCg(loaded);
  // The reference's condition: ISA sea level, whatever the plant file's ground elevation.
  const double rho = sim::IsaDensity(0.0);
  Validation v;
  for (const ReferenceSpeed& ref : reference.helisim) {
    SpeedComparison s;
    s.speed_kt = ref.speed_kt;
    s.reference_eigenvalues = sim::SortedEigenvalues(ref.a);
    const bool hover = ref.speed_kt == 0;
    try {
      const sim::TrimResult trim = sim::TrimFlight(params, rho, ref.speed_kt * kMpsPerKt);
      const sim::LinearModel model = sim::LinearizeTrim(params, trim, rho);
      s.trimmed = true;
      s.model_eigenvalues = model.eigenvalues;
      s.modes = CompareModes(model.eigenvalues, NameModes(s.reference_eigenvalues, hover), hover);
      s.derivatives = CompareDerivatives(model, sim::LinearizeParts(params, trim, rho), ref);
      if (hover) Explain(reference.differences, s);
      if (hover) {
        const sim::BladePitch pitch = sim::MixControls(params.mixing, trim.servo);
        const double hover_kt = 0.0;
        const struct {
          const char* key;
          double model;
        } checks[] = {{"collective_deg", Deg(pitch.theta0)}, {"pitch_deg", Deg(trim.theta)}};
        for (const auto& c : checks) {
          const auto curve = reference.flight_test.find(c.key);
          if (curve == reference.flight_test.end()) continue;
          const double ft = FlightTestAt(curve->second, hover_kt);
          v.trims.push_back({c.key, hover_kt, c.model, ft, kHoverTrimBoundDeg, std::abs(c.model - ft) <= kHoverTrimBoundDeg});
        }
      }
    } catch (const sim::TrimError& e) {
      s.trim_error = e.what();
    }
    v.speeds.push_back(std::move(s));
  }
  return v;
}

}  // namespace heli::analysis
