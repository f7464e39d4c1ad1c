#include "interfaces/node/health.hpp"

#include <cstring>

namespace hil::node {

HealthPublisher::HealthPublisher(const dds::Participant& p, const std::string& name, hil_NodeRole role,
                                 time::Nanoseconds loop_period)
    : topic_(p), writer_(p, topic_) {
  std::strncpy(h_.node_name, name.c_str(), sizeof(h_.node_name) - 1);
  h_.role = role;
  h_.loop_period_ns = loop_period.count();
}

void HealthPublisher::Publish(hil_NodeState state, time::LoopStats& window, std::uint64_t overruns_total,
                              const HealthCounters& c, time::Nanoseconds sample_time,
                              time::Nanoseconds publish_time) {
  h_.state = state;
  h_.sample_time_ns = sample_time.count();
  h_.jitter_min_ns = window.Min().count();
  h_.jitter_mean_ns = window.Mean().count();
  h_.jitter_p99_ns = window.Quantile(0.99).count();
  h_.jitter_max_ns = window.Max().count();
  if (h_.jitter_max_ns < h_.jitter_min_ns) h_.jitter_max_ns = h_.jitter_min_ns;
  static_assert(sizeof(h_.jitter_histogram) / sizeof(h_.jitter_histogram[0]) == time::LoopStats::kBuckets,
                "NodeHealth.jitter_histogram has LoopStats' buckets");
  for (int k = 0; k < time::LoopStats::kBuckets; ++k) h_.jitter_histogram[k] = window.Buckets()[static_cast<std::size_t>(k)];
  h_.overruns = overruns_total;
  h_.messages_sent = c.messages_sent;
  h_.messages_received = c.messages_received;
  h_.rejected_samples = c.rejected_samples;
  h_.deadline_misses = c.deadline_misses;
  h_.errors = c.errors;
  writer_.Publish(h_, publish_time);
  window = time::LoopStats{};
}

void HealthPublisher::Leave() {
  h_.state = hil_NODE_STOPPING;
  writer_.writer().Dispose(h_);
}

}  // namespace hil::node
