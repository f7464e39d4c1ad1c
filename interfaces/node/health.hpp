// NodeHealth publishing: a node's state, loop period, wake-up latency statistics, overruns and
// message/error counters, once per health period, on hil/node_health (keyed by node name).
#pragma once

#include <cstdint>
#include <string>

#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/writer_thread.hpp"
#include "interfaces/time/loop_stats.hpp"

namespace hil::node {

/// Counters a node reports in its health.
struct HealthCounters {
  std::uint64_t messages_sent = 0;
  std::uint64_t messages_received = 0;
  std::uint64_t rejected_samples = 0;
  std::uint64_t deadline_misses = 0;
  std::uint64_t errors = 0;
};

/// Publishes one node's NodeHealth. The latency statistics are of the window since the last
/// report (the histogram is reset after each report).
class HealthPublisher {
 public:
  HealthPublisher(const dds::Participant& p, const std::string& name, hil_NodeRole role,
                  time::Nanoseconds loop_period);
  /// Publishes now: `sample_time` in the node's time base, `publish_time` CLOCK_MONOTONIC.
  void Publish(hil_NodeState state, time::LoopStats& window, std::uint64_t overruns_total,
               const HealthCounters& c, time::Nanoseconds sample_time, time::Nanoseconds publish_time);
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

}  // namespace hil::node
