// rig/record/can_channel.hpp: CanBatcher's periods and its cut of a full batch; AddCanChannels
// adds a candump log to a recording as a can/<bus> channel of hil::CanFrames, every frame
// there once with its id, flags, data and time, merged by log time, the recording's own
// messages, metadata and attachments unchanged; a bad log leaves the recording as it was.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <vector>

#include "can_frames.h"
#include "interfaces/can/candump_log.hpp"
#include "interfaces/dds/cdr.hpp"
#include "rig/record/can_channel.hpp"
#include "rig/record/mcap_reader.hpp"

namespace hil::record {
namespace {

namespace fs = std::filesystem;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kOffset = 1'700'000'000'000'000'000;  // the log's wall-clock time of log time 0

can::CanFrame Frame(std::uint32_t id, std::int64_t t, std::uint8_t dlc = 2) {
  can::CanFrame f;
  f.id = id;
  f.dlc = dlc;
  for (int i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(id + i);
  f.stamp_ns = t;
  return f;
}

TEST(CanBatcher, OneBatchPerPeriodAndAFullOneIsCut) {
  CanBatcher b(5 * kMs);
  EXPECT_FALSE(b.Add(Frame(0x80, 1 * kMs)));
  EXPECT_FALSE(b.Add(Frame(0x181, 2 * kMs)));
  const auto first = b.Add(Frame(0x80, 6 * kMs));  // the next period completes the first
  ASSERT_TRUE(first);
  EXPECT_EQ(first->period_start_ns, 0);
  EXPECT_EQ(first->frames.size(), 2u);
  for (std::size_t i = 0; i < kMaxFramesPerBatch; ++i) {
    const auto full = b.Add(Frame(0x181, 7 * kMs));
    if (i + 1 < kMaxFramesPerBatch) EXPECT_FALSE(full) << i;
    else {
      ASSERT_TRUE(full);
      EXPECT_EQ(full->frames.size(), kMaxFramesPerBatch);
      EXPECT_EQ(full->period_start_ns, 5 * kMs);
    }
  }
  const auto last = b.Finish();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->frames.size(), 1u);
  EXPECT_EQ(last->period_start_ns, 5 * kMs);
  EXPECT_FALSE(b.Finish());
  EXPECT_THROW(CanBatcher(0), std::invalid_argument);
}

class AddCanChannelsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hil_can_channel_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    mcap_ = (dir_ / "recording.mcap").string();
    McapWriter w;
    ASSERT_TRUE(w.Open(mcap_).ok());
    ASSERT_TRUE(w.AddMetadata("run", {{"scenario", "x"}}).ok());
    ASSERT_TRUE(w.AddAttachment("scenario.yaml", "application/yaml", "name: x\n", 0, 0).ok());
    const std::uint16_t ch = w.AddChannel(0, "hil/alarm", "cdr");
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(w.Write(ch, i, i * 3 * kMs, i * 3 * kMs, "m" + std::to_string(i)).ok());
    ASSERT_TRUE(w.Close().ok());
    // 30 ms of frames: SYNC every 5 ms, a TPDO after each, one extended and one remote frame.
    std::ofstream log(dir_ / "can.log");
    char line[128];
    for (int k = 0; k < 6; ++k) {
      for (const can::CanFrame& f : {Frame(0x80, k * 5 * kMs, 0), Frame(0x181, k * 5 * kMs + kMs, 8)}) {
        can::CanFrame g = f;
        g.stamp_ns += kOffset;
        log.write(line, static_cast<std::streamsize>(can::FormatCandumpLine(g, "vcan0", line, sizeof line)));
      }
    }
    can::CanFrame ext = Frame(0x1234567 | can::kEffFlag, 26 * kMs + kOffset, 1),
                  rtr = Frame(0x701 | can::kRtrFlag, 27 * kMs + kOffset, 0);
    log.write(line, static_cast<std::streamsize>(can::FormatCandumpLine(ext, "vcan0", line, sizeof line)));
    log.write(line, static_cast<std::streamsize>(can::FormatCandumpLine(rtr, "vcan0", line, sizeof line)));
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  std::string mcap_;
};

TEST_F(AddCanChannelsTest, EveryFrameOnceInTimeOrderAndTheRecordingAsItWas) {
  CanChannelsResult r;
  const Status st = AddCanChannels(mcap_, {{(dir_ / "can.log").string(), "plant", kOffset}}, 5 * kMs, &r);
  ASSERT_TRUE(st.ok()) << st.message();
  EXPECT_EQ(r.messages, 10u);
  EXPECT_EQ(r.frames, 14u);
  EXPECT_EQ(r.batches, 6u);
  EXPECT_FALSE(fs::exists(mcap_ + ".can.tmp"));
  McapReader in;
  ASSERT_TRUE(in.Open(mcap_).ok());
  McapMessage m;
  std::uint64_t last = 0, alarms = 0;
  std::vector<hil_CanFrame> frames;
  while (in.Next(m)) {
    EXPECT_GE(m.log_time_ns, last);
    last = m.log_time_ns;
    const McapChannel& ch = in.channels().at(m.channel_id);
    if (ch.topic == "hil/alarm") {
      EXPECT_EQ(m.data, "m" + std::to_string(alarms++));
      continue;
    }
    ASSERT_EQ(ch.topic, "can/plant");
    EXPECT_EQ(in.schemas().at(ch.schema_id).name, "hil::CanFrames");
    EXPECT_EQ(in.schemas().at(ch.schema_id).encoding, "omgidl");
    hil_CanFrames b{};
    std::string why;
    ASSERT_TRUE(
        dds::ReadCdr(std::as_bytes(std::span<const char>(m.data.data(), m.data.size())), &b, &hil_CanFrames_desc, &why))
        << why;
    EXPECT_STREQ(b.bus, "plant");
    EXPECT_EQ(m.log_time_ns, static_cast<std::uint64_t>(b.sample_time_ns));
    for (std::uint32_t k = 0; k < b.frames._length; ++k) frames.push_back(b.frames._buffer[k]);
    dds_sample_free(&b, &hil_CanFrames_desc, DDS_FREE_CONTENTS);
  }
  ASSERT_TRUE(in.status().ok()) << in.status().message();
  EXPECT_EQ(alarms, 10u);
  ASSERT_EQ(frames.size(), 14u);
  EXPECT_EQ(frames[0].id, 0x80u);
  EXPECT_EQ(frames[1].id, 0x181u);
  EXPECT_EQ(frames[1].dlc, 8);
  EXPECT_EQ(frames[1].data[7], 0x181u + 7 - 0x100u);  // octets: the low byte
  EXPECT_EQ(frames[1].receive_time_ns, kMs);
  EXPECT_EQ(frames[12].id, 0x1234567u);
  EXPECT_TRUE(frames[12].extended);
  EXPECT_EQ(frames[13].id, 0x701u);
  EXPECT_TRUE(frames[13].remote);
  ASSERT_EQ(in.metadata().size(), 1u);
  EXPECT_EQ(in.metadata()[0].metadata.at("scenario"), "x");
  ASSERT_EQ(in.attachments().size(), 1u);
  EXPECT_EQ(in.attachments()[0].data, "name: x\n");
}

TEST_F(AddCanChannelsTest, ABadLogLeavesTheRecordingAsItWas) {
  const std::uintmax_t before = fs::file_size(mcap_);
  std::ofstream(dir_ / "bad.log") << "(1700000000.000001) vcan0 080#\nthis is not candump\n";
  const Status st = AddCanChannels(mcap_, {{(dir_ / "bad.log").string(), "plant", kOffset}}, 5 * kMs);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("bad.log' line 2"), std::string::npos) << st.message();
  EXPECT_EQ(fs::file_size(mcap_), before);
  EXPECT_FALSE(fs::exists(mcap_ + ".can.tmp"));
  const Status missing = AddCanChannels(mcap_, {{(dir_ / "none.log").string(), "plant", 0}}, 5 * kMs);
  EXPECT_NE(missing.message().find("none.log"), std::string::npos) << missing.message();
}

}  // namespace
}  // namespace hil::record
