// heli-hil campaign --backend slurm on a real one-node Slurm cluster (Debian's slurm-wlm and
// munge, started by campaign/slurm/one-node-cluster.sh for this suite): the same summary as the
// local backend, and a task cancelled mid-run (scancel) is the only run the same command
// submits again. Skipped only where Slurm is not installed or the tests do not run as root.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "../hil/cli_support.h"

namespace heli::campaign {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using namespace heli::hil::testing;

// Waits up to `seconds` for `done`; whether it came.
template <class F>
bool WaitFor(F done, int seconds) {
  for (int i = 0; i < 10 * seconds; ++i) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return done();
}

class SlurmBackendTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (RunShell("command -v sbatch slurmctld slurmd munged").exit_code != 0) {
      skip_reason_ = "slurm-wlm or munge is not installed";
      return;
    }
    if (geteuid() != 0) {
      skip_reason_ = "a one-node cluster's slurmd runs as root";
      return;
    }
    cluster_ = TempDir("slurm_cluster");
    // Ports of this test process's own: two test runs on one machine start two clusters.
    const long base = 6900 + 2 * (static_cast<long>(::getpid()) % 500);
    setenv("HELI_SLURMCTLD_PORT", std::to_string(base).c_str(), 1);
    setenv("HELI_SLURMD_PORT", std::to_string(base + 1).c_str(), 1);
    const CliResult started =
        RunShell(std::string(HELI_SOURCE_DIR) + "/campaign/slurm/one-node-cluster.sh start " + cluster_.string());
    if (started.exit_code != 0) {
      setup_error_ = started.output;
      return;
    }
    setenv("SLURM_CONF", (cluster_ / "slurm.conf").c_str(), 1);
  }
  static void TearDownTestSuite() {
    if (cluster_.empty()) return;
    RunShell(std::string(HELI_SOURCE_DIR) + "/campaign/slurm/one-node-cluster.sh stop " + cluster_.string());
  }
  void SetUp() override {
    if (!skip_reason_.empty()) GTEST_SKIP() << skip_reason_;
    ASSERT_TRUE(setup_error_.empty()) << "the one-node cluster did not start:\n" << setup_error_;
    dir_ = TempDir("slurm_campaign");
    WriteText(dir_ / "hover.yaml",
              ShortScenario(3.0, "metrics: {settle_s: 1}  # the hold judged after the first second\ncriteria:\n  - {metric: hold_horizontal_error_max_m, max: 0.91}\n"));
    WriteText(dir_ / "dispersed.yaml",
              "scenario: hover.yaml\nruns: 3\nseed: 8\ndispersions:\n"
              "  - {key: plant.environment.turbulence.w20_kt, uniform: {low: 0, high: 10}}\n"
              "  - {key: initial.heading_deg, uniform: {low: -45, high: 45}}\n");
  }
  CliResult Campaign(const fs::path& out, const std::string& extra) const {
    return RunCli("campaign " + (dir_ / "dispersed.yaml").string() + " --out " + out.string() + " " + extra);
  }
  // Until the campaign's collecting job has written its tables (and ended).
  static bool Collected(const fs::path& out) {
    return WaitFor([&] { return fs::exists(out / "summary.csv") && fs::exists(out / "statistics.csv"); }, 180) &&
           WaitFor([&] { return RunShell("squeue -h -n heli-campaign,heli-campaign-collect").output.empty(); }, 60);
  }

  static inline fs::path cluster_;
  static inline std::string skip_reason_, setup_error_;
  fs::path dir_;
};

