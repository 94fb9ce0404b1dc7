#pragma once
// Running the heli-hil command line from tests: exit code and output of a real process.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <thread>
#include <unistd.h>

#include <fcntl.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace heli::hil::testing {

struct CliResult {
  int exit_code{-1};
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command, capturing its output (stdout and stderr).
inline CliResult RunShell(const std::string& shell_command) {
  const std::string command = shell_command + " 2>&1";
  CliResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

/// Runs `heli-hil ARGS` from the source tree, capturing its output.
inline CliResult RunCli(const std::string& args) { return RunShell(std::string(HELI_CLI) + " " + args); }

/// `heli-hil ARGS...` started in the background (its output to `log`), as a user's shell does.
inline pid_t StartCli(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<std::string> argv = {HELI_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  std::vector<char*> c_argv;
  for (std::string& a : argv) c_argv.push_back(a.data());
  c_argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, HELI_CLI, &actions, nullptr, c_argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

/// How a background process ended: its exit code, 128 + N when signal N killed it (then
/// `killed_by_signal` is set), -1 when it had not ended within `timeout_s` (it is then killed).
inline int WaitForExit(pid_t pid, double timeout_s, bool* killed_by_signal = nullptr) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (killed_by_signal) *killed_by_signal = WIFSIGNALED(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The live (not zombie) child processes of `parent`, from /proc.
inline std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t comm_end = stat.rfind(')');  // the name in parentheses may hold spaces
    if (comm_end == std::string::npos) continue;
    std::istringstream rest(stat.substr(comm_end + 1));
    std::string state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != "Z") children.push_back(std::stoi(name));
  }
  return children;
}

/// Whether process `pid` is still alive (not a zombie).
inline bool Alive(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t comm_end = stat.rfind(')');
  return comm_end != std::string::npos && stat.substr(comm_end + 2, 1) != "Z";
}

/// A fresh temporary folder for one test.
// Per process: two test runs on one machine (two checkouts, ctest -j) must not share folders.
inline std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("heli_hil_test_" + name + "_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A text's lines, without their line breaks.
inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// A short scenario over the default scene: `extra` YAML lines appended.
inline std::string ShortScenario(double duration_s, const std::string& extra = "") {
  return "seed: 3\nduration_s: " + std::to_string(duration_s) + "\nscene: " + std::string(HELI_SOURCE_DIR) +
         "/scenes/grass.yaml\ninitial: {altitude_m: 20}\n" + extra;
}

}  // namespace heli::hil::testing
