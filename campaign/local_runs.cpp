#include "campaign/local_runs.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

#include "hil/stop.h"

namespace heli::campaign {
namespace {

// In a process group of its own, passed every stop signal: a run stopped so writes its metrics.
pid_t Spawn(const std::string& self, const RunJob& job) {
  std::vector<std::string> args = {self, "run", job.scenario, "--quiet", "--out", job.dir.string()};
  args.insert(args.end(), job.args.begin(), job.args.end());
  return hil::SpawnChild(args, hil::Forward::kEvery, job.dir.string() + ".log");
}

}  // namespace

void RunLocally(const std::string& self, std::vector<RunJob>& jobs, int parallel,
                const std::function<void(const RunJob&)>& done) {
  std::map<pid_t, RunJob*> running;
  // On any failure the runs still going are stopped and reaped before the caller cleans up.
  struct Reaper {
    std::map<pid_t, RunJob*>& running;
    ~Reaper() {
      for (const auto& [pid, job] : running) kill(pid, SIGTERM);
      for (const auto& [pid, job] : running) {
        waitpid(pid, nullptr, 0);
        hil::ForgetChild(pid);
      }
    }
  } reaper{running};
  size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    // Stopped (SIGINT, SIGTERM): no run is started; those flying were passed the signal.
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel && !hil::StopSignal()) {
      RunJob& job = jobs[next++];
      running[Spawn(self, job)] = &job;
    }
    int status = 0;
    const pid_t ended = waitpid(-1, &status, 0);
    if (ended < 0 && running.empty()) break;  // stopped before the next one started
    if (ended < 0) throw std::runtime_error("waitpid failed");
    const auto it = running.find(ended);
    if (it == running.end()) continue;
    hil::ForgetChild(ended);
    it->second->exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    RunJob& finished = *it->second;
    running.erase(it);
    done(finished);
  }
}

const char* DescribeExit(int exit_code) {
  switch (exit_code) {
    case 0: return "pass";
    case 1: return "criteria failed";
    case 3: return "diverged";
    default: break;
  }
  if (exit_code == hil::StoppedExitCode(SIGINT)) return "stopped (SIGINT): run again to finish it";
  if (exit_code == hil::StoppedExitCode(SIGTERM)) return "stopped (SIGTERM): run again to finish it";
  return "error (see its .log)";
}

int JobsOrCores(int jobs) {
  return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace heli::campaign
