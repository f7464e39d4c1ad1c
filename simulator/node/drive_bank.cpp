#include "simulator/node/drive_bank.hpp"

#include <spdlog/spdlog.h>

#include <span>

#include "interfaces/can/codec.hpp"
#include "interfaces/node/node.hpp"

namespace hil::sim {
namespace {

constexpr const char* kLogIface = "vcan0";  ///< the interface canplayer replays onto by default
constexpr std::int64_t kLogFlushNs = 1'000'000'000;

}  // namespace

DriveBank::DriveBank(can::CanBus& bus, bool deferred, double bitrate_bps)
    : bus_(bus), deferred_(deferred), load_(bitrate_bps) {
  for (int i = 0; i < can::kNumDrives; ++i) {
    can::DriveNode::Config c;
    c.node_id = static_cast<std::uint8_t>(i + 1);
    drives_[static_cast<std::size_t>(i)].emplace(c);
  }
}

void DriveBank::PowerOn(std::chrono::nanoseconds now) {
  std::lock_guard<std::mutex> l(m_);
  now_ns_ = now.count();
  out_.Clear();
  for (auto& d : drives_) d->PowerOn(now_ns_, out_);
  SendLocked();
}

void DriveBank::Advance(std::chrono::nanoseconds now, const std::array<double, can::kNumDrives>& speed_rad_s,
                        const std::array<double, can::kNumDrives>& load_pressure_pa) {
  std::lock_guard<std::mutex> l(m_);
  now_ns_ = now.count();
  out_.Clear();
  for (std::size_t i = 0; i < drives_.size(); ++i) drives_[i]->SetMeasurement(speed_rad_s[i], load_pressure_pa[i]);
  if (deferred_) {
    step_frames_n_ = 0;
    const int n = queue_.PopAll(batch_);
    for (int j = 0; j < n; ++j) {
      for (auto& d : drives_) d->OnFrame(batch_[static_cast<std::size_t>(j)], now_ns_, out_);
      if (out_.size() > can::FrameOut::kCapacity - 16) SendLocked(), out_.Clear();
    }
  }
  if (out_.size() > can::FrameOut::kCapacity - 16) SendLocked(), out_.Clear();
  ApplyDriveFaultsLocked();
  for (auto& d : drives_) d->Tick(now_ns_, out_);
  if (deferred_) {
    can::CanFrame t;
    if (can::Encode(can::TimeOfNs(now_ns_), t) == can::Status::kOk) out_.Push(t);
  }
  SendLocked();
  ReportChangesLocked();
}

void DriveBank::OnFrame(const can::CanFrame& f) {
  std::lock_guard<std::mutex> l(m_);
  if (deferred_) {
    const can::SyncGroups::Result r = groups_.Add(f);
    if (r == can::SyncGroups::Result::kDropped && !can::TakenByDrives(f)) return;  // from outside: counted
    LogLocked(f);
    load_.Add(f);
    ++processed_;
    if (r == can::SyncGroups::Result::kStepClosed)
      for (const can::CanFrame& g : groups_.TakeClosed()) queue_.Push(g);  // a full queue counts the drop
    if (r == can::SyncGroups::Result::kResendAsked) resend_asked_ = true;
    return;
  }
  if (!can::TakenByDrives(f)) ++foreign_ids_;  // the drives' decoders ignore it; the log keeps the bus
  LogLocked(f);
  load_.Add(f);  // every frame on the bus, whether a drive takes it or not
  out_.Clear();
  for (auto& d : drives_) d->OnFrame(f, now_ns_, out_);
  SendLocked();
  ++processed_;
}

bool DriveBank::ResendIfAsked() {
  std::lock_guard<std::mutex> l(m_);
  if (!resend_asked_) return false;
  resend_asked_ = false;
  const std::size_t n = bus_.SendBatch(std::span<const can::CanFrame>(step_frames_.data(), step_frames_n_));
  for (std::size_t i = 0; i < n; ++i) load_.Add(step_frames_[i]);
  ++resends_;
  return true;
}

void DriveBank::SetDriveFault(std::size_t drive, config::FaultKind kind, bool active) {
  std::lock_guard<std::mutex> l(m_);
  if (drive >= drives_.size() || pending_faults_n_ >= pending_faults_.size()) return;
  pending_faults_[pending_faults_n_++] = {drive, kind, active};
}

// EMCY 0x5000: "device hardware" (CiA 301 error code table), the drive's own electronics.
constexpr std::uint16_t kEmcyDeviceHardware = 0x5000;

void DriveBank::ApplyDriveFaultsLocked() {
  for (std::size_t k = 0; k < pending_faults_n_; ++k) {
    const DriveFault& f = pending_faults_[k];
    can::DriveNode& d = *drives_[f.drive];
    switch (f.kind) {
      case config::FaultKind::kDriveEmcy:
        d.SetDeviceFault(f.active, kEmcyDeviceHardware, now_ns_, out_);
        break;
      case config::FaultKind::kDriveHeartbeatStop:
        d.SetHeartbeatSilenced(f.active);
        break;
      case config::FaultKind::kDriveReboot:
        if (f.active) d.PowerOff();
        else d.PowerOn(now_ns_, out_);
        break;
      default:
        break;
    }
  }
  pending_faults_n_ = 0;
}

DriveOutputs DriveBank::Outputs() const {
  std::lock_guard<std::mutex> l(m_);
  DriveOutputs o;
  for (std::size_t i = 0; i < drives_.size(); ++i) {
    o.valve_v[i] = drives_[i]->valve_command();
    o.brake[i] = (drives_[i]->status_word() & can::kStatusBrakeEngaged) != 0;
  }
  return o;
}

can::BusLoad DriveBank::TakeLoad(std::chrono::nanoseconds window) {
  std::lock_guard<std::mutex> l(m_);
  return load_.Take(window.count());
}

std::uint64_t DriveBank::foreign_ids() const {
  std::lock_guard<std::mutex> l(m_);
  return foreign_ids_ + groups_.counts().foreign;
}
std::uint64_t DriveBank::extra_frames() const {
  std::lock_guard<std::mutex> l(m_);
  return groups_.counts().extra;
}
std::uint64_t DriveBank::resends() const {
  std::lock_guard<std::mutex> l(m_);
  return resends_;
}
std::uint64_t DriveBank::processed() const {
  std::lock_guard<std::mutex> l(m_);
  return processed_;
}
std::uint64_t DriveBank::sent() const {
  std::lock_guard<std::mutex> l(m_);
  return sent_;
}
std::int64_t DriveBank::synced_step() const {
  std::lock_guard<std::mutex> l(m_);
  return groups_.synced_step();
}

void DriveBank::EnableLog(const std::string& path, std::int64_t offset_ns) {
  std::lock_guard<std::mutex> l(m_);
  log_offset_ns_ = offset_ns;
  std::string error;
  if (!log_.Open(path, error)) throw config::ConfigError("--can-log: " + error);
}
std::string DriveBank::CloseLog() {
  std::lock_guard<std::mutex> l(m_);
  log_.Close();
  return log_.error();
}
std::string DriveBank::LogError() const {
  std::lock_guard<std::mutex> l(m_);
  return log_.error();
}

void DriveBank::SendLocked() {
  if (out_.size() == 0) return;
  const std::size_t n = bus_.SendBatch(std::span<const can::CanFrame>(out_.begin(), out_.end()));
  sent_ += n;
  // Only what went out loads the bus. SendBatch sends in order and says how many: a frame given
  // up in between (ENOBUFS, rare) is miscounted as the last one, and the frames of one batch
  // are all TPDO1s or all heartbeats, so the bits are right.
  for (std::size_t i = 0; i < n && i < static_cast<std::size_t>(out_.size()); ++i) load_.Add(out_[static_cast<int>(i)]);
  for (const can::CanFrame& f : out_) LogLocked(f);
  // Lockstep: the step's frames, kept in case the controller asks for them again.
  if (deferred_)
    for (const can::CanFrame& f : out_)
      if (step_frames_n_ < step_frames_.size()) step_frames_[step_frames_n_++] = f;
}

// The CAN log: the frame at the drives' time; flushed every second of it, so that a killed
// simulator leaves all but about its last second on disk.
void DriveBank::LogLocked(const can::CanFrame& f) {
  if (!log_.is_open()) return;
  can::CanFrame g = f;
  g.stamp_ns = now_ns_ + log_offset_ns_;
  bool ok = log_.Write(g, kLogIface);
  if (ok && now_ns_ - log_flushed_ns_ >= kLogFlushNs) {
    ok = log_.Flush();
    log_flushed_ns_ = now_ns_;
  }
  if (!ok && !log_.error().empty()) log_.Close();  // the log ends at its last whole line; the plant goes on
}

// Logs a drive's master-lost and brake transitions (with the plant's time).
void DriveBank::ReportChangesLocked() {
  for (std::size_t i = 0; i < drives_.size(); ++i) {
    const bool lost = drives_[i]->master_lost();
    if (lost && !lost_[i])
      spdlog::warn(
          "drive {}: master heartbeat lost at t = {:.3f} s, {:.3f} s after it was last heard: "
          "valve {:.3f} V, brake on",
          i + 1, static_cast<double>(now_ns_) * 1e-9,
          static_cast<double>(now_ns_ - drives_[i]->master_last_heard_ns()) * 1e-9, drives_[i]->valve_command());
    lost_[i] = lost;
  }
}

}  // namespace hil::sim
