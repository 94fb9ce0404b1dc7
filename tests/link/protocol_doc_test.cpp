// docs/protocol.md is what outsiders build from (examples/python_onboard/onboard.py was written
// from it alone): its tables must say what the code's encoder writes. Each figure is read from
// the page and checked against the bytes link/wire.cpp produces.
#include <gtest/gtest.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <string>

#include "link/wire.h"

namespace heli::link {
namespace {

// The tests run in the source tree (ctest's WORKING_DIRECTORY).
std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The number right after `prefix`, on the first line of the page holding `line_key` there (the
// whole page when it is empty); -1 when the page does not say. (No std::regex: GCC 12 warns in
// it at -O1 with the sanitizers.)
long Stated(const std::string& page, const std::string& prefix, const std::string& line_key = "") {
  std::size_t at = line_key.empty() ? 0 : page.find(line_key);
  if (at == std::string::npos) return -1;
  const std::size_t line_end = line_key.empty() ? std::string::npos : page.find('\n', at);
  at = page.find(prefix, at);
  if (at == std::string::npos || at > line_end) return -1;
  at += prefix.size();
  std::size_t digits = 0;
  while (at + digits < page.size() && std::isdigit(static_cast<unsigned char>(page[at + digits]))) ++digits;
  return digits ? std::stol(page.substr(at, digits)) : -1;
}

std::size_t PayloadBytes(const Message& message) { return Encode(1, message).size() - kHeaderBytes; }

// A frame's payload with `n` samples of each kind, the others empty.
template <class S>
std::size_t FrameBytes(std::vector<S> SensorFrame::*samples, std::size_t n) {
  SensorFrame frame;
  (frame.*samples).assign(n, S{});
  return PayloadBytes(frame);
}

class ProtocolDocTest : public ::testing::Test {
 protected:
  const std::string page_ = ReadFile("docs/protocol.md");
};

TEST_F(ProtocolDocTest, TheTitleAndTheHeaderTableGiveTheCodesVersion) {
  ASSERT_FALSE(page_.empty()) << "docs/protocol.md not found from the working directory";
  EXPECT_EQ(Stated(page_, "# The heli-hil link protocol, version "), kProtocolVersion);
  EXPECT_EQ(Stated(page_, "protocol version, `u16` = "), kProtocolVersion);
  EXPECT_NE(page_.find("A " + std::to_string(kHeaderBytes) + "-byte header"), std::string::npos);
}

TEST_F(ProtocolDocTest, TheLimitsAreTheCodes) {
  EXPECT_EQ(Stated(page_, "exceeds the channel's limit: **"), static_cast<long>(kMaxDatagramBytes));
  EXPECT_NE(page_.find("IMU count | `u8` (≤ " + std::to_string(kMaxSamplesPerFrame) + ")"), std::string::npos);
  EXPECT_NE(page_.find("feature count | `u16` (≤ " + std::to_string(kMaxFeatures) + ")"), std::string::npos);
}

TEST_F(ProtocolDocTest, EveryRecordsSizeIsWhatTheEncoderWrites) {
  // GIVEN the sizes the page states
  // WHEN the encoder writes one more of each
  // THEN each takes exactly the bytes the page says
  EXPECT_EQ(Stated(page_, "per sample (", "| IMU count |"),
            static_cast<long>(FrameBytes(&SensorFrame::imu, 1) - FrameBytes(&SensorFrame::imu, 0)));
  EXPECT_EQ(Stated(page_, "per sample (", "| AHRS count |"),
            static_cast<long>(FrameBytes(&SensorFrame::ahrs, 1) - FrameBytes(&SensorFrame::ahrs, 0)));
  EXPECT_EQ(Stated(page_, "per sample (", "| altimeter count |"),
            static_cast<long>(FrameBytes(&SensorFrame::altimeter, 1) - FrameBytes(&SensorFrame::altimeter, 0)));
  EXPECT_EQ(Stated(page_, "per sample (", "| servo count |"),
            static_cast<long>(FrameBytes(&SensorFrame::servo, 1) - FrameBytes(&SensorFrame::servo, 0)));
  VisionCycleMsg cycle;
  const std::size_t no_features = PayloadBytes(cycle);
  cycle.features.resize(1);
  EXPECT_EQ(Stated(page_, "per feature (", "| feature count |"),
            static_cast<long>(PayloadBytes(cycle) - no_features));
  // field_seq u32, cycle_us i64, the estimate, feature count u16
  EXPECT_EQ(Stated(page_, "**NavEstimate** ("), static_cast<long>(no_features - 4 - 8 - 2));
  EXPECT_EQ(Stated(page_, "design point count | `u16` ("), 38);
}

TEST_F(ProtocolDocTest, ThePythonExampleSpeaksTheCodesVersion) {
  const std::string example = ReadFile("examples/python_onboard/onboard.py");
  ASSERT_FALSE(example.empty());
  EXPECT_EQ(Stated(example, "\nVERSION = "), kProtocolVersion);
}

}  // namespace
}  // namespace heli::link
