#include "analysis/validation_report.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>

#include "analysis/plant_tools.h"
#include "analysis/validation.h"
#include "analysis/validation_responses.h"
#include "core/config.h"
#include "core/rotation.h"
#include "report/plot.h"
#include "report/run_report.h"
#include "hil/run_config.h"
#include "hil/telemetry.h"
#include "sim/atmosphere.h"
#include "sim/trim.h"

namespace heli::analysis {
namespace {

namespace fs = std::filesystem;
using report::Chart;
using report::Series;

constexpr double kSweepStepKt = 5.0;
constexpr double kSweepToKt = 140.0;
// The derivatives shown over speed: the ones that set the modes.
constexpr const char* kMainDerivatives[] = {"X_u", "Z_w", "M_u", "M_w", "M_q", "Y_v",
                                            "L_v", "L_p", "N_v", "N_r", "M_theta1s", "L_theta1c"};
// Trim quantities: key, title, unit.
struct TrimQuantity {
  const char* key;
  const char* title;
  const char* unit;
};
constexpr TrimQuantity kTrimQuantities[] = {{"collective_deg", "collective theta0", "deg"},
                                            {"lon_cyclic_deg", "longitudinal cyclic theta1s", "deg"},
                                            {"lat_cyclic_deg", "lateral cyclic theta1c", "deg"},
                                            {"tail_collective_deg", "tail-rotor collective theta0T", "deg"},
                                            {"pitch_deg", "pitch attitude", "deg"},
                                            {"power_kw", "main-rotor power", "kW"}};

// The model at one speed of the sweep.
struct SweepPoint {
  double speed_kt{0};
  std::map<std::string, double> trim;         ///< kTrimQuantities' keys and roll_deg
  std::map<std::string, double> derivatives;  ///< by DerivativeName
  std::vector<std::complex<double>> eigenvalues;
};

std::vector<SweepPoint> Sweep(const sim::PlantParams& loaded, std::vector<std::string>& notes) {
  const sim::PlantParams params = sim::ReferredToCg(loaded);
  const double rho = sim::IsaDensity(0.0);  // the reference's condition, as Validate
  std::vector<SweepPoint> out;
  const int n = static_cast<int>(std::lround(kSweepToKt / kSweepStepKt));
  for (int i = 0; i <= n; ++i) {
    SweepPoint s;
    s.speed_kt = i * kSweepStepKt;
    try {
      const sim::TrimResult trim = sim::TrimFlight(params, rho, s.speed_kt * kMpsPerKt);
      const sim::BladePitch b = sim::MixControls(params.mixing, trim.servo);
      s.trim = {{"collective_deg", Deg(b.theta0)},     {"lon_cyclic_deg", Deg(b.theta1s)},
                {"lat_cyclic_deg", Deg(b.theta1c)},    {"tail_collective_deg", Deg(b.theta0_tail)},
                {"pitch_deg", Deg(trim.theta)},        {"roll_deg", Deg(trim.phi)},
                {"power_kw", trim.loads.main_rotor.torque * params.main_rotor.omega / 1000.0}};
      const sim::LinearModel model = sim::LinearizeTrim(params, trim, rho);
      s.eigenvalues = model.eigenvalues;
      for (int r = 0; r < 6; ++r) {
        for (int c = 0; c < 12; ++c) s.derivatives[DerivativeName(r, c)] = ModelDerivative(model.a, model.b, r, c);
      }
      out.push_back(std::move(s));
    } catch (const sim::TrimError& e) {
      notes.push_back("no trim at " + std::to_string(static_cast<int>(s.speed_kt)) + " kt: " + e.what());
    }
  }
  return out;
}

// Helisim's trim attitude from its A matrix: the theta-dot row holds cos(Phi) on q and
// -sin(Phi) on r, the phi-dot row cos(Phi) tan(Theta) on r.
double HelisimPitchDeg(const ReferenceSpeed& r) { return Deg(std::atan2(r.a(6, 7), r.a(3, 2))); }
double HelisimRollDeg(const ReferenceSpeed& r) { return Deg(std::atan2(-r.a(3, 7), r.a(3, 2))); }

std::string Num(double v, int digits = 4) {
  if (!std::isfinite(v)) return "—";
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string Complex(std::complex<double> e) {
  if (!std::isfinite(e.real())) return "—";
  char b[64];
  if (std::abs(e.imag()) < 5e-5) std::snprintf(b, sizeof b, "%.4f", e.real());
  else std::snprintf(b, sizeof b, "%.4f ± %.4fi", e.real(), std::abs(e.imag()));
  return b;
}

std::string Percent(double e) { return std::isfinite(e) ? Num(100.0 * e, 3) + " %" : "—"; }

const char* Verdict(bool pass) { return pass ? "<b class=pass>PASS</b>" : "<b class=fail>FAIL</b>"; }

const ReferenceSpeed* ReferenceAt(const ReferenceData& ref, double kt) {
  for (const ReferenceSpeed& r : ref.helisim) {
    if (r.speed_kt == kt) return &r;
  }
  return nullptr;
}

std::optional<double> NamedReferenceDerivative(const ReferenceSpeed& r, const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    for (int c = 0; c < 12; ++c) {
      if (DerivativeName(i, c) == name) return ReferenceDerivative(r, i, c);
    }
  }
  return std::nullopt;
}

void WriteFigures(const fs::path& dir, const Validation& v, const std::vector<SweepPoint>& sweep,
                  const ReferenceData& ref, const std::vector<AxisResponse>& responses) {
  // Root locus: the model every 5 kt, Helisim at its 8 speeds; all modes, then the slow ones.
  Series model_all{"model, 0-140 kt every 5 kt", {}, {}, true}, ref_all{"Helisim, 0-140 kt every 20 kt", {}, {}, true};
  Series model_slow = model_all, ref_slow = ref_all;
  const auto add = [](Series& all, Series& slow, std::complex<double> e) {
    if (e.imag() < 0) return;
    all.x.push_back(e.real()), all.y.push_back(e.imag());
    if (e.real() > -1.2) slow.x.push_back(e.real()), slow.y.push_back(e.imag());
  };
  for (const SweepPoint& s : sweep) {
    for (const auto& e : s.eigenvalues) add(model_all, model_slow, e);
  }
  for (const SpeedComparison& s : v.speeds) {
    for (const auto& e : s.reference_eigenvalues) add(ref_all, ref_slow, e);
  }
  report::WritePng({{"Modes over speed", "real part [1/s]", "imaginary part [rad/s]", {model_all, ref_all}},
                 {"Slow modes (real part above -1.2): Dutch roll, phugoids, heave, spiral", "real part [1/s]",
                  "imaginary part [rad/s]", {model_slow, ref_slow}}},
                (dir / "root_locus.png").string(), 2, 640, 420);

  // Trim curves over the flight test (and Helisim's own attitude where its A gives it).
  std::vector<Chart> trims;
  for (const TrimQuantity& q : kTrimQuantities) {
    Series model{"model", {}, {}};
    for (const SweepPoint& s : sweep) model.x.push_back(s.speed_kt), model.y.push_back(s.trim.at(q.key));
    Chart c{q.title, "true airspeed [kt]", std::string("[") + q.unit + "]", {model}};
    const auto ft = ref.flight_test.find(q.key);
    if (ft != ref.flight_test.end()) c.series.push_back({"flight test", ft->second.speed_kt, ft->second.value, true});
    if (std::string(q.key) == "pitch_deg") {
      Series helisim{"Helisim", {}, {}, true};
      for (const ReferenceSpeed& r : ref.helisim) helisim.x.push_back(r.speed_kt), helisim.y.push_back(HelisimPitchDeg(r));
      c.series.push_back(helisim);
    }
    trims.push_back(c);
  }
  report::WritePng(trims, (dir / "trim_curves.png").string(), 3, 520, 340);

  // The main derivatives over speed.
  std::vector<Chart> derivatives;
  for (const char* name : kMainDerivatives) {
    Series model{"model", {}, {}}, helisim{"Helisim", {}, {}, true};
    for (const SweepPoint& s : sweep) model.x.push_back(s.speed_kt), model.y.push_back(s.derivatives.at(name));
    for (const ReferenceSpeed& r : ref.helisim) helisim.x.push_back(r.speed_kt), helisim.y.push_back(*NamedReferenceDerivative(r, name));
    derivatives.push_back({name, "true airspeed [kt]", "", {model, helisim}});
  }
  report::WritePng(derivatives, (dir / "derivatives.png").string(), 4, 420, 300);

  std::vector<Chart> charts;
  for (const AxisResponse& r : responses) {
    charts.push_back({Num(r.doublet_deg, 2) + " deg doublet of " + r.control + ": " + r.output, "t [s]",
                      r.output + " [" + r.unit + "]",
                      {{"nonlinear plant", r.t_s, r.nonlinear},
                       {"full linear model", r.t_s, r.full_linear},
                       {"8-state model (rotor quasi-steady)", r.t_s, r.rigid_linear}}});
  }
  report::WritePng(charts, (dir / "responses.png").string(), 2, 640, 360);
}

nlohmann::ordered_json ValidationJson(const Validation& v) {
  nlohmann::ordered_json j;
  j["pass"] = v.Pass();
  for (const SpeedComparison& s : v.speeds) {
    nlohmann::ordered_json sj;
    sj["speed_kt"] = s.speed_kt;
    sj["trimmed"] = s.trimmed;
    if (!s.trimmed) sj["trim_error"] = s.trim_error;
    sj["modes_pass"] = s.ModesPass();
    for (const ModeComparison& m : s.modes) {
      sj["modes"].push_back({{"mode", m.mode}, {"model", {m.model.real(), m.model.imag()}},
                             {"reference", {m.reference.real(), m.reference.imag()}}, {"error", m.error},
                             {"bounded", m.bounded}, {"pass", m.pass}});
    }
    for (const DerivativeComparison& d : s.derivatives) {
      nlohmann::ordered_json dj = {{"name", d.name}, {"model", d.model}, {"reference", d.reference},
                                   {"error", std::isfinite(d.error) ? nlohmann::json(d.error) : nlohmann::json(nullptr)},
                                   {"significant", d.significant}, {"within", d.within}};
      if (!d.reason.empty()) dj["reason"] = d.reason;
      sj["derivatives"].push_back(dj);
    }
    j["speeds"].push_back(sj);
  }
  for (const TrimComparison& t : v.trims) {
    j["trims"].push_back({{"quantity", t.quantity}, {"speed_kt", t.speed_kt}, {"model", t.model},
                          {"flight_test", t.flight_test}, {"bound", t.bound}, {"pass", t.pass}});
  }
  return j;
}

std::string ModesCsv(const Validation& v) {
  std::string s = "speed_kt,mode,model_re,model_im,helisim_re,helisim_im,error,bounded,pass\n";
  for (const SpeedComparison& sp : v.speeds) {
    for (const ModeComparison& m : sp.modes) {
      char line[256];
      std::snprintf(line, sizeof line, "%g,%s,%.6g,%.6g,%.6g,%.6g,%.4g,%d,%d\n", sp.speed_kt, m.mode.c_str(),
                    m.model.real(), std::abs(m.model.imag()), m.reference.real(), std::abs(m.reference.imag()),
                    m.error, m.bounded, m.pass);
      s += line;
    }
  }
  return s;
}

std::string DerivativesCsv(const Validation& v) {
  std::string s = "speed_kt,derivative,model,helisim,error,significant,within";
  for (const char* p : sim::kPartNames) s += std::string(",") + p;
  s += ",gravity_and_kinematics\n";
  for (const SpeedComparison& sp : v.speeds) {
    for (const DerivativeComparison& d : sp.derivatives) {
      char line[256];
      std::snprintf(line, sizeof line, "%g,%s,%.6g,%.6g,%.4g,%d,%d", sp.speed_kt, d.name.c_str(), d.model, d.reference,
                    d.error, d.significant, d.within);
      s += line;
      for (double p : d.parts) s.append(",").append(Num(p, 6));
      s += "\n";
    }
  }
  return s;
}

std::string ResponsesCsv(const std::vector<AxisResponse>& responses) {
  std::string s = "t_s";
  for (const AxisResponse& r : responses) {
    for (const char* model : {"nonlinear", "full_linear", "rigid_linear"}) s.append(",").append(r.control).append("_").append(r.output).append("_").append(model);
  }
  s += "\n";
  for (size_t i = 0; !responses.empty() && i < responses.front().t_s.size(); ++i) {
    s += Num(responses.front().t_s[i], 6);
    for (const AxisResponse& r : responses) {
      s.append(",").append(Num(r.nonlinear[i], 8)).append(",").append(Num(r.full_linear[i], 8)).append(",").append(Num(r.rigid_linear[i], 8));
    }
    s += "\n";
  }
  return s;
}

std::string ModesHtml(const Validation& v) {
  std::ostringstream h;
  h << "<h2>Modes</h2><p>Eigenvalues [1/s] of the 8-state linearization (rotor quasi-steady) against Helisim's, "
       "matched closest pair first. Bound: in hover every mode, at 20-140 kt the roll and pitch subsidences and the "
       "Dutch roll within 15 % (|Δλ| / |λ|); everywhere the same kind (oscillatory: damping ratio below 0.99) and no "
       "divergence the reference lacks.</p>";
  for (const SpeedComparison& s : v.speeds) {
    h << "<h3>" << Num(s.speed_kt) << " kt " << Verdict(s.ModesPass()) << "</h3>";
    if (!s.trimmed) {
      h << "<p>" << report::Escaped(s.trim_error) << "</p>";
      continue;
    }
    h << "<table><tr><th>mode</th><th>model</th><th>Helisim</th><th>error</th><th>bounded</th><th></th></tr>";
    for (const ModeComparison& m : s.modes) {
      h << "<tr><td>" << m.mode << "</td><td>" << Complex(m.model) << "</td><td>" << Complex(m.reference) << "</td><td>"
        << Percent(m.error) << "</td><td>" << (m.bounded ? "15 %" : "kind") << "</td><td>" << Verdict(m.pass)
        << "</td></tr>";
    }
    h << "</table>";
  }
  return h.str();
}

std::string HoverDerivativesHtml(const SpeedComparison& s, const ReferenceData& ref) {
  std::ostringstream h;
  h << "<h2>Hover derivatives " << Verdict(s.DerivativesPass()) << "</h2><p>Every A entry with |Helisim| > 0.05 and B "
       "entry with |Helisim| > 1 (moment rows primed, as Helisim's), with each part's share in the model. Outside 15 %: "
       "the reason (analysis/reference/differences.json) and NASA CR-3144's value where it gives one (unprimed, "
       "Ixz = 0).</p><table><tr><th>derivative</th><th>model</th><th>Helisim</th><th>error</th>";
  for (const char* p : sim::kPartNames) h << "<th>" << p << "</th>";
  h << "<th>gravity, kinematics</th><th>CR-3144</th><th>reason</th></tr>";
  for (const DerivativeComparison& d : s.derivatives) {
    if (!d.significant) continue;
    const auto second = ref.second_reference_hover.find(d.name);
    h << "<tr" << (d.within ? "" : " class=off") << "><td>" << d.name << "</td><td>" << Num(d.model) << "</td><td>"
      << Num(d.reference) << "</td><td>" << Percent(d.error) << "</td>";
    for (double p : d.parts) h << "<td>" << Num(p, 3) << "</td>";
    h << "<td>" << (second != ref.second_reference_hover.end() ? Num(second->second) : "") << "</td><td>"
      << (d.within                 ? ""
          : d.reason.empty()         ? "<b class=fail>none given</b>"
          : d.explained              ? report::Escaped(d.reason)
                                     : "<b class=fail>given for " + Num(d.explained_model) + ", the model moved:</b> " +
                                           report::Escaped(d.reason))
      << "</td></tr>";
  }
  h << "</table>";
  for (const std::string& name : s.stale_reasons) {
    h << "<p><b class=fail>stale reason</b>: differences.json explains " << name
      << ", which is now within its bound or not judged: the reason no longer applies.</p>";
  }
  return h.str();
}

std::string ForwardDerivativesHtml(const Validation& v) {
  std::ostringstream h;
  h << "<h2>Main derivatives over speed</h2><p>Model / Helisim (error); not bounded: the modes above are. "
       "<a href=derivatives.csv>derivatives.csv</a> holds every entry with each part's share.</p><table><tr><th>kt</th>";
  for (const char* n : kMainDerivatives) h << "<th>" << n << "</th>";
  h << "</tr>";
  for (const SpeedComparison& s : v.speeds) {
    if (!s.trimmed) continue;
    h << "<tr><td>" << Num(s.speed_kt) << "</td>";
    for (const char* n : kMainDerivatives) {
      for (const DerivativeComparison& d : s.derivatives) {
        if (d.name != n) continue;
        h << "<td" << (d.within ? "" : " class=off") << ">" << Num(d.model, 3) << " / " << Num(d.reference, 3) << " ("
          << Percent(d.error) << ")</td>";
      }
    }
    h << "</tr>";
  }
  h << "</table>";
  return h.str();
}

std::string TrimHtml(const Validation& v, const std::vector<SweepPoint>& sweep, const ReferenceData& ref) {
  std::ostringstream h;
  h << "<h2>Trim</h2><p>Hover, against the flight test (bound 0.5 deg):</p><table><tr><th>quantity</th><th>model</th>"
       "<th>flight test</th><th>bound</th><th></th></tr>";
  for (const TrimComparison& t : v.trims) {
    h << "<tr><td>" << t.quantity << "</td><td>" << Num(t.model) << "</td><td>" << Num(t.flight_test) << "</td><td>"
      << Num(t.bound) << "</td><td>" << Verdict(t.pass) << "</td></tr>";
  }
  h << "</table><p>Over speed (model every 20 kt; Helisim's attitude from its A matrices):</p><table><tr><th>kt</th>";
  for (const TrimQuantity& q : kTrimQuantities) h << "<th>" << q.key << "</th>";
  h << "<th>roll_deg</th><th>Helisim pitch</th><th>Helisim roll</th></tr>";
  for (const SweepPoint& s : sweep) {
    const ReferenceSpeed* r = ReferenceAt(ref, s.speed_kt);
    if (!r) continue;
    h << "<tr><td>" << Num(s.speed_kt) << "</td>";
    for (const TrimQuantity& q : kTrimQuantities) h << "<td>" << Num(s.trim.at(q.key)) << "</td>";
    h << "<td>" << Num(s.trim.at("roll_deg")) << "</td><td>" << Num(HelisimPitchDeg(*r)) << "</td><td>"
      << Num(HelisimRollDeg(*r)) << "</td></tr>";
  }
  h << "</table><img src=trim_curves.png>";
  return h.str();
}

std::string ResponsesHtml(const std::vector<AxisResponse>& responses) {
  std::ostringstream h;
  h << "<h2>Time responses</h2><p>Hover at 100 m, still air: a doublet of commanded blade pitch on each control (1 s "
       "each way from 0.5 s), small enough that the servos' rate limit is not reached. The nonlinear plant as it flies "
       "in a run against its own full linearization (the same servo, flapping, inflow and engine states) and the "
       "8-state model. Largest difference full linear minus "
       "nonlinear, of the nonlinear's peak:</p><table><tr><th>control</th><th>output</th><th>difference</th></tr>";
  for (const AxisResponse& r : responses) {
    h << "<tr><td>" << r.control << "</td><td>" << r.output << "</td><td>" << Percent(r.FullLinearError()) << "</td></tr>";
  }
  h << "</table><img src=responses.png>";
  return h.str();
}

std::string IndexHtml(const Validation& v, const std::vector<SweepPoint>& sweep, const ReferenceData& ref,
                      const std::vector<AxisResponse>& responses, const std::vector<std::string>& sets,
                      double mass_kg, const std::vector<std::string>& notes) {
  std::ostringstream h;
  h << "<!doctype html><html><head><meta charset=utf-8><title>heli-hil validation</title><style>"
       "body{font-family:sans-serif;max-width:1400px;margin:auto}table{border-collapse:collapse;margin:8px 0}"
       "td,th{border:1px solid #bbb;padding:2px 6px;font-size:13px;text-align:right}td:first-child{text-align:left}"
       ".pass{color:#070}.fail{color:#b00}tr.off td,td.off{background:#fff3d6}img{max-width:100%}"
       "</style></head><body><h1>BO 105 plant against Helisim and the flight test " << Verdict(v.Pass()) << "</h1>";
  h << "<p>Reference: Padfield, Helicopter Flight Dynamics (2nd ed.), Appendix 4B, Helisim BO 105 at 0-140 kt, and "
       "the flight-test trims of its chapter 4 (analysis/reference/helisim_bo105.json, whose provenance is "
       "docs/validation/helisim_reference.md). Plant: sim/bo105.yaml";
  for (const std::string& s : sets) h << " --set " << report::Escaped(s);
  h << ". Level flight, ISA sea level (the reference's condition), " << Num(mass_kg) << " kg (Helisim's: 2200 kg).</p>";
  for (const std::string& n : notes) h << "<p>" << report::Escaped(n) << "</p>";
  h << "<img src=root_locus.png>" << ModesHtml(v);
  for (const SpeedComparison& s : v.speeds) {
    if (s.speed_kt == 0 && s.trimmed) h << HoverDerivativesHtml(s, ref);
  }
  h << ForwardDerivativesHtml(v) << "<img src=derivatives.png>" << TrimHtml(v, sweep, ref) << ResponsesHtml(responses);
  h << "<p>Machine-readable: <a href=validation.json>validation.json</a>, <a href=modes.csv>modes.csv</a>, "
       "<a href=derivatives.csv>derivatives.csv</a>, <a href=responses.csv>responses.csv</a>.</p></body></html>\n";
  return h.str();
}

void PrintSummary(const Validation& v, const fs::path& out) {
  for (const SpeedComparison& s : v.speeds) {
    int failed = 0;
    for (const ModeComparison& m : s.modes) failed += m.pass ? 0 : 1;
    std::printf("%5.0f kt  modes %s", s.speed_kt, s.ModesPass() ? "PASS" : "FAIL");
    if (!s.trimmed) std::printf(" (no trim)");
    else if (failed) std::printf(" (%d of %zu off)", failed, s.modes.size());
    if (s.speed_kt == 0 && s.trimmed) std::printf("  derivatives %s", s.DerivativesPass() ? "PASS" : "FAIL");
    std::printf("\n");
  }
  for (const TrimComparison& t : v.trims) {
    std::printf("hover trim %-15s model %6.2f flight test %6.2f  %s\n", t.quantity.c_str(), t.model, t.flight_test,
                t.pass ? "PASS" : "FAIL");
  }
  std::printf("validation %s: %s\n", v.Pass() ? "PASS" : "FAIL", (out / "index.html").string().c_str());
}

}  // namespace

int ValidateCommand(const ValidateOptions& o) {
  const sim::PlantParams params = LoadPlantFile(o.sets);
  const ReferenceData reference = LoadReferenceData();
  const fs::path out = hil::OutputFolder(o.out);
  Validation v;
  hil::WriteFolderWhole(out, "validation.json", "validation", [&](const fs::path& partial) {
    v = Validate(params, reference);
    std::vector<std::string> notes;
    const std::vector<SweepPoint> sweep = Sweep(params, notes);
    const std::vector<AxisResponse> responses = ControlResponses(params);
    WriteFigures(partial, v, sweep, reference, responses);
    hil::WriteTextFile(partial / "validation.json", ValidationJson(v).dump(1) + "\n");
    hil::WriteTextFile(partial / "modes.csv", ModesCsv(v));
    hil::WriteTextFile(partial / "derivatives.csv", DerivativesCsv(v));
    hil::WriteTextFile(partial / "responses.csv", ResponsesCsv(responses));
    hil::WriteTextFile(partial / "index.html", IndexHtml(v, sweep, reference, responses, o.sets, params.mass.mass, notes));
  });
  PrintSummary(v, out);
  return v.Pass() ? 0 : 1;
}

}  // namespace heli::analysis
