#include "interfaces/node/health.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hil::node {

std::size_t InputLedger::AddPort(std::string_view name) {
  if (size_ == kMaxPorts) throw std::length_error("InputLedger: more than 6 ports (NodeHealth.input_ports)");
  const std::size_t n = std::min(name.size(), kNameBytes - 1);  // a longer name is cut
  std::memcpy(names_[size_].data(), name.data(), n);
  names_[size_][n] = '\0';
  return size_++;
}

std::uint64_t InputLedger::total() const {
  std::uint64_t t = 0;
  for (std::size_t i = 0; i < size_; ++i) t += counts_[i].total();
  return t;
}

void InputLedger::Fill(hil_NodeHealth& h) const {
  h.input_port_count = static_cast<std::uint32_t>(size_);
  for (std::size_t i = 0; i < kMaxPorts; ++i) {
    hil_PortInput& p = h.input_ports[i];
    std::memset(p.port, 0, sizeof p.port);
    if (i >= size_) {
      p.foreign = p.malformed = p.extra = p.lost = 0;
      continue;
    }

    std::memcpy(p.port, names_[i].data(), kNameBytes);
    p.foreign = counts_[i].foreign;
    p.malformed = counts_[i].malformed;
    p.extra = counts_[i].extra;
    p.lost = counts_[i].lost;
  }
}

HealthPublisher::HealthPublisher(const dds::Participant& p, const std::string& name, hil_NodeRole role,
                                 time::Nanoseconds loop_period)
    : topic_(p), writer_(p, topic_) {
  std::strncpy(h_.node_name, name.c_str(), sizeof(h_.node_name) - 1);
  h_.role = role;
  h_.loop_period_ns = loop_period.count();
}

void HealthPublisher::Publish(hil_NodeState state, time::LoopStats& window, std::uint64_t overruns_total,
                              const HealthCounters& c, time::Nanoseconds sample_time, time::Nanoseconds publish_time) {
  h_.state = state;
  h_.sample_time_ns = sample_time.count();
  h_.jitter_min_ns = window.Min().count();
  h_.jitter_mean_ns = window.Mean().count();
  h_.jitter_p99_ns = window.Quantile(0.99).count();
  h_.jitter_max_ns = window.Max().count();
  if (h_.jitter_max_ns < h_.jitter_min_ns) h_.jitter_max_ns = h_.jitter_min_ns;
  static_assert(sizeof(h_.jitter_histogram) / sizeof(h_.jitter_histogram[0]) == time::LoopStats::kBuckets,
                "NodeHealth.jitter_histogram has LoopStats' buckets");
  for (int k = 0; k < time::LoopStats::kBuckets; ++k)
    h_.jitter_histogram[k] = window.Buckets()[static_cast<std::size_t>(k)];
  h_.overruns = overruns_total;
  h_.messages_sent = c.messages_sent;
  h_.messages_received = c.messages_received;
  h_.rejected_samples = c.rejected_samples;
  h_.deadline_misses = c.deadline_misses;
  h_.errors = c.errors;
  c.inputs.Fill(h_);
  writer_.Publish(h_, publish_time);
  window = time::LoopStats{};
}

void HealthPublisher::Leave() {
  h_.state = hil_NODE_STOPPING;
  writer_.writer().Dispose(h_);
}

void AddOffLoopLosses(HealthCounters& c, const dds::WriterThread& writer, const dds::ReaderThread* reader) {
  c.errors += writer.errors() + writer.dropped();
  if (reader != nullptr) c.errors += reader->errors() + reader->dropped();
}

bool HealthCadence::Due(time::Nanoseconds now) {
  if (now < next_) return false;
  next_ = now + period_;
  return true;
}

bool HealthCadence::DueAtStep(std::int64_t k, time::Nanoseconds step_period, time::Nanoseconds wall) {
  const std::int64_t every =
      std::max<std::int64_t>(1, std::llround(static_cast<double>(period_.count()) /
                                             static_cast<double>(std::max<std::int64_t>(1, step_period.count()))));
  if (k % every != 0 && wall < next_wall_) return false;
  next_wall_ = wall + period_;
  return true;
}

}  // namespace hil::node
