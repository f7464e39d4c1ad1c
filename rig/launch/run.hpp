// `hil-rig run` and `hil-rig test`: start the nodes of a rig configuration, wait until each
// reports ready, play a scenario's mission on them (in lockstep or in real time), watch for a
// node that dies, print the verdict, write JUnit XML and a JSON summary, and stop every node.
#pragma once

#include <string>
#include <vector>

#include "rig/launch/outcome.hpp"

namespace hil::rig {

struct RunArgs {
  std::string scenario_file;  ///< empty: the built-in default scenario
  std::string rig_file;       ///< empty: the built-in rig/rig.yaml
  std::string out_dir = "out/run";
  std::string mode;         ///< "", "lockstep" or "realtime": overrides the scenario's
  int domain = -1;          ///< DDS domain; -1: a free one, leased (interfaces/dds/domain_lease.hpp)
  std::string can_uri;      ///< overrides the rig file's CAN wiring (both sides)
  int udp_port_base = 0;    ///< 0: derived from the domain
  std::string params_file;  ///< passed to every node as --params
  bool progress = true;     ///< progress line on a terminal
  double drain_s = 1.0;     ///< after a node dies, let the others run this long (wall)
  int panel_port = 0;       ///< hil-monitor's web panel port ({panel_port}); 0: any free port
  int foxglove_port = 0;    ///< hil-monitor's Foxglove WebSocket port ({foxglove_port}); 0: any free port
  int cpu_slot = 0;         ///< lockstep pinning: the rig's CPU set shifted this many widths (ShiftLockstepCpus)
};

/// Runs one scenario; returns 0 on pass, 1 on fail, 2 on bad configuration.
int RunScenarioCommand(const RunArgs& a);

struct TestArgs {
  std::string dir;  ///< folder of scenario files (*.yaml)
  std::string rig_file;
  std::string out_dir = "out/test";
  unsigned jobs = 0;     ///< 0: one run per two cores
  int domain_base = -1;  ///< DDS domain of the first scenario, the others following; -1: each leases one
  std::string mode;
  Selection selection;     ///< which scenarios run (filters, tags, the shard)
  double timeout_s = 0.0;  ///< each run's wall-time limit (a scenario's timeout_s overrides it); 0: none
  bool fail_fast = false;  ///< after the first run that is not green, start no other
};

/// Runs the selected scenarios of a folder (several at once), writes one aggregate JUnit report,
/// summary.json and an index; returns 0 when every scenario is green (passed, failed as
/// expected, or skipped), 1 if not, 2 on bad arguments.
int RunTestCommand(const TestArgs& a);

struct MergeArgs {
  std::vector<std::string> shard_dirs;  ///< the output folders of one test's shards
  std::string out_dir = "out/merged";
};

/// Joins the outputs of a test's shards (`hil-rig test --shard I/N`) into one report: JUnit,
/// summary.json, index and fault coverage. Returns as RunTestCommand; 2 when the folders are
/// not one test's shards (a shard missing or given twice, a scenario in two).
int RunMergeCommand(const MergeArgs& a);

}  // namespace hil::rig
