#include "rig/faultbox/dds_fault_stage.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace hil::faultbox {
namespace {

using config::FaultKind;
using config::FaultSignal;

constexpr std::int64_t kNever = std::numeric_limits<std::int64_t>::max();
std::int64_t Ns(double s) { return std::isinf(s) ? kNever : std::llround(s * 1e9); }

// A uniform number in [0, 1) from the seed and a sample's time (splitmix64): the same sample
// gets the same draw whenever and however often it is asked for.
double Draw(std::uint64_t seed, std::int64_t t_ns) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (static_cast<std::uint64_t>(t_ns) + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

}  // namespace

DdsFaultStage::DdsFaultStage(const std::vector<config::FaultSpec>& plan, std::uint64_t seed, bool lockstep,
                             std::int64_t sample_period_ns)
    : lockstep_(lockstep), period_ns_(sample_period_ns > 0 ? sample_period_ns : 1), seed_(seed ^ 0xDD5B41D6Eull) {
  for (std::size_t i = 0; i < plan.size(); ++i) {
    if (!config::IsDdsFault(plan[i].kind)) continue;
    Fault f;
    f.spec = plan[i];
    f.plan_index = i;
    f.start_ns = Ns(plan[i].start_s);
    f.end_ns = Ns(plan[i].end_s);
    faults_.push_back(f);
  }
}

void DdsFaultStage::SetActive(std::size_t plan_index, bool active) {
  for (Fault& f : faults_)
    if (f.plan_index == plan_index) f.active = active;
}

bool DdsFaultStage::Acts(const Fault& f, std::int64_t sample_time_ns) const {
  return lockstep_ ? sample_time_ns >= f.start_ns && sample_time_ns < f.end_ns : f.active;
}

// Lockstep: the n-th sample of the fault counted from its start by the topic's period.
bool DdsFaultStage::LosesIn(const Fault& f, std::int64_t sample_time_ns) const {
  const config::FaultSpec& s = f.spec;
  if (s.every_nth == 0) return Draw(seed_ + f.plan_index, sample_time_ns) < s.share;
  if (!lockstep_) return (f.seen + 1) % s.every_nth == 0;
  const std::int64_t n = (sample_time_ns - f.start_ns) / period_ns_ + 1;
  return n % static_cast<std::int64_t>(s.every_nth) == 0;
}

bool DdsFaultStage::Loses(std::int64_t sample_time_ns) const {
  for (const Fault& f : faults_)
    if (f.spec.kind == FaultKind::kDdsLoss && Acts(f, sample_time_ns) && LosesIn(f, sample_time_ns)) return true;
  return false;
}

void DdsFaultStage::Emit(const hil_SensorReadings& s, SampleOut& out) {
  if (out.Push(s)) ++counters_.forwarded;
  else ++counters_.overflow;
}

void DdsFaultStage::OnSample(const hil_SensorReadings& in, std::int64_t now_ns, SampleOut& out) {
  if (in.seq == 0) {  // a priming sample: the session's, not data
    Emit(in, out);
    return;
  }
  ++counters_.in;
  hil_SensorReadings s = in;
  const std::int64_t t = s.sample_time_ns;
  bool delay = false, stale = false;
  double delay_s = 0.0, age_s = 0.0;
  for (Fault& f : faults_) {
    if (!Acts(f, t)) continue;
    const config::FaultSpec& spec = f.spec;
    switch (spec.kind) {
      case FaultKind::kDdsLoss: {
        const bool lost = LosesIn(f, t);
        ++f.seen;
        if (lost) {
          ++counters_.lost;
          return;
        }
        break;
      }
      case FaultKind::kDdsOutOfRange: {
        const double deg = std::numbers::pi / 180.0;
        if (spec.signal == FaultSignal::kDepth) s.depth_m[spec.index] = spec.value;
        else if (spec.signal == FaultSignal::kHeel) s.heel_rad = spec.value * deg;
        else if (spec.signal == FaultSignal::kTrim) s.trim_rad = spec.value * deg;
        ++counters_.altered;
        break;
      }
      case FaultKind::kDdsDelay:
        delay = true;
        delay_s = spec.delay_s;
        break;
      case FaultKind::kDdsStale:
        stale = true;
        age_s = spec.age_s;
        break;
      default:
        break;
    }
  }
  // The history holds what came in, as it came (the replays' source).
  history_[history_head_] = {now_ns, s};
  history_head_ = (history_head_ + 1) % kHistory;
  if (history_n_ < kHistory) ++history_n_;
  if (stale) {
    // The newest sample that came in at least age_s ago goes out in this one's place, as it was.
    const std::int64_t before = now_ns - Ns(age_s);
    for (std::size_t k = 1; k <= history_n_; ++k) {
      const Timed& h = history_[(history_head_ + kHistory - k) % kHistory];
      if (h.t_ns <= before) {
        Emit(h.s, out);
        ++counters_.replayed;
        return;
      }
    }
    return;  // nothing that old yet: this sample is withheld, as a replay of nothing
  }
  if (delay) {
    if (queue_n_ >= kQueueCapacity) {
      ++counters_.overflow;
      return;
    }
    queue_[(queue_head_ + queue_n_) % kQueueCapacity] = {now_ns + Ns(delay_s), s};
    ++queue_n_;
    ++counters_.delayed;
    return;
  }
  Release(now_ns, true, out);  // what a delay that has ended still holds goes first, in order
  Emit(s, out);
}

void DdsFaultStage::Tick(std::int64_t now_ns, SampleOut& out) { Release(now_ns, false, out); }

void DdsFaultStage::Release(std::int64_t now_ns, bool all, SampleOut& out) {
  while (queue_n_ > 0 && (all || queue_[queue_head_].t_ns <= now_ns)) {
    Emit(queue_[queue_head_].s, out);
    queue_head_ = (queue_head_ + 1) % kQueueCapacity;
    --queue_n_;
  }
}

}  // namespace hil::faultbox
