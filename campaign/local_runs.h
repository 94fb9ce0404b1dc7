#pragma once
// Runs as processes on this machine: each a `heli-hil run` of its own (so each is bit-identical
// to running it alone), at most N at once, its output in FOLDER.log. The one way sweeps, Monte
// Carlo and campaigns start their runs here.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace heli::campaign {

/// One run to start: `self run SCENARIO --quiet --out DIR` and its other arguments.
struct RunJob {
  std::string scenario;
  std::vector<std::string> args;  ///< after the scenario: --seed N, --set path=value, ...
  std::filesystem::path dir;      ///< its run folder; its output goes to DIR.log
  int exit_code{-1};              ///< once done: the process's, -1 when it died of a signal
};

/// Runs every job, at most `parallel` at once, calling `done` as each ends. Any failure of its
/// own (a process that cannot be started) stops the runs still going and reaps them first.
void RunLocally(const std::string& self, std::vector<RunJob>& jobs, int parallel,
                const std::function<void(const RunJob&)>& done);

/// What an exit code of `heli-hil run` means, in a word or three.
const char* DescribeExit(int exit_code);

/// One per core (at least 1) when `jobs` is 0.
int JobsOrCores(int jobs);

}  // namespace heli::campaign
