// CANopen behaviour of the drive network, as pure logic: time is passed in (ns, any epoch,
// monotonic), frames come in through OnFrame and go out into a fixed-capacity FrameOut.
// Nothing here reads a clock, sleeps, allocates after construction or throws.
//
//   DriveNode  - one winch drive (CiA 408-like): NMT slave, heartbeat producer (100 ms) and
//                consumer of the master's heartbeat (250 ms), SYNC-driven TPDO1/RPDO1, EMCY.
//   Master     - SPEED_CTRL: NMT start-all, SYNC producer (5 ms), heartbeat producer, consumer
//                of the eight drives' heartbeats (reports a lost drive, starts again a drive
//                that booted, fell back to pre-operational or was stopped by someone else),
//                TPDO1 cache with staleness (older than 3 SYNC periods), RPDO1 sender.
#pragma once

#include <array>
#include <cstdint>

#include "interfaces/can/codec.hpp"

namespace hil::can {

/// A fixed-capacity list of frames to send.
class FrameOut {
 public:
  static constexpr int kCapacity = 32;
  bool Push(const CanFrame& f) {
    if (size_ >= kCapacity) {
      ++overflow_;
      return false;
    }
    frames_[size_++] = f;
    return true;
  }
  int size() const { return size_; }
  const CanFrame& operator[](int i) const { return frames_[i]; }
  const CanFrame* begin() const { return frames_.data(); }
  const CanFrame* end() const { return frames_.data() + size_; }
  void Clear() { size_ = 0; }
  std::uint64_t overflow() const { return overflow_; }

 private:
  std::array<CanFrame, kCapacity> frames_{};
  int size_ = 0;
  std::uint64_t overflow_ = 0;
};

// Status word bits of TPDO1 (CiA 408-like device status).
inline constexpr std::uint16_t kStatusReady = 0x0001;       ///< drive powered and ready
inline constexpr std::uint16_t kStatusEnabled = 0x0002;     ///< operational, valve follows RPDO
inline constexpr std::uint16_t kStatusFault = 0x0008;       ///< an EMCY is active
inline constexpr std::uint16_t kStatusMasterLost = 0x0010;  ///< master heartbeat timed out
/// The spring-applied brake holds the drum: the drive is not enabled (not operational, master
/// lost, or disabled by the controller's control word).
inline constexpr std::uint16_t kStatusBrakeEngaged = 0x0020;
// Control word bits of RPDO1.
inline constexpr std::uint16_t kControlEnable = 0x0001;  ///< valve follows the command
inline constexpr std::uint16_t kControlFaultReset = 0x0080;

struct DriveCounters {
  std::uint64_t syncs = 0;
  std::uint64_t rpdos = 0;
  std::uint64_t tpdos = 0;
  std::uint64_t emcys = 0;
  std::uint64_t rejected = 0;  ///< frames the decoder rejected
  std::uint64_t ignored = 0;   ///< valid frames not for this node or state
  std::uint64_t heartbeat_losses = 0;
  std::uint64_t emcy_inhibited = 0;  ///< EMCYs suppressed by the inhibit time
};

class DriveNode {
 public:
  struct Config {
    std::uint8_t node_id = 1;
    std::int64_t heartbeat_period_ns = kHeartbeatPeriodNs;
    std::int64_t master_timeout_ns = kHeartbeatTimeoutNs;  ///< 0 disables the consumer
    std::int64_t emcy_inhibit_ns = kEmcyInhibitNs;
  };

  explicit DriveNode(const Config& config);

  /// Power on / end of reset: sends the boot-up message and enters pre-operational.
  void PowerOn(std::int64_t now_ns, FrameOut& out);
  /// One frame from the bus.
  void OnFrame(const CanFrame& frame, std::int64_t now_ns, FrameOut& out);
  /// Advances time: heartbeat producer, master heartbeat consumer.
  void Tick(std::int64_t now_ns, FrameOut& out);
  /// The latest measurement, sent in TPDO1 at the next SYNC (values are clamped to the DBC range
  /// and a NaN is sent as 0 with the fault bit set).
  void SetMeasurement(double speed_rad_s, double pressure_pa);
  /// Raise an EMCY (subject to the inhibit time) and set the fault bit.
  void RaiseFault(std::uint16_t code, std::uint8_t vendor_code, std::uint32_t vendor_data, std::int64_t now_ns,
                  FrameOut& out);
  /// A fault of the drive's own hardware (`on`): EMCY `code`, the fault bit set, the valve
  /// closed and the drive not enabled (its brake on) while the cause lasts; when it ends
  /// (`on` false) the fault bit stays until a control word with fault reset clears it.
  void SetDeviceFault(bool on, std::uint16_t code, std::int64_t now_ns, FrameOut& out);
  /// Power lost: the drive is silent, its valve closed, its brake on, until PowerOn.
  void PowerOff();
  /// While `silenced`, the heartbeat producer sends nothing (the rest works as before).
  void SetHeartbeatSilenced(bool silenced) { heartbeat_silenced_ = silenced; }
  bool powered() const { return powered_; }

