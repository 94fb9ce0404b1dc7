// Stopping a run as a user does, with SIGTERM or SIGINT: it ends at the next tick, keeps the
// part flown with its metrics marked incomplete, says where, and exits 128 + the signal; a
// second signal ends it at once; nothing it started is left running.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>

#include "cli_support.h"

namespace heli::hil {
namespace {

using namespace heli::hil::testing;
namespace fs = std::filesystem;

// Long enough that no run ends on its own before it is stopped.
fs::path LongHover(const fs::path& dir) {
  const fs::path scenario = dir / "long_hover.yaml";
  WriteText(scenario, ShortScenario(600, "criteria:\n  - {metric: hold_horizontal_error_max_m, max: 1.0}\n"));
  return scenario;
}

// Every telemetry row whole: as many cells as the header.
void ExpectWholeRows(const fs::path& telemetry) {
  std::istringstream in(ReadText(telemetry));
  std::string header, row;
  ASSERT_TRUE(std::getline(in, header));
  const auto cells = [](const std::string& line) { return std::count(line.begin(), line.end(), ','); };
  long rows = 0;
  while (std::getline(in, row)) {
    ASSERT_EQ(cells(row), cells(header)) << "row " << rows;
    ++rows;
  }
  EXPECT_GT(rows, 50);
}

TEST(StopTest, ARunStoppedWithSigtermKeepsThePartFlownMarkedIncomplete) {
  // GIVEN a 600 s hover under way
  const fs::path dir = TempDir("stop_run");
  const fs::path out = dir / "run";
  const pid_t pid = StartCli({"run", LongHover(dir).string(), "--quiet", "--out", out.string()}, dir / "log");
  ASSERT_GT(pid, 0);
  // WHEN it is sent SIGTERM after 5 s
  std::this_thread::sleep_for(std::chrono::seconds(5));
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  // THEN it exits 143 within a few seconds, saying where the part flown is ...
  ASSERT_EQ(WaitForExit(pid, 30), 143) << ReadText(dir / "log");
  const std::string log = ReadText(dir / "log");
  EXPECT_NE(log.find("stopped by SIGTERM at t = "), std::string::npos) << log;
  EXPECT_NE(log.find("run folder: " + out.string()), std::string::npos) << log;
  // ... in the run folder itself, whole: metrics of the part flown, "complete": false, and the
  // reason; telemetry up to the stop in whole rows; its report drawn
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  const nlohmann::json metrics = nlohmann::json::parse(ReadText(out / "metrics.json"));
  EXPECT_EQ(metrics["complete"], false);
  EXPECT_EQ(metrics["ended"], "stopped");
  EXPECT_NE(metrics["reason"].get<std::string>().find("SIGTERM"), std::string::npos);
  const double flown_s = metrics["metrics"]["simulated_s"];
  EXPECT_GT(flown_s, 1.0);
  EXPECT_LT(flown_s, 600.0);
  ExpectWholeRows(out / "telemetry.csv");
  EXPECT_TRUE(fs::exists(out / "index.html"));
}

TEST(StopTest, ARunFlownToItsEndIsComplete) {
  const fs::path dir = TempDir("stop_complete");
  const fs::path scenario = dir / "short.yaml";
  WriteText(scenario, ShortScenario(1));
  const CliResult r = RunCli("run " + scenario.string() + " --quiet --out " + (dir / "run").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json metrics = nlohmann::json::parse(ReadText(dir / "run" / "metrics.json"));
  EXPECT_EQ(metrics["complete"], true);
  EXPECT_FALSE(metrics.contains("ended"));
}

TEST(StopTest, ASecondSignalEndsTheRunAtOnce) {
  const fs::path dir = TempDir("stop_twice");
  const pid_t pid = StartCli({"run", LongHover(dir).string(), "--quiet", "--out", (dir / "run").string()}, dir / "log");
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(3));
  // As an impatient user's Ctrl-C twice (the second once the first has been taken: two pending
  // alike are one): the process dies of the second, before it has drawn its report.
  ASSERT_EQ(kill(pid, SIGINT), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_EQ(kill(pid, SIGINT), 0);
  bool killed = false;
  EXPECT_EQ(WaitForExit(pid, 10, &killed), 128 + SIGINT) << ReadText(dir / "log");
  EXPECT_TRUE(killed) << "it finished its stop instead of ending at once: " << ReadText(dir / "log");
}

TEST(StopTest, ARunWithTheOnboardComputerBehindTheLinkStopsItToo) {
  // GIVEN a hover with heli-hil-onboard in lockstep behind the link
  const fs::path dir = TempDir("stop_onboard");
  const fs::path out = dir / "run";
  const pid_t pid = StartCli(
      {"run", LongHover(dir).string(), "--quiet", "--onboard", "lockstep", "--out", out.string()}, dir / "log");
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(5));
  const std::vector<pid_t> onboard = ChildrenOf(pid);
  ASSERT_EQ(onboard.size(), 1u) << "the on-board computer was not started";
  // WHEN the run is sent SIGTERM
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  // THEN it ends its link at the next tick (not lost: stopped), and the on-board computer is gone
  ASSERT_EQ(WaitForExit(pid, 30), 143) << ReadText(dir / "log");
  const nlohmann::json metrics = nlohmann::json::parse(ReadText(out / "metrics.json"));
  EXPECT_EQ(metrics["ended"], "stopped");
  EXPECT_FALSE(Alive(onboard[0]));
}

}  // namespace
}  // namespace heli::hil
