// heli-hil-onboard behind the link, against the same run in one process: lockstep gives the
// same bytes, even over a link that loses, doubles, corrupts and delays; an on-board computer
// started by hand (--external) works as the child does; one that never comes is exit 5 with
// nothing half-written.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <thread>

#include "cli_support.h"

namespace heli::hil {
namespace {

using namespace heli::hil::testing;

const std::string kHover = std::string(HELI_SOURCE_DIR) + "/scenarios/hover.yaml";
const std::string kMovingTarget = std::string(HELI_SOURCE_DIR) + "/scenarios/moving_target.yaml";

// metrics.json without the link's own figures (and the onboard key of config.yaml aside, the
// runs are the same run).
nlohmann::json MetricsWithoutLink(const std::filesystem::path& run) {
  nlohmann::json j = nlohmann::json::parse(ReadText(run / "metrics.json"));
  nlohmann::json& m = j["metrics"];
  for (auto it = m.begin(); it != m.end();) {
    const std::string key = it.key();
    it = key.rfind("link_", 0) == 0 || key.rfind("onboard_", 0) == 0 ? m.erase(it) : std::next(it);
  }
  return j;
}

nlohmann::json MetricsOf(const std::filesystem::path& run) {
  return nlohmann::json::parse(ReadText(run / "metrics.json"))["metrics"];
}

void ExpectSameRecords(const std::filesystem::path& a, const std::filesystem::path& b) {
  const std::string telemetry = ReadText(a / "telemetry.csv");
  ASSERT_GT(telemetry.size(), 10'000u);
  EXPECT_TRUE(telemetry == ReadText(b / "telemetry.csv")) << "telemetry.csv differs";
  EXPECT_TRUE(ReadText(a / "features.csv") == ReadText(b / "features.csv")) << "features.csv differs";
  EXPECT_EQ(ReadText(a / "events.csv"), ReadText(b / "events.csv"));
  EXPECT_EQ(MetricsWithoutLink(a), MetricsWithoutLink(b));
}

TEST(OnboardLinkTest, LockstepAcrossTwoProcessesGivesTheBytesOfTheRunInOne) {
  // GIVEN the moving-target scenario (a target acquired and followed, gusts), shortened
  const auto dir = TempDir("lockstep");
  const std::string common = "run " + kMovingTarget + " --quiet --set duration_s=6 --out ";
  // WHEN it runs in one process and with heli-hil-onboard in lockstep
  ASSERT_EQ(RunCli(common + (dir / "in_process").string()).exit_code, 0);
  const CliResult lockstep = RunCli(common + (dir / "lockstep").string() + " --onboard lockstep");
  ASSERT_EQ(lockstep.exit_code, 0) << lockstep.output;
  // THEN every record is the same, byte for byte
  ExpectSameRecords(dir / "in_process", dir / "lockstep");
  const nlohmann::json m = MetricsOf(dir / "lockstep");
  EXPECT_GT(m["link_vision_cycles"].get<double>(), 100);
  EXPECT_EQ(m["onboard_exit_status"].get<double>(), 0);
}

TEST(OnboardLinkTest, LockstepOverALinkThatLosesDoublesAndCorruptsStillGivesTheSameBytes) {
  // GIVEN the hover, and a link losing 10 %, doubling 5 %, corrupting 5 % with 3 ms of jitter
  const auto dir = TempDir("lockstep_faults");
  const std::string common = "run " + kHover + " --quiet --set duration_s=4 --set metrics.settle_s=1 --out ";
  ASSERT_EQ(RunCli(common + (dir / "in_process").string()).exit_code, 0);
  const CliResult faulty = RunCli(common + (dir / "lockstep").string() +
                                  " --onboard lockstep --set link.faults.loss_percent=10"
                                  " --set link.faults.duplicate_percent=5 --set link.faults.corrupt_percent=5"
                                  " --set link.faults.jitter_ms=3 --set link.lockstep_timeout_ms=20");
  ASSERT_EQ(faulty.exit_code, 0) << faulty.output;
  // THEN the retries mask it all
  ExpectSameRecords(dir / "in_process", dir / "lockstep");
  // AND the statistics show what happened
  const nlohmann::json m = MetricsOf(dir / "lockstep");
  EXPECT_GT(m["link_faults_lost"].get<double>(), 0);
  EXPECT_GT(m["link_faults_corrupted"].get<double>(), 0);
  EXPECT_GT(m["link_frames_resent"].get<double>(), 0);
  EXPECT_GT(m["link_rejected"].get<double>() + m["onboard_rejected"].get<double>(), 0);  // the corrupt ones
  EXPECT_GT(m["onboard_frames_stale"].get<double>(), 0);  // frames sent again, or doubled
}

TEST(RealtimeTest, PacedInOneProcessTheRunKeepsTheWallClockAndItsBitsAndReportsItsDeadlines) {
  // GIVEN the hover, 3 s of it
  const auto dir = TempDir("realtime_in_process");
  const std::string common = "run " + kHover + " --quiet --set duration_s=3 --set metrics.settle_s=1 --out ";
  // WHEN it runs as fast as it can, and paced to the wall clock
  ASSERT_EQ(RunCli(common + (dir / "fast").string()).exit_code, 0);
  const CliResult paced = RunCli(common + (dir / "paced").string() + " --realtime");
  ASSERT_EQ(paced.exit_code, 0) << paced.output;
  // THEN the paced one took the wall clock's time (not faster than real time) ...
  const nlohmann::json timing = nlohmann::json::parse(ReadText(dir / "paced" / "timing.json"));
  EXPECT_GE(timing["total_s"].get<double>(), 3.0 - 0.002);
  // ... made the same records (in one process the loop waits for vision, paced or not) ...
  EXPECT_TRUE(ReadText(dir / "fast" / "telemetry.csv") == ReadText(dir / "paced" / "telemetry.csv"));
  // ... and reports its ticks' deadlines and each stage's jitter
  const nlohmann::json m = MetricsOf(dir / "paced");
  EXPECT_EQ(m["realtime_ticks"].get<double>(), 3000);
  EXPECT_TRUE(m.contains("realtime_deadline_miss_percent"));
  EXPECT_TRUE(m.contains("realtime_dynamics_p99_ms"));
  for (const char* stage : {"sensors", "control", "dynamics", "telemetry", "vision_wait"}) {
    EXPECT_GT(timing["realtime_stages"][stage]["calls"].get<long>(), 0) << stage;
  }
  // AND a run as fast as it can has none of it in its metrics (they are wall-clock figures)
  const nlohmann::json fast = MetricsOf(dir / "fast");
  EXPECT_FALSE(fast.contains("realtime_ticks"));
  EXPECT_FALSE(fast.contains("link_commands"));
}

TEST(OnboardLinkTest, AnOnboardComputerStartedByHandConnectsToTheNamedAddress) {
  // GIVEN a run waiting for an on-board computer on a named loopback port
  const auto dir = TempDir("external");
  const int port = 42000 + static_cast<int>(::getpid() % 2000);
  const std::string address = "127.0.0.1:" + std::to_string(port);
  CliResult run;
  std::thread sim([&] {
    run = RunCli("run " + kHover + " --quiet --set duration_s=2 --set metrics.settle_s=1 --onboard lockstep --external --listen " + address +
                 " --out " + (dir / "run").string());
  });
  // WHEN heli-hil-onboard is started on its own and told where
  const std::string onboard = std::filesystem::path(HELI_CLI).parent_path() / "heli-hil-onboard";
  int onboard_exit = -1;
  for (int attempt = 0; attempt < 50 && onboard_exit != 0; ++attempt) {  // until the run listens
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    onboard_exit = std::system((onboard + " --connect " + address + " --timeout-s 1 2>/dev/null").c_str());
  }
  sim.join();
  // THEN the run is made with it
  EXPECT_EQ(onboard_exit, 0);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("waiting for the on-board computer"), std::string::npos);
}

TEST(OnboardLinkTest, AnOnboardComputerThatNeverComesIsExit5WithNothingHalfWritten) {
  const auto dir = TempDir("no_onboard");
  const CliResult r = RunCli("run " + kHover + " --quiet --onboard lockstep --external --set link.connect_timeout_s=0.5"
                             " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("no on-board computer connected"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.partial"));
}

TEST(OnboardLinkTest, AnOnboardProgramThatEndsBeforeConnectingIsExit5AtOnceWithItsStatus) {
  // GIVEN an on-board program that ends at once (as one would that cannot start)
  const auto dir = TempDir("onboard_ends");
  const auto start = std::chrono::steady_clock::now();
  const CliResult r = RunCli("run " + kHover + " --quiet --onboard lockstep --onboard-program /bin/false --out " +
                             (dir / "run").string());
  // THEN the run stops with the link's exit code and the program's status, without waiting out
  // the 20 s connect timeout, and leaves nothing behind
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("ended (exit status 1) before it connected"), std::string::npos) << r.output;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 10.0);
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
}

