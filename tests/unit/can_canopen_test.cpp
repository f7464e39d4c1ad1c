// Unit tests of the CANopen drive and master logic (interfaces/can/canopen.*). Time is simulated:
// a step of 1 ms; frames produced by one node are handed to the others in the same step.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "interfaces/can/canopen.hpp"

namespace hil::can {
namespace {

constexpr std::int64_t kMs = 1'000'000;

// A simulated network: the master and eight drives, frames delivered to all but the sender.
struct Network {
  Master master{Master::Config{}};
  std::vector<DriveNode> drives;
  std::vector<CanFrame> log;  // every frame on the bus
  bool master_heartbeat_enabled = true;
  bool drive3_silent = false;
  std::int64_t now = 0;

  Network() {
    for (std::uint8_t n = 1; n <= kNumDrives; ++n) drives.emplace_back(DriveNode::Config{n});
  }

  void Deliver(const FrameOut& out, int sender) {  // sender -1 = master
    for (const CanFrame& f : out) {
      if (sender == -1 && !master_heartbeat_enabled && f.id == 0x700u + kMasterNodeId) continue;
      if (drive3_silent && f.id > 0x080 && (f.id & 0x7F) == 3) continue;  // T3 is off the bus
      log.push_back(f);
      FrameOut replies;
      if (sender != -1) master.OnFrame(f, now, replies);
      for (int i = 0; i < kNumDrives; ++i)
        if (i != sender) drives[i].OnFrame(f, now, replies);
      if (replies.size() > 0) Deliver(replies, -2);  // replies: from "someone", to everyone
    }
  }

  void PowerOn() {
    for (int i = 0; i < kNumDrives; ++i) {
      FrameOut out;
      drives[i].PowerOn(now, out);
      Deliver(out, i);
    }
    FrameOut out;
    master.Start(now, out);
    Deliver(out, -1);
  }

