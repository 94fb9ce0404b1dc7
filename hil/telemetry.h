#pragma once
// telemetry.csv: one row per controller cycle, units in the column names. x is north and y
// east of the start point; h is the CG's height above ground.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "control/position_hold.h"
#include "hil/run_config.h"
#include "core/signals.h"
#include "core/truth.h"
#include "scenes/objects.h"
#include "vision/vision_sensor.h"

namespace heli::hil {

/// One controller cycle's record.
struct TelemetryRow {
  TimeUs t_us{0};
  TruthState truth;
  NavEstimate nav;  ///< the latest estimate the controller has
  TruthState truth_at_image;  ///< the truth at that estimate's image time: what it is judged against
  Command command;
  AltimeterSample altimeter;
  AhrsSample ahrs;
  const control::PositionHoldState* control{nullptr};  ///< the controller's mode and command models
};

/// Streams rows to a CSV file; flushed on every row's batch so a diverged run keeps its record.
class TelemetryWriter {
 public:
  TelemetryWriter(const std::string& path, double start_north_m, double start_east_m);
  void Write(const TelemetryRow& row);
  void Flush() { out_.flush(); }

 private:
  std::ofstream out_;
  double start_north_m_, start_east_m_;
};

/// features.csv: one row per feature and vision cycle (predicted and measured pixel,
/// correlation peak, innovation, status).
class FeatureLogWriter {
 public:
  explicit FeatureLogWriter(const std::string& path);
  void Write(TimeUs image_t_us, const std::vector<vision::FeatureReport>& reports);
  void Flush() { out_.flush(); }

 private:
  std::ofstream out_;
};

/// events.csv: one row per scenario event, at the tick it was applied, with what it set; and the
/// sensor faults' rows (see WriteNote).
class EventLogWriter {
 public:
  explicit EventLogWriter(const std::string& path);
  void Write(TimeUs applied_us, const Event& event);
  /// Any other row: a sensor fault's start or end (at its scheduled time), the on-board side's
  /// finding of one ("fault_detected=NAME", at the estimate's image time).
  void WriteNote(TimeUs t_us, double at_s, const std::string& what);
  void Flush() { out_.flush(); }

 private:
  std::ofstream out_;
};

/// objects.csv: per field and scene object, where the object truly is in the image (the
/// camera model at mid-exposure): the truth for judging what vision reports about it.
class ObjectLogWriter {
 public:
  explicit ObjectLogWriter(const std::string& path);
  void Write(TimeUs image_t_us, FieldParity parity, const std::vector<scenes::VisibleObject>& objects);
  void Flush() { out_.flush(); }

 private:
  std::ofstream out_;
};

/// Writes a whole text file of the run folder; std::runtime_error naming it when it cannot.
void WriteTextFile(const std::filesystem::path& path, const std::string& text);

/// A numeric CSV file (telemetry.csv) by column name; a cell that is not a number reads as NaN.
/// Throws std::runtime_error when the file cannot be read or has no header.
std::map<std::string, std::vector<double>> ReadCsvColumns(const std::string& path);

/// The telemetry's rows that carry a new estimate, from the first that used features on: the
/// telemetry repeats an estimate until the next arrives, and before capture it is the seed, not
/// a measurement.
std::vector<size_t> EstimateRowsOf(const std::vector<double>& est_image_t_s, const std::vector<double>& features_used);

}  // namespace heli::hil