TEST_F(SlurmBackendTest, AJobArrayGivesTheLocalSummaryAndACancelledTaskIsTheOnlyOneSubmittedAgain) {
  const CliResult local = Campaign(dir_ / "local", "--jobs 2");
  ASSERT_EQ(local.exit_code, 0) << local.output;
  const std::string summary = ReadText(dir_ / "local" / "summary.csv");

  // A job array and a job that collects once it ends.
  const CliResult submitted = Campaign(dir_ / "slurm", "--backend slurm");
  ASSERT_EQ(submitted.exit_code, 0) << submitted.output;
  EXPECT_THAT(submitted.output, HasSubstr("submitted 3 runs as job array"));
  ASSERT_TRUE(Collected(dir_ / "slurm")) << RunShell("squeue; cat " + (dir_ / "slurm/slurm/*.out").string()).output;
  EXPECT_EQ(ReadText(dir_ / "slurm" / "summary.csv"), summary);
  EXPECT_THAT(RunCli("campaign status " + (dir_ / "slurm").string()).output, HasSubstr("3 done, 0 failed"));

  // Several runs a task (what a campaign larger than Slurm's array limit is split into): the same runs
  const CliResult paired = Campaign(dir_ / "paired", "--backend slurm --runs-per-task 2");
  ASSERT_EQ(paired.exit_code, 0) << paired.output;
  EXPECT_THAT(paired.output, HasSubstr("submitted 3 runs as job array"));
  EXPECT_THAT(paired.output, HasSubstr("(2 tasks of up to 2 runs)"));
  EXPECT_EQ(ReadText(dir_ / "paired" / "slurm" / "submission_0.txt"), "0 1\n2\n");
  ASSERT_TRUE(Collected(dir_ / "paired")) << RunShell("cat " + (dir_ / "paired/slurm/*.out").string()).output;
  EXPECT_EQ(ReadText(dir_ / "paired" / "summary.csv"), summary);

  // WHEN a task is cancelled while its run flies (runs of 120 s: seconds of wall time), then the same command
  const fs::path cancelled = dir_ / "cancelled";
  const CliResult long_runs = Campaign(cancelled, "--backend slurm --set duration_s=120");
  ASSERT_EQ(long_runs.exit_code, 0) << long_runs.output;
  // (while they are queued or flying, the same command refuses: it would start them twice)
  const CliResult twice = Campaign(cancelled, "--backend slurm --set duration_s=120");
  EXPECT_EQ(twice.exit_code, 2) << twice.output;
  EXPECT_THAT(twice.output, HasSubstr("still queued or running"));
  std::string array;
  std::istringstream(ReadText(cancelled / "slurm" / "jobs.txt")) >> array >> array;
  ASSERT_TRUE(WaitFor([&] { return fs::exists(cancelled / "run_0000.log"); }, 60));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // under way
  ASSERT_EQ(RunShell("scancel " + array + "_0").exit_code, 0);
  ASSERT_TRUE(Collected(cancelled));
  EXPECT_THAT(RunCli("campaign status " + cancelled.string()).output, HasSubstr("2 done"));
  const auto kept = fs::last_write_time(cancelled / "run_0001" / "metrics.json");
  const CliResult again = Campaign(cancelled, "--backend slurm --set duration_s=120");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  // THEN only the cancelled run is submitted; every run then has its metrics once
  EXPECT_THAT(again.output, HasSubstr("submitted 1 runs"));
  fs::remove(cancelled / "summary.csv");
  ASSERT_TRUE(Collected(cancelled));
  EXPECT_THAT(RunCli("campaign status " + cancelled.string()).output, HasSubstr("3 done, 0 failed"));
  EXPECT_EQ(fs::last_write_time(cancelled / "run_0001" / "metrics.json"), kept);
}

TEST_F(SlurmBackendTest, TheGustyHoverCampaignGivesTheSameSummaryOnOneWorkerTwoWorkersAndTheCluster) {
  // The repository's own campaign, shortened: eight 10 s runs with every dispersion drawn.
  const std::string campaign = std::string(HELI_SOURCE_DIR) + "/campaigns/gusty_hover_dispersed.yaml";
  const auto run = [&](const char* name, const std::string& backend) {
    const fs::path out = dir_ / name;
    const CliResult result = RunCli("campaign " + campaign + " --runs 8 --set duration_s=10 --out " + out.string() +
                                    " " + backend);
    EXPECT_EQ(result.exit_code, 0) << result.output;
    return out;
  };
  const fs::path one = run("one", "--backend local --jobs 1");
  const fs::path two = run("two", "--backend local --jobs 2");
  const fs::path cluster = run("cluster", "--backend slurm");
  ASSERT_TRUE(Collected(cluster)) << RunShell("squeue; cat " + (cluster / "slurm/*.out").string()).output;
  const std::string summary = ReadText(one / "summary.csv");
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 9) << summary;
  EXPECT_EQ(ReadText(two / "summary.csv"), summary);
  EXPECT_EQ(ReadText(cluster / "summary.csv"), summary);
  EXPECT_EQ(ReadText(cluster / "statistics.csv"), ReadText(one / "statistics.csv"));
}

}  // namespace
}  // namespace heli::campaign
