#include "interfaces/can/lockstep_frames.hpp"

#include <algorithm>

namespace hil::can {

namespace {
bool PlainFrame(const CanFrame& f) { return !f.error && (f.id & (kEffFlag | kRtrFlag)) == 0; }
}  // namespace

bool TakenByDrives(const CanFrame& f) {
  if (!PlainFrame(f)) return false;
  return f.id == kCobNmt || f.id == kCobSync || (f.id > kCobRpdo1 && f.id <= kCobRpdo1 + kNumDrives) ||
         f.id == kCobHeartbeat + kMasterNodeId;
}

bool TakenByMaster(const CanFrame& f) {
  if (!PlainFrame(f)) return false;
  const std::uint32_t fn = f.id & 0x780, node = f.id & 0x7F;
  const bool drive = node >= 1 && node <= kNumDrives;
  return f.id == kCobTime || (drive && (fn == kCobTpdo1 || fn == kCobEmcy || fn == kCobHeartbeat));
}

SyncGroups::Result SyncGroups::Add(const CanFrame& f) {
  if (!TakenByDrives(f)) {
    ++counts_.foreign;
    return Result::kDropped;
  }
  if (f.id != kCobSync) {
    if (open_n_ == open_.size()) {
      ++counts_.extra;  // more than a step's frames without a SYNC: not all the controller's
      return Result::kDropped;
    }
    open_[open_n_++] = f;
    return Result::kPending;
  }
  const int counter = f.dlc >= 1 ? f.data[0] : -1;
  if (counter == SyncCounterOfStep(synced_step_ + 1)) {
    closed_n_ = std::min(open_n_, closed_.size() - 1);
    std::copy_n(open_.begin(), closed_n_, closed_.begin());
    closed_[closed_n_++] = f;
    open_n_ = 0;
    ++synced_step_;
    return Result::kStepClosed;
  }
  if (synced_step_ >= 0 && counter == SyncCounterOfStep(synced_step_)) {
    counts_.extra += open_n_ + 1;  // the controller sent its last step again: it lacks our answer
    open_n_ = 0;
    return Result::kResendAsked;
  }
  ++counts_.extra;  // a SYNC of no step: not the controller's; the frames before it wait for its SYNC
  return Result::kDropped;
}

void StepFrames::Await(std::int64_t step_time_ns) {
  awaited_ns_ = step_time_ns;
  n_ = 0;
}

StepFrames::Result StepFrames::Add(const CanFrame& f) {
  if (!TakenByMaster(f)) {
    ++counts_.foreign;
    return Result::kDropped;
  }
  if (f.id != kCobTime) {
    if (n_ == frames_.size()) {
      ++counts_.extra;  // more than a step's frames: not all the drives'
      return Result::kDropped;
    }
    frames_[n_++] = f;
    return Result::kPending;
  }
  Message m;
  if (!Decode(f, m).ok()) {
    ++counts_.malformed;
    return Result::kDropped;
  }
  if (NsOfTime(m.time) == awaited_ns_) return Result::kComplete;
  // An earlier step's frames sent again (the simulator answering a resend), or a TIME from
  // outside: the frames before it are not this step's.
  counts_.extra += n_ + 1;
  n_ = 0;
  return Result::kDropped;
}

}  // namespace hil::can