// An on-board program that is killed 2 s after it starts (heli-hil-onboard under `timeout`).
std::filesystem::path DyingOnboard(const std::filesystem::path& dir) {
  const auto script = dir / "dying_onboard.sh";
  const std::string onboard = std::filesystem::path(HELI_CLI).parent_path() / "heli-hil-onboard";
  WriteText(script, "#!/bin/sh\nexec timeout -s KILL 2 " + onboard + " \"$@\"\n");
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  return script;
}

long Rows(const std::filesystem::path& csv) {
  const std::string text = ReadText(csv);
  return static_cast<long>(std::count(text.begin(), text.end(), '\n')) - 1;
}

TEST(OnboardLinkTest, InRealTimeTheSimulationRunsOnWhenTheOnboardComputerDies) {
  // GIVEN a real-time run of 5 s whose on-board computer is killed after 2 s
  const auto dir = TempDir("onboard_dies_realtime");
  const CliResult r = RunCli("run " + kHover + " --quiet --set duration_s=5 --set metrics.settle_s=1 --onboard realtime --onboard-program " +
                             DyingOnboard(dir).string() + " --out " + (dir / "run").string());
  // THEN the simulation flies on to the end (the servos hold the last command): no link
  // error, every controller cycle recorded, and the metrics say what happened
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.output;
  EXPECT_EQ(Rows(dir / "run" / "telemetry.csv"), 5 * 50);
  const nlohmann::json m = MetricsOf(dir / "run");
  EXPECT_EQ(m["onboard_exit_status"].get<double>(), -1);  // killed
  EXPECT_LT(m["link_commands"].get<double>(), 5 * 50);
  EXPECT_EQ(m["simulated_s"].get<double>(), 5);
}

