// hil-speed-controller: layer 3 (ARBFNN-BSMC, or the PID baseline) for all eight winches, and the
// CANopen master of the drive network:
//   in:  hil/winch_speed_instructions (DDS); TPDO1 speed and pressure, heartbeats, EMCY (CAN)
//   out: NMT, SYNC, heartbeat, RPDO1 valve commands (CAN); hil/winch_states, hil/alarm,
//        hil/node_health (DDS)
// Each SYNC period: send SYNC, collect the eight TPDO1s it triggers, step the law of each winch,
// send the eight RPDO1s (applied by the drives at the next SYNC), publish the winch states.
// Lost instructions or a lost drive: that valve gets 0 V with the enable bit clear (the drive
// closes its valve and brakes) and an alarm is raised.
#pragma once

#include <string>

#include "config/params.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/time/clock.hpp"

namespace CLI {
class App;
}  // namespace CLI

namespace hil::speed {

/// hil-speed-controller's options: the common ones and its own.
struct SpeedControllerOptions : node::NodeOptions {
  std::string law = "arbfnn";          ///< arbfnn (ARBFNN-BSMC) or pid
  double instruction_timeout_s = 0.1;  ///< real time: instructions older than this are lost, s
  int instruction_lag = 1;             ///< lockstep: layer 3 at step k uses the instruction of step k - lag
};

/// Adds hil-speed-controller's options (the common ones, --law, --instruction-timeout,
/// --instruction-lag) to `app`.
void AddSpeedControllerOptions(CLI::App& app, SpeedControllerOptions& o);

/// Opens the CAN bus of --can (a ConfigError if it cannot), builds the node and runs it until
/// it is stopped; returns the exit code. `wall` is the node's wall time (publish stamps,
/// real-time deadlines, watchdogs); lockstep time is that of the drives' step frames.
int RunSpeedController(const SpeedControllerOptions& o, const config::Params& p, time::Clock& wall);

}  // namespace hil::speed
