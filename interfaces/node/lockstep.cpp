#include "interfaces/node/lockstep.hpp"

#include <cstdlib>

#include <cstring>

#include <stdexcept>
#include "interfaces/can/lockstep_frames.hpp"
#include "interfaces/time/step_clock.hpp"

namespace hil::node {

LockstepParticipant::LockstepParticipant(const dds::Participant& p, dds::WaitSet& ws, dds_attach_t token,
                                         std::string name)
    : LockstepParticipant(p, std::move(name)) {
  tick_reader_.emplace(p, tick_topic_);
  ws.Attach(*tick_reader_, token);
}

LockstepParticipant::LockstepParticipant(const dds::Participant& p, std::string name)
    : tick_topic_(p), done_topic_(p), done_writer_(p, done_topic_) {
  if (name.empty() || name.size() >= sizeof(done_.node_name))
    throw std::invalid_argument("lockstep: node name '" + name + "' must have 1..64 characters");
  std::strncpy(done_.node_name, name.c_str(), sizeof(done_.node_name) - 1);
}

void LockstepParticipant::Join(time::Nanoseconds publish_time, std::int64_t first_step, std::uint64_t can_frames_sent) {
  done_.step = -1;
  done_.next_step = first_step < 0 ? 0 : first_step;
  done_.sample_time_ns = 0;
  done_.can_frames_sent = can_frames_sent;
  next_step_ = done_.next_step;
  done_writer_.Publish(done_, publish_time);
}

void LockstepParticipant::JoinPacedBySync(time::Nanoseconds publish_time, std::uint64_t can_frames_sent) {
  done_.step = -1;
  done_.next_step = kPacedBySync;
  done_.sample_time_ns = 0;
  done_.can_frames_sent = can_frames_sent;
  next_step_ = 0;
  done_writer_.Publish(done_, publish_time);
}

bool LockstepParticipant::PollTick(hil_LockstepTick& out) {
  if (!tick_reader_) return false;
  hil_LockstepTick t;
  bool got = false;
  while (tick_reader_->TakeOne(t)) {
    if (t.step >= next_step_) {
      out = t;
      got = true;
    }
  }
  return got;
}

void LockstepParticipant::Done(const hil_LockstepTick& tick, std::int64_t next_step, std::uint64_t can_frames_sent,
                               time::Nanoseconds publish_time) {
  DoneAt(tick.step, tick.sample_time_ns, next_step, can_frames_sent, publish_time);
}

void LockstepParticipant::DoneAt(std::int64_t step, std::int64_t sample_time_ns, std::int64_t next_step,
                                 std::uint64_t can_frames_sent, time::Nanoseconds publish_time) {
  done_.step = step;
  done_.next_step = next_step > step ? next_step : step + 1;
  done_.sample_time_ns = sample_time_ns;
  done_.can_frames_sent = can_frames_sent;
  next_step_ = done_.next_step;
  done_writer_.Publish(done_, publish_time);
}

LockstepCoordinator::LockstepCoordinator(const dds::Participant& p, dds::WaitSet& ws, dds_attach_t token,
                                         std::vector<std::string> participants, time::Nanoseconds step_period)
    : names_(std::move(participants)),
      states_(names_.size()),
      period_(step_period),
      tick_topic_(p),
      done_topic_(p),
      tick_writer_(p, tick_topic_),
      done_reader_(p, done_topic_) {
  if (period_.count() <= 0) throw std::invalid_argument("lockstep: the step period must be > 0");
  ws.Attach(done_reader_, token);
}

void LockstepCoordinator::Drain() {
  for (;;) {
    const std::size_t n = done_reader_.Take(batch_);
    for (std::size_t i = 0; i < n; ++i) {
      const hil_LockstepDone& d = batch_[i];
      bool participant = false;
      for (std::size_t j = 0; j < names_.size(); ++j) {
        if (std::strcmp(d.node_name, names_[j].c_str()) != 0) continue;
        participant = true;
        State& s = states_[j];
        s.joined = true;
        if (d.next_step == kPacedBySync) {
          s.by_sync = true;
          s.frames = d.can_frames_sent;
        } else if (d.step >= s.step) {  // reliable and ordered per writer; a restart would begin at -1
          s.step = d.step;
          s.next_step = d.next_step;
          s.frames = d.can_frames_sent;
        } else {
          ++stale_reports_;
        }
      }
      if (!participant) ++foreign_reports_;
    }
    if (n < batch_.size()) return;
  }
}

bool LockstepCoordinator::AllJoined() {
  Drain();
  for (const State& s : states_)
    if (!s.joined) return false;
  return true;
}

void LockstepCoordinator::PublishTick(std::int64_t step, time::Nanoseconds publish_time, bool sensors_published) {
  tick_.sensors_published = sensors_published;
  tick_.step = step;
  tick_.step_period_ns = period_.count();
  tick_.sample_time_ns = time::StepTime(step, period_).count();
  tick_writer_.Publish(tick_, publish_time);
}

std::uint64_t LockstepCoordinator::FramesSent() const {
  std::uint64_t sum = 0;
  for (const State& s : states_) sum += s.frames;
  return sum;
}

bool LockstepCoordinator::WaitsForReport(const State& s, std::int64_t step) {
  return !s.by_sync && s.next_step <= step && s.step < step;
}

bool LockstepCoordinator::WaitsForSync(const State& s, std::int64_t step, std::int64_t synced_step) {
  return s.by_sync && synced_step < step + 1;
}

bool LockstepCoordinator::StepComplete(std::int64_t step, std::uint64_t frames_received, std::int64_t synced_step) {
  Drain();
  for (const State& s : states_)
    if (WaitsForReport(s, step) || WaitsForSync(s, step, synced_step)) return false;
  return frames_received >= FramesSent();
}

bool LockstepCoordinator::WaitsOnBus(std::int64_t step, std::uint64_t frames_received, std::int64_t synced_step) const {
  bool sync_missing = false;
  for (const State& s : states_) {
    if (WaitsForReport(s, step)) return false;
    sync_missing = sync_missing || WaitsForSync(s, step, synced_step);
  }
  return sync_missing || frames_received < FramesSent();
}

std::string LockstepCoordinator::Waiting(std::int64_t step, std::uint64_t frames_received,
                                         std::int64_t synced_step) const {
  std::string out;
  for (std::size_t j = 0; j < names_.size(); ++j) {
    const State& s = states_[j];
    if (!s.joined || WaitsForReport(s, step)) {
      if (!out.empty()) out += ", ";
      out += names_[j] + (s.joined ? " (done with step " + std::to_string(s.step) + ")" : " (never joined)");
    } else if (WaitsForSync(s, step, synced_step)) {
      if (!out.empty()) out += ", ";
      out += names_[j] + " (its SYNC of step " + std::to_string(step + 1) + ", counter " +
             std::to_string(can::SyncCounterOfStep(step + 1)) + "; the latest received: step " +
             std::to_string(synced_step) + ")";
    }
  }
  if (out.empty() && frames_received < FramesSent())
    out = "CAN frames (" + std::to_string(frames_received) + " of " + std::to_string(FramesSent()) + " received)";
  return out;
}

void ExitStuck(AlarmPublisher& alarms, std::chrono::nanoseconds watchdog, std::chrono::nanoseconds sample_time,
               std::int64_t step, const char* what) {
  spdlog::error("lockstep watchdog: step {} waited {} s for {}", step, std::chrono::duration<double>(watchdog).count(),
                what);
  alarms.Raise(hil_SEVERITY_CRITICAL, hil_ALARM_LOCKSTEP_STUCK, sample_time, "lockstep: step %lld stuck waiting for %s",
               static_cast<long long>(step), what);
  std::exit(kExitWatchdog);
}

}  // namespace hil::node
