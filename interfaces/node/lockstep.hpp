// The lockstep protocol of docs/icd.md ("Lockstep"): hil-simulator is the time master and
// publishes hil/lockstep_tick for step k when the plant is at t_k; each participant answers
// hil/lockstep_done for step k when it has finished everything that step k asks of it, saying
// at which step it must be waited for again and how many CAN frames it has sent so far. The
// simulator steps the plant from t_k to t_k+1 only when every due participant is done and every
// one of those frames has reached the simulated drives. Done reports of a node that is not a
// participant are counted (foreign) and change nothing. Nothing here reads a clock: publish
// times are passed in, and the watchdog is the caller's.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "interfaces/dds/dds.hpp"
#include "interfaces/node/alarm.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/time/clock.hpp"

namespace hil::node {

/// `next_step` of a join report that says: this participant (the drive network's CANopen
/// master) reports no steps; it is done with step k when the simulator has received its SYNC of
/// step k+1, the last frame it sends in a step (docs/icd.md, "Lockstep").
inline constexpr std::int64_t kPacedBySync = -2;

/// The participant's side: reads ticks, publishes its done reports.
class LockstepParticipant {
 public:
  /// Attaches the tick reader to `ws` with `token`.
  LockstepParticipant(const dds::Participant& p, dds::WaitSet& ws, dds_attach_t token, std::string name);
  /// A participant that reads no ticks: it acts on data samples (their sample times say which
  /// step they belong to) and reports with DoneAt. hil-monitor and hil-rig are such.
  LockstepParticipant(const dds::Participant& p, std::string name);

  /// Announces the node: done with step -1, next needed at `first_step`, having sent
  /// `can_frames_sent` CAN frames while joining.
  void Join(time::Nanoseconds publish_time, std::int64_t first_step = 0, std::uint64_t can_frames_sent = 0);
  /// Announces the node as paced by its SYNCs (kPacedBySync): it sends no done reports after
  /// this one; `can_frames_sent` are the frames sent while joining, the SYNC of step 0 last.
  void JoinPacedBySync(time::Nanoseconds publish_time, std::uint64_t can_frames_sent);
  /// Waits until the time master's reader of done reports is there (so that its CAN side is
  /// up, too: the simulator opens its bus first); false at the timeout.
  bool WaitForCoordinator(std::chrono::nanoseconds timeout) { return done_writer_.WaitForReaders(1, timeout); }
  /// Takes the newest tick if it is one this node must act on (step >= the next step it asked
  /// for); true then, with the tick in `out`.
  bool PollTick(hil_LockstepTick& out);
  /// Reports `tick`'s step done; the simulator waits for this node again at `next_step`.
  void Done(const hil_LockstepTick& tick, std::int64_t next_step, std::uint64_t can_frames_sent,
            time::Nanoseconds publish_time);
  /// Reports step `step` (time `sample_time_ns`) done without a tick.
  void DoneAt(std::int64_t step, std::int64_t sample_time_ns, std::int64_t next_step, std::uint64_t can_frames_sent,
              time::Nanoseconds publish_time);
  /// The step the node asked to be woken at.
  std::int64_t next_step() const { return next_step_; }
  /// Samples rejected by validation (ticks).
  std::uint64_t rejected() const { return tick_reader_ ? tick_reader_->rejected() : 0; }

 private:
  dds::Topic<hil_LockstepTick> tick_topic_;
  dds::Topic<hil_LockstepDone> done_topic_;
  std::optional<dds::Reader<hil_LockstepTick>> tick_reader_;
  dds::Writer<hil_LockstepDone> done_writer_;
  hil_LockstepDone done_{};
  std::int64_t next_step_ = 0;
};

/// Before joining: waits until `reader` has matched a writer (within `timeout`) and then has
/// received that writer's priming sample (docs/icd.md, "Priming"; within kPrimeAfterMatch), so
/// that the participant receives that topic from t = 0. Having matched the writer is not
/// enough: with Cyclone 0.10 a reader that the writer matched before it had heard any heartbeat
/// from the writer drops the first samples, and the transient-local history does not bring them
/// back (seen as 1 to 5 winch states missing from hil-monitor's recording in about one run in
/// six). True once primed; false otherwise, with a warning naming `topic` (the node joins anyway:
/// its first samples of that topic may be missing, e.g. from a writer that does not prime), or
/// at once when a stop is requested (StopRequested: the node then stops, within a slice).
/// `keep_alive` runs about every slice of the wait (the node's health, so that a long wait does
/// not look like a dead node).
inline constexpr std::chrono::nanoseconds kPrimeAfterMatch = std::chrono::seconds(2);

template <typename Reader, typename KeepAlive>
bool WaitForPrimeBeforeJoining(Reader& reader, const char* topic, std::chrono::nanoseconds timeout,
                               KeepAlive&& keep_alive) {
  constexpr std::chrono::nanoseconds kSlice = std::chrono::milliseconds(200);
  const auto seconds = [](std::chrono::nanoseconds d) { return std::chrono::duration<double>(d).count(); };
  spdlog::info("lockstep: waiting for the first sample of {} before joining", topic);
  bool matched = false;
  for (std::chrono::nanoseconds left = timeout; !matched && left > std::chrono::nanoseconds::zero(); left -= kSlice) {
    if (StopRequested()) return false;
    matched = reader.WaitForWriters(1, std::min(left, kSlice));
    if (!matched) keep_alive();
  }
  if (!matched) {
    spdlog::warn("lockstep: no writer of {} within {:.1f} s; joining anyway (its first samples may be missing)", topic,
                 seconds(timeout));
    return false;
  }
  for (std::chrono::nanoseconds left = kPrimeAfterMatch; left > std::chrono::nanoseconds::zero(); left -= kSlice) {
    if (StopRequested()) return false;
    if (reader.WaitForPrime(std::min(left, kSlice))) return true;
    keep_alive();
  }
  spdlog::warn(
      "lockstep: the writer of {} sent no priming sample within {:.1f} s of matching; joining anyway "
      "(its first samples may be missing)",
      topic, seconds(kPrimeAfterMatch));
  return false;
}

/// The time master's side: publishes ticks, collects done reports.
class LockstepCoordinator {
 public:
  /// `participants`: the node names that take part (from the simulator's configuration).
  LockstepCoordinator(const dds::Participant& p, dds::WaitSet& ws, dds_attach_t token,
                      std::vector<std::string> participants, time::Nanoseconds step_period);

