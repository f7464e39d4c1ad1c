// forge_sample: a participant that does not belong to the rig, for the robustness tests
// (tests/system/robustness.cmake). It publishes samples of one topic on a rig's DDS domain, as
// any process on the domain can: a passing verdict, in-range sensor readings, a mission command.
//
//   forge_sample --domain D --topic verdict|sensor_readings|mission_command|winch_speed_instructions
//                [--count N] [--period-ms P] [--time-ns T] [--time-step-ns S] [--wait-readers-s W]
//                [--readers R] [--dds-profile P] [--expect-ack] [--kind start|emergency_stop]
//
// It waits up to W seconds for R readers of the topic, then writes N samples P ms apart (wall
// clock), the first stamped T ns, each next S ns later, and waits up to W seconds for the
// readers to acknowledge them. With a secured profile (`hil-rig pki profile`) it is a participant
// with that identity. With --expect-ack (mission_command only) it waits W seconds for hil-master's
// hil/mission_ack of its first command.
// Exit 0 when every sample was written (and, with --expect-ack, acknowledged); 3 when no reader
// matched within W (the topic was not discovered); 4 when DDS Security refused the writer; 5 when
// no ack came; 1 on another error.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <thread>

#include "interfaces/dds/dds.hpp"
#include "interfaces/time/deadline.hpp"

namespace {

using namespace hil;

struct Args {
  int domain = 0;
  std::string topic;
  int count = 20;
  int period_ms = 50;
  long long time_ns = 4'000'000'000'000'000'000LL;  // 4e9 s: later than any run
  long long time_step_ns = 0;
  double wait_readers_s = 10.0;
  unsigned readers = 1;
  std::string profile = "loopback";
  bool expect_ack = false;
  std::string kind = "start";
};

constexpr int kNoReader = 3, kRefused = 4, kNoAck = 5;

template <typename T, typename Fill>
int Forge(const Args& a, Fill fill) {
  dds::Participant p(dds::DdsConfig{a.domain, a.profile});
  std::optional<dds::Topic<T>> t_opt;
  std::optional<dds::Writer<T>> w_opt;
  try {
    t_opt.emplace(p);
    w_opt.emplace(p, *t_opt);
  } catch (const dds::DdsError& e) {
    if (e.retcode() != DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) throw;
    std::printf("forge_sample: DDS Security refused it: %s\n", e.what());
    return kRefused;
  }
  dds::Topic<T>& t = *t_opt;
  dds::Writer<T>& w = *w_opt;
  const std::chrono::milliseconds wait(static_cast<long long>(a.wait_readers_s * 1000));
  // The ack reader first, matched before the command goes: an ack is not kept for a late reader.
  std::optional<dds::Topic<hil_MissionAck>> t_ack;
  std::optional<dds::Reader<hil_MissionAck>> r_ack;
  if (a.expect_ack) {
    t_ack.emplace(p);
    r_ack.emplace(p, *t_ack);
  }
  bool matched = w.WaitForReaders(a.readers, wait);
  if (matched && r_ack && !r_ack->WaitForWriters(1, wait))
    std::fprintf(stderr, "forge_sample: no writer of hil/mission_ack within %.1f s\n", a.wait_readers_s);
  if (!matched)
    std::fprintf(stderr, "forge_sample: fewer than %u readers of %s within %.1f s; writing anyway\n", a.readers,
                 t.name(), a.wait_readers_s);
  time::MonotonicClock clock;
  for (int i = 0; i < a.count; ++i) {
    T s{};
    s.sample_time_ns = a.time_ns + static_cast<long long>(i) * a.time_step_ns;
    fill(s, i);
    w.Publish(s, clock.Now());
    // Paced on the wall clock: the point is traffic from outside while the rig runs.
    std::this_thread::sleep_for(std::chrono::milliseconds(a.period_ms));
  }
  if (!w.WaitForAcks(wait))
    std::fprintf(stderr, "forge_sample: not every reader acknowledged within %.1f s\n", a.wait_readers_s);
  std::printf("forge_sample: wrote %d samples of %s on domain %d\n", a.count, t.name(), a.domain);
  if (a.expect_ack) {
    const time::Deadline deadline(wait);
    hil_MissionAck ack{};
    while (!deadline.Expired()) {
      if (r_ack->WaitForData(std::chrono::milliseconds(100)) && r_ack->TakeOne(ack)) {
        std::printf("forge_sample: ack of command %llu: %s %s\n", static_cast<unsigned long long>(ack.command_id),
                    ack.accepted ? "accepted" : "refused", ack.reason);
        return 0;
      }
    }
    std::printf("forge_sample: no hil/mission_ack within %.1f s\n", a.wait_readers_s);
    return kNoAck;
  }
  return matched ? 0 : kNoReader;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"forge_sample: publish samples of one rig topic from outside the rig (robustness tests)"};
  Args a;
  app.add_option("--domain", a.domain, "DDS domain")->required()->check(CLI::Range(0, 232));
  app.add_option("--topic", a.topic, "verdict, sensor_readings, mission_command or winch_speed_instructions")
      ->required()
      ->check(CLI::IsMember({"verdict", "sensor_readings", "mission_command", "winch_speed_instructions"}));
  app.add_option("--dds-profile", a.profile, "Cyclone configuration: loopback, multihost or an XML file");
  app.add_flag("--expect-ack", a.expect_ack, "mission_command: wait for hil-master's ack of the first command");
  app.add_option("--kind", a.kind, "mission_command: start (to 100 m at 3.5 m/min) or emergency_stop")
      ->check(CLI::IsMember({"start", "emergency_stop"}));
  app.add_option("--count", a.count, "samples to write")->check(CLI::Range(1, 1000000));
  app.add_option("--period-ms", a.period_ms, "wall-clock ms between samples")->check(CLI::Range(0, 60000));
  app.add_option("--time-ns", a.time_ns, "sample_time_ns of the first sample");
  app.add_option("--time-step-ns", a.time_step_ns, "sample_time_ns step between samples");
  app.add_option("--wait-readers-s", a.wait_readers_s, "wait this long for a reader first, s")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--readers", a.readers, "readers to wait for")->check(CLI::Range(1u, 64u));
  CLI11_PARSE(app, argc, argv);
  try {
    if (a.topic == "verdict")
      return Forge<hil_Verdict>(a, [](hil_Verdict& v, int) {
        std::strncpy(v.scenario, "forged", sizeof v.scenario - 1);
        v.passed = true;
        v.samples = 1000000;
      });
    if (a.topic == "sensor_readings")
      return Forge<hil_SensorReadings>(a, [](hil_SensorReadings& s, int) {
        for (double& d : s.depth_m) d = 11.0;  // in range: 0..100 m
      });
    if (a.topic == "winch_speed_instructions")
      return Forge<hil_WinchSpeedInstructions>(a, [](hil_WinchSpeedInstructions& s, int) {
        for (double& v : s.speed_m_per_min) v = 3.5;  // every winch at full speed
      });
    const bool stop = a.kind == "emergency_stop";
    return Forge<hil_MissionCommand>(a, [stop](hil_MissionCommand& c, int i) {
      c.command_id = 1000 + static_cast<unsigned long long>(i);
      std::strncpy(c.issuer, "intruder", sizeof c.issuer - 1);
      c.kind = stop ? hil_COMMAND_EMERGENCY_STOP : hil_COMMAND_START;
      c.target_depth_m = 100.0;
      c.speed_m_per_min = 3.5;
    });
  } catch (const std::exception& e) {
    std::fprintf(stderr, "forge_sample: %s\n", e.what());
    return 1;
  }
}
