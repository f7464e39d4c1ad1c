// Heap allocations per CAN frame sent and received in steady state (expected: 0), over the
// virtual bus with the full CANopen master/drive exchange, and over the cannelloni UDP bus.
// This file replaces the global allocation functions with counting ones.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <new>
#include <string>

#include "interfaces/can/bus.hpp"
#include "interfaces/can/canopen.hpp"
#include "tests/unit/alloc_counter.hpp"

namespace hil::can {
namespace {

using namespace std::chrono_literals;

// One simulated cycle: master SYNC + RPDOs on bus m, drives answer on bus d.
struct Loop {
  std::unique_ptr<CanBus> mbus, dbus;
  Master master{Master::Config{}};
  std::array<DriveNode, kNumDrives> drives{DriveNode{{1}}, DriveNode{{2}}, DriveNode{{3}}, DriveNode{{4}},
                                           DriveNode{{5}}, DriveNode{{6}}, DriveNode{{7}}, DriveNode{{8}}};
  std::int64_t now = 0;
  std::uint64_t frames = 0;

  void Send(CanBus& bus, const FrameOut& out) {
    for (const CanFrame& f : out) {
      ASSERT_EQ(bus.Send(f), SendResult::kOk);
      ++frames;
    }
  }
  void DrainDrives() {
    CanFrame f;
    while (dbus->Receive(f, 0ns)) {
      ++frames;
      FrameOut out;
      for (DriveNode& d : drives) d.OnFrame(f, now, out);
      Send(*dbus, out);
    }
  }
  void DrainMaster() {
    CanFrame f;
    while (mbus->Receive(f, 0ns)) {
      ++frames;
      FrameOut out;
      master.OnFrame(f, now, out);
      Send(*mbus, out);
    }
  }
  void Start() {
    for (DriveNode& d : drives) {
      FrameOut out;
      d.PowerOn(now, out);
      Send(*dbus, out);
    }
    FrameOut out;
    master.Start(now, out);
    Send(*mbus, out);
    DrainDrives();
    DrainMaster();
  }
  void Cycle() {
    now += kSyncPeriodNs;
    FrameOut out;
    master.Tick(now, out);
    master.SendValveCommands({0.01, -0.02, 0.03, -0.04, 0.05, -0.06, 0.07, -0.08}, out);
    Send(*mbus, out);
    DrainDrives();
    for (DriveNode& d : drives) {
      d.SetMeasurement(12.5, 3e6);
      FrameOut o;
      d.Tick(now, o);
      Send(*dbus, o);
    }
    DrainMaster();
  }
};

TEST(CanAllocations, ZeroPerFrameInSteadyStateOverTheVirtualBus) {
  Loop loop;
  loop.mbus = OpenBus("virtual://alloc").bus;
  loop.dbus = OpenBus("virtual://alloc").bus;
  ASSERT_TRUE(loop.mbus && loop.dbus);
  loop.Start();
  for (int i = 0; i < 200; ++i) loop.Cycle();  // warm up (1 s simulated)
  const std::uint64_t frames0 = loop.frames;
  std::uint64_t allocations = 0;
  {
    hil::test::AllocationCounter counter;
    for (int i = 0; i < 2000; ++i) loop.Cycle();  // 10 s simulated
    allocations = counter.Stop();
  }
  const std::uint64_t frames = loop.frames - frames0;
  EXPECT_GT(frames, 2000u * 17 * 2);
  EXPECT_EQ(allocations, 0u) << "allocations over " << frames << " frames sent+received";
  EXPECT_NEAR(loop.drives[7].valve_command(), -0.08, 1e-5);
  EXPECT_EQ(loop.master.lost_drives(), 0);
}

TEST(CanAllocations, ZeroPerFrameInSteadyStateOverUdp) {
  const int pa = 40000 + (::getpid() % 20000), pb = pa + 1;
  auto a = OpenBus("udp://" + std::to_string(pa) + "@127.0.0.1:" + std::to_string(pb)).bus;
  auto b = OpenBus("udp://" + std::to_string(pb) + "@127.0.0.1:" + std::to_string(pa)).bus;
  ASSERT_TRUE(a && b);
  CanFrame f, g;
  ASSERT_EQ(Encode(Tpdo1{1, 1.0, 2.0, 3}, f), Status::kOk);
  for (int i = 0; i < 100; ++i) {
    a->Send(f);
    ASSERT_TRUE(b->Receive(g, 1s));
  }
  std::uint64_t allocations = 0;
  {
    hil::test::AllocationCounter counter;
    for (int i = 0; i < 2000; ++i) {
      a->Send(f);
      if (!b->Receive(g, 1s)) break;
    }
    allocations = counter.Stop();
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace hil::can
