#pragma once
// heli-hil-onboard's work: the on-board computer served over the link until the simulation
// says bye. Lockstep: each frame is taken in order and answered before the next (its vision
// cycle before the answer when the estimate is due by then, else after it, so the simulation
// runs on meanwhile). Real time: frames are answered as they come and each field that arrives
// is processed at once, the newest first; what is late is dropped.
#include <string>

#include "link/endpoints.h"

namespace heli::onboard {

/// The software's name in the hello's answer.
inline constexpr const char* kSoftware = "heli-hil-onboard 0.1 (protocol 1)";

/// Serves `link` until the simulation ends the run (or the link is gone: LinkError). Throws
/// config::ConfigError when the hello's configuration is bad.
void Serve(link::OnboardLink& link);

}  // namespace heli::onboard
