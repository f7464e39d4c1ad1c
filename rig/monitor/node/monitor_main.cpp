// hil-monitor: the simulation monitoring center (rig/monitor/node/monitor_node.hpp). Subscribes
// to every topic, shows a live status line, evaluates Section II.E's requirements as the run goes
// and publishes the verdict on hil/verdict and to hil-rig; raises alarms for a node that stops
// publishing its health and for a loop that overruns. It also serves the web panel (rig/web):
// the live view to every browser, and the operators' commands, checked, to hil-master.
#include <CLI/CLI.hpp>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "interfaces/node/node.hpp"
#include "rig/monitor/node/monitor_node.hpp"

int main(int argc, char** argv) {
  using namespace hil;
  CLI::App app{"hil-monitor: the monitoring center (live status, Section II.E's verdict, node alarms)", "hil-monitor"};
  rig::MonitorOptions o;
  o.web_root = HIL_WEB_ROOT;
  node::AddCommonOptions(app, o, "hil-monitor", false);
  app.add_option("--scenario", o.scenario_path, "scenario file: name and pass criteria (default: built in)")
      ->check(CLI::ExistingFile);
  app.add_option("--truth-period", o.truth_period_s, "hil/ground_truth period of the simulator, s")
      ->check(node::NumberIn(0.001, 1.0, "seconds in [0.001, 1]"))
      ->capture_default_str();
  app.add_option("--status-period", o.status_period_s, "seconds between status lines")
      ->check(node::NumberIn(0.1, 3600.0, "seconds in [0.1, 3600]"))
      ->capture_default_str();
  app.add_option("--record", o.record_path,
                 "record every topic into this MCAP file (zstd chunks, CDR messages, idl/hil.idl as schema)");
  app.add_option("--series", o.series_path,
                 "write the run report's time series (CSV, one row per ground-truth sample)");
  app.add_option("--node-timeout", o.node_timeout_s, "a node silent for this long (s) is reported stopped")
      ->check(node::NumberIn(0.5, 60.0, "seconds in [0.5, 60]"))
      ->capture_default_str();
  app.add_flag("!--no-panel", o.panel, "do not serve the web panel");
  app.add_option("--http-address", o.http_address, "the panel's listen address (IP)")->capture_default_str();
  app.add_option("--http-port", o.http_port, "the panel's TCP port (0: any free port, see --panel-file)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--tls-cert", o.tls_cert,
                 "serve the panel over https and wss with this PEM certificate (chain); needed for an address that "
                 "is not the loopback's")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", o.tls_key, "the PEM private key of --tls-cert")->check(CLI::ExistingFile);
  app.add_option("--tls-client-ca", o.tls_client_ca,
                 "PEM CA certificates of operators' client certificates: one whose CN is an operator's name "
                 "commands without a token")
      ->check(CLI::ExistingFile);
  app.add_option("--web-root", o.web_root, "the panel's files")->check(CLI::ExistingDirectory)->capture_default_str();
  app.add_option("--token", o.token,
                 "the token of the operator named 'operator' (default: a random one, printed, unless --operators)");
  app.add_option("--operators", o.operators_file,
                 "the operators and their tokens: YAML or JSON, operators: {NAME: {token: T} or {token_sha256: HEX}}")
      ->check(CLI::ExistingFile);
  app.add_option("--panel-rate", o.panel_messages_per_s,
                 "messages a second one panel connection may send (more are refused; 0: no limit)")
      ->check(node::NumberIn(0.0, 1000.0, "messages per second in [0, 1000]"))
      ->capture_default_str();
  app.add_option("--panel-burst", o.panel_message_burst, "messages one panel connection may send at once")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--allow-origin", o.allowed_origins,
                 "another Origin the panel's WebSocket accepts (e.g. http://host:8080)");
  app.add_option("--panel-file", o.panel_file,
                 "write the panel's URL, port and token (and the Foxglove URL) here as JSON (mode 0600)");
  app.add_flag("!--no-foxglove", o.foxglove, "do not serve the Foxglove WebSocket");
  app.add_option("--foxglove-port", o.foxglove_port,
                 "the Foxglove WebSocket's TCP port, on --foxglove-address (0: any free port, see --panel-file)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--foxglove-address", o.foxglove_address,
                 "the Foxglove WebSocket's listen address: a loopback one (it has no TLS)")
      ->capture_default_str();
  app.add_option(
         "--verdict-fd", o.verdict_fd,
         "report the verdict on this inherited pipe (hil-rig passes it; hil/verdict on DDS stays the live view)")
      ->check(CLI::Range(3, 65535));
  app.add_option("--panel-update-hz", o.panel_update_hz, "live-view updates per second to each browser")
      ->check(node::NumberIn(1.0, 50.0, "updates per second in [1, 50]"))
      ->capture_default_str();
  time::MonotonicClock wall;
  return node::RunMain(app, argc, argv, [&] {
    const node::NodeConfig c = node::StartNode(o, o.scenario_path);
    rig::MonitorNode n(o, c.params, c.scenario, wall);
    return n.Run();
  });
}
