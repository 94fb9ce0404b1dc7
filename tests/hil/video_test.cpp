// --video: camera.mp4 plays (ffprobe reads its stream and counts its frames), and writing it
// changes none of the run's results.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>

#include "cli_support.h"

namespace heli::hil {
namespace {

using ::testing::HasSubstr;
using namespace heli::hil::testing;

std::string Ffprobe(const std::filesystem::path& video) {
  const std::string command = "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                              "stream=codec_name,width,height,nb_read_frames -of default=nw=1 " +
                              video.string() + " 2>&1";
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char buffer[512];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) out.append(buffer, n);
  pclose(pipe);
  return out;
}

TEST(VideoTest, CameraVideoPlaysWithOneFramePerVisionCycleAndChangesNoResult) {
  // GIVEN a 2 s run with a shade sliding in, with and without --video
  const auto dir = TempDir("video");
  const auto scenario = dir / "scenario.yaml";
  WriteText(scenario, ShortScenario(2.0, "scene_params:\n  image_occluders:\n"
                                         "    - {side: left, start_s: 0.5, ramp_s: 0.5, fraction: 0.4}\n"));
  const auto with = dir / "with", without = dir / "without";
  ASSERT_EQ(RunCli("run " + scenario.string() + " --quiet --video --out " + with.string()).exit_code, 0);
  ASSERT_EQ(RunCli("run " + scenario.string() + " --quiet --out " + without.string()).exit_code, 0);
  // THEN ffprobe decodes 50 frames (25 Hz vision) of 756 x 576 (a field's lines doubled)
  ASSERT_EQ(std::system("command -v ffprobe > /dev/null"), 0) << "ffprobe is missing: ./hil.sh installs ffmpeg";
  const std::string probe = Ffprobe(with / "camera.mp4");
  EXPECT_THAT(probe, HasSubstr("width=756"));
  EXPECT_THAT(probe, HasSubstr("height=576"));
  EXPECT_THAT(probe, HasSubstr("nb_read_frames=50"));
  EXPECT_THAT(ReadText(with / "index.html"), HasSubstr("camera.mp4"));
  // AND the results are the same bits
  for (const char* file : {"telemetry.csv", "features.csv", "metrics.json"}) {
    EXPECT_EQ(ReadText(with / file), ReadText(without / file)) << file;
  }
  EXPECT_FALSE(std::filesystem::exists(without / "camera.mp4"));
}

}  // namespace
}  // namespace heli::hil
