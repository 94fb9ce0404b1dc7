#pragma once
// The plant against published BO 105 data (heli-hil validate): its 8-state linearization
// against Padfield's Helisim derivatives and modes at 0..140 kt, its trims against the flight
// test, each comparison with the bound it is judged by (issue 19; docs/validation/README.md).
// The reference data are analysis/reference/helisim_bo105.json; the reasons for the entries that
// stay outside their bound are analysis/reference/differences.json.
#include <Eigen/Core>
#include <array>
#include <complex>
#include <map>
#include <string>
#include <vector>

#include "sim/linearize.h"
#include "sim/params.h"

namespace heli::analysis {

/// Helisim at one speed: A (8x8, Padfield's order, primed moment rows) and B (the 6 load rows).
struct ReferenceSpeed {
  double speed_kt{0};
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 6, 4> b;
};

/// A flight-test trim curve: values at their own speeds.
struct TrimCurve {
  std::vector<double> speed_kt, value;
};

/// Why a hover derivative stays outside its bound, and the model's value the reason was given
/// for: a model that moves more than the bound from it needs its reason looked at again.
struct Difference {
  double model{0};
  std::string reason;
};

/// The reference data file.
struct ReferenceData {
  std::vector<ReferenceSpeed> helisim;
  std::map<std::string, TrimCurve> flight_test;           ///< by TrimJson key (collective_deg, ...)
  std::map<std::string, double> second_reference_hover;   ///< CR-3144, unprimed, by derivative name
  std::map<std::string, Difference> differences;          ///< by derivative name ("X_q")
};

/// Reads analysis/reference/*.json from the data folder; throws config::ConfigError naming the
/// file and key when one is missing or malformed (the flight test's hover collective and pitch
/// attitude, which the validation judges, included).
ReferenceData LoadReferenceData();

/// One mode, the model's eigenvalue matched to the reference's.
struct ModeComparison {
  std::string mode;                 ///< roll subsidence, Dutch roll, ...
  std::complex<double> model, reference;  ///< oscillatory modes: the upper member
  double error{0};                  ///< |model - reference| / |reference|
  bool oscillatory_model{false}, oscillatory_reference{false};
  bool bounded{false};              ///< judged against the 15 % bound
  bool pass{false};                 ///< same kind, no divergence the reference lacks, within bound if bounded
};

/// One derivative (an A or B entry in a load row).
struct DerivativeComparison {
  std::string name;                 ///< "L_p", "M_theta1s": row, then column
  double model{0}, reference{0};
  double error{0};                  ///< |model - reference| / |reference|
  bool significant{false};          ///< |reference| > 0.05 (A) or > 1 (B)
  bool within{false};               ///< error <= 15 %
  std::string reason;               ///< differences.json's, where the entry is outside its bound
  double explained_model{0};        ///< the model's value the reason was given for
  /// Outside the bound, with a reason given for a model value within the bound of this one.
  bool explained{false};
  std::array<double, sim::kParts + 1> parts{};  ///< each part's share, then gravity and kinematics
};

/// The model at one reference speed.
struct SpeedComparison {
  double speed_kt{0};
  bool trimmed{false};
  std::string trim_error;           ///< why not, when not trimmed
  std::vector<std::complex<double>> model_eigenvalues, reference_eigenvalues;
  std::vector<ModeComparison> modes;
  std::vector<DerivativeComparison> derivatives;  ///< all 6x8 A and 6x4 B load-row entries
  /// Hover: reasons given for entries that are now within their bound or not significant.
  std::vector<std::string> stale_reasons;
  bool ModesPass() const;
  /// Hover: every significant derivative within its bound or explained, and no stale reason.
  bool DerivativesPass() const;
};

/// The model's trim beside the flight test at one point.
struct TrimComparison {
  std::string quantity;             ///< collective_deg, pitch_deg
  double speed_kt{0};
  double model{0}, flight_test{0};
  double bound{0};                  ///< |model - flight test| <= bound
  bool pass{false};
};

struct Validation {
  std::vector<SpeedComparison> speeds;
  std::vector<TrimComparison> trims;
  bool Pass() const;
};

/// The bounds (issue 19's done-when).
inline constexpr double kModeBound = 0.15;        ///< relative eigenvalue error
inline constexpr double kDerivativeBound = 0.15;  ///< relative derivative error
inline constexpr double kSignificantA = 0.05;     ///< |A| above which an entry is judged
inline constexpr double kSignificantB = 1.0;
inline constexpr double kHoverTrimBoundDeg = 0.5;  ///< collective and pitch attitude at hover

/// The rows of A that hold loads, X Z M Y L N (the other two are the kinematics).
inline constexpr std::array<int, 6> kLoadRows = {0, 1, 2, 4, 5, 7};

/// The derivatives' names: load rows X Z M Y L N (0..5), columns u w q theta v p phi r and the
/// controls theta0 theta1s theta1c theta0T (0..11).
std::string DerivativeName(int load_row, int column);

/// A model's derivative: A's entry in the load row for a state, B's for a control.
double ModelDerivative(const Eigen::Matrix<double, 8, 8>& a, const Eigen::Matrix<double, 8, 4>& b, int load_row,
                       int column);

/// The reference's derivative (its B holds the six load rows only).
double ReferenceDerivative(const ReferenceSpeed& reference, int load_row, int column);

/// Names the modes of a reference eigenvalue set (level flight, Helisim-like): the two fastest
/// subsidences roll and pitch, at speed the faster oscillation the Dutch roll and the slower the
/// phugoid (in hover the lateral and the longitudinal phugoid, stable and unstable), the rest
/// heave and spiral (in hover heave and yaw). Oscillatory: damping ratio below 0.99.
std::vector<std::pair<std::string, std::complex<double>>> NameModes(const std::vector<std::complex<double>>& eigenvalues,
                                                                    bool hover);

/// Matches the model's eigenvalues to the named reference modes (closest pairs first) and
/// judges them: in hover every mode against the bound, in forward flight the roll and pitch
/// subsidences and the Dutch roll; everywhere the same kind and no divergence the reference lacks.
std::vector<ModeComparison> CompareModes(const std::vector<std::complex<double>>& model,
                                         const std::vector<std::pair<std::string, std::complex<double>>>& reference,
                                         bool hover);

/// The whole comparison for a plant (its parameters as loaded, before ReferredToCg).
Validation Validate(const sim::PlantParams& params, const ReferenceData& reference);

}  // namespace heli::analysis
