#pragma once
// The on-board half's own types on the wire (link/wire.h carries only core/ signals and
// plain records): the reference, the controller's status, the features of a vision cycle and
// the controller's design point. One pair of functions per type, each the other's inverse.
#include <vector>

#include "control/position_hold.h"
#include "link/wire.h"
#include "vision/vision_sensor.h"

namespace heli::onboard {

link::WireReference ToWire(const control::Reference& r);
control::Reference FromWire(const link::WireReference& r);

/// The parts of the controller's state its telemetry and the metrics read.
link::ControlStatus ToWire(const control::PositionHoldState& s);
control::PositionHoldState FromWire(const link::ControlStatus& s);

link::WireFeature ToWire(const vision::FeatureReport& f);
vision::FeatureReport FromWire(const link::WireFeature& f);
std::vector<link::WireFeature> ToWire(const std::vector<vision::FeatureReport>& reports);
std::vector<vision::FeatureReport> FromWire(const std::vector<link::WireFeature>& features);

/// The design point as 38 numbers: trim sticks (4), trim pitch and roll, the response per stick
/// and per rate (row by row, 16 each). FromWire throws std::invalid_argument on another count.
std::vector<double> ToWire(const control::DesignPoint& d);
control::DesignPoint DesignPointFromWire(const std::vector<double>& x);

}  // namespace heli::onboard