  NmtState state() const { return state_; }
  /// The valve command actually applied (V): 0 unless operational, enabled and master alive.
  double valve_command() const { return applied_valve_; }
  bool master_lost() const { return master_lost_; }
  /// When the master's heartbeat was last received (ns, the caller's time base); 0 if never.
  std::int64_t master_last_heard_ns() const { return master_last_ns_; }
  std::uint16_t status_word() const;
  const DriveCounters& counters() const { return counters_; }
  const DecodeCounters& decode_counters() const { return decoder_.counters(); }
  std::uint8_t node_id() const { return cfg_.node_id; }

 private:
  void Enter(NmtState s, std::int64_t now_ns, FrameOut& out);
  void SendHeartbeat(NmtState s, FrameOut& out);
  void ZeroValve();

  Config cfg_;
  Decoder decoder_;
  DriveCounters counters_;
  NmtState state_ = NmtState::kBootUp;  ///< kBootUp = initialising (not yet powered)
  bool powered_ = false;
  std::int64_t next_heartbeat_ns_ = 0;
  bool master_seen_ = false;
  bool master_lost_ = false;
  std::int64_t master_last_ns_ = 0;
  bool fault_ = false;
  std::int64_t last_emcy_ns_ = INT64_MIN;
  bool have_pending_ = false;
  double pending_valve_ = 0.0;
  std::uint16_t pending_control_ = 0;
  double applied_valve_ = 0.0;
  double speed_ = 0.0;
  double pressure_ = 0.0;
  bool measurement_bad_ = false;
  bool device_fault_ = false;
  bool heartbeat_silenced_ = false;
};

struct MasterCounters {
  std::uint64_t syncs = 0;
  std::uint64_t tpdos = 0;
  std::uint64_t emcys = 0;
  std::uint64_t rejected = 0;
  std::uint64_t rate_limited = 0;
  std::uint64_t drive_losses = 0;
  std::uint64_t encode_errors = 0;
  std::uint64_t restarts = 0;  ///< NMT starts sent to a drive found booted, pre-operational or stopped
};

/// What the master knows about one drive.
struct DriveView {
  bool heartbeat_seen = false;
  bool lost = false;  ///< heartbeat seen once, then silent for longer than the timeout
  NmtState state = NmtState::kBootUp;
  std::int64_t last_heartbeat_ns = 0;
  bool tpdo_seen = false;
  Tpdo1 tpdo;
  std::int64_t tpdo_ns = 0;
  Emcy last_emcy;
  bool emcy_active = false;
  /// Boot-up messages after the first heartbeat seen: how often the drive rebooted.
  std::uint32_t reboots = 0;
};

class Master {
 public:
  struct Config {
    std::int64_t sync_period_ns = kSyncPeriodNs;
    std::int64_t heartbeat_period_ns = kHeartbeatPeriodNs;
    std::int64_t drive_timeout_ns = kHeartbeatTimeoutNs;
    int stale_cycles = 3;                           ///< a TPDO older than stale_cycles * sync_period is stale
    std::uint32_t max_frames_per_id_per_cycle = 4;  ///< babbling-node limit
  };

  explicit Master(const Config& config);

  /// Sends its boot-up heartbeat and NMT "start all nodes"; SYNC starts at now_ns.
  void Start(std::int64_t now_ns, FrameOut& out);
  void OnFrame(const CanFrame& frame, std::int64_t now_ns, FrameOut& out);
  /// SYNC producer, heartbeat producer, drive heartbeat consumer.
  void Tick(std::int64_t now_ns, FrameOut& out);
  /// Queues the RPDO1 of every drive with the commanded valve voltages (V). A command that the
  /// codec rejects (NaN, out of range) is sent as 0 V with the enable bit clear, and counted.
  void SendValveCommands(const std::array<double, kNumDrives>& valve_v, FrameOut& out);
  /// The same with drive i+1 enabled only if bit i of enable_mask is set; a disabled drive gets
  /// 0 V with the enable bit clear (it closes its valve and applies its brake).
  void SendValveCommands(const std::array<double, kNumDrives>& valve_v, std::uint8_t enable_mask, FrameOut& out);
  /// Sends an NMT command.
  void SendNmt(NmtCommandSpecifier cs, std::uint8_t node_id, FrameOut& out);

  const DriveView& drive(int node_id) const { return drives_[node_id - 1]; }
  /// The latest TPDO1 of a drive; `stale` is true when none arrived within stale_cycles periods.
  Tpdo1 Measurement(int node_id, std::int64_t now_ns, bool& stale) const;
  /// Bit i set = drive node i+1 lost.
  std::uint8_t lost_drives() const;
  std::uint8_t sync_counter() const { return sync_counter_; }
  const MasterCounters& counters() const { return counters_; }
  const DecodeCounters& decode_counters() const { return decoder_.counters(); }

 private:
  Config cfg_;
  Decoder decoder_;
  RateLimiter limiter_;
  MasterCounters counters_;
  std::array<DriveView, kNumDrives> drives_{};
  bool started_ = false;
  std::int64_t next_sync_ns_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  std::uint8_t sync_counter_ = 0;
};

}  // namespace hil::can
