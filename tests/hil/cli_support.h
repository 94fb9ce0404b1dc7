#pragma once
// Running the heli-hil command line from tests: exit code and output of a real process.
#include <sys/wait.h>

#include <cstdio>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

/// A short scenario over the default scene: `extra` YAML lines appended.
inline std::string ShortScenario(double duration_s, const std::string& extra = "") {
  return "seed: 3\nduration_s: " + std::to_string(duration_s) + "\nscene: " + std::string(HELI_SOURCE_DIR) +
         "/scenes/grass.yaml\ninitial: {altitude_m: 20}\n" + extra;
}

}  // namespace heli::hil::testing
