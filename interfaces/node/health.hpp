// NodeHealth publishing: a node's state, loop period, wake-up latency statistics, overruns and
// message/error counters, once per health period, on hil/node_health (keyed by node name).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/reader_thread.hpp"
#include "interfaces/dds/writer_thread.hpp"
#include "interfaces/time/loop_stats.hpp"

namespace hil::node {

/// What one port of a node received and did not use (NodeHealth.input_ports, docs/icd.md,
/// "Input accounting").
struct PortInputCounts {
  std::uint64_t foreign = 0;    ///< from a sender that is not the port's peer, or of an id or kind nothing here takes
  std::uint64_t malformed = 0;  ///< not decodable, or failed validation
  std::uint64_t extra = 0;      ///< well formed, of no step the node waits for (a copy, out of its window)
  std::uint64_t lost = 0;       ///< dropped before the node read it (kernel buffer, a full queue)
  std::uint64_t total() const { return foreign + malformed + extra + lost; }
};

/// The ports of a node and their PortInputCounts: the node names its ports once (a DDS topic it
/// reads, its CAN bus) and keeps their counts up to date; the health carries them. Fixed
/// storage: copying one allocates nothing (a real-time loop copies its counters into a health).
class InputLedger {
 public:
  static constexpr std::size_t kMaxPorts = 6;  ///< NodeHealth.input_ports
  /// Adds a port; returns its index. Throws std::length_error beyond kMaxPorts (a programming error).
  std::size_t AddPort(std::string_view name);
  /// The counts of port `i` (as returned by AddPort), to count into.
  PortInputCounts& operator[](std::size_t i) { return counts_[i]; }
  const PortInputCounts& operator[](std::size_t i) const { return counts_[i]; }
  std::size_t size() const { return size_; }
  const char* name(std::size_t i) const { return names_[i].data(); }
  /// Everything counted, over every port.
  std::uint64_t total() const;
  /// Copies the ports into a NodeHealth (names cut to the IDL bound of 48 bytes).
  void Fill(hil_NodeHealth& h) const;

 private:
  static constexpr std::size_t kNameBytes = sizeof(hil_PortInput::port);  ///< string<48> and its terminator
  std::array<std::array<char, kNameBytes>, kMaxPorts> names_{};
  std::array<PortInputCounts, kMaxPorts> counts_{};
  std::size_t size_ = 0;
};

/// Counters a node reports in its health.
struct HealthCounters {
  std::uint64_t messages_sent = 0;
  std::uint64_t messages_received = 0;
  std::uint64_t rejected_samples = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t errors = 0;
  InputLedger inputs;  ///< per port: input received and not used
};

/// Publishes one node's NodeHealth. The latency statistics are of the window since the last
/// report (the histogram is reset after each report).
class HealthPublisher {
 public:
  HealthPublisher(const dds::Participant& p, const std::string& name, hil_NodeRole role, time::Nanoseconds loop_period);
  /// Publishes now: `sample_time` in the node's time base, `publish_time` CLOCK_MONOTONIC.
  void Publish(hil_NodeState state, time::LoopStats& window, std::uint64_t overruns_total, const HealthCounters& c,
               time::Nanoseconds sample_time, time::Nanoseconds publish_time);
  /// From now on Publish() queues for `thread` (real time: the write, which allocates in
  /// Cyclone, runs off the loop; dds/writer_thread.hpp). Before the thread's Start().
  void OffloadTo(dds::WriterThread& thread) { writer_.OffloadTo(thread); }
  /// Disposes the node's instance (clean shutdown: the monitor sees it leave, not die). With a
  /// WriterThread, after its Stop(): a health still queued would bring the instance back.
  void Leave();
  /// Health samples written so far.
  std::uint64_t published() const { return writer_.published(); }

 private:
  dds::Topic<hil_NodeHealth> topic_;
  dds::QueuedWriter<hil_NodeHealth> writer_;
  hil_NodeHealth h_{};
};

/// Adds what a real-time node lost off its loop (writes its writer thread could not make or
/// dropped, takes its reader thread could not make or dropped) to `c.errors`.
void AddOffLoopLosses(HealthCounters& c, const dds::WriterThread& writer, const dds::ReaderThread* reader);

/// When a node publishes its health: every `period` of the node's time, and in lockstep also
/// at least once every `period` of wall time (a slow lockstep run must not look like a node
/// that stopped to hil-monitor).
class HealthCadence {
 public:
  explicit HealthCadence(time::Nanoseconds period) : period_(period) {}
  /// Real time, at the loop's time `now`: true on the first call, then once `period` has passed
  /// since the last true.
  bool Due(time::Nanoseconds now);
  /// Lockstep, at step `k` of `step_period` and wall time `wall`: true at every step that
  /// starts a period of simulated time, and when `period` of wall time has passed since the
  /// last true (or since Start()).
  bool DueAtStep(std::int64_t k, time::Nanoseconds step_period, time::Nanoseconds wall);
  /// Lockstep: the wall time from which DueAtStep counts (the node joined).
  void Start(time::Nanoseconds wall) { next_wall_ = wall + period_; }

 private:
  time::Nanoseconds period_;
  time::Nanoseconds next_{time::Nanoseconds::min()};
  time::Nanoseconds next_wall_{0};
};

}  // namespace hil::node
