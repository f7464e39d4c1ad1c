// hil-simulator: the real-time simulator. Steps the plant (platform, cables, eight hydraulic
// winches) and its sensors, plays the eight CANopen drives on CAN, and publishes what the
// controllers may see (hil/sensor_readings) and what only monitoring may see (hil/ground_truth).
// In lockstep mode it is the time master (interfaces/node/lockstep.hpp). This file parses the
// options, loads the parameters and the scenario, opens the CAN bus and runs the node
// (simulator_node.hpp).
#include <CLI/CLI.hpp>

#include <memory>
#include <utility>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "interfaces/can/bus.hpp"
#include "interfaces/node/node.hpp"
#include "simulator/node/simulator_node.hpp"

using namespace hil;

int main(int argc, char** argv) {
  CLI::App app{"hil-simulator: the plant, its sensors and the eight CANopen drives (lockstep time master)",
               "hil-simulator"};
  sim::SimulatorOptions o;
  node::AddCommonOptions(app, o, "hil-simulator", true);
  app.add_option("--scenario", o.scenario_path, "scenario file: initial state, seed, uncertainties (default: built in)")
      ->check(CLI::ExistingFile);
  app.add_option("--participants", o.participants, "lockstep: the node names to wait for each step")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--sensor-period", o.sensor_period_s, "hil/sensor_readings period, s")
      ->check(node::NumberIn(0.001, 1.0, "seconds in [0.001, 1]"))
      ->capture_default_str();
  app.add_option("--truth-period", o.truth_period_s, "hil/ground_truth period, s")
      ->check(node::NumberIn(0.001, 1.0, "seconds in [0.001, 1]"))
      ->capture_default_str();
  app.add_option("--run-for", o.run_for_s, "real time: stop after this many seconds (0: until SIGTERM)")
      ->check(node::NumberIn(0.0, 86400.0, "seconds in [0, 86400]"))
      ->capture_default_str();
  app.add_option("--can-log", o.can_log,
                 "log every CAN frame of the drives here (candump -l format, canplayer replays it)");
  app.add_option("--can-log-start", o.can_log_start_ns,
                 "the wall-clock time (ns since 1970) of rig time 0, which the CAN log's stamps add to rig time "
                 "(default: the node's start in lockstep; wall clock less monotonic clock in real time)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--latency-out", o.latency_out,
                 "real time: write wake-up and feedback-to-command latencies (JSON) here at exit");
  time::MonotonicClock wall;
  return node::RunMain(app, argc, argv, [&] {
    const node::NodeConfig c = node::StartNode(o, o.scenario_path);
    if (o.mode == node::Mode::kLockstep && o.participants.empty())
      throw config::ConfigError("--participants: empty; expected the lockstep participants' node names");
    can::OpenResult bus = can::OpenBus(o.can_uri);
    if (!bus.bus) throw config::ConfigError("--can: " + bus.error);
    sim::SimulatorNode n(o, c.params, c.scenario, std::move(bus.bus), wall);
    return n.Run();
  });
}