TEST(OnboardLinkTest, InLockstepAnOnboardComputerThatDiesStopsTheRunWithExit5AndItsRecordsKept) {
  const auto dir = TempDir("onboard_dies_lockstep");
  const CliResult r = RunCli("run " + kHover + " --quiet --set duration_s=30 --onboard lockstep --onboard-program " +
                             DyingOnboard(dir).string() + " --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_code, 5) << r.output;
  EXPECT_NE(r.output.find("the on-board computer closed the link"), std::string::npos) << r.output;
  const long rows = Rows(dir / "run" / "telemetry.csv");
  EXPECT_GT(rows, 0);
  EXPECT_LT(rows, 30 * 50);
}

TEST(OnboardLinkTest, LinkOptionsWithoutALinkOrABadAddressAreBadInput) {
  const auto dir = TempDir("bad_link_options");
  const std::string run = "run " + kHover + " --quiet --out " + (dir / "run").string();
  const CliResult no_link = RunCli(run + " --external");
  EXPECT_EQ(no_link.exit_code, 2) << no_link.output;
  EXPECT_NE(no_link.output.find("--external: needs --onboard"), std::string::npos) << no_link.output;
  const CliResult bad_address = RunCli(run + " --onboard lockstep --listen nowhere");
  EXPECT_EQ(bad_address.exit_code, 2) << bad_address.output;
  EXPECT_NE(bad_address.output.find("--listen 'nowhere': expected HOST:PORT"), std::string::npos) << bad_address.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
}

TEST(OnboardLinkTest, AnUnknownOnboardModeIsBadInputNamingTheKey) {
  const auto dir = TempDir("bad_onboard");
  const CliResult r = RunCli("run " + kHover + " --quiet --set onboard=elsewhere --out " + (dir / "run").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("onboard"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace heli::hil
