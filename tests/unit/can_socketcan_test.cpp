// SocketCAN test binary, run by the VM stage inside a guest with a real vcan0 (NOT registered
// with ctest: this host's kernel has no AF_CAN). See docs/icd.md (part 2, CAN), "VM stage".
//
// Environment:
//   HIL_CAN_IFACE              interface (default vcan0)
//   HIL_CAN_SENT_LOG           if set, the frames of the nominal cycle are written there in
//                              candump -l format (compare with `candump -l IFACE`)
//   HIL_CAN_INJECT_TIMEOUT_S   seconds to wait for the injected frames after READY (default 10)
//   HIL_CAN_EXPECT_ERROR_FRAME 0 = do not require the injected error frame (default 1)
// Exit code: 0 all tests passed, 1 a test failed (GoogleTest). Stdout carries the lines
// "READY", "INJECTED <kind> <frame> <reason>" and "SURVIVED" (one each, flushed).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "interfaces/can/bus.hpp"
#include "interfaces/can/candump_log.hpp"
#include "interfaces/can/canopen.hpp"
#include "interfaces/time/deadline.hpp"

namespace hil::can {
namespace {

using namespace std::chrono_literals;

std::string Iface() {
  const char* e = std::getenv("HIL_CAN_IFACE");
  return e && *e ? e : "vcan0";
}

std::vector<CanFrame> NominalCycle() {
  std::vector<CanFrame> v;
  CanFrame f;
  Encode(NmtCommand{NmtCommandSpecifier::kStart, 0}, f);
  v.push_back(f);
  Encode(Sync{true, 1}, f);
  v.push_back(f);
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) {
    Encode(Tpdo1{n, 2.5 * n - 11.0, 1.5e6 * n - 6e6, kStatusReady | kStatusEnabled}, f);
    v.push_back(f);
  }
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) {
    Encode(Rpdo1{n, 0.0125 * n - 0.05, kControlEnable}, f);
    v.push_back(f);
  }
  for (std::uint8_t n = 1; n <= kNumDrives; ++n) {
    Encode(Heartbeat{n, NmtState::kOperational}, f);
    v.push_back(f);
  }
  Encode(Heartbeat{kMasterNodeId, NmtState::kOperational}, f);
  v.push_back(f);
  return v;
}

std::string Text(const CanFrame& f) {
  char buf[128];
  FormatCandumpLine(f, "x", buf, sizeof buf);
  std::string s(buf);
  s = s.substr(s.find(" x ") + 3);
  if (!s.empty() && s.back() == '\n') s.pop_back();
  return s;
}

TEST(SocketCan, Opens) {
  OpenResult r = OpenBus("socketcan://" + Iface());
  ASSERT_NE(r.bus, nullptr) << r.error;
  EXPECT_EQ(r.bus->name(), Iface());
}

TEST(SocketCan, SendsTheNominalCycleAndAnotherSocketReceivesIt) {
  OpenResult tx = OpenBus("socketcan://" + Iface());
  OpenResult rx = OpenBus("socketcan://" + Iface());
  ASSERT_NE(tx.bus, nullptr) << tx.error;
  ASSERT_NE(rx.bus, nullptr) << rx.error;
  CandumpLogger log;
  if (const char* path = std::getenv("HIL_CAN_SENT_LOG"); path && *path) {
    std::string err;
    ASSERT_TRUE(log.Open(path, err)) << err;
  }
  const std::vector<CanFrame> cycle = NominalCycle();
  for (CanFrame f : cycle) {
    f.stamp_ns = time::WallClock{}.Now().count();
    ASSERT_EQ(tx.bus->Send(f), SendResult::kOk) << Text(f);
    if (log.is_open()) log.Write(f, Iface());
  }
  log.Close();
  EXPECT_EQ(tx.bus->counters().sent, cycle.size());
  for (const CanFrame& want : cycle) {
    CanFrame got;
    ASSERT_TRUE(rx.bus->Receive(got, 2s)) << "missing " << Text(want);
    EXPECT_EQ(Text(got), Text(want));
    EXPECT_GT(got.stamp_ns, 1600000000LL * 1000000000) << "kernel timestamp (SO_TIMESTAMPNS)";
    Message m;
    EXPECT_TRUE(Decode(got, m).ok()) << Text(got);
  }
  std::printf("SENT %zu frames on %s\n", cycle.size(), Iface().c_str());
  std::fflush(stdout);
}

