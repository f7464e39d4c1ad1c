#include "rig/faultbox/can_fault_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "interfaces/can/bus_load.hpp"

namespace hil::faultbox {
namespace {

using config::FaultBusTarget;
using config::FaultKind;

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
/// The filler frames of can_bus_load: the lowest-priority extended identifier.
constexpr std::uint32_t kFillerId = can::kEffFlag | can::kEffMask;
/// data[2] of a protocol violation: a bit-stuffing error (linux/can/error.h, CAN_ERR_PROT_STUFF).
constexpr std::uint8_t kErrProtStuff = 0x04;

std::int64_t Ns(double s) { return std::isinf(s) ? kNever : std::llround(s * 1e9); }
std::size_t Index(Side s) { return s == Side::kToPlant ? 0 : 1; }

}  // namespace

CanFaultStage::CanFaultStage(const std::vector<config::FaultSpec>& plan, std::uint64_t seed, bool lockstep,
                             std::int64_t step_ns, double bitrate_bps)
    : lockstep_(lockstep), step_ns_(step_ns), bitrate_bps_(bitrate_bps), rng_(seed ^ 0xFA17B0C5ull) {
  for (const config::FaultSpec& s : plan) {
    if (!config::IsBusFault(s.kind)) continue;
    Fault f;
    f.spec = s;
    f.start_ns = Ns(s.start_s);
    f.end_ns = Ns(s.end_s);
    faults_.push_back(f);
  }
  queue_.reserve(kQueueCapacity);
}

// Lockstep: the frame that closes a step of its side (the plant's TIME, the cabinet's SYNC).
bool CanFaultStage::Closes(Side to, const can::CanFrame& f) const {
  if (f.error) return false;
  return to == Side::kToCabinet ? f.id == can::kCobTime : f.id == can::kCobSync;
}

bool CanFaultStage::Matches(const config::FaultSpec& s, Side to, const can::CanFrame& f) {
  if (f.error) return false;
  switch (s.bus) {
    case FaultBusTarget::kFromCabinet:
      return to == Side::kToPlant;
    case FaultBusTarget::kFromPlant:
      return to == Side::kToCabinet;
    case FaultBusTarget::kBus:
      return true;
    case FaultBusTarget::kNode: {
      if (s.index == 8) return to == Side::kToPlant;  // the speed controller: every frame of the cabinet
      if ((f.id & ~can::kSffMask) != 0) return false;
      const std::uint32_t n = static_cast<std::uint32_t>(s.index) + 1, fn = f.id & 0x780;
      return (f.id & 0x7F) == n &&
             (fn == can::kCobEmcy || fn == can::kCobTpdo1 || fn == can::kCobRpdo1 || fn == can::kCobHeartbeat);
    }
    default:
      return false;  // injections' targets
  }
}

void CanFaultStage::OnFrame(Side to, const can::CanFrame& f, std::int64_t now_ns, ForwardOut& out) {
  ++counters_.in;
  std::int64_t t = now_ns;
  if (lockstep_) {
    if (Closes(to, f)) {
      if (to == Side::kToCabinet) {
        can::Message m;
        if (decoder_.Decode(f, m).ok() && m.kind == can::MessageKind::kTime) last_time_ns_ = can::NsOfTime(m.time);
      }
      now_ns_ = std::max(now_ns_, last_time_ns_);
      FlushReorder(to, out);
      Release(last_time_ns_, to, false, out);
      Inject(last_time_ns_, to, false, out);
      Emit(to, f, out);
      return;
    }
    // A frame of the plant belongs to the step its TIME closes; one of the cabinet to the step
    // of the last TIME (it answers it).
    t = to == Side::kToCabinet ? last_time_ns_ + step_ns_ : last_time_ns_;
  } else {
    now_ns_ = std::max(now_ns_, t);
  }
  Pass(to, f, t, out);
}

void CanFaultStage::Pass(Side to, can::CanFrame f, std::int64_t t, ForwardOut& out) {
  bool duplicate = false;
  for (Fault& x : faults_) {
    if (t < x.start_ns || t >= x.end_ns || !Matches(x.spec, to, f)) continue;
    const config::FaultSpec& s = x.spec;
    switch (s.kind) {
      case FaultKind::kCanLoss: {
        ++x.seen;
        const bool lost = s.every_nth > 0 ? x.seen % s.every_nth == 0 : uniform_(rng_) < s.share;
        if (lost) {
          ++counters_.lost;
          return;
        }
        break;
      }
      case FaultKind::kCanBusOff:
        ++counters_.lost;
        return;
      case FaultKind::kCanHold:
        ++counters_.held;
        Enqueue({x.end_ns, 0, to, f});
        return;
      case FaultKind::kCanDelay:
        ++counters_.delayed;
        Enqueue({t + Ns(s.delay_s + s.jitter_s * uniform_(rng_)), 0, to, f});
        return;
      case FaultKind::kCanCorrupt:
        if (f.dlc > 0 && uniform_(rng_) < s.share) {
          const std::uint64_t bit = rng_() % (8u * f.dlc);
          f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
          ++counters_.corrupted;
        }
        break;
      case FaultKind::kCanDuplicate:
        if (uniform_(rng_) < s.share) duplicate = true;
        break;
      case FaultKind::kCanReorder: {
        const std::size_t i = Index(to);
        if (!reorder_pending_[i] && uniform_(rng_) < s.share) {
          reorder_pending_[i] = true;
          reorder_frame_[i] = f;
          ++counters_.reordered;
          return;
        }
        break;
      }
      default:
        break;
    }
  }
  Emit(to, f, out);
  if (duplicate) {
    Emit(to, f, out);
    ++counters_.duplicated;
  }
  FlushReorder(to, out);  // a frame held back goes behind this one
}

void CanFaultStage::Tick(std::int64_t now_ns, ForwardOut& out) {
  if (lockstep_) return;
  now_ns_ = std::max(now_ns_, now_ns);
  Release(now_ns_, Side::kToPlant, true, out);
  Inject(now_ns_, Side::kToPlant, true, out);
}

void CanFaultStage::Emit(Side to, const can::CanFrame& f, ForwardOut& out) {
  if (out.Push(to, f)) ++counters_.forwarded;
  else ++counters_.overflow;
}

void CanFaultStage::FlushReorder(Side to, ForwardOut& out) {
  const std::size_t i = Index(to);
  if (!reorder_pending_[i]) return;
  reorder_pending_[i] = false;
  Emit(to, reorder_frame_[i], out);
}

// Kept in the order of release, first come first out among equal times.
void CanFaultStage::Enqueue(const Queued& q) {
  if (queue_.size() >= kQueueCapacity) {
    ++counters_.overflow;
    return;
  }
  Queued e = q;
  e.seq = ++seq_;
  const auto at = std::upper_bound(queue_.begin(), queue_.end(), e.release_ns,
                                   [](std::int64_t r, const Queued& x) { return r < x.release_ns; });
  queue_.insert(at, e);
}

void CanFaultStage::Release(std::int64_t t, Side only, bool any_side, ForwardOut& out) {
  const auto due_end = std::upper_bound(queue_.begin(), queue_.end(), t,
                                        [](std::int64_t r, const Queued& x) { return r < x.release_ns; });
  const auto mine = [&](const Queued& q) { return any_side || q.to == only; };
  for (auto it = queue_.begin(); it != due_end; ++it)
    if (mine(*it)) Emit(it->to, it->frame, out);
  const auto kept_end = std::remove_if(queue_.begin(), due_end, mine);
  queue_.erase(kept_end, due_end);
}

void CanFaultStage::Inject(std::int64_t t, Side only, bool any_side, ForwardOut& out) {
  for (Fault& x : faults_) {
    const config::FaultSpec& s = x.spec;
    if (s.kind != FaultKind::kCanInject && s.kind != FaultKind::kCanBabble && s.kind != FaultKind::kCanBusLoad &&
        s.kind != FaultKind::kCanErrorFrames)
      continue;
    double rate_hz = s.rate_hz;
    can::CanFrame f;
    if (s.kind == FaultKind::kCanErrorFrames) {
      // A bus error as a Linux controller reports it: a protocol violation (a stuff error) seen
      // while receiving, with error counters that grow by one per error, as a receiver's do.
      f.error = true;
      f.id = can::kErrProt | can::kErrBusError;
      f.dlc = 8;
      f.data[2] = kErrProtStuff;
      const std::uint64_t n = x.injected[0] + x.injected[1];
      f.data[7] = static_cast<std::uint8_t>(std::min<std::uint64_t>(n, 127));
    } else if (s.kind == FaultKind::kCanBusLoad) {
      f.id = kFillerId;
      f.dlc = 8;
      rate_hz = s.value / 100.0 * bitrate_bps_ / can::WorstCaseFrameBits(8, true);
    } else {
      f.id = s.can_id;
      f.dlc = s.dlc;
      std::copy(std::begin(s.data), std::end(s.data), std::begin(f.data));
    }
    for (Side to : {Side::kToPlant, Side::kToCabinet}) {
      if (!any_side && to != only) continue;
      const bool goes = s.bus == FaultBusTarget::kBus || (s.bus == FaultBusTarget::kToPlant && to == Side::kToPlant) ||
                        (s.bus == FaultBusTarget::kToCabinet && to == Side::kToCabinet);
      if (!goes) continue;
      // The frames owed since the fault began, counted whole (no sum of fractions drifts).
      const std::size_t i = Index(to);
      const std::int64_t until = std::min(t, x.end_ns);
      if (until <= x.start_ns) continue;
      const auto owed =
          static_cast<std::uint64_t>(std::floor(rate_hz * static_cast<double>(until - x.start_ns) * 1e-9 + 1e-9));
      for (; x.injected[i] < owed; ++x.injected[i]) {
        Emit(to, f, out);
        ++counters_.injected;
      }
    }
  }
}

}  // namespace hil::faultbox