  /// Takes pending done reports; true once every participant has joined.
  bool AllJoined();
  /// Publishes the tick of step k (time k * period).
  void PublishTick(std::int64_t step, time::Nanoseconds publish_time, bool sensors_published = false);
  /// Takes pending done reports; true when every participant due at `step` has finished it,
  /// `frames_received` (CAN frames the drives have received) covers what they sent, and, for a
  /// participant paced by its SYNCs, `synced_step` (the latest step whose SYNC the drives have
  /// received, by its counter; -1 for none) has reached step+1 (the SYNC of step 0 is sent on
  /// joining).
  bool StepComplete(std::int64_t step, std::uint64_t frames_received, std::int64_t synced_step = -1);
  /// True when every participant that reports over DDS is done with step k but CAN frames are
  /// missing (frames, or the SYNC of a participant paced by it): step k then waits on the CAN
  /// bus. False when it waits for a done report (or for nothing).
  bool WaitsOnBus(std::int64_t step, std::uint64_t frames_received, std::int64_t synced_step = -1) const;
  /// Participants (comma-separated) that step k still waits for, or "CAN frames (n of m)" if
  /// only frames are missing: for the watchdog's message.
  std::string Waiting(std::int64_t step, std::uint64_t frames_received, std::int64_t synced_step = -1) const;
  /// Done reports from a node that is not a participant (ignored) and reports that go back
  /// in a participant's steps (ignored).
  std::uint64_t foreign_reports() const { return foreign_reports_; }
  std::uint64_t stale_reports() const { return stale_reports_; }
  /// The participants' names.
  const std::vector<std::string>& participants() const { return names_; }
  time::Nanoseconds step_period() const { return period_; }

 private:
  struct State {
    bool joined = false;
    bool by_sync = false;  ///< joined with kPacedBySync
    std::int64_t step = -1, next_step = 0;
    std::uint64_t frames = 0;
  };
  void Drain();
  std::uint64_t FramesSent() const;
  /// True if `s` reports its steps over DDS and has not yet reported `step`, which is due.
  static bool WaitsForReport(const State& s, std::int64_t step);
  /// True if `s` is paced by its SYNCs and its SYNC of step + 1 has not been received.
  static bool WaitsForSync(const State& s, std::int64_t step, std::int64_t synced_step);

  std::vector<std::string> names_;
  std::vector<State> states_;
  time::Nanoseconds period_;
  dds::Topic<hil_LockstepTick> tick_topic_;
  dds::Topic<hil_LockstepDone> done_topic_;
  dds::Writer<hil_LockstepTick> tick_writer_;
  dds::Reader<hil_LockstepDone> done_reader_;
  std::array<hil_LockstepDone, 16> batch_{};
  hil_LockstepTick tick_{};
  std::uint64_t foreign_reports_ = 0, stale_reports_ = 0;
};

/// A lockstep wait that took longer than its watchdog: logged, alarm ALARM_LOCKSTEP_STUCK
/// raised at `sample_time` naming the step and what was awaited, then the process exits with
/// kExitWatchdog (hil-rig names the stuck node from the alarm).
[[noreturn]] void ExitStuck(AlarmPublisher& alarms, std::chrono::nanoseconds watchdog,
                            std::chrono::nanoseconds sample_time, std::int64_t step, const char* what);

/// Lockstep: waits for `ready()`, calling `poll()` before each check (a read condition stays
/// triggered while its reader holds samples, so a wait must leave none behind), blocking on `ws`
/// up to 50 ms at a time. False when a stop is requested; after `watchdog` of `wall` time,
/// ExitStuck.
template <typename Poll, typename Ready>
bool WaitInStep(dds::WaitSet& ws, const time::Clock& wall, std::chrono::nanoseconds watchdog, AlarmPublisher& alarms,
                std::chrono::nanoseconds sample_time, std::int64_t step, const char* what, Poll poll, Ready ready) {
  const std::chrono::nanoseconds start = wall.Now();
  for (;;) {
    poll();
    if (ready()) return true;
    if (StopRequested()) return false;
    if (wall.Now() - start > watchdog) ExitStuck(alarms, watchdog, sample_time, step, what);
    ws.Wait(std::chrono::milliseconds(50));
  }
}

}  // namespace hil::node
