#pragma once
// telemetry.csv: one row per controller cycle, units in the column names. x is north and y
// east of the start point; h is the CG's height above ground.
#include <fstream>
#include <string>

#include "control/position_hold.h"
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

}  // namespace heli::hil
