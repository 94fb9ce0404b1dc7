#pragma once
// The on-board half as heli-hil-onboard, behind the link (link/endpoints.h, docs/protocol.md):
// started here as a child process on loopback, or connecting from elsewhere to a named
// address. The simulation draws the fields and sends them with the sensor samples; commands
// and vision cycles come back. Lockstep waits for every answer (the same bits as in this
// process); real time never waits: a command acts when it arrives, a late one is dropped.
#include <memory>
#include <string>

#include "hil/onboard_port.h"
#include "link/endpoints.h"
#include "link/wire.h"

namespace heli::hil {

struct RemoteOptions {
  link::LinkMode mode{link::LinkMode::kLockstep};
  std::string listen{"127.0.0.1:0"};  ///< where the link listens (loopback unless named)
  std::string onboard_executable;     ///< started with --connect; empty: wait for one to connect
};

/// The link's figures for metrics.json: link_* (the simulation's side, the fault injector's)
/// and onboard_* (the on-board computer's counters, its exit status).
Metrics LinkMetricsOf(const link::SimLinkStats& stats, const link::OnboardCounters& onboard, double onboard_exit_status);

/// Starts (or waits for) the on-board computer and sends it its configuration.
/// link::LinkError when it does not connect or answer.
std::unique_ptr<OnboardPort> MakeRemoteOnboard(const RunConfig& config, const control::DesignPoint& design,
                                               const RemoteOptions& options);

}  // namespace heli::hil