  void Step(const std::array<double, kNumDrives>& valve) {
    now += kMs;
    FrameOut out;
    master.Tick(now, out);
    const bool sync = std::any_of(out.begin(), out.end(), [](const CanFrame& f) { return f.id == 0x080; });
    Deliver(out, -1);
    if (sync) {
      FrameOut cmd;
      master.SendValveCommands(valve, cmd);
      Deliver(cmd, -1);
    }
    for (int i = 0; i < kNumDrives; ++i) {
      FrameOut o;
      drives[i].Tick(now, o);
      Deliver(o, i);
    }
  }
};

std::array<double, kNumDrives> Valves(double v) {
  std::array<double, kNumDrives> a;
  a.fill(v);
  return a;
}

TEST(CanOpen, BootsToPreOperationalThenMasterStartsAll) {
  Network net;
  net.PowerOn();
  // Boot-up messages (state 0) from every drive, then NMT start all.
  int bootups = 0;
  for (const CanFrame& f : net.log)
    if ((f.id & 0x780) == 0x700 && f.dlc == 1 && f.data[0] == 0 && f.id != 0x710) ++bootups;
  EXPECT_EQ(bootups, kNumDrives);
  for (const DriveNode& d : net.drives) EXPECT_EQ(d.state(), NmtState::kOperational);
}

TEST(CanOpen, SyncDrivesPdoExchangeAndRpdoIsAppliedAtNextSync) {
  Network net;
  net.PowerOn();
  for (int i = 0; i < kNumDrives; ++i) net.drives[i].SetMeasurement(1.5 * (i + 1), 1e6 * (i + 1));
  net.Step(Valves(0.0421));  // t = 1 ms: first SYNC (master starts SYNC at t=0+... )
  for (int k = 0; k < 20; ++k) net.Step(Valves(0.0421));
  for (const DriveNode& d : net.drives) EXPECT_NEAR(d.valve_command(), 0.0421, 1e-5);
  bool stale = true;
  const Tpdo1 t = net.master.Measurement(4, net.now, stale);
  EXPECT_FALSE(stale);
  EXPECT_NEAR(t.speed_rad_s, 6.0, 0.002);
  EXPECT_NEAR(t.pressure_pa, 4e6, 1);
  EXPECT_TRUE(t.status_word & kStatusEnabled);
  EXPECT_FALSE(t.status_word & kStatusBrakeEngaged) << "an enabled drive has its brake released";
  // SYNC every 5 ms: 21 ms -> 5 SYNCs (t = 1, 6, 11, 16, 21 ms).
  EXPECT_EQ(net.master.counters().syncs, 5u);
  EXPECT_EQ(net.master.counters().tpdos, 5u * kNumDrives);
  EXPECT_EQ(net.drives[0].counters().tpdos, 5u);
}

// In lockstep the SYNC's arrival tells the simulator that the master's frames of a cycle are in
// (docs/icd.md, "Lockstep"), so nothing may follow it in the cycle: the heartbeat goes first.
TEST(CanOpen, TheSyncIsTheLastFrameOfTheMastersCycle) {
  Network net;
  net.PowerOn();
  int cycles_with_both = 0;
  for (int k = 0; k < 250; ++k) {
    net.now += kMs;
    FrameOut out;
    net.master.Tick(net.now, out);
    bool sync = false, heartbeat = false;
    for (const CanFrame& f : out) {
      EXPECT_FALSE(sync) << "a frame (id 0x" << std::hex << f.id << ") after the SYNC at t = " << std::dec << net.now;
      if (f.id == 0x080) sync = true;
      if (f.id == 0x700 + kMasterNodeId) heartbeat = true;
    }
    if (sync && heartbeat) ++cycles_with_both;
  }
  EXPECT_GE(cycles_with_both, 2) << "250 ms: heartbeats at 100 and 200 ms fall on SYNC cycles";
}

TEST(CanOpen, HeartbeatsEvery100ms) {
  Network net;
  net.PowerOn();
  net.log.clear();
  for (int k = 0; k < 1000; ++k) net.Step(Valves(0.0));
  int drive_hb = 0, master_hb = 0;
  for (const CanFrame& f : net.log) {
    if (f.id == 0x710) ++master_hb;
    else if ((f.id & 0x780) == 0x700) ++drive_hb;
  }
  EXPECT_EQ(master_hb, 10);
  EXPECT_EQ(drive_hb, 10 * kNumDrives);
  EXPECT_EQ(net.master.lost_drives(), 0);
}

TEST(CanOpen, DriveZeroesValveAndSendsEmcyWhenMasterHeartbeatStops) {
  Network net;
  net.PowerOn();
  for (int k = 0; k < 250; ++k) net.Step(Valves(0.08));
  ASSERT_NEAR(net.drives[0].valve_command(), 0.08, 1e-5);
  // The last master heartbeat went out at t = 200 ms; stop it.
  net.master_heartbeat_enabled = false;
  const std::int64_t last_hb = 200 * kMs;
  std::int64_t zeroed_at = -1;
  std::size_t first = net.log.size();
  while (net.now < 600 * kMs) {
    net.Step(Valves(0.08));
    if (zeroed_at < 0 && net.drives[0].valve_command() == 0.0) zeroed_at = net.now;
  }
  ASSERT_GT(zeroed_at, 0);
  EXPECT_GT(zeroed_at, last_hb + kHeartbeatTimeoutNs - kMs) << "not before the timeout";
  EXPECT_LE(zeroed_at, last_hb + kHeartbeatTimeoutNs) << "within the timeout";
  for (const DriveNode& d : net.drives) {
    EXPECT_EQ(d.valve_command(), 0.0);
    EXPECT_TRUE(d.master_lost());
    EXPECT_EQ(d.counters().heartbeat_losses, 1u);
  }
  // Each drive fell back to pre-operational (heartbeat 0x7F) when it lost the master.
  int preop = 0;
  for (std::size_t i = first; i < net.log.size(); ++i)
    if ((net.log[i].id & 0x780) == 0x700 && net.log[i].id != 0x710 && net.log[i].data[0] == 0x7F) ++preop;
  EXPECT_GE(preop, kNumDrives);
  int emcy = 0;
  for (std::size_t i = first; i < net.log.size(); ++i) {
    const CanFrame& f = net.log[i];
    if ((f.id & 0x780) == 0x080 && f.id != 0x080) {
      ++emcy;
      EXPECT_EQ(f.data[0] | (f.data[1] << 8), kEmcyHeartbeatLost);
      EXPECT_TRUE(f.data[2] & kErrRegCommunication);
    }
  }
  EXPECT_EQ(emcy, kNumDrives);
  EXPECT_TRUE(net.master.drive(1).emcy_active);
  // Master back: EMCY error reset, the master restarts the drives, valves follow again.
  net.master_heartbeat_enabled = true;
  for (int k = 0; k < 300; ++k) net.Step(Valves(0.03));
  for (const DriveNode& d : net.drives) {
    EXPECT_FALSE(d.master_lost());
    EXPECT_EQ(d.state(), NmtState::kOperational);
    EXPECT_NEAR(d.valve_command(), 0.03, 1e-5);
  }
  EXPECT_FALSE(net.master.drive(1).emcy_active);
}

TEST(CanOpen, MasterReportsALostDriveAndFlagsItsTpdoStale) {
  Network net;
  net.PowerOn();
  for (int k = 0; k < 100; ++k) net.Step(Valves(0.0));
  bool stale = true;
  net.master.Measurement(3, net.now, stale);
  EXPECT_FALSE(stale);
  net.drive3_silent = true;  // node 3 (T3) falls off the bus
  const std::int64_t silent_from = net.now;
  for (int k = 0; k < 16; ++k) net.Step(Valves(0.0));
  net.master.Measurement(3, net.now, stale);
  EXPECT_TRUE(stale) << "older than 3 SYNC periods";
  net.master.Measurement(2, net.now, stale);
  EXPECT_FALSE(stale);
  while (net.now < silent_from + 400 * kMs) net.Step(Valves(0.0));
  EXPECT_EQ(net.master.lost_drives(), 1u << 2);
  EXPECT_TRUE(net.master.drive(3).lost);
  EXPECT_EQ(net.master.counters().drive_losses, 1u);
  net.master.Measurement(99, net.now, stale);
  EXPECT_TRUE(stale) << "a bad node id is stale, not a crash";
}

// A fault of the drive's hardware: one EMCY, the fault bit, the valve closed and the brake on
// while it lasts; after it ends the fault bit stays until a fault reset.
TEST(CanOpen, ADeviceFaultSendsEmcyAndDisablesTheDriveUntilReset) {
  Network net;
  net.PowerOn();
  for (int k = 0; k < 20; ++k) net.Step(Valves(0.03));
  ASSERT_NEAR(net.drives[1].valve_command(), 0.03, 1e-5);
  const std::size_t before = net.log.size();
  FrameOut out;
  net.drives[1].SetDeviceFault(true, 0x5000, net.now, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out[0].id, 0x080u + 2);  // EMCY of node 2
  EXPECT_EQ(out[0].data[0], 0x00);
  EXPECT_EQ(out[0].data[1], 0x50);
  net.Deliver(out, 1);
  EXPECT_GT(net.log.size(), before);
  for (int k = 0; k < 20; ++k) net.Step(Valves(0.03));
  EXPECT_EQ(net.drives[1].valve_command(), 0.0) << "a faulted drive closes its valve";
  EXPECT_TRUE(net.drives[1].status_word() & kStatusFault);
  EXPECT_TRUE(net.drives[1].status_word() & kStatusBrakeEngaged);
  EXPECT_FALSE(net.drives[1].status_word() & kStatusEnabled);
  EXPECT_TRUE(net.master.drive(2).emcy_active);
  EXPECT_EQ(net.master.drive(2).last_emcy.error_code, 0x5000);
  EXPECT_NEAR(net.drives[0].valve_command(), 0.03, 1e-5) << "the others go on";
  // A fault reset while the cause lasts does not clear it.
  FrameOut none;
  CanFrame reset;
  ASSERT_EQ(Encode(Rpdo1{2, 0.0, kControlFaultReset}, reset), Status::kOk);
  net.drives[1].OnFrame(reset, net.now, none);
  EXPECT_TRUE(net.drives[1].status_word() & kStatusFault);
  net.drives[1].SetDeviceFault(false, 0x5000, net.now, none);
  EXPECT_EQ(none.size(), 0);
  EXPECT_TRUE(net.drives[1].status_word() & kStatusFault) << "the fault bit waits for a reset";
  net.drives[1].OnFrame(reset, net.now, none);
  EXPECT_FALSE(net.drives[1].status_word() & kStatusFault);
}

// A drive without heartbeats is found lost by the master; one that reboots is counted, and
// started again by the master from its boot-up message.
TEST(CanOpen, ASilentHeartbeatIsALostDriveAndARebootIsCounted) {
  Network net;
  net.PowerOn();
  for (int k = 0; k < 300; ++k) net.Step(Valves(0.0));
  EXPECT_EQ(net.master.drive(5).reboots, 0u) << "the first boot-up is not a reboot";
  net.drives[4].SetHeartbeatSilenced(true);
  for (int k = 0; k < 400; ++k) net.Step(Valves(0.0));
  EXPECT_EQ(net.master.lost_drives(), 1u << 4);
  bool stale = true;
  net.master.Measurement(5, net.now, stale);
  EXPECT_FALSE(stale) << "it still answers SYNCs";
  net.drives[4].SetHeartbeatSilenced(false);
  for (int k = 0; k < 200; ++k) net.Step(Valves(0.0));
  EXPECT_EQ(net.master.lost_drives(), 0u);

  net.drives[6].PowerOff();
  EXPECT_FALSE(net.drives[6].powered());
  EXPECT_TRUE(net.drives[6].status_word() & kStatusBrakeEngaged);
  const std::uint64_t tpdos = net.drives[6].counters().tpdos;
  for (int k = 0; k < 100; ++k) net.Step(Valves(0.0));
  EXPECT_EQ(net.drives[6].counters().tpdos, tpdos) << "an unpowered drive is silent";
  FrameOut out;
  net.drives[6].PowerOn(net.now, out);
  net.Deliver(out, 6);
  EXPECT_EQ(net.master.drive(7).reboots, 1u);
  for (int k = 0; k < 10; ++k) net.Step(Valves(0.0));
  EXPECT_EQ(net.drives[6].state(), NmtState::kOperational) << "the master started it again";
}

TEST(CanOpen, NmtStopAndResetAndPreOperational) {
  Network net;
  net.PowerOn();
  for (int k = 0; k < 20; ++k) net.Step(Valves(0.05));
  FrameOut out;
  net.master.SendNmt(NmtCommandSpecifier::kStop, 2, out);
  net.Deliver(out, -1);
  EXPECT_EQ(net.drives[1].state(), NmtState::kStopped);
  EXPECT_EQ(net.drives[1].valve_command(), 0.0);
  EXPECT_TRUE(net.drives[1].status_word() & kStatusBrakeEngaged) << "a stopped drive brakes its winch";
  EXPECT_FALSE(net.drives[0].status_word() & kStatusBrakeEngaged);
  EXPECT_EQ(net.drives[0].state(), NmtState::kOperational);
  const auto tpdos = net.drives[1].counters().tpdos;
  for (int k = 0; k < 20; ++k) net.Step(Valves(0.05));  // 20 ms (a step is 1 ms): before its next heartbeat
  EXPECT_EQ(net.drives[1].counters().tpdos, tpdos) << "no PDOs when stopped";
  EXPECT_EQ(net.drives[1].state(), NmtState::kStopped);
  // Its heartbeat says it is stopped, which this master never does to a drive: someone else on
  // the bus did, and the master starts it again (a stopped drive would leave its winch braked).
  for (int k = 0; k < 150 && net.drives[1].state() == NmtState::kStopped; ++k) net.Step(Valves(0.05));
  EXPECT_EQ(net.drives[1].state(), NmtState::kOperational);
  EXPECT_EQ(net.master.counters().restarts, 1u);
  for (int k = 0; k < 10; ++k) net.Step(Valves(0.05));
  EXPECT_GT(net.drives[1].counters().tpdos, tpdos) << "PDOs again once started";
  out.Clear();
  net.master.SendNmt(NmtCommandSpecifier::kEnterPreOperational, 0, out);
  net.Deliver(out, -1);
  for (const DriveNode& d : net.drives) EXPECT_EQ(d.state(), NmtState::kPreOperational);
  // Reset node: boot-up again; the master sees it and starts it.
  out.Clear();
  net.master.SendNmt(NmtCommandSpecifier::kResetNode, 5, out);
  net.log.clear();
  net.Deliver(out, -1);
  bool bootup = false;
  for (const CanFrame& f : net.log) bootup |= f.id == 0x705 && f.data[0] == 0;
  EXPECT_TRUE(bootup);
}

TEST(CanOpen, BadFramesAreCountedAndRaiseEmcyWithoutTouchingTheValve) {
  Network net;
  net.PowerOn();
  for (int k = 0; k < 20; ++k) net.Step(Valves(0.02));
  DriveNode& d = net.drives[0];
  FrameOut out;
  CanFrame bad;
  ASSERT_EQ(Encode(Rpdo1{1, 0.0, 1}, bad), Status::kOk);
  bad.dlc = 3;
  d.OnFrame(bad, net.now, out);
  ASSERT_EQ(out.size(), 1);
  EXPECT_EQ(out[0].id, 0x081u);
  EXPECT_EQ(out[0].data[0] | (out[0].data[1] << 8), kEmcyPdoLength);
  // A second one inside the inhibit time is suppressed.
  d.OnFrame(bad, net.now + kMs, out);
  EXPECT_EQ(out.size(), 1);
  EXPECT_EQ(d.counters().emcy_inhibited, 1u);
  CanFrame unknown;
  unknown.id = 0x123;
  unknown.dlc = 8;
  d.OnFrame(unknown, net.now, out);
  CanFrame err;
  err.error = true;
  err.id = kErrBusOff;
  d.OnFrame(err, net.now, out);
  EXPECT_EQ(d.counters().rejected, 4u);
  EXPECT_EQ(d.decode_counters().wrong_dlc, 2u);
  EXPECT_EQ(d.decode_counters().unknown_id, 1u);
  EXPECT_EQ(d.decode_counters().error_frames, 1u);
  EXPECT_NEAR(d.valve_command(), 0.02, 1e-5);
  EXPECT_TRUE(d.status_word() & kStatusFault);
  // NaN measurement: sent as 0 with the fault bit, never a NaN on the bus.
  d.SetMeasurement(std::numeric_limits<double>::quiet_NaN(), 1e6);
  net.Step(Valves(0.02));
  for (int k = 0; k < 5; ++k) net.Step(Valves(0.02));
  bool stale = true;
  const Tpdo1 t = net.master.Measurement(1, net.now, stale);
  EXPECT_EQ(t.speed_rad_s, 0.0);
  EXPECT_TRUE(t.status_word & kStatusFault);
}

TEST(CanOpen, MasterRejectsNaNCommandsAndRateLimitsABabblingNode) {
  Master master{Master::Config{}};
  FrameOut out;
  master.Start(0, out);
  out.Clear();
  std::array<double, kNumDrives> v = Valves(0.01);
  v[2] = std::numeric_limits<double>::quiet_NaN();
  v[5] = 11.0;
  master.SendValveCommands(v, out);
  ASSERT_EQ(out.size(), kNumDrives);
  Message m;
  ASSERT_TRUE(Decode(out[2], m).ok());
  EXPECT_EQ(m.rpdo1.valve_v, 0.0);
  EXPECT_EQ(m.rpdo1.control_word & kControlEnable, 0);
  EXPECT_EQ(master.counters().encode_errors, 2u);
  // Babbling node: 500 TPDOs from node 4 within one SYNC period.
  CanFrame t;
  ASSERT_EQ(Encode(Tpdo1{4, 1.0, 2.0, 0}, t), Status::kOk);
  for (int i = 0; i < 500; ++i) master.OnFrame(t, 1000 + i * 1000, out);
  EXPECT_EQ(master.counters().tpdos, 4u);
  EXPECT_EQ(master.counters().rate_limited, 496u);
}

}  // namespace
}  // namespace hil::can
