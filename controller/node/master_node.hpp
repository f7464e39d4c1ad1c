// hil-master: the master and diving controller. Mission management, layer 1 (DivePlanner) and
// layer 2 (two RelativeCoupling synchronizers), wired to DDS and a clock:
//   in:  hil/sensor_readings, hil/winch_states, hil/mission_command (and lockstep ticks)
//   out: hil/winch_speed_instructions (every layer-2 period), hil/mission_status, hil/mission_ack,
//        hil/alarm, hil/node_health (and lockstep done reports)
// docs/operating.md describes its options; docs/icd.md the topics.
#pragma once

#include <string>
#include <vector>

#include "config/params.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/time/clock.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace hil::master {

/// hil-master's options: the common ones and its own.
struct MasterOptions : node::NodeOptions {
  /// Issuers whose mission commands this master takes; one ending in '/' is a prefix (the
  /// panel's operators are "<monitor>/panel/<client>"). Anyone on the DDS domain can publish
  /// a command under any name: this keeps a stray or mistyped issuer out, it does not
  /// authenticate one (docs/operating.md).
  std::vector<std::string> accept_issuers{"hil-rig", "hil-monitor/panel/"};
};

/// Adds hil-master's options (the common ones, --accept-issuer) to `app`.
void AddMasterOptions(CLI::App& app, MasterOptions& o);

/// Builds the master from its options and parameters and runs it until it is stopped (SIGINT,
/// SIGTERM) or, in lockstep, the time master ends the run; returns the exit code. `wall` is the
/// node's wall time (publish stamps, real-time deadlines, watchdogs); lockstep time comes from
/// the time master's ticks.
int RunMaster(const MasterOptions& o, const config::Params& p, time::Clock& wall);

}  // namespace hil::master
