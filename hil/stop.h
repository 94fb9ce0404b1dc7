#pragma once
// Stopping on SIGINT and SIGTERM as a well-made Unix tool does. The first signal asks the work
// under way to stop at its next step (a run at its next tick, a batch before its next run) and
// is passed on to the child processes that stop the same way (a batch's runs); a second one
// ends the process at once, passed on to every child first. Children are started here, each in
// a process group of its own, so that a terminal's Ctrl-C reaches them once, through this
// process, and never twice.
#include <sys/types.h>

#include <string>
#include <vector>

namespace heli::hil {

/// Installs the handlers for SIGINT and SIGTERM (once per process).
void InstallStopHandlers();

/// The first stop signal received (SIGINT, SIGTERM), 0 while none has been.
int StopSignal();

/// "SIGINT", "SIGTERM", or "signal N".
std::string SignalName(int signal_number);

/// The exit code of a process stopped by `signal_number` (130 for SIGINT, 143 for SIGTERM).
int StoppedExitCode(int signal_number);

/// Which stop signals a child is passed.
enum class Forward {
  kEvery,       ///< the first and the second: it stops itself cleanly (a `heli-hil run`)
  kSecondOnly,  ///< only the one that ends everything: its parent stops it (heli-hil-onboard)
};

/// Starts `argv` (argv[0] the executable) in a process group of its own, its stdout and stderr
/// to `output_file` when one is given, and registers it for the stop signals. The pid, or a
/// runtime_error naming the program.
pid_t SpawnChild(const std::vector<std::string>& argv, Forward forward, const std::string& output_file = "");

/// Forgets a child once it has been reaped (waitpid): no signal goes to its pid again.
void ForgetChild(pid_t pid);

}  // namespace heli::hil
