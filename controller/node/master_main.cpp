// hil-master's main: its options, the node's start (node::StartNode), then the master
// (controller/node/master_node.hpp).
#include <CLI/CLI.hpp>

#include "controller/node/master_node.hpp"

int main(int argc, char** argv) {
  using namespace hil;
  CLI::App app{"hil-master: the master and diving controller (mission management, layers 1 and 2)", "hil-master"};
  master::MasterOptions o;
  master::AddMasterOptions(app, o);
  time::MonotonicClock wall;
  return node::RunMain(app, argc, argv, [&] { return master::RunMaster(o, node::StartNode(o).params, wall); });
}
