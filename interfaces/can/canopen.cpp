// CANopen drive and master logic: see canopen.hpp and docs/icd.md (part 2, CAN).
#include "interfaces/can/canopen.hpp"

#include <cmath>

namespace hil::can {
namespace {

void PushEncoded(Status s, const CanFrame& f, FrameOut& out) {
  if (s == Status::kOk) out.Push(f);
}

double Clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

}  // namespace

// ---------------------------------------------------------------------------------------------
// DriveNode
// ---------------------------------------------------------------------------------------------
DriveNode::DriveNode(const Config& config) : cfg_(config) {}

void DriveNode::SendHeartbeat(NmtState s, FrameOut& out) {
  CanFrame f;
  PushEncoded(Encode(Heartbeat{cfg_.node_id, s}, f), f, out);
}

void DriveNode::ZeroValve() {
  applied_valve_ = 0.0;
  have_pending_ = false;
  pending_valve_ = 0.0;
  pending_control_ = 0;
}

void DriveNode::Enter(NmtState s, std::int64_t now_ns, FrameOut& out) {
  (void)now_ns;
  (void)out;
  if (s != NmtState::kOperational) ZeroValve();
  state_ = s;
}

void DriveNode::PowerOn(std::int64_t now_ns, FrameOut& out) {
  powered_ = true;
  master_seen_ = false;
  master_lost_ = false;
  fault_ = device_fault_;  // a fault of the hardware outlives a reset
  last_emcy_ns_ = INT64_MIN;
  ZeroValve();
  SendHeartbeat(NmtState::kBootUp, out);  // boot-up message
  Enter(NmtState::kPreOperational, now_ns, out);
  next_heartbeat_ns_ = now_ns + cfg_.heartbeat_period_ns;
}

void DriveNode::SetMeasurement(double speed_rad_s, double pressure_pa) {
  measurement_bad_ = std::isnan(speed_rad_s) || std::isnan(pressure_pa);
  speed_ = std::isnan(speed_rad_s) ? 0.0 : Clamp(speed_rad_s, kSpeedMin, kSpeedMax);
  pressure_ = std::isnan(pressure_pa) ? 0.0 : Clamp(pressure_pa, kPressureMin, kPressureMax);
}

std::uint16_t DriveNode::status_word() const {
  std::uint16_t s = 0;
  if (powered_) s |= kStatusReady;
  if (state_ == NmtState::kOperational && !master_lost_ && !device_fault_ && (pending_control_ & kControlEnable))
    s |= kStatusEnabled;
  if ((s & kStatusEnabled) == 0) s |= kStatusBrakeEngaged;
  if (fault_ || measurement_bad_) s |= kStatusFault;
  if (master_lost_) s |= kStatusMasterLost;
  return s;
}

void DriveNode::RaiseFault(std::uint16_t code, std::uint8_t vendor_code, std::uint32_t vendor_data, std::int64_t now_ns,
                           FrameOut& out) {
  fault_ = true;
  // Stopped nodes send no EMCY (CiA 301); the inhibit time limits a fault storm.
  if (state_ == NmtState::kStopped || !powered_) return;
  if (last_emcy_ns_ != INT64_MIN && now_ns - last_emcy_ns_ < cfg_.emcy_inhibit_ns) {
    ++counters_.emcy_inhibited;
    return;
  }
  std::uint8_t reg = kErrRegGeneric;
  if ((code & 0xFF00) == 0x8100 || (code & 0xFF00) == 0x8200) reg |= kErrRegCommunication;
  CanFrame f;
  PushEncoded(Encode(Emcy{cfg_.node_id, code, reg, vendor_code, vendor_data}, f), f, out);
  last_emcy_ns_ = now_ns;
  ++counters_.emcys;
}

void DriveNode::SetDeviceFault(bool on, std::uint16_t code, std::int64_t now_ns, FrameOut& out) {
  if (on == device_fault_) return;
  device_fault_ = on;
  if (!on) return;  // the fault bit stays until a fault reset
  ZeroValve();
  last_emcy_ns_ = INT64_MIN;  // a new fault's EMCY is never inhibited
  RaiseFault(code, 0, 0, now_ns, out);
}

void DriveNode::PowerOff() {
  powered_ = false;
  ZeroValve();
  state_ = NmtState::kBootUp;
}

void DriveNode::OnFrame(const CanFrame& frame, std::int64_t now_ns, FrameOut& out) {
  if (!powered_) return;
  Tick(now_ns, out);
  Message m;
  const DecodeResult r = decoder_.Decode(frame, m);
  if (!r.ok()) {
    ++counters_.rejected;
    // A malformed RPDO addressed to this drive is a fault of the drive's input: EMCY.
    if (!frame.error && (frame.id & ~kSffMask) == 0 && frame.id == kCobRpdo1 + cfg_.node_id &&
        state_ == NmtState::kOperational) {
      RaiseFault(r.status == Status::kWrongDlc ? kEmcyPdoLength : kEmcyPdoValue, static_cast<std::uint8_t>(r.status),
                 frame.dlc, now_ns, out);
    }
    return;
  }
  switch (m.kind) {
    case MessageKind::kNmt: {
      if (m.nmt.node_id != 0 && m.nmt.node_id != cfg_.node_id) {
        ++counters_.ignored;
        return;
      }
      switch (m.nmt.command) {
        case NmtCommandSpecifier::kStart:
          Enter(NmtState::kOperational, now_ns, out);
          break;
        case NmtCommandSpecifier::kStop:
          Enter(NmtState::kStopped, now_ns, out);
          break;
        case NmtCommandSpecifier::kEnterPreOperational:
          Enter(NmtState::kPreOperational, now_ns, out);
          break;
        case NmtCommandSpecifier::kResetNode:
        case NmtCommandSpecifier::kResetCommunication:
          PowerOn(now_ns, out);
          break;
      }
      return;
    }
    case MessageKind::kSync: {
      ++counters_.syncs;
      if (state_ != NmtState::kOperational) return;
      // Synchronous RPDO: the command received in the last cycle is actuated now.
      if (have_pending_ && !master_lost_ && !device_fault_ && (pending_control_ & kControlEnable))
        applied_valve_ = pending_valve_;
      else applied_valve_ = 0.0;
      CanFrame f;
      const Status s = Encode(Tpdo1{cfg_.node_id, speed_, pressure_, status_word()}, f);
      if (s == Status::kOk) {
        out.Push(f);
        ++counters_.tpdos;
      }
      return;
    }
    case MessageKind::kRpdo1: {
      if (m.rpdo1.node_id != cfg_.node_id || state_ != NmtState::kOperational) {
        ++counters_.ignored;
        return;
      }
      ++counters_.rpdos;
      pending_valve_ = m.rpdo1.valve_v;
      pending_control_ = m.rpdo1.control_word;
      have_pending_ = true;
      if ((pending_control_ & kControlFaultReset) && !device_fault_) fault_ = false;
      return;
    }
    case MessageKind::kHeartbeat: {
      if (m.heartbeat.node_id != kMasterNodeId) {
        ++counters_.ignored;
        return;
      }
      master_seen_ = true;
      master_last_ns_ = now_ns;
      if (master_lost_) {
        master_lost_ = false;
        fault_ = device_fault_;
        if (state_ != NmtState::kStopped && !device_fault_) {
          CanFrame f;
          PushEncoded(Encode(Emcy{cfg_.node_id, kEmcyErrorReset, 0, 0, 0}, f), f, out);
          ++counters_.emcys;
        }
      }
      return;
    }
    default:
      ++counters_.ignored;
      return;
  }
}

void DriveNode::Tick(std::int64_t now_ns, FrameOut& out) {
  if (!powered_) return;
  if (now_ns >= next_heartbeat_ns_) {
    if (!heartbeat_silenced_) SendHeartbeat(state_, out);
    next_heartbeat_ns_ += cfg_.heartbeat_period_ns;
    if (next_heartbeat_ns_ <= now_ns) next_heartbeat_ns_ = now_ns + cfg_.heartbeat_period_ns;
  }
  if (cfg_.master_timeout_ns > 0 && master_seen_ && !master_lost_ &&
      now_ns - master_last_ns_ >= cfg_.master_timeout_ns) {
    master_lost_ = true;
    ++counters_.heartbeat_losses;
    ZeroValve();
    last_emcy_ns_ = INT64_MIN;  // this EMCY is never inhibited
    RaiseFault(kEmcyHeartbeatLost, 0, kMasterNodeId, now_ns, out);
    // CiA 301 object 0x1029 default: a communication error sends an operational node to
    // pre-operational; the master restarts it when it is back.
    if (state_ == NmtState::kOperational) Enter(NmtState::kPreOperational, now_ns, out);
  }
}

// ---------------------------------------------------------------------------------------------
// Master
// ---------------------------------------------------------------------------------------------
Master::Master(const Config& config)
    : cfg_(config), limiter_(config.sync_period_ns, config.max_frames_per_id_per_cycle) {}

void Master::SendNmt(NmtCommandSpecifier cs, std::uint8_t node_id, FrameOut& out) {
  CanFrame f;
  PushEncoded(Encode(NmtCommand{cs, node_id}, f), f, out);
}

void Master::Start(std::int64_t now_ns, FrameOut& out) {
  started_ = true;
  CanFrame f;
  PushEncoded(Encode(Heartbeat{kMasterNodeId, NmtState::kBootUp}, f), f, out);
  SendNmt(NmtCommandSpecifier::kStart, 0, out);
  next_sync_ns_ = now_ns;
  next_heartbeat_ns_ = now_ns + cfg_.heartbeat_period_ns;
  sync_counter_ = 0;
}

void Master::Tick(std::int64_t now_ns, FrameOut& out) {
  if (!started_) return;
  // The heartbeat goes before the SYNC: the SYNC is the last frame of a cycle, so that in
  // lockstep its arrival tells the simulator that the cycle's frames are all in (docs/icd.md).
  if (now_ns >= next_heartbeat_ns_) {
    CanFrame f;
    PushEncoded(Encode(Heartbeat{kMasterNodeId, NmtState::kOperational}, f), f, out);
    next_heartbeat_ns_ += cfg_.heartbeat_period_ns;
    if (next_heartbeat_ns_ <= now_ns) next_heartbeat_ns_ = now_ns + cfg_.heartbeat_period_ns;
  }
  if (now_ns >= next_sync_ns_) {
    sync_counter_ = static_cast<std::uint8_t>(sync_counter_ >= 240 ? 1 : sync_counter_ + 1);
    CanFrame f;
    PushEncoded(Encode(Sync{true, sync_counter_}, f), f, out);
    ++counters_.syncs;
    next_sync_ns_ += cfg_.sync_period_ns;
    if (next_sync_ns_ <= now_ns) next_sync_ns_ = now_ns + cfg_.sync_period_ns;  // no burst
  }
  for (DriveView& d : drives_) {
    if (d.heartbeat_seen && !d.lost && now_ns - d.last_heartbeat_ns >= cfg_.drive_timeout_ns) {
      d.lost = true;
      ++counters_.drive_losses;
    }
  }
}

void Master::OnFrame(const CanFrame& frame, std::int64_t now_ns, FrameOut& out) {
  if (!frame.error && !limiter_.Admit(frame.id, now_ns)) {
    ++counters_.rate_limited;
    return;
  }
  Message m;
  if (!decoder_.Decode(frame, m).ok()) {
    ++counters_.rejected;
    return;
  }
  switch (m.kind) {
    case MessageKind::kHeartbeat: {
      const std::uint8_t n = m.heartbeat.node_id;
      if (n < 1 || n > kNumDrives) return;
      DriveView& d = drives_[n - 1];
      if (d.heartbeat_seen && m.heartbeat.state == NmtState::kBootUp) ++d.reboots;
      d.heartbeat_seen = true;
      d.lost = false;
      d.state = m.heartbeat.state;
      d.last_heartbeat_ns = now_ns;
      // A drive that (re)booted, fell back to pre-operational or was stopped (this master never
      // stops one: an NMT command from elsewhere on the bus did) is started again.
      if (started_ &&
          (d.state == NmtState::kBootUp || d.state == NmtState::kPreOperational || d.state == NmtState::kStopped)) {
        SendNmt(NmtCommandSpecifier::kStart, n, out);
        ++counters_.restarts;
      }
      return;
    }
    case MessageKind::kTpdo1: {
      DriveView& d = drives_[m.tpdo1.node_id - 1];
      d.tpdo_seen = true;
      d.tpdo = m.tpdo1;
      d.tpdo_ns = now_ns;
      ++counters_.tpdos;
      return;
    }
    case MessageKind::kEmcy: {
      DriveView& d = drives_[m.emcy.node_id - 1];
      d.last_emcy = m.emcy;
      d.emcy_active = m.emcy.error_code != kEmcyErrorReset;
      ++counters_.emcys;
      return;
    }
    default:
      return;
  }
}

void Master::SendValveCommands(const std::array<double, kNumDrives>& valve_v, FrameOut& out) {
  SendValveCommands(valve_v, 0xFF, out);
}

void Master::SendValveCommands(const std::array<double, kNumDrives>& valve_v, std::uint8_t enable_mask, FrameOut& out) {
  for (int i = 0; i < kNumDrives; ++i) {
    CanFrame f;
    const bool enable = (enable_mask >> i) & 1u;
    Rpdo1 r{static_cast<std::uint8_t>(i + 1), enable ? valve_v[i] : 0.0,
            static_cast<std::uint16_t>(enable ? kControlEnable : 0)};
    if (Encode(r, f) != Status::kOk) {
      ++counters_.encode_errors;
      r.valve_v = 0.0;
      r.control_word = 0;
      if (Encode(r, f) != Status::kOk) continue;
    }
    out.Push(f);
  }
}

Tpdo1 Master::Measurement(int node_id, std::int64_t now_ns, bool& stale) const {
  stale = true;
  if (node_id < 1 || node_id > kNumDrives) return Tpdo1{};
  const DriveView& d = drives_[node_id - 1];
  stale = !d.tpdo_seen || now_ns - d.tpdo_ns > cfg_.stale_cycles * cfg_.sync_period_ns;
  return d.tpdo;
}

std::uint8_t Master::lost_drives() const {
  std::uint8_t m = 0;
  for (int i = 0; i < kNumDrives; ++i)
    if (drives_[i].lost) m = static_cast<std::uint8_t>(m | (1u << i));
  return m;
}

}  // namespace hil::can
