// Ping-pong latency between two processes through the project's typed DDS layer (loopback).
//
//   dds_pingpong pong DOMAIN DURATION_S
//   dds_pingpong ping DOMAIN ROUNDTRIPS
//
// ping sends hil/sensor_readings (stream QoS), pong answers each with
// hil/winch_speed_instructions (instruction QoS) carrying the same seq: the hil-simulator ->
// hil-master -> hil-speed-controller hop of one control cycle. ping reports half the round
// trip (as ddsperf does): mean, p50, p90, p99, max in microseconds, after 1000 warm-up trips.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "interfaces/dds/dds.hpp"
#include "interfaces/time/clock.hpp"
#include "interfaces/time/deadline.hpp"

using namespace std::chrono_literals;
using namespace hil::dds;

// The benchmark's clock (the DDS layer reads none of its own).
static hil::time::MonotonicClock g_clock;
namespace {

int Pong(int domain, double duration_s) {
  Participant p(DdsConfig{domain, "loopback"});
  Topic<hil_SensorReadings> tin(p);
  Topic<hil_WinchSpeedInstructions> tout(p);
  Reader<hil_SensorReadings> in(p, tin);
  Writer<hil_WinchSpeedInstructions> out(p, tout);
  WaitSet ws(p);
  ws.Attach(in, 1);
  std::array<hil_SensorReadings, 4> s{};
  hil_WinchSpeedInstructions r{};
  const hil::time::Deadline deadline(
      std::chrono::duration_cast<hil::time::Nanoseconds>(std::chrono::duration<double>(duration_s)));
  while (!deadline.Expired()) {
    if (ws.Wait(100ms).empty()) continue;
    const std::size_t n = in.Take(s);  // one take per wake-up, as ddsperf does
    for (std::size_t i = 0; i < n; ++i) {
      r.seq = s[i].seq;
      r.sample_time_ns = s[i].sample_time_ns;
      r.publish_time_ns = g_clock.Now().count();
      out.Write(r);
    }
  }
  return 0;
}

double Percentile(const std::vector<double>& sorted, double q) {
  const std::size_t i = std::min(sorted.size() - 1, static_cast<std::size_t>(q * (sorted.size() - 1) + 0.5));
  return sorted[i];
}

int Ping(int domain, long roundtrips) {
  Participant p(DdsConfig{domain, "loopback"});
  Topic<hil_SensorReadings> tout(p);
  Topic<hil_WinchSpeedInstructions> tin(p);
  Writer<hil_SensorReadings> out(p, tout);
  Reader<hil_WinchSpeedInstructions> in(p, tin);
  if (!out.WaitForReaders(1, 10s) || !in.WaitForWriters(1, 10s)) {
    std::fprintf(stderr, "dds_pingpong ping: no pong within 10 s\n");
    return 2;
  }
  WaitSet ws(p);
  ws.Attach(in, 1);
  hil_SensorReadings s{};
  std::array<hil_WinchSpeedInstructions, 4> r{};
  constexpr long kWarmup = 1000;
  std::vector<double> half_us;
  half_us.reserve(static_cast<std::size_t>(roundtrips));
  long lost = 0;
  for (long k = 0; k < kWarmup + roundtrips; ++k) {
    s.seq = static_cast<std::uint64_t>(k + 1);
    const std::int64_t t0 = g_clock.Now().count();
    s.sample_time_ns = t0;
    s.publish_time_ns = t0;
    out.Write(s);
    bool got = false;
    const hil::time::Deadline deadline(1s);
    while (!got && !deadline.Expired()) {
      if (ws.WaitUntil(deadline).empty()) continue;
      const std::size_t n = in.Take(r);
      for (std::size_t i = 0; i < n; ++i)
        if (r[i].seq == s.seq) got = true;
    }
    const std::int64_t t1 = g_clock.Now().count();
    if (!got) {
      ++lost;
      continue;
    }
    if (k >= kWarmup) half_us.push_back(static_cast<double>(t1 - t0) / 2e3);
  }
  if (half_us.empty()) {
    std::fprintf(stderr, "dds_pingpong ping: no round trip completed\n");
    return 2;
  }
  std::vector<double> sorted = half_us;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0;
  for (double v : sorted) sum += v;
  std::printf("wrapper cnt %zu lost %ld mean %.3fus 50%% %.3fus 90%% %.3fus 99%% %.3fus max %.3fus\n", sorted.size(),
              lost, sum / static_cast<double>(sorted.size()), Percentile(sorted, 0.5), Percentile(sorted, 0.9),
              Percentile(sorted, 0.99), sorted.back());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s pong DOMAIN DURATION_S | ping DOMAIN ROUNDTRIPS\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  try {
    const DdsConfig c = ParseDdsConfig(argv[2], "loopback");
    if (mode == "pong") return Pong(c.domain_id, std::atof(argv[3]));
    if (mode == "ping") return Ping(c.domain_id, std::max(1L, std::atol(argv[3])));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_pingpong: %s\n", e.what());
    return 2;
  }
  std::fprintf(stderr, "dds_pingpong: mode '%s' is not valid: expected ping or pong\n", mode.c_str());
  return 2;
}
