// What hil-faultbox adds to a frame's path in real time (docs/operating.md, "The fault box"):
// frames sent over a direct UDP link and over a link through a running hil-faultbox (no fault
// acting), alternately in the same run, one every --gap-us; the one-way time of each (send to
// receive, CLOCK_MONOTONIC on this host), and the median and 99th percentile of both paths and
// of their difference. The target: the box adds at most 50 us to the median.
//   faultbox_latency [--faultbox PATH] [--frames N] [--gap-us G] [--json OUT]
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "interfaces/can/bus.hpp"
#include "interfaces/dds/domain_lease.hpp"
#include "interfaces/time/clock.hpp"
#include "rig/launch/process.hpp"

using namespace hil;
using std::chrono::nanoseconds;

namespace {

std::unique_ptr<can::CanBus> Open(int local, int remote) {
  can::OpenResult r = can::OpenBus("udp://" + std::to_string(local) + "@127.0.0.1:" + std::to_string(remote));
  if (!r.bus) throw std::runtime_error(r.error);
  return std::move(r.bus);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

// One frame from `tx` to `rx`: its one-way time in us, or nothing if it did not come in 100 ms.
std::optional<double> OneWay(can::CanBus& tx, can::CanBus& rx, time::Clock& mono, std::uint32_t seq) {
  can::CanFrame f, g;
  f.id = 0x181;
  f.dlc = 8;
  std::memcpy(f.data, &seq, sizeof(seq));
  const nanoseconds t0 = mono.Now();
  if (tx.Send(f) != can::SendResult::kOk) return std::nullopt;
  for (;;) {
    if (!rx.Receive(g, std::chrono::milliseconds(100))) return std::nullopt;
    std::uint32_t got = 0;
    std::memcpy(&got, g.data, sizeof(got));
    if (got == seq) return static_cast<double>((mono.Now() - t0).count()) * 1e-3;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"faultbox_latency: a frame's one-way time over a direct UDP link and through hil-faultbox",
               "faultbox_latency"};
  std::string faultbox = HIL_FAULTBOX_PATH, json_out;  // the one this build made
  int frames = 20000, gap_us = 500;
  app.add_option("--faultbox", faultbox, "the hil-faultbox to measure")->capture_default_str();
  app.add_option("--frames", frames, "frames over each path")->check(CLI::Range(100, 10000000))->capture_default_str();
  app.add_option("--gap-us", gap_us, "between two frames, us")->check(CLI::Range(50, 100000))->capture_default_str();
  app.add_option("--json", json_out, "write the figures here as JSON");
  CLI11_PARSE(app, argc, argv);
  try {
    if (faultbox.empty()) throw std::runtime_error("hil-faultbox not found; give --faultbox PATH");
    const dds::DomainLease lease = dds::DomainLease::Acquire();
    const int d = lease.first(), base = 40000 + 8 * d;
    rig::ChildProcess box(
        {faultbox, "--mode", "realtime", "--domain", std::to_string(d), "--name", "hil-faultbox-bench", "--cabinet",
         "udp://" + std::to_string(base + 1) + "@127.0.0.1:" + std::to_string(base), "--plant",
         "udp://" + std::to_string(base + 2) + "@127.0.0.1:" + std::to_string(base + 3)},
        "/dev/null");
    auto cabinet = Open(base, base + 1), plant = Open(base + 3, base + 2);
    auto direct_tx = Open(base + 4, base + 5), direct_rx = Open(base + 5, base + 4);
    time::MonotonicClock mono;
    // The box is up once a frame comes through (its sockets open after its DDS participant).
    bool up = false;
    for (std::uint32_t k = 0; k < 100 && !up; ++k) up = OneWay(*cabinet, *plant, mono, 0xFFFF0000u + k).has_value();
    if (!up) throw std::runtime_error("no frame came through hil-faultbox within 10 s");
    std::vector<double> direct, through, diff;
    std::uint64_t lost = 0;
    nanoseconds next = mono.Now();
    for (int i = 0; i < frames; ++i) {
      next += std::chrono::microseconds(gap_us);
      mono.SleepUntil(next);
      const auto a = OneWay(*direct_tx, *direct_rx, mono, static_cast<std::uint32_t>(2 * i));
      next += std::chrono::microseconds(gap_us);
      mono.SleepUntil(next);
      const auto b = OneWay(*cabinet, *plant, mono, static_cast<std::uint32_t>(2 * i + 1));
      if (!a || !b) {
        ++lost;
        continue;
      }
      direct.push_back(*a);
      through.push_back(*b);
      diff.push_back(*b - *a);
    }
    box.Stop(std::chrono::milliseconds(2000));
    nlohmann::json j;
    j["frames"] = frames;
    j["gap_us"] = gap_us;
    j["lost"] = lost;
    for (const auto& [name, v] : {std::pair<const char*, const std::vector<double>*>{"direct_us", &direct},
                                  {"through_faultbox_us", &through},
                                  {"added_us", &diff}})
      j[name] = {{"median", Quantile(*v, 0.5)}, {"p99", Quantile(*v, 0.99)}, {"max", Quantile(*v, 1.0)}};
    const double added = Quantile(through, 0.5) - Quantile(direct, 0.5);
    j["added_median_us"] = added;
    std::printf(
        "one-way time of %d frames each way, %d us apart (lost %llu):\n"
        "  direct UDP link       median %7.1f us, p99 %7.1f us\n"
        "  through hil-faultbox  median %7.1f us, p99 %7.1f us\n"
        "  added by the box      median %7.1f us (difference of the medians; per pair: median %.1f, p99 %.1f)\n",
        frames, gap_us, static_cast<unsigned long long>(lost), Quantile(direct, 0.5), Quantile(direct, 0.99),
        Quantile(through, 0.5), Quantile(through, 0.99), added, Quantile(diff, 0.5), Quantile(diff, 0.99));
    if (!json_out.empty()) std::ofstream(json_out) << j.dump(2) << "\n";
    return added <= 50.0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "faultbox_latency: %s\n", e.what());
    return 1;
  }
}