TEST(SocketCan, KernelFiltersPassOnlyTheSelectedFrames) {
  OpenResult tx = OpenBus("socketcan://" + Iface());
  OpenResult rx = OpenBus("socketcan://" + Iface());
  ASSERT_NE(tx.bus, nullptr) << tx.error;
  ASSERT_NE(rx.bus, nullptr) << rx.error;
  const CanFilter tpdo_only[] = {{0x180, 0x780}};
  ASSERT_TRUE(rx.bus->SetFilters(tpdo_only));
  for (const CanFrame& f : NominalCycle()) ASSERT_EQ(tx.bus->Send(f), SendResult::kOk);
  int got = 0;
  CanFrame f;
  while (rx.bus->Receive(f, 200ms)) {
    EXPECT_EQ(f.id & 0x780u, 0x180u) << Text(f);
    ++got;
  }
  EXPECT_EQ(got, kNumDrives);
}

TEST(SocketCan, ReportsInjectedBadFramesAndSurvives) {
  OpenResult r = OpenBus("socketcan://" + Iface());
  ASSERT_NE(r.bus, nullptr) << r.error;
  int timeout_s = 10;
  if (const char* e = std::getenv("HIL_CAN_INJECT_TIMEOUT_S"); e && *e) timeout_s = std::atoi(e);
  // HIL_CAN_EXPECT_ERROR_FRAME=0: do not wait for (nor require) the injected error frame.
  const char* ee = std::getenv("HIL_CAN_EXPECT_ERROR_FRAME");
  const bool expect_error_frame = !(ee && std::strcmp(ee, "0") == 0);
  Decoder dec;
  bool wrong_dlc = false, unknown_id = false, error_frame = !expect_error_frame;
  std::printf("READY\n");
  std::fflush(stdout);
  const time::Deadline deadline{std::chrono::seconds(timeout_s)};
  while (!(wrong_dlc && unknown_id && error_frame) && !deadline.Expired()) {
    CanFrame f;
    if (!r.bus->Receive(f, 100ms)) continue;
    Message m;
    const DecodeResult res = dec.Decode(f, m);
    const char* kind = nullptr;
    std::string reason = res.reason;
    if (res.status == Status::kWrongDlc) {
      kind = "wrong_dlc";
      wrong_dlc = true;
    } else if (res.status == Status::kUnknownId) {
      kind = "unknown_id";
      unknown_id = true;
    } else if (res.status == Status::kErrorFrame) {
      kind = "error_frame";
      error_frame = true;
      char buf[160];
      reason = DescribeErrorFrame(f, buf, sizeof buf);
    } else if (!res.ok()) {
      kind = "rejected";
    } else {
      kind = "valid";
    }
    std::printf("INJECTED %s %s %s\n", kind, Text(f).c_str(), reason.c_str());
    std::fflush(stdout);
  }
  EXPECT_TRUE(wrong_dlc) << "no frame with a wrong DLC (e.g. cansend " << Iface() << " 181#0102)";
  EXPECT_TRUE(unknown_id) << "no frame with an unknown id (e.g. cansend " << Iface() << " 123#DEADBEEF)";
  EXPECT_TRUE(error_frame) << "no error frame (set HIL_CAN_EXPECT_ERROR_FRAME=0 if the kernel "
                              "refuses to send one)"
                           << " (e.g. cansend " << Iface() << " 20000004#0004000000000000)";
  const BusCounters c = r.bus->counters();
  EXPECT_GE(c.errors, expect_error_frame ? 1u : 0u);
  // Survives: the bus still sends and decodes.
  CanFrame f;
  ASSERT_EQ(Encode(Heartbeat{kMasterNodeId, NmtState::kOperational}, f), Status::kOk);
  EXPECT_EQ(r.bus->Send(f), SendResult::kOk);
  std::printf(
      "SURVIVED received=%llu errors=%llu wrong_dlc=%llu unknown_id=%llu "
      "error_frames=%llu\n",
      static_cast<unsigned long long>(c.received), static_cast<unsigned long long>(c.errors),
      static_cast<unsigned long long>(dec.counters().wrong_dlc),
      static_cast<unsigned long long>(dec.counters().unknown_id),
      static_cast<unsigned long long>(dec.counters().error_frames));
  std::fflush(stdout);
}

TEST(SocketCan, UnknownInterfaceFailsWithAMessage) {
  OpenResult r = OpenBus("socketcan://nocan9");
  EXPECT_EQ(r.bus, nullptr);
  EXPECT_NE(r.error.find("no CAN interface \"nocan9\""), std::string::npos) << r.error;
}

}  // namespace
}  // namespace hil::can
