// simulator/node/drive_bank: the eight simulated drives on a virtual:// CAN bus, with the
// controller's side played by the test on a second endpoint of the same bus, in simulated time.
#include "simulator/node/drive_bank.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "interfaces/can/codec.hpp"
#include "interfaces/node/node.hpp"

namespace hil::sim {
namespace {

using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr double kBitrate = 500'000.0;

// A bus of this test and process alone, so that tests in parallel do not hear each other.
std::string BusUri() {
  static int n = 0;
  return "virtual://drives" + std::to_string(::getpid()) + "_" + std::to_string(++n);
}

std::unique_ptr<can::CanBus> Open(const std::string& uri) {
  can::OpenResult r = can::OpenBus(uri);
  EXPECT_TRUE(r.bus) << r.error;
  return std::move(r.bus);
}

struct Buses {
  Buses() : uri(BusUri()), drives(Open(uri)), controller(Open(uri)) {}
  std::string uri;
  std::unique_ptr<can::CanBus> drives, controller;
};

// Every frame the controller's endpoint has received so far.
std::vector<can::CanFrame> Received(can::CanBus& bus) {
  std::vector<can::CanFrame> v;
  can::CanFrame f;
  while (bus.Receive(f, nanoseconds(0))) v.push_back(f);
  return v;
}

template <typename M>
can::CanFrame Frame(const M& m) {
  can::CanFrame f;
  EXPECT_EQ(can::Encode(m, f), can::Status::kOk);
  return f;
}

can::CanFrame StartAll() { return Frame(can::NmtCommand{can::NmtCommandSpecifier::kStart, 0}); }
can::CanFrame SyncOfStep(std::int64_t k) { return Frame(can::Sync{true, can::SyncCounterOfStep(k)}); }
can::CanFrame Enable(int node, double valve_v) {
  return Frame(can::Rpdo1{static_cast<std::uint8_t>(node), valve_v, can::kControlEnable});
}

std::array<double, can::kNumDrives> Speeds() {
  std::array<double, can::kNumDrives> s{};
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = 0.5 * static_cast<double>(i + 1);
  return s;
}
std::array<double, can::kNumDrives> Pressures() {
  std::array<double, can::kNumDrives> p{};
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = 1e6 * static_cast<double>(i + 1);
  return p;
}

int CountIds(const std::vector<can::CanFrame>& v, std::uint32_t base) {
  int n = 0;
  for (const can::CanFrame& f : v)
    if (f.id > base && f.id <= base + can::kNumDrives) ++n;
  return n;
}

TEST(DriveBank, PowerOnSendsTheEightBootUps) {
  Buses b;
  DriveBank bank(*b.drives, false, kBitrate);
  bank.PowerOn(nanoseconds(0));
  const std::vector<can::CanFrame> got = Received(*b.controller);
  ASSERT_EQ(got.size(), 8u);
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].id, can::kCobHeartbeat + i + 1);
    EXPECT_EQ(got[i].dlc, 1);
    EXPECT_EQ(got[i].data[0], 0) << "boot-up";
  }
  EXPECT_EQ(bank.sent(), 8u);
  EXPECT_EQ(bank.TakeLoad(milliseconds(1000)).frames, 8u);
}

TEST(DriveBank, RealTimeAnswersASyncAtOnceWithTheMeasurementsOfTheLastAdvance) {
  Buses b;
  DriveBank bank(*b.drives, false, kBitrate);
  bank.PowerOn(nanoseconds(0));
  bank.OnFrame(StartAll());
  bank.Advance(milliseconds(1), Speeds(), Pressures());
  Received(*b.controller);
  bank.OnFrame(SyncOfStep(0));
  const std::vector<can::CanFrame> got = Received(*b.controller);
  ASSERT_EQ(CountIds(got, can::kCobTpdo1), 8);
  for (const can::CanFrame& f : got) {
    can::Message m;
    ASSERT_TRUE(can::Decode(f, m).ok());
    if (m.kind != can::MessageKind::kTpdo1) continue;
    const std::size_t i = m.tpdo1.node_id - 1u;
    EXPECT_NEAR(m.tpdo1.speed_rad_s, Speeds()[i], 0.002);
    EXPECT_NEAR(m.tpdo1.pressure_pa, Pressures()[i], 1.0);
  }
  EXPECT_EQ(bank.processed(), 2u);
}

TEST(DriveBank, ADriveNotEnabledBrakesItsWinchAndAnEnabledOneAppliesItsCommand) {
  Buses b;
  DriveBank bank(*b.drives, false, kBitrate);
  bank.PowerOn(nanoseconds(0));
  for (bool brake : bank.Outputs().brake) EXPECT_TRUE(brake);
  bank.OnFrame(StartAll());
  for (int i = 1; i <= can::kNumDrives; ++i) bank.OnFrame(Enable(i, 0.25 * i));
  bank.OnFrame(SyncOfStep(0));
  const DriveOutputs o = bank.Outputs();
  for (std::size_t i = 0; i < o.brake.size(); ++i) {
    EXPECT_FALSE(o.brake[i]) << "drive " << i + 1;
    EXPECT_NEAR(o.valve_v[i], 0.25 * static_cast<double>(i + 1), 1e-5);
  }
}

TEST(DriveBank, RealTimeCountsAFrameNoDriveTakesAndKeepsItInTheLoad) {
  Buses b;
  DriveBank bank(*b.drives, false, kBitrate);
  can::CanFrame outside;
  outside.id = 0x555;
  outside.dlc = 2;
  bank.OnFrame(outside);
  EXPECT_EQ(bank.foreign_ids(), 1u);
  EXPECT_EQ(bank.processed(), 1u);
  EXPECT_EQ(bank.TakeLoad(milliseconds(1000)).frames, 1u);
}

