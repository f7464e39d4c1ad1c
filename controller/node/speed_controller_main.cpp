// hil-speed-controller's main: its options, the node's start (node::StartNode), then the node
// (controller/node/speed_controller_node.hpp).
#include <CLI/CLI.hpp>

#include "controller/node/speed_controller_node.hpp"

int main(int argc, char** argv) {
  using namespace hil;
  CLI::App app{"hil-speed-controller: layer 3 (ARBFNN-BSMC) for the eight winches, master of the CAN drive network",
               "hil-speed-controller"};
  speed::SpeedControllerOptions o;
  speed::AddSpeedControllerOptions(app, o);
  time::MonotonicClock wall;
  return node::RunMain(app, argc, argv, [&] { return speed::RunSpeedController(o, node::StartNode(o).params, wall); });
}
