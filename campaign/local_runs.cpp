#include "campaign/local_runs.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace heli::campaign {
namespace {

pid_t Spawn(const std::string& self, const RunJob& job) {
  std::vector<std::string> args = {self, "run", job.scenario, "--quiet", "--out", job.dir.string()};
  args.insert(args.end(), job.args.begin(), job.args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string log = job.dir.string() + ".log";
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, self.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + self + ": " + std::strerror(rc));
  return pid;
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
      for (const auto& [pid, job] : running) waitpid(pid, nullptr, 0);
    }
  } reaper{running};
  size_t next = 0;
  while (next < jobs.size() || !running.empty()) {
    while (next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      RunJob& job = jobs[next++];
      running[Spawn(self, job)] = &job;
    }
    int status = 0;
    const pid_t ended = waitpid(-1, &status, 0);
    if (ended < 0) throw std::runtime_error("waitpid failed");
    const auto it = running.find(ended);
    if (it == running.end()) continue;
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
    default: return "error (see its .log)";
  }
}

int JobsOrCores(int jobs) {
  return jobs > 0 ? jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace heli::campaign
