#include "simulator/node/latency_probe.hpp"

#include <algorithm>

#include "interfaces/can/canopen.hpp"

namespace hil::sim {

void LatencyProbe::Enable(std::size_t capacity) {
  std::lock_guard<std::mutex> l(m_);
  latencies_.reserve(capacity);
  arrivals_.reserve(capacity);
  capacity_ = capacity;
  enabled_.store(capacity > 0, std::memory_order_release);
}

void LatencyProbe::OnFrame(const can::CanFrame& f, std::chrono::nanoseconds wall_before,
                           std::chrono::nanoseconds mono_after) {
  std::lock_guard<std::mutex> l(m_);
  if (capacity_ == 0) return;
  if (f.id == can::kCobSync) {
    tpdo_left_wall_ns_ = wall_before.count();
    tpdo_sent_ = mono_after;
  } else if (f.id == can::kCobRpdo1 + 1 && tpdo_sent_.count() > 0 && latencies_.size() < capacity_) {
    latencies_.push_back((mono_after - tpdo_sent_).count());
    arrivals_.push_back(f.stamp_ns - tpdo_left_wall_ns_);
    tpdo_sent_ = std::chrono::nanoseconds(0);
  }
}

std::vector<std::int64_t> LatencyProbe::Latencies() const {
  std::lock_guard<std::mutex> l(m_);
  return latencies_;
}

std::vector<std::int64_t> LatencyProbe::Arrivals() const {
  std::lock_guard<std::mutex> l(m_);
  return arrivals_;
}

nlohmann::json Distribution(std::vector<std::int64_t>& v) {
  std::sort(v.begin(), v.end());
  const auto q = [&v](double p) -> double {
    return v.empty() ? 0.0
                     : static_cast<double>(
                           v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))]);
  };
  return nlohmann::json{{"count", v.size()},
                        {"p50", q(0.5)},
                        {"p90", q(0.9)},
                        {"p99", q(0.99)},
                        {"p999", q(0.999)},
                        {"min", v.empty() ? 0.0 : static_cast<double>(v.front())},
                        {"max", v.empty() ? 0.0 : static_cast<double>(v.back())}};
}

}  // namespace hil::sim
