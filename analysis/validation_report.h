#pragma once
// heli-hil validate: the validation report of the plant against the published BO 105 data, as
// a folder: index.html, validation.json, the modes' and derivatives' tables as CSV, the root
// locus over speed, the trim curves over the flight test, the main derivatives over speed and
// one time response per axis (PNG).
#include <string>
#include <vector>

namespace heli::analysis {

struct ValidateOptions {
  std::string out{"runs/validation"};
  std::vector<std::string> sets;  ///< plant overrides, path=value (another configuration)
};

/// Writes the report (the folder appears whole or not at all); prints the verdicts. Returns 0
/// when every bound holds, 1 when one does not, 2 on bad input.
int ValidateCommand(const ValidateOptions& options);

}  // namespace heli::analysis
