// Fuzz target canopen: interfaces/can/canopen.hpp's state machines, can::Master (SPEED_CTRL) and
// the eight can::DriveNode, on one simulated bus. The input is a program of operations, one
// byte each and its arguments: a frame from outside (any id, DLC, payload, or an error frame),
// a time step of up to ~4.3 s followed by every node's Tick, the master's valve commands (any
// doubles: NaN, infinities, out of range) with an enable mask, an NMT command of the master
// (any command byte, any node), a drive's measurement (any doubles), a drive fault, a drive's
// power-on. Frames the nodes send are delivered to the others, a few rounds deep.
//
// Invariants after every operation: each drive's applied valve command is finite, within
// +-10 V, and 0 unless the drive is operational with a live master; a drive reports "enabled"
// only when operational with a live master; every frame a node sends is a valid frame of the
// network (decodes); the master's cached measurements are finite and inside the DBC ranges; a
// lost drive is one whose heartbeat was seen; the SYNC counter stays in 0..240.
#include <array>
#include <cmath>
#include <vector>

#include "interfaces/can/canopen.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {

using namespace hil::can;

struct Bus {
  Master master{Master::Config{}};
  std::vector<DriveNode> drives;
  std::int64_t now = 0;

  Bus() {
    for (std::uint8_t n = 1; n <= kNumDrives; ++n) drives.emplace_back(DriveNode::Config{n});
  }

  static void CheckSent(const FrameOut& out) {
    for (const CanFrame& f : out) {
      Message m;
      FUZZ_CHECK(!f.error && f.dlc <= 8);
      FUZZ_CHECK(Decode(f, m).ok());
    }
  }

  // Delivers `frames` (sent by `sender`: -1 master, 0..7 a drive, -2 outside) to every other
  // node; what they answer is delivered in turn, up to `depth` rounds.
  void Deliver(const FrameOut& frames, int sender, int depth) {
    if (sender != -2) CheckSent(frames);
    for (const CanFrame& f : frames) {
      FrameOut replies;
      if (sender != -1) master.OnFrame(f, now, replies);
      for (int i = 0; i < kNumDrives; ++i)
        if (i != sender) drives[i].OnFrame(f, now, replies);
      if (depth > 0) Deliver(replies, -3, depth - 1);
      else CheckSent(replies);
    }
  }

  void TickAll() {
    FrameOut out;
    master.Tick(now, out);
    Deliver(out, -1, 3);
    for (int i = 0; i < kNumDrives; ++i) {
      FrameOut d;
      drives[i].Tick(now, d);
      Deliver(d, i, 3);
    }
  }

  void CheckInvariants() const {
    for (const DriveNode& d : drives) {
      const double v = d.valve_command();
      FUZZ_CHECK(std::isfinite(v) && v >= kValveMin && v <= kValveMax);
      if (v != 0.0) FUZZ_CHECK(d.state() == NmtState::kOperational && !d.master_lost());
      if (d.status_word() & kStatusEnabled) FUZZ_CHECK(d.state() == NmtState::kOperational && !d.master_lost());
    }
    for (int n = 1; n <= kNumDrives; ++n) {
      bool stale = false;
      const Tpdo1 t = master.Measurement(n, now, stale);
      FUZZ_CHECK(std::isfinite(t.speed_rad_s) && t.speed_rad_s >= kSpeedMin && t.speed_rad_s <= kSpeedMax);
      FUZZ_CHECK(std::isfinite(t.pressure_pa) && t.pressure_pa >= kPressureMin && t.pressure_pa <= kPressureMax);
      if (master.drive(n).lost) FUZZ_CHECK(master.drive(n).heartbeat_seen);
      if ((master.lost_drives() >> (n - 1)) & 1u) FUZZ_CHECK(master.drive(n).lost);
    }
    FUZZ_CHECK(master.sync_counter() <= 240);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hil::fuzz::Input in(data, size);
  Bus bus;
  {
    FrameOut out;
    bus.master.Start(0, out);
    bus.Deliver(out, -1, 3);
    for (int i = 0; i < kNumDrives; ++i) {
      FrameOut d;
      bus.drives[i].PowerOn(0, d);
      bus.Deliver(d, i, 3);
    }
  }
  int ops = 0;
  while (!in.empty() && ops++ < 4096) {
    const std::uint8_t op = in.U8();
    switch (op % 8) {
      case 0:
      case 7: {  // a frame from outside: standard id, or any id with op 7
        CanFrame f;
        f.id = op % 8 == 0 ? (in.Int<std::uint16_t>() & kSffMask) : in.Int<std::uint32_t>();
        f.dlc = op % 8 == 0 ? static_cast<std::uint8_t>(in.U8() % 9) : in.U8();
        f.error = op % 8 == 7 && (op & 0x80);
        for (std::uint8_t& b : f.data) b = in.U8();
        f.stamp_ns = bus.now;
        FrameOut one;
        one.Push(f);
        bus.Deliver(one, -2, 3);
        break;
      }
      case 1: {  // time goes on
        bus.now += in.Int<std::uint32_t>();
        bus.TickAll();
        break;
      }
      case 2: {  // the controller's valve commands
        std::array<double, kNumDrives> v{};
        for (double& x : v) x = in.Double();
        const std::uint8_t mask = in.U8();
        FrameOut out;
        bus.master.SendValveCommands(v, mask, out);
        bus.Deliver(out, -1, 3);
        break;
      }
      case 3: {  // an NMT command of the master (any specifier byte, any node id)
        const auto cs = static_cast<NmtCommandSpecifier>(in.U8());
        const std::uint8_t node = in.U8();
        FrameOut out;
        bus.master.SendNmt(cs, node, out);
        bus.Deliver(out, -1, 3);
        break;
      }
      case 4: {  // a drive's measurement
        DriveNode& d = bus.drives[in.U8() % kNumDrives];
        const double w = in.Double();
        const double p = in.Double();
        d.SetMeasurement(w, p);
        break;
      }
      case 5: {  // a drive's fault
        const int i = in.U8() % kNumDrives;
        const auto code = in.Int<std::uint16_t>();
        const std::uint8_t vendor = in.U8();
        const auto vendor_data = in.Int<std::uint32_t>();
        FrameOut out;
        bus.drives[i].RaiseFault(code, vendor, vendor_data, bus.now, out);
        bus.Deliver(out, i, 3);
        break;
      }
      case 6: {  // a drive restarts
        const int i = in.U8() % kNumDrives;
        FrameOut out;
        bus.drives[i].PowerOn(bus.now, out);
        bus.Deliver(out, i, 3);
        break;
      }
    }
    bus.CheckInvariants();
  }
  return 0;
}