// Lockstep: the controller's frames of a step reach the drives only at the next Advance after
// the SYNC that closes the step, and every Advance ends with TIME of its time.
TEST(DriveBank, LockstepDeliversAStepsFramesAtTheNextAdvanceAndEndsEachStepWithTime) {
  Buses b;
  DriveBank bank(*b.drives, true, kBitrate);
  bank.PowerOn(nanoseconds(0));
  EXPECT_EQ(bank.synced_step(), -1);
  bank.OnFrame(StartAll());
  bank.OnFrame(SyncOfStep(0));  // joining: the SYNC of step 0 closes what came before it
  EXPECT_EQ(bank.synced_step(), 0);
  EXPECT_EQ(bank.processed(), 2u);
  Received(*b.controller);
  bank.Advance(nanoseconds(0), Speeds(), Pressures());
  std::vector<can::CanFrame> got = Received(*b.controller);
  ASSERT_FALSE(got.empty());
  can::Message m;
  ASSERT_TRUE(can::Decode(got.back(), m).ok());
  ASSERT_EQ(m.kind, can::MessageKind::kTime);
  EXPECT_EQ(can::NsOfTime(m.time), 0);
  EXPECT_EQ(CountIds(got, can::kCobTpdo1), 8) << "the SYNC of step 0 is answered at step 0";

  for (int i = 1; i <= can::kNumDrives; ++i) bank.OnFrame(Enable(i, 1.0));
  bank.Advance(milliseconds(5), Speeds(), Pressures());
  for (bool brake : bank.Outputs().brake) EXPECT_TRUE(brake) << "the step's frames are not closed yet";
  bank.OnFrame(SyncOfStep(1));
  EXPECT_EQ(bank.synced_step(), 1);
  for (bool brake : bank.Outputs().brake) EXPECT_TRUE(brake) << "closed, but delivered at the next step";
  Received(*b.controller);
  bank.Advance(milliseconds(10), Speeds(), Pressures());
  for (bool brake : bank.Outputs().brake) EXPECT_FALSE(brake);
  got = Received(*b.controller);
  ASSERT_TRUE(can::Decode(got.back(), m).ok());
  ASSERT_EQ(m.kind, can::MessageKind::kTime);
  EXPECT_EQ(can::NsOfTime(m.time), 10'000'000);
}

TEST(DriveBank, LockstepDropsAFrameFromOutsideAndResendsAStepAskedForAgain) {
  Buses b;
  DriveBank bank(*b.drives, true, kBitrate);
  bank.PowerOn(nanoseconds(0));
  bank.OnFrame(StartAll());
  bank.OnFrame(SyncOfStep(0));
  Received(*b.controller);  // the boot-ups
  bank.Advance(nanoseconds(0), Speeds(), Pressures());
  const std::vector<can::CanFrame> step = Received(*b.controller);
  EXPECT_FALSE(bank.ResendIfAsked()) << "nobody asked";

  can::CanFrame outside;
  outside.id = 0x555;
  outside.dlc = 1;
  bank.OnFrame(outside);
  EXPECT_EQ(bank.foreign_ids(), 1u);
  EXPECT_EQ(bank.processed(), 2u) << "a frame from outside is not the drives'";

  bank.OnFrame(SyncOfStep(0));  // a copy of the SYNC of the step under way: send it again
  EXPECT_TRUE(bank.ResendIfAsked());
  EXPECT_EQ(bank.resends(), 1u);
  const std::vector<can::CanFrame> again = Received(*b.controller);
  ASSERT_EQ(again.size(), step.size());
  for (std::size_t i = 0; i < step.size(); ++i) EXPECT_EQ(again[i].id, step[i].id);
  EXPECT_FALSE(bank.ResendIfAsked());
}

// The stamps are the plant's time plus the log's offset, the run's wall-clock start (here
// 1 January 2024, 00:00:00.25 UTC).
TEST(DriveBank, LogsEveryFrameAtThePlantsTimePlusTheOffsetInCandumpFormat) {
  Buses b;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("drive_bank_" + std::to_string(::getpid()) + ".log");
  constexpr std::int64_t kStartNs = 1'704'067'200'250'000'000;
  {
    DriveBank bank(*b.drives, true, kBitrate);
    bank.EnableLog(path.string(), kStartNs);
    bank.PowerOn(nanoseconds(0));
    bank.OnFrame(StartAll());
    bank.OnFrame(SyncOfStep(0));
    bank.Advance(milliseconds(5), Speeds(), Pressures());
    EXPECT_EQ(bank.LogError(), "");
    EXPECT_EQ(bank.CloseLog(), "");
  }
  std::ifstream in(path);
  std::string first, line, last;
  std::getline(in, first);
  int lines = 1;
  while (std::getline(in, line)) last = line, ++lines;
  EXPECT_EQ(first, "(1704067200.250000) vcan0 701#00");
  EXPECT_EQ(last.rfind("(1704067200.255000) vcan0 100#", 0), 0u) << last;  // TIME, the step's last frame
  EXPECT_GE(lines, 8 + 2 + 8 + 1);
  std::filesystem::remove(path);
}

TEST(DriveBank, ALogThatCannotBeOpenedIsAConfigurationErrorNamingThePath) {
  Buses b;
  DriveBank bank(*b.drives, false, kBitrate);
  try {
    bank.EnableLog("/nonexistent-dir/can.log", 0);
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--can-log"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/can.log"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hil::sim
