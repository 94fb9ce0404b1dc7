// heli-hil-onboard: the vision sensor and the controller as a program of their own, talking
// to heli-hil's simulation over the link protocol (docs/protocol.md).
#include <CLI/CLI.hpp>

#include <cstdio>

#include "core/config.h"
#include "link/endpoints.h"
#include "onboard/server.h"

int main(int argc, char** argv) {
  CLI::App app{"heli-hil-onboard: the on-board computer (vision sensor and controller) of a heli-hil run"};
  std::string connect;
  double timeout_s = 20;
  app.add_option("--connect", connect, "the simulation's address, HOST:PORT (heli-hil run --onboard ... --listen)")
      ->required();
  app.add_option("--timeout-s", timeout_s, "for the connection and the simulation's hello")->check(CLI::Range(0.1, 3600.0));
  CLI11_PARSE(app, argc, argv);
  try {
    heli::link::OnboardLink link(heli::link::ParseEndpoint(connect), static_cast<int>(timeout_s * 1e3));
    heli::onboard::Serve(link);
  } catch (const heli::config::ConfigError& e) {
    std::fprintf(stderr, "heli-hil-onboard: bad configuration from the simulation:\n");
    for (const std::string& p : e.problems()) std::fprintf(stderr, "  %s\n", p.c_str());
    return 2;
  } catch (const heli::link::LinkError& e) {
    std::fprintf(stderr, "heli-hil-onboard: link: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "heli-hil-onboard: error: %s\n", e.what());
    return 4;
  }
  return 0;
}
