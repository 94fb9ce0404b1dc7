// heli-hil validate: the reference data against their own stored eigenvalues, the mode matching,
// the derivative breakdown against closed forms, and the default plant against every bound of
// issue 19 (the regression test: what meets its bound now keeps meeting it).
#include "analysis/validation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>

#include "../hil/cli_support.h"
#include "analysis/plant_tools.h"
#include "analysis/validation_responses.h"
#include "core/rotation.h"
#include "sim/atmosphere.h"
#include "sim/trim.h"

namespace heli::analysis {
namespace {

using ::testing::HasSubstr;
using namespace heli::hil::testing;

const ReferenceSpeed& At(const ReferenceData& r, double kt) {
  for (const ReferenceSpeed& s : r.helisim) {
    if (s.speed_kt == kt) return s;
  }
  throw std::runtime_error("no reference at " + std::to_string(kt));
}

std::vector<std::complex<double>> Eigenvalues(const Eigen::Matrix<double, 8, 8>& a) {
  const Eigen::EigenSolver<Eigen::Matrix<double, 8, 8>> solver(a, false);
  return {solver.eigenvalues().data(), solver.eigenvalues().data() + 8};
}

TEST(ValidationReferenceTest, TheTranscribedMatricesGiveTheEigenvaluesStoredBesideThem) {
  // GIVEN the Helisim matrices as the reference file holds them (40 kt's sign typo corrected)
  const ReferenceData r = LoadReferenceData();
  ASSERT_EQ(r.helisim.size(), 8u);
  // WHEN their modes are named
  const auto hover = NameModes(Eigenvalues(At(r, 0).a), true);
  const auto forty = NameModes(Eigenvalues(At(r, 40).a), false);
  // THEN they are HEROES's independently stored eigenvalues (getPadfieldEigenvaluesMap.m): a
  // transcription error in any entry that matters would move them
  constexpr double kStoredTol = 5e-4;  // the stored values' 4 digits
  const auto find = [](const auto& modes, const std::string& name) {
    for (const auto& [n, e] : modes) {
      if (n == name) return e;
    }
    return std::complex<double>(std::nan(""), 0);
  };
  EXPECT_NEAR(find(hover, "roll subsidence").real(), -14.2112, kStoredTol);
  EXPECT_NEAR(find(hover, "pitch subsidence").real(), -3.8365, kStoredTol);
  EXPECT_NEAR(find(hover, "longitudinal phugoid").real(), 0.2361, kStoredTol);
  EXPECT_NEAR(find(hover, "longitudinal phugoid").imag(), 0.5248, kStoredTol);
  EXPECT_NEAR(find(hover, "lateral phugoid").real(), -0.2098, kStoredTol);
  EXPECT_NEAR(find(forty, "Dutch roll").real(), -0.4000, kStoredTol);
  EXPECT_NEAR(find(forty, "Dutch roll").imag(), 1.5964, kStoredTol);
  EXPECT_NEAR(find(forty, "phugoid").real(), 0.0100, kStoredTol);
  EXPECT_NEAR(find(forty, "heave subsidence").real(), -0.5727, kStoredTol);
  EXPECT_NEAR(find(forty, "spiral").real(), -0.0013, kStoredTol);
  // AND the flight test's hover collective and pitch attitude are the digitised ones
  EXPECT_NEAR(r.flight_test.at("collective_deg").value.front(), 14.2571, 1e-4);
  EXPECT_NEAR(r.flight_test.at("pitch_deg").value.front(), 2.71375, 1e-5);
}

TEST(ValidationModesTest, MatchingJudgesKindDivergenceAndTheBound) {
  const ReferenceData r = LoadReferenceData();
  const std::vector<std::complex<double>> reference = Eigenvalues(At(r, 100).a);
  const auto named = NameModes(reference, false);
  // GIVEN the reference compared with itself: every mode matched exactly, all pass
  for (const ModeComparison& m : CompareModes(reference, named, false)) {
    EXPECT_NEAR(m.error, 0.0, 1e-12) << m.mode;
    EXPECT_TRUE(m.pass) << m.mode;
  }
  // WHEN the phugoid is replaced by two real roots, one divergent (as the plant had at 100 kt
  // before the fuselage's moments were corrected), and the Dutch roll slowed by 30 %
  std::vector<std::complex<double>> model;
  for (const auto& e : reference) {
    if (std::abs(e.imag()) > 2.0) model.push_back({e.real(), 0.7 * e.imag()});
    else if (std::abs(e.imag()) > 0.1) model.push_back(e.imag() > 0 ? 0.5 : -0.2);
    else model.push_back(e);
  }
  // THEN the phugoid fails its kind, the Dutch roll its bound, the subsidences still pass, and
  // the divergent root left over fails as an instability the reference lacks
  std::map<std::string, bool> pass;
  for (const ModeComparison& m : CompareModes(model, named, false)) pass[m.mode] = m.pass;
  const std::map<std::string, bool> expected = {{"roll subsidence", true},  {"pitch subsidence", true},
                                                {"heave subsidence", true}, {"spiral", true},
                                                {"Dutch roll", false},      {"phugoid", false},
                                                {"unmatched model mode", false}};
  EXPECT_EQ(pass, expected);
  // AND a spiral turned divergent (+0.02 where Helisim's is -0.027) fails, though not bounded
  std::vector<std::complex<double>> spiral = reference;
  for (auto& e : spiral) {
    if (std::abs(e.imag()) < 1e-9 && std::abs(e.real()) < 0.1) e = 0.02;
  }
  for (const ModeComparison& m : CompareModes(spiral, named, false)) {
    EXPECT_EQ(m.pass, m.mode != "spiral") << m.mode;
  }
}

TEST(ValidationDerivativesTest, AReasonHoldsOnlyForTheValueItWasGivenForAndNeverGoesStale) {
  // GIVEN the reference data, with X_q's reason given for a value twice the model's, and a
  // reason for Z_w, which is within its bound
  ReferenceData r = LoadReferenceData();
  ASSERT_TRUE(r.differences.count("X_q"));
  r.differences["X_q"].model *= 2.0;
  r.differences["Z_w"] = {-0.33, "no longer needed"};
  // WHEN the default plant is validated against it
  const Validation v = Validate(LoadPlantFile({}), r);
  const SpeedComparison& hover = v.speeds.front();
  // THEN X_q is no longer explained, Z_w's reason is stale, and the hover derivatives fail
  for (const DerivativeComparison& d : hover.derivatives) {
    if (d.name == "X_q") { EXPECT_FALSE(d.explained); }
    if (d.name == "X_theta1s") { EXPECT_TRUE(d.explained); }
  }
  EXPECT_EQ(hover.stale_reasons, std::vector<std::string>{"Z_w"});
  EXPECT_FALSE(hover.DerivativesPass());
  EXPECT_FALSE(v.Pass());
}

TEST(ValidationPartsTest, WhatNoPartCarriesIsGravityAndTheKinematicsInClosedForm) {
  // GIVEN the default plant trimmed at 80 kt
  const sim::PlantParams params = sim::ReferredToCg(LoadPlantFile({}));
  const double rho = sim::IsaDensity(0.0);
  const sim::TrimResult trim = sim::TrimFlight(params, rho, 80.0 * 1852.0 / 3600.0);
  // WHEN its derivatives are split by part
  const sim::PartShares shares = sim::LinearizeParts(params, trim, rho);
  // THEN what is left over is Padfield's kinematic and gravity terms (p. 277): X_q = -W_e,
  // Z_q = U_e, Y_r = -U_e, Y_p = W_e, X_theta = -g cos(Theta), Y_phi = g cos(Phi) cos(Theta),
  // and no aerodynamic derivative (X_u, M_w) at all
  const double g = params.environment.gravity;
  const double ue = trim.v_body.x(), we = trim.v_body.z();
  constexpr double kTol = 1e-6;
  EXPECT_NEAR(shares.a_rest(0, 2), -we, kTol);
  EXPECT_NEAR(shares.a_rest(1, 2), ue, kTol);
  EXPECT_NEAR(shares.a_rest(4, 7), -ue, kTol);
  EXPECT_NEAR(shares.a_rest(4, 5), we, kTol);
  // The attitude columns by central differences of g sin: truncation g h^2 / 6 = 1.6e-6 at h = 1e-3 rad.
  constexpr double kGravityTol = 1e-5;
  EXPECT_NEAR(shares.a_rest(0, 3), -g * std::cos(trim.theta), kGravityTol);
  EXPECT_NEAR(shares.a_rest(4, 6), g * std::cos(trim.phi) * std::cos(trim.theta), kGravityTol);
  EXPECT_NEAR(shares.a_rest(0, 0), 0.0, kTol);
  EXPECT_NEAR(shares.a_rest(2, 1), 0.0, kTol);
  // AND the tail rotor alone carries the pedal: its side force per mass, 6.08 m aft and 1.72 m
  // above the CG, through the inertia tensor into roll and yaw
  const auto& tail = shares.b[static_cast<int>(sim::Part::kTailRotor)];
  const double y = tail(4, 3) * params.mass.mass;  // [N/rad]
  const Eigen::Vector3d moment = params.tail_rotor.p_hub_in_body.cross(Eigen::Vector3d(0.0, y, 0.0));
  const Eigen::Vector3d expected = params.mass.InertiaTensor().ldlt().solve(moment);
  EXPECT_NEAR(tail(5, 3), expected.x(), 1e-9 * std::abs(expected.x()));
  EXPECT_NEAR(tail(7, 3), expected.z(), 1e-9 * std::abs(expected.z()));
  for (int k = 0; k < sim::kParts; ++k) {
    if (k != static_cast<int>(sim::Part::kTailRotor)) { EXPECT_EQ(shares.b[k].col(3).norm(), 0.0) << sim::kPartNames[k]; }
  }
}

TEST(ValidationTest, TheDefaultPlantMeetsEveryBoundOfTheValidation) {
  // GIVEN the default plant and the published data
  const ReferenceData r = LoadReferenceData();
  // WHEN it is validated
  const Validation v = Validate(LoadPlantFile({}), r);
  // THEN it trims at every reference speed, every mode is of the reference's kind with no
  // divergence the reference lacks, in hover every mode and at speed the roll and pitch
  // subsidences and the Dutch roll within 15 %
  ASSERT_EQ(v.speeds.size(), 8u);
  for (const SpeedComparison& s : v.speeds) {
    ASSERT_TRUE(s.trimmed) << s.speed_kt << " kt: " << s.trim_error;
    for (const ModeComparison& m : s.modes) {
      EXPECT_TRUE(m.pass) << s.speed_kt << " kt " << m.mode << ": model " << m.model << " Helisim " << m.reference
                          << " error " << m.error;
    }
  }
  // AND every significant hover derivative is within 15 % or has its reason
  for (const DerivativeComparison& d : v.speeds.front().derivatives) {
    EXPECT_TRUE(!d.significant || d.within || !d.reason.empty())
        << d.name << ": model " << d.model << " Helisim " << d.reference << " error " << d.error;
  }
  // AND the hover collective and pitch attitude are within 0.5 deg of the flight test
  ASSERT_EQ(v.trims.size(), 2u);
  for (const TrimComparison& t : v.trims) {
    EXPECT_TRUE(t.pass) << t.quantity << ": model " << t.model << " flight test " << t.flight_test;
  }
  EXPECT_TRUE(v.Pass());
}

TEST(ValidationResponsesTest, ThePlantFliesAsItsOwnLinearizationForSmallDoublets) {
  // GIVEN the default plant in hover
  // WHEN each control gets its doublet, the nonlinear plant beside its full linearization
  const std::vector<AxisResponse> responses = ControlResponses(LoadPlantFile({}));
  ASSERT_EQ(responses.size(), 4u);
  // THEN the two agree within 3 % of the response's peak (measured 0.4..1.5 %): the plant's
  // integration (ODE body, CVODE rotor, 1 ms ticks) and its linearization are the same model
  constexpr double kAgreement = 0.03;
  for (const AxisResponse& r : responses) {
    EXPECT_LT(r.FullLinearError(), kAgreement) << r.control << " -> " << r.output;
    double peak = 0;
    for (double v : r.nonlinear) peak = std::max(peak, std::abs(v));
    EXPECT_GT(peak, 0.05) << r.control << ": a response to judge";
  }
}

TEST(ValidateCommandTest, WritesTheReportAndFailsAConfigurationOutsideTheBounds) {
  const auto dir = TempDir("validate");
  // WHEN the default plant is validated into a folder
  const CliResult ok = RunCli("validate --out " + (dir / "report").string());
  // THEN it passes and the report holds its tables and figures
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_THAT(ok.output, HasSubstr("validation PASS"));
  for (const char* f : {"index.html", "validation.json", "modes.csv", "derivatives.csv", "root_locus.png",
                        "trim_curves.png", "derivatives.png", "responses.png", "responses.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / "report" / f)) << f;
  }
  const auto j = nlohmann::json::parse(ReadText(dir / "report/validation.json"));
  EXPECT_TRUE(j["pass"].get<bool>());
  // AND Pitt-Peters's disc-moment inflow, with its 25 % more roll damping, fails the hover modes
  const CliResult pitt = RunCli("validate --out " + (dir / "pitt").string() + " --set main_rotor.inflow=pitt_peters");
  EXPECT_EQ(pitt.exit_code, 1) << pitt.output;
  EXPECT_THAT(pitt.output, HasSubstr("0 kt  modes FAIL"));
  // AND a folder that is not a validation report is left alone: exit 2, nothing written
  std::filesystem::create_directories(dir / "other");
  WriteText(dir / "other/keep.txt", "x");
  const CliResult refused = RunCli("validate --out " + (dir / "other").string());
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_THAT(refused.output, HasSubstr("not a heli-hil validation folder"));
  EXPECT_FALSE(std::filesystem::exists(dir / "other/index.html"));
  // AND an unknown inflow model names the key
  const CliResult bad = RunCli("validate --out " + (dir / "bad").string() + " --set main_rotor.inflow=vortex");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_THAT(bad.output, HasSubstr("main_rotor.inflow"));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace heli::analysis
