#pragma once
#include <stdexcept>

namespace heli::sim {

/// The simulation left the modelled envelope (NaN, speed or attitude limits, or the rotor
/// system's integration failing): a run stops and keeps what it recorded.
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace heli::sim
