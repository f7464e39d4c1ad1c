// Unit tests of the CAN bus-load meter (interfaces/can/bus_load.*): the worst-case frame length
// of docs/icd.md's "Bus load" table, bad DLCs (clamped to 8 data bytes), error frames (not
// counted), and the load of the drive network's nominal traffic over a window.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "interfaces/can/bus_load.hpp"
#include "interfaces/can/codec.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace hil::can {
namespace {

constexpr std::int64_t kSecondNs = 1'000'000'000;

CanFrame Frame(std::uint32_t id, std::uint8_t dlc) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

TEST(CanBusLoad, FrameBitsAreTheIcdTable) {
  // docs/icd.md, "Bus load": 47 + 8 DLC + floor((34 + 8 DLC - 1) / 4).
  EXPECT_EQ(WorstCaseFrameBits(0), 55u);
  EXPECT_EQ(WorstCaseFrameBits(1), 65u);
  EXPECT_EQ(WorstCaseFrameBits(2), 75u);
  EXPECT_EQ(WorstCaseFrameBits(6), 115u);
  EXPECT_EQ(WorstCaseFrameBits(8), 135u);
  for (std::uint8_t dlc = 0; dlc <= 8; ++dlc)
    EXPECT_EQ(WorstCaseFrameBits(dlc), 47u + 8u * dlc + (34u + 8u * dlc - 1u) / 4u) << int(dlc);
}

TEST(CanBusLoad, FrameBitsOfTheDriveNetworksMessages) {
  CanFrame f;
  ASSERT_EQ(Encode(Tpdo1{3, 1.25, 1.1e7, 0x3}, f), Status::kOk);  // 8 bytes: the longest frame
  EXPECT_EQ(WorstCaseFrameBits(f), 135u);
  ASSERT_EQ(Encode(Rpdo1{3, -0.05, 1}, f), Status::kOk);  // 6 bytes
  EXPECT_EQ(WorstCaseFrameBits(f), 115u);
  ASSERT_EQ(Encode(Sync{true, 7}, f), Status::kOk);  // SYNC with its counter: DLC 1
  EXPECT_EQ(WorstCaseFrameBits(f), 65u);
  ASSERT_EQ(Encode(Sync{false, 0}, f), Status::kOk);  // SYNC without a counter: DLC 0
  EXPECT_EQ(f.dlc, 0);
  EXPECT_EQ(WorstCaseFrameBits(f), 55u);
  ASSERT_EQ(Encode(Heartbeat{5, NmtState::kOperational}, f), Status::kOk);
  EXPECT_EQ(WorstCaseFrameBits(f), 65u);
}

TEST(CanBusLoad, ExtendedAndRemoteFrames) {
  // 29-bit identifier: g = 54 (Davis et al. 2007): 54 + 64 + 13 + floor(117 / 4) = 160.
  EXPECT_EQ(WorstCaseFrameBits(8, true), 160u);
  EXPECT_EQ(WorstCaseFrameBits(Frame(kEffFlag | 0x1234567u, 8)), 160u);
  EXPECT_EQ(WorstCaseFrameBits(0, true), 80u);
  // A remote frame has no data field, whatever its DLC.
  EXPECT_EQ(WorstCaseFrameBits(Frame(kRtrFlag | 0x181u, 8)), 55u);
  EXPECT_EQ(WorstCaseFrameBits(8, false, true), 55u);
}

TEST(CanBusLoad, DlcAbove8IsClampedToEightBytes) {
  // ISO 11898-1: a classic frame with DLC 9..15 carries 8 bytes; larger values are no DLC at all
  // and are taken as the longest frame, so the load is never underestimated.
  for (const std::uint8_t dlc : {9, 12, 15, 16, 200, 255})
    EXPECT_EQ(WorstCaseFrameBits(dlc), WorstCaseFrameBits(8)) << int(dlc);
  BusLoadMeter m(1e6);
  EXPECT_TRUE(m.Add(Frame(0x181, 200)));
  EXPECT_EQ(m.bits(), 135u);
}

TEST(CanBusLoad, ErrorFramesAreNotCounted) {
  BusLoadMeter m(1e6);
  CanFrame e;
  e.error = true;
  e.id = kErrCrtl;
  e.dlc = 8;
  EXPECT_EQ(WorstCaseFrameBits(e), 0u);
  EXPECT_FALSE(m.Add(e));
  EXPECT_EQ(m.frames(), 0u);
  EXPECT_EQ(m.bits(), 0u);
}

// One second of the drive network's cyclic traffic (docs/icd.md, "Bus load"): every 5 ms a SYNC,
// 8 TPDO1 and 8 RPDO1; every 100 ms 9 heartbeats. 418 850 bit/s: 41.9 % of 1 Mbit/s.
void AddOneSecondOfCyclicTraffic(BusLoadMeter& m) {
  CanFrame f;
  for (int cycle = 0; cycle < 200; ++cycle) {
    ASSERT_EQ(Encode(Sync{true, static_cast<std::uint8_t>(1 + cycle % 240)}, f), Status::kOk);
    ASSERT_TRUE(m.Add(f));
    for (std::uint8_t n = 1; n <= kNumDrives; ++n) {
      ASSERT_EQ(Encode(Tpdo1{n, 0.5, 1e7, 0x3}, f), Status::kOk);
      ASSERT_TRUE(m.Add(f));
      ASSERT_EQ(Encode(Rpdo1{n, 0.01, 1}, f), Status::kOk);
      ASSERT_TRUE(m.Add(f));
    }
    if (cycle % 20 == 0) {
      for (std::uint8_t n = 1; n <= kNumDrives; ++n) {
        ASSERT_EQ(Encode(Heartbeat{n, NmtState::kOperational}, f), Status::kOk);
        ASSERT_TRUE(m.Add(f));
      }
      ASSERT_EQ(Encode(Heartbeat{kMasterNodeId, NmtState::kOperational}, f), Status::kOk);
      ASSERT_TRUE(m.Add(f));
    }
  }
}

TEST(CanBusLoad, NominalTrafficIsTheIcdsCyclicLoad) {
  BusLoadMeter m(1e6);
  AddOneSecondOfCyclicTraffic(m);
  const BusLoad l = m.Take(kSecondNs);
  EXPECT_EQ(l.window_ns, kSecondNs);
  EXPECT_EQ(l.frames, 200u * 17u + 10u * 9u);
  EXPECT_EQ(l.bits, 418'850u);
  EXPECT_DOUBLE_EQ(l.load_pct, 41.885);
  // Take started the next window.
  EXPECT_EQ(m.frames(), 0u);
  const BusLoad empty = m.Take(kSecondNs);
  EXPECT_EQ(empty.frames, 0u);
  EXPECT_EQ(empty.bits, 0u);
  EXPECT_EQ(empty.load_pct, 0.0);
}

TEST(CanBusLoad, LoadScalesWithWindowAndBitRate) {
  BusLoadMeter slow(500'000.0);
  AddOneSecondOfCyclicTraffic(slow);
  EXPECT_DOUBLE_EQ(slow.Take(kSecondNs).load_pct, 83.77);  // the ICD: 87 % with EMCY and NMT
  BusLoadMeter m(1e6);
  m.Add(Frame(0x181, 8));
  EXPECT_DOUBLE_EQ(m.Take(kSecondNs / 1000).load_pct, 13.5);  // 135 bits in 1 ms
  EXPECT_DOUBLE_EQ(LoadPercent(135, 135'000, 1e6), 100.0);    // a frame back to back
}

TEST(CanBusLoad, NoWindowOrNoBitRateGivesZeroLoad) {
  BusLoadMeter m(1e6);
  m.Add(Frame(0x080, 1));
  const BusLoad l = m.Take(0);
  EXPECT_EQ(l.frames, 1u);  // the counts are still returned
  EXPECT_EQ(l.bits, 65u);
  EXPECT_EQ(l.load_pct, 0.0);
  EXPECT_EQ(LoadPercent(65, -5, 1e6), 0.0);
  EXPECT_EQ(LoadPercent(65, kSecondNs, 0.0), 0.0);
  EXPECT_EQ(LoadPercent(65, kSecondNs, -1e6), 0.0);
  EXPECT_EQ(LoadPercent(65, kSecondNs, std::numeric_limits<double>::quiet_NaN()), 0.0);
  EXPECT_EQ(LoadPercent(65, kSecondNs, std::numeric_limits<double>::infinity()), 0.0);
}

TEST(CanBusLoad, AddAndTakeDoNotAllocate) {
  BusLoadMeter m(1e6);
  const CanFrame f = Frame(0x181, 8);
  test::AllocationCounter count;
  for (int i = 0; i < 1000; ++i) m.Add(f);
  const BusLoad l = m.Take(kSecondNs);
  EXPECT_EQ(count.Stop(), 0u);
  EXPECT_EQ(l.frames, 1000u);
}

}  // namespace
}  // namespace hil::can
