// The eight simulated CANopen drives of the winches (can::DriveNode, node ids 1..8) on one CAN
// bus: what they receive, what they answer, the frames they log, and the bus load they see.
// Shared between a CAN receive thread (frames) and the plant loop (time, measurements); every
// public member takes the bank's lock. Reads no clock: time is an argument.
//
// Each drive brakes its winch whenever it is not enabled (not operational, master lost, or
// disabled by the controller): Outputs says which.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "config/fault_plan.hpp"
#include "interfaces/can/bus.hpp"
#include "interfaces/can/bus_load.hpp"
#include "interfaces/can/candump_log.hpp"
#include "interfaces/can/canopen.hpp"
#include "interfaces/can/lockstep_frames.hpp"
#include "interfaces/node/can_thread.hpp"

namespace hil::sim {

/// The drives' valve voltages and brakes, one per winch.
struct DriveOutputs {
  std::array<double, can::kNumDrives> valve_v{};  ///< valve voltage each drive applies
  std::array<bool, can::kNumDrives> brake{};      ///< true: the drive is not enabled and brakes its winch
};

/// The eight drives on `bus`. Every frame they receive or send is counted for the bus load
/// (TakeLoad).
class DriveBank {
 public:
  /// `deferred` (lockstep): frames are queued as they arrive and delivered to the drives at the
  /// start of the next step (Advance), so that a frame sent during step k acts at t_k+1 whatever
  /// the wall-clock order; otherwise (real time) each frame is handled on arrival. The load is a
  /// percentage of `bitrate_bps` (config can.bitrate_bps).
  DriveBank(can::CanBus& bus, bool deferred, double bitrate_bps);

  /// Boots the drives at `now` (their boot-up messages go out).
  void PowerOn(std::chrono::nanoseconds now);
  /// The plant loop: time moves on to `now`; the drives' latest measurements (motor speed,
  /// rad/s, and load pressure, Pa, per winch); heartbeats. Lockstep: first the frames of the
  /// last step (in arrival order, before the measurements change: a SYNC among them answers with
  /// the state at `now`), then the heartbeats, then TIME(now): the last frame of the step, after
  /// which the controllers' master takes the step's frames as in.
  void Advance(std::chrono::nanoseconds now, const std::array<double, can::kNumDrives>& speed_rad_s,
               const std::array<double, can::kNumDrives>& load_pressure_pa);
  /// A frame from the bus (lockstep: the plant loop's drain; real time: the receive thread).
  /// Lockstep: a frame no drive takes is counted and dropped; the others wait for the SYNC that
  /// closes the controller's step (by its counter: the SYNC of the next step), and go to the
  /// drives at the next step with it. A SYNC of the step already begun is the controller asking
  /// again (it did not get this step's frames): its frames are dropped and this step's frames
  /// are sent once more (ResendIfAsked). Real time: the drives answer at once, at the time of
  /// the last Advance.
  void OnFrame(const can::CanFrame& f);
  /// Lockstep: sends this step's frames once more if the controller asked for them (a SYNC of
  /// the step already begun came in); true if it did.
  bool ResendIfAsked();
  /// A drive fault of the plan (drive_emcy, drive_heartbeat_stop, drive_reboot) begins
  /// (`active`) or ends on drive `drive` (0..7): it acts at the next Advance, after the frames
  /// of the last step and before the heartbeats. drive_emcy: EMCY 0x5000 and the drive faulted
  /// (valve closed, brake on); drive_heartbeat_stop: no heartbeats; drive_reboot: the drive off
  /// (silent, braked), then at its end a boot-up message and pre-operational. Other kinds and
  /// drives past 7 are ignored.
  void SetDriveFault(std::size_t drive, config::FaultKind kind, bool active);
  /// Valve voltages the drives apply and which winches they brake.
  DriveOutputs Outputs() const;
  /// The frames received and sent since the last call, as the load of a window `window` long.
  can::BusLoad TakeLoad(std::chrono::nanoseconds window);

  /// Frames lost because the lockstep queue was full, or because more of them came than a
  /// step's without a SYNC.
  std::uint64_t dropped() const { return queue_.dropped(); }
  /// Frames with an id no drive takes (not the controller's: from outside the rig), dropped.
  std::uint64_t foreign_ids() const;
  /// Lockstep: frames of no step the drives wait for (a step the controller sent again, a
  /// SYNC of no step), dropped.
  std::uint64_t extra_frames() const;
  /// Lockstep: how often this step's frames were sent again (ResendIfAsked).
  std::uint64_t resends() const;
  /// Frames the drives took from the bus (lockstep: counted as they arrive, before the step
  /// that delivers them).
  std::uint64_t processed() const;
  /// Frames the drives sent.
  std::uint64_t sent() const;
  /// Lockstep: the latest step whose SYNC (by its counter) the drives have received, -1 for
  /// none, for a participant paced by its SYNCs.
  std::int64_t synced_step() const;

  /// Logs every frame the drives receive and send to `path` in candump's -l format, stamped
  /// with the plant's time (simulated in lockstep) plus `offset_ns` (the wall-clock time of the
  /// plant's time 0), on interface vcan0 (canplayer's default); flushed every second of the
  /// plant's time. Throws config::ConfigError naming the path.
  void EnableLog(const std::string& path, std::int64_t offset_ns);
  /// Closes the log (flushes what is buffered); the first write failure since it was opened
  /// ("" if none: a full disk, say, names the file and the reason).
  std::string CloseLog();
  /// The log's first write failure so far ("" if none).
  std::string LogError() const;

 private:
  void SendLocked();
  void LogLocked(const can::CanFrame& f);
  void ReportChangesLocked();
  void ApplyDriveFaultsLocked();

  can::CanBus& bus_;
  bool deferred_;
  node::FrameQueue queue_;
  std::array<can::CanFrame, node::FrameQueue::kCapacity> batch_{};
  mutable std::mutex m_;
  can::CandumpLogger log_;
  std::int64_t log_flushed_ns_ = 0;
  std::int64_t log_offset_ns_ = 0;  ///< added to the plant's time in the log's stamps
  std::array<std::optional<can::DriveNode>, can::kNumDrives> drives_;
  std::array<bool, can::kNumDrives> lost_{};
  can::FrameOut out_;
  can::BusLoadMeter load_;
  std::int64_t now_ns_ = 0;
  std::uint64_t processed_ = 0, sent_ = 0;
  // Lockstep: the controller's frames by step (closed by its SYNCs), this step's frames (for a
  // resend), and frames no drive takes (real time; lockstep: SyncGroups counts them).
  can::SyncGroups groups_;
  std::array<can::CanFrame, can::kMaxStepFrames> step_frames_{};
  std::size_t step_frames_n_ = 0;
  bool resend_asked_ = false;
  std::uint64_t foreign_ids_ = 0, resends_ = 0;
  struct DriveFault {
    std::size_t drive;
    config::FaultKind kind;
    bool active;
  };
  std::array<DriveFault, 3 * can::kNumDrives> pending_faults_{};  ///< SetDriveFault's, for the next Advance
  std::size_t pending_faults_n_ = 0;
};

}  // namespace hil::sim
