#include "hil/stop.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <stdexcept>

extern char** environ;

namespace heli::hil {
namespace {

// The children to pass signals on to: a fixed table of lock-free atomics, because the signal
// handler reads it (it may allocate nothing and take no lock). A batch runs at most 256 runs at
// once, each with at most one on-board child of its own (in its own process). A slot holds
// the pid and whether it is passed the first signal in one word, 2 pid + every, 0 when free.
constexpr size_t kMaxChildren = 512;
std::array<std::atomic<long>, kMaxChildren> g_children{};
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<long>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

long SlotValue(pid_t pid, Forward forward) { return 2L * pid + (forward == Forward::kEvery ? 1 : 0); }

void PassOn(int signal_number, bool first) {
  for (const std::atomic<long>& slot : g_children) {
    const long value = slot.load();
    if (value > 0 && (!first || value % 2 == 1)) kill(static_cast<pid_t>(value / 2), signal_number);
  }
}

// Async-signal-safe: atomics, kill, signal and raise only.
void OnStopSignal(int signal_number) {
  const int saved_errno = errno;
  int none = 0;
  const bool first = g_stop_signal.compare_exchange_strong(none, signal_number);
  PassOn(signal_number, first);
  if (!first) {
    // The default action, taken as the handler returns (the signal is blocked until then).
    signal(signal_number, SIG_DFL);
    raise(signal_number);
  }
  errno = saved_errno;
}

sigset_t StopSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

void Register(pid_t pid, Forward forward) {
  for (std::atomic<long>& slot : g_children) {
    long empty = 0;
    if (slot.compare_exchange_strong(empty, SlotValue(pid, forward))) return;
  }
  kill(pid, SIGKILL);  // it could not be stopped with this process: not left behind
  throw std::runtime_error("more than " + std::to_string(kMaxChildren) + " child processes at once");
}

}  // namespace

void InstallStopHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    action.sa_mask = StopSignals();  // one handler at a time: the second waits for the first
    action.sa_flags = SA_RESTART;    // blocking calls go on; the stop is taken at the next step
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  });
}

int StopSignal() { return g_stop_signal.load(); }

std::string SignalName(int signal_number) {
  switch (signal_number) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "signal " + std::to_string(signal_number);
  }
}

int StoppedExitCode(int signal_number) { return 128 + signal_number; }

pid_t SpawnChild(const std::vector<std::string>& argv, Forward forward, const std::string& output_file) {
  std::vector<std::string> args = argv;
  std::vector<char*> c_argv;
  for (std::string& a : args) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!output_file.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  // Its own process group, no signal blocked, the stop signals at their default.
  const sigset_t stops = StopSignals();
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &stops);
  // A stop signal arriving between the start and the registration waits for the registration,
  // so that it reaches the child too.
  sigset_t previous;
  pthread_sigmask(SIG_BLOCK, &stops, &previous);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0].c_str(), &actions, &attributes, c_argv.data(), environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  try {
    if (rc == 0) Register(pid, forward);
  } catch (...) {
    pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    throw;
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0] + ": " + std::strerror(rc));
  return pid;
}

void ForgetChild(pid_t pid) {
  for (std::atomic<long>& slot : g_children) {
    long value = slot.load();
    if (value > 0 && value / 2 == pid && slot.compare_exchange_strong(value, 0)) return;
  }
}

}  // namespace heli::hil
