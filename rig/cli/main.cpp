// hil-rig: the rig's command line. `dive` and `reproduce` run the libraries in one process on
// simulated time; `run` and `test` launch the distributed nodes (rig/launch/); `replay` plays a
// recording back onto DDS (and its CAN log onto a CAN transport).
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>

#include "config/params_loader.hpp"
#include "interfaces/node/node.hpp"
#include "rig/cli/commands.hpp"
#include "rig/launch/replay.hpp"
#include "rig/launch/run.hpp"
#include "rig/security/pki.hpp"

namespace {

constexpr int kUsageError = 2;

// Validators whose messages say what was expected.
CLI::Validator Between(double lo, double hi, const std::string& what) { return hil::node::NumberIn(lo, hi, what); }

// A file the command will read: it must exist, be a regular file and be readable.
CLI::Validator ReadableFile(const std::string& kind) {
  return CLI::Validator(
      [kind](std::string& s) -> std::string {
        std::error_code ec;
        if (!std::filesystem::exists(s, ec)) return "value '" + s + "' does not exist; expected " + kind;
        if (std::filesystem::is_directory(s, ec)) return "value '" + s + "' is a directory; expected " + kind;
        if (!std::filesystem::is_regular_file(s, ec))
          return "value '" + s + "' is not a regular file; expected " + kind;
        std::FILE* f = std::fopen(s.c_str(), "r");
        if (!f) return "value '" + s + "' cannot be opened (" + std::strerror(errno) + "); expected " + kind;
        std::fclose(f);
        return {};
      },
      "FILE");
}

// An output folder: not empty (an empty --out would write into the current folder).
CLI::Validator OutputFolder() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        if (s.empty()) return "value '' is empty; expected a folder to write into";
        return {};
      },
      "DIR");
}

// "--a, --b, ..." of a subcommand, for the unknown-option message.
std::string OptionNames(const CLI::App& app) {
  std::string out;
  for (const CLI::Option* o : app.get_options()) {
    if (o->get_name().empty()) continue;
    if (!out.empty()) out += ", ";
    out += o->get_name();
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "hil-rig: hardware-in-the-loop rig for the cable-driven underwater parallel platform "
      "(Xia et al., IEEE Access 2018)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", hil::node::VersionLine("hil-rig"), "print the version and commit, and exit");

  hil::rig::DiveArgs dive;
  std::string controller = "arbfnn-bsmc", sync = "on", world = "lake";
  auto* d = app.add_subcommand("dive",
                               "One closed-loop dive of the full plant with all three layers, in "
                               "simulated time; prints a Table 6/7-style summary and the Section II.E verdict");
  d->add_option("--from", dive.dive.from_m, "start depth (m)")
      ->default_val(10.0)
      ->check(Between(1.0, 100.0, "a depth in [1, 100] m"));
  d->add_option("--to", dive.dive.to_m, "target depth (m)")
      ->default_val(40.0)
      ->check(Between(1.0, 100.0, "a depth in [1, 100] m"));
  d->add_option("--speed", dive.dive.speed_m_per_min, "dive speed (m/min)")
      ->default_val(1.5)
      ->check(Between(0.0, 10.0,
                      "a speed in m/min, inside the parameters' planner.min_speed_m_per_min.."
                      "max_speed_m_per_min (0.5..3.5 by default)"));
  d->add_option("--alpha0", dive.dive.heel0_deg, "initial heel alpha (deg)")
      ->default_val(0.0)
      ->check(Between(-5.0, 5.0, "an angle in [-5, 5] deg"));
  d->add_option("--beta0", dive.dive.trim0_deg, "initial trim beta (deg)")
      ->default_val(0.0)
      ->check(Between(-5.0, 5.0, "an angle in [-5, 5] deg"));
  d->add_option("--controller", controller, "layer-3 speed controller")
      ->default_val("arbfnn-bsmc")
      ->check(hil::node::OneOf({"arbfnn-bsmc", "pid"}));
  d->add_option("--sync", sync, "layer-2 synchronous control")
      ->default_val("on")
      ->check(hil::node::OneOf({"on", "off"}));
  d->add_option("--seed", dive.dive.seed, "seed of the world: sensor noise, current, winch spread")->default_val(1);
  d->add_option("--world", world, "the plant's world: lake (Section V: noise, current, asymmetry) or ideal")
      ->default_val("lake")
      ->check(hil::node::OneOf({"lake", "ideal"}));
  d->add_option("--noise-scale", dive.dive.world.noise_scale, "multiplies every sensor's noise (0: noiseless)")
      ->default_val(1.0)
      ->check(Between(0.0, 100.0, "a factor in [0, 100]"));
  d->add_option("--params", dive.params_file, "parameter file (default: the built-in config/params.yaml)")
      ->check(ReadableFile("a parameter file (YAML)"));
  d->add_option("--out", dive.out_dir, "write the time series (CSV) and figures (PNG) here");
  d->add_option("--json", dive.json_file, "write the summary as JSON here");

  hil::rig::ReproduceArgs rep;
  auto* r = app.add_subcommand("reproduce",
                               "The paper's Section IV simulations and both lake dives, each beside "
                               "the paper's values (Tables 1-4, Figs. 15, 17-21, Tables 6-7)");
  r->add_option("--params", rep.params_file, "parameter file (default: the built-in config/params.yaml)")
      ->check(ReadableFile("a parameter file (YAML)"));
  r->add_option("--reproduce", rep.reproduce_file,
                "experiment definitions (default: the built-in config/reproduce.yaml)")
      ->check(ReadableFile("an experiment file (YAML, docs/reproduce.md)"));
  r->add_option("--out", rep.out_dir, "write CSV series and PNG figures here");
  r->add_option("--json", rep.json_file, "write every table as JSON here (docs/reproduce.md)");
  r->add_option("--jobs", rep.jobs, "simulations run in parallel (default: one per core)")->check(CLI::Range(1u, 64u));

  hil::rig::RunArgs run;
  bool no_progress = false;
  auto* rn =
      app.add_subcommand("run",
                         "Run a scenario on the full rig, every node its own process over DDS and "
                         "CAN; prints the verdict, writes JUnit XML and a JSON summary; exit 0 on pass, 1 on fail");
  rn->add_option("scenario", run.scenario_file, "scenario file (default: the built-in rig/scenarios/default.yaml)")
      ->check(ReadableFile("a scenario file (YAML, docs/scenarios.md)"));
  rn->add_option("--rig", run.rig_file, "rig configuration (default: the built-in rig/rig.yaml)")
      ->check(ReadableFile("a rig file (YAML, docs/operating.md)"));
  rn->add_option("--out", run.out_dir, "output folder (logs, summary.json, junit.xml)")
      ->check(OutputFolder())
      ->capture_default_str();
  rn->add_option("--mode", run.mode, "override the scenario's mode")->check(hil::node::OneOf({"lockstep", "realtime"}));
  rn->add_option("--domain", run.domain, "DDS domain (default: a free one, leased for the run)")
      ->check(CLI::Range(0, 232));
  rn->add_option("--can", run.can_uri,
                 "CAN transport both sides use, e.g. socketcan://vcan0 (default: the rig file's)");
  rn->add_option("--panel-port", run.panel_port,
                 "TCP port of the web panel on 127.0.0.1 (default: any free port, printed)")
      ->check(CLI::Range(0, 65535));
  rn->add_option("--foxglove-port", run.foxglove_port,
                 "TCP port of the Foxglove WebSocket on 127.0.0.1, e.g. 8765 (default: any free port, printed)")
      ->check(CLI::Range(0, 65535));
  rn->add_option("--udp-port-base", run.udp_port_base,
                 "first of the two UDP ports of the CAN link (default: from the domain)")
      ->check(CLI::Range(1024, 65000));
  rn->add_option("--params", run.params_file, "parameter file for every node (default: the built-in params.yaml)")
      ->check(ReadableFile("a parameter file (YAML)"));
  rn->add_option("--drain", run.drain_s, "after a node dies, let the others run this long before stopping them, s")
      ->check(Between(0.0, 60.0, "seconds in [0, 60]"))
      ->capture_default_str();
  rn->add_option("--cpu-slot", run.cpu_slot,
                 "lockstep: pin to the N-th copy of the rig file's lockstep_cpus (each CPU plus N times the set's "
                 "width; hil-rig test gives each concurrent run its own); CPUs the host lacks are left out")
      ->check(CLI::Range(0, 1023))
      ->capture_default_str();
  rn->add_flag("--no-progress", no_progress, "no progress line");

  hil::rig::TestArgs test;
  auto* ts = app.add_subcommand("test",
                                "Run every scenario of a folder, several at once, each in its own DDS domain "
                                "and CAN channel; one aggregate JUnit report; exit 0 when all pass");
  ts->add_option("dir", test.dir, "folder of scenario files (*.yaml)")->required()->check(CLI::ExistingDirectory);
  ts->add_option("--rig", test.rig_file, "rig configuration (default: the built-in rig/rig.yaml)")
      ->check(ReadableFile("a rig file (YAML, docs/operating.md)"));
  ts->add_option("--out", test.out_dir, "output folder")->check(OutputFolder())->capture_default_str();
  ts->add_option("--jobs", test.jobs, "scenarios at once (default: one per two cores)")->check(CLI::Range(1u, 64u));
  ts->add_option(
        "--domain-base", test.domain_base,
        "DDS domain of the first scenario, the others following two apart (default: each two free ones, leased)")
      ->check(CLI::Range(0, 232));
  ts->add_option("--mode", test.mode, "override every scenario's mode")
      ->check(hil::node::OneOf({"lockstep", "realtime"}));
  ts->add_option("--filter", test.selection.filters,
                 "run only the scenarios whose file name (without .yaml) matches this glob, e.g. 'attitude_*'; "
                 "may be given again (any matches)");
  ts->add_option("--tag", test.selection.tags, "run only the scenarios with this tag; may be given again (any)");
  ts->add_option("--exclude-tag", test.selection.exclude_tags,
                 "leave out the scenarios with this tag; may be given again");
  ts->add_option("--timeout", test.timeout_s,
                 "each run's wall-time limit, s (a scenario's timeout_s overrides it); a run past it is stopped "
                 "and reported as an error (default: none)")
      ->check(Between(1.0, 86400.0, "a time in [1, 86400] s"));
  ts->add_flag("--fail-fast", test.fail_fast,
               "after the first scenario that is not green, start no other (the rest are reported skipped)");
  std::string shard;
  ts->add_option("--shard", shard,
                 "run only shard I of N (e.g. 2/4): the selected scenarios sorted by file name, every N-th from "
                 "the I-th; each in exactly one shard. Join the shards' outputs with hil-rig merge")
      ->check(CLI::Validator(
          [](const std::string& v) {
            return hil::rig::ParseShard(v) ? std::string()
                                           : "--shard: " + v + ": expected I/N with 1 <= I <= N <= 1000";
          },
          "I/N"));

  hil::rig::MergeArgs merge;
  auto* mg = app.add_subcommand("merge",
                                "Join the outputs of a test's shards (hil-rig test --shard I/N) into one report: "
                                "JUnit, summary.json, index and fault coverage; exit 0 when every scenario is green");
  mg->add_option("shards", merge.shard_dirs, "every shard's output folder (hil-rig test --out)")
      ->required()
      ->check(CLI::ExistingDirectory);
  mg->add_option("--out", merge.out_dir, "output folder")->check(OutputFolder())->capture_default_str();

  hil::rig::ReplayArgs replay;
  bool replay_no_progress = false;
  auto* rp = app.add_subcommand("replay",
                                "Play a recording (the MCAP file of hil-monitor --record, e.g. a run's "
                                "recording.mcap) back onto DDS at its recorded pace, and a CAN log onto a "
                                "CAN transport; prints the messages sent per topic");
  rp->add_option("file", replay.file, "the recording (MCAP)")->required();
  rp->add_option("--speed", replay.speed, "playback speed, times the recorded pace")
      ->default_val(1.0)
      ->check(Between(0.1, 1000.0, "a speed factor in [0.1, 1000]"));
  rp->add_option("--domain", replay.domain, "DDS domain to publish on")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  rp->add_option("--dds-profile", replay.dds_profile, "Cyclone configuration: loopback, multihost or an XML file")
      ->capture_default_str();
  rp->add_option("--dds-security", replay.dds_security,
                 "publish with DDS Security, as the replay identity of this PKI directory (hil-rig pki init)")
      ->check(CLI::ExistingDirectory);
  auto* rp_log = rp->add_option("--can-log", replay.can_log,
                                "send the frames of this candump -l log instead of the recording's can/ channel "
                                "(on the recording's time base)");
  auto* rp_can = rp->add_option("--can", replay.can_uri,
                                "send the recording's CAN frames (its can/ channel, or --can-log's) here: "
                                "virtual://, udp:// or socketcan://");
  rp_log->needs(rp_can);
  rp->add_option("--topics", replay.topics,
                 "replay only these topics, comma-separated (e.g. hil/ground_truth,hil/alarm)")
      ->delimiter(',');
  rp->add_option("--wait-readers", replay.wait_readers_s,
                 "before the first message, wait at most this long (s) for every topic to have a reader")
      ->check(Between(0.0, 60.0, "a time in [0, 60] s"))
      ->capture_default_str();
  rp->add_flag("--no-progress", replay_no_progress, "no progress line");

  hil::rig::PkiOptions pki;
  std::string pki_domains = "0-230", pki_protection = "encrypt";
  auto* pk = app.add_subcommand("pki",
                                "The public-key infrastructure of a secured rig (DDS Security, made with openssl; "
                                "docs/operating.md, \"DDS Security\")");
  pk->require_subcommand(1);
  auto* pk_init = pk->add_subcommand(
      "init",
      "Make both CAs, the revocation list, the signed governance document and every node's certificate, key and "
      "signed permissions in DIR (then set dds.security: DIR in a rig file)");
  pk_init->add_option("dir", pki.dir, "the PKI directory (new or empty)")->required();
  pk_init->add_option("--days", pki.days, "validity of the certificates and permissions, days")
      ->check(CLI::Range(1, 36500))
      ->capture_default_str();
  pk_init->add_option("--ca-days", pki.ca_days, "validity of the two CAs, days")
      ->check(CLI::Range(1, 36500))
      ->capture_default_str();
  pk_init->add_option("--domains", pki_domains, "the DDS domains the documents cover, MIN-MAX")->capture_default_str();
  pk_init->add_option("--protection", pki_protection, "how every topic's data is protected")
      ->check(hil::node::OneOf({"encrypt", "sign"}))
      ->capture_default_str();
  pk_init->add_flag("--force", pki.force, "replace the PKI in a non-empty DIR");
  std::string pki_dir, pki_name, pki_role, pki_base = "loopback", pki_out;
  int pki_days = 365;
  auto* pk_issue = pk->add_subcommand(
      "issue", "Issue one more identity in DIR with the permissions of a rig identity, e.g. a real controller cabinet");
  pk_issue->add_option("dir", pki_dir, "the PKI directory")->required()->check(CLI::ExistingDirectory);
  pk_issue->add_option("name", pki_name, "the identity's name (its folder and its certificate's CN)")->required();
  pk_issue->add_option("--role", pki_role, "whose permissions it gets")
      ->required()
      ->check(hil::node::OneOf({"simulator", "master", "speed_controller", "monitor", "faultbox", "rig", "replay"}));
  pk_issue->add_option("--days", pki_days, "validity, days")->check(CLI::Range(1, 36500))->capture_default_str();
  auto* pk_revoke = pk->add_subcommand(
      "revoke", "Revoke an identity's certificate: every participant refuses it from its next start");
  pk_revoke->add_option("dir", pki_dir, "the PKI directory")->required()->check(CLI::ExistingDirectory);
  pk_revoke->add_option("name", pki_name, "the identity")->required();
  auto* pk_profile =
      pk->add_subcommand("profile",
                         "Print (or write) the Cyclone XML profile of one identity: give it to any Cyclone DDS program "
                         "(CYCLONEDDS_URI=file://FILE, or a node's --dds-profile FILE)");
  pk_profile->add_option("dir", pki_dir, "the PKI directory")->required()->check(CLI::ExistingDirectory);
  pk_profile->add_option("name", pki_name, "the identity")->required();
  pk_profile->add_option("--base", pki_base, "the profile to secure: loopback, multihost or a Cyclone XML file")
      ->capture_default_str();
  pk_profile->add_option("--out", pki_out, "write it here (default: standard output)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ExtrasError& e) {
    const CLI::App* sub = d->parsed()            ? d
                          : r->parsed()          ? r
                          : rn->parsed()         ? rn
                          : ts->parsed()         ? ts
                          : mg->parsed()         ? mg
                          : rp->parsed()         ? rp
                          : pk_init->parsed()    ? pk_init
                          : pk_issue->parsed()   ? pk_issue
                          : pk_revoke->parsed()  ? pk_revoke
                          : pk_profile->parsed() ? pk_profile
                                                 : &app;
    std::fprintf(stderr, "hil-rig: %s; expected one of: %s (see hil-rig %s --help)\n", e.what(),
                 OptionNames(*sub).c_str(), sub == &app ? "" : sub->get_name().c_str());
    return kUsageError;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "hil-rig: %s (see hil-rig --help)\n", e.what());
    return kUsageError;
  }
  try {
    if (d->parsed()) {
      dive.dive.controller =
          controller == "pid" ? hil::rig::SpeedControllerKind::kPid : hil::rig::SpeedControllerKind::kArbfnnBsmc;
      dive.dive.sync = sync == "on";
      if (world == "ideal") dive.dive.world = hil::config::WorldSpec::Ideal();
      return hil::rig::RunDiveCommand(dive);
    }
    if (rn->parsed()) {
      run.progress = !no_progress;
      return hil::rig::RunScenarioCommand(run);
    }
    if (ts->parsed()) {
      if (const auto sh = hil::rig::ParseShard(shard)) {
        test.selection.shard_index = sh->first;
        test.selection.shard_count = sh->second;
      }
      return hil::rig::RunTestCommand(test);
    }
    if (mg->parsed()) return hil::rig::RunMergeCommand(merge);
    if (pk->parsed()) {
      hil::rig::PkiCommand c;
      c.init = pki;
      c.domains = pki_domains;
      c.protection = pki_protection;
      c.action = pk_init->parsed()     ? hil::rig::PkiCommand::kInit
                 : pk_issue->parsed()  ? hil::rig::PkiCommand::kIssue
                 : pk_revoke->parsed() ? hil::rig::PkiCommand::kRevoke
                                       : hil::rig::PkiCommand::kProfile;
      c.dir = pki_dir;
      c.name = pki_name;
      c.role = pki_role;
      c.days = pki_days;
      c.base = pki_base;
      c.out = pki_out;
      return hil::rig::RunPkiCommand(c);
    }
    if (rp->parsed()) {
      replay.progress = !replay_no_progress;
      return hil::rig::RunReplayCommand(replay);
    }
    return hil::rig::RunReproduceCommand(rep);
  } catch (const hil::config::ConfigError& e) {
    std::fprintf(stderr, "hil-rig: %s\n", e.what());
    return kUsageError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hil-rig: error: %s\n", e.what());
    return 1;
  }
}
