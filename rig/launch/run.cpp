#include "rig/launch/run.hpp"

#include "rig/launch/format.hpp"

#include <signal.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <thread>

#include "config/params_loader.hpp"
#include "config/scenario.hpp"
#include "config/units.hpp"
#include "interfaces/can/bus.hpp"
#include "interfaces/dds/dds.hpp"
#include "interfaces/dds/domain_lease.hpp"
#include "interfaces/dds/security.hpp"
#include "interfaces/file/digest.hpp"
#include "interfaces/file/write_file.hpp"
#include "interfaces/node/build_info.hpp"
#include "interfaces/node/lockstep.hpp"
#include "interfaces/node/node.hpp"
#include "interfaces/time/clock.hpp"
#include "interfaces/time/deadline.hpp"
#include "interfaces/time/step_clock.hpp"
#include "rig/launch/junit.hpp"
#include "rig/launch/outcome.hpp"
#include "rig/launch/output.hpp"
#include "rig/launch/process.hpp"
#include "rig/launch/rig_config.hpp"
#include "rig/monitor/verdict_channel.hpp"
#include "rig/record/can_channel.hpp"
#include "rig/report/run_report.hpp"
#include "rig/security/pki.hpp"

namespace hil::rig {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
using std::chrono::nanoseconds;
constexpr const char* kRigNodeName = "hil-rig";

std::atomic<int> g_signal{0};
extern "C" void OnRigSignal(int s) { g_signal.store(s); }

/// A fatal condition of a run (bad configuration: 2; anything else: 1).
struct RunError : std::runtime_error {
  RunError(const std::string& m, int code) : std::runtime_error(m), exit_code(code) {}
  int exit_code;
};

// "YYYY-MM-DD hh:mm:ss UTC" of a wall-clock time in ns since 1970.
std::string UtcDate(std::int64_t unix_ns) {
  const std::time_t secs = static_cast<std::time_t>(unix_ns / 1'000'000'000);
  std::tm tm{};
  char text[32] = "unknown";
  if (::gmtime_r(&secs, &tm) != nullptr) std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

std::string Expand(std::string s, const std::map<std::string, std::string>& vars) {
  for (const auto& [k, v] : vars) {
    const std::string key = "{" + k + "}";
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + v.size()))
      s.replace(at, key.size(), v);
  }
  return s;
}

/// One role as the run sees it.
struct Node {
  RoleConfig cfg;
  std::vector<std::string> argv;
  std::vector<int> pass_fds;  ///< descriptors the process inherits (the monitor's verdict channel)
  std::optional<ChildProcess> proc;
  bool ready = false;
  std::optional<ExitStatus> exit;
  std::uint64_t peak_rss = 0;
  bool down_by_plan = false;  ///< killed by a node fault of the plan: its end is not a failure
};

enum Token : dds_attach_t { kHealth = 1, kStatus, kAck, kVerdict, kAlarm, kTruth };

class Run {
 public:
  Run(const RunArgs& a) : a_(a) {}

  int Execute() {
    const time::Stopwatch wall(mono_);
    // The run's wall-clock start, read once with the monotonic clock beside it: the summary's and
    // the report's date, and the wall-clock time of rig time 0 (Time0WallNs), the CAN log's.
    start_wall_ns_ = time::ToWire(time::WallClock{}.Now());
    start_mono_ns_ = time::ToWire(mono_.Now());
    Prepare();
    try {
      StartNodes();
      WaitReady();
      if (lockstep_mode_) PlayLockstep();
      else PlayRealTime();
    } catch (const RunError& e) {
      Fail(e.what());
      if (e.exit_code == 2) config_error_ = true;
    }
    if (g_signal.load()) Fail(std::string("interrupted by signal ") + std::to_string(g_signal.load()));
    if (death_seen_ && !refused_configuration_) Drain();
    StopNodes();
    // The monitor's last report, sent as it stopped (its recording closed by then).
    if (verdict_channel_ && verdict_channel_->Poll()) {
      verdict_ = verdict_channel_->latest()->verdict;
      have_verdict_ = true;
    }
    wall_s_ = wall.ElapsedSeconds();
    AddCanToRecording();
    return Report();
  }

  // The CAN bus into the recording: the simulator's can.log as channel can/plant of the
  // monitor's recording.mcap (rig/record/can_channel.hpp), its stamps less the wall-clock time of
  // rig time 0 they were given. Both files are the built-in rig file's; a rig file that writes
  // them elsewhere, or a run without them, keeps its recording as it is.
  void AddCanToRecording() {
    const fs::path mcap = fs::path(out_) / "recording.mcap", log = fs::path(out_) / "can.log";
    std::error_code ec;
    if (!fs::is_regular_file(mcap, ec) || !fs::is_regular_file(log, ec)) return;
    const time::Stopwatch took(mono_);
    const std::uintmax_t before = fs::file_size(mcap, ec);
    record::CanChannelsResult r;
    if (const record::Status st =
            record::AddCanChannels(mcap.string(), {{log.string(), "plant", Time0WallNs()}}, can::kSyncPeriodNs, &r);
        !st) {
      Fail(st.message());
      return;
    }
    const std::uintmax_t after = fs::file_size(mcap, ec);
    std::printf(
        "recording: %llu CAN frames of can.log added as channel can/plant (%llu messages) in %.1f s: %.1f MB, "
        "%.1f MB of them the monitor's\n",
        static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.batches), took.ElapsedSeconds(),
        static_cast<double>(after) * 1e-6, static_cast<double>(before) * 1e-6);
  }

 private:
  // --- set-up ---------------------------------------------------------------------------------
  void Prepare() {
    // Everything given is checked before anything is written to the output folder.
    params_ = a_.params_file.empty() ? config::DefaultParams() : config::LoadParams(a_.params_file);
    params_sha256_ = file::Sha256Hex(a_.params_file.empty() ? std::string(config::DefaultParamsYaml())
                                                            : file::ReadWholeFile(a_.params_file));
    CheckRigParams();
    const config::Criteria crit = config::DefaultCriteria(params_);
    if (a_.scenario_file.empty()) {
      scenario_text_ = std::string(config::DefaultScenarioYaml());
      scenario_ = config::ParseScenario(scenario_text_, "built-in default.yaml", crit);
    } else {
      scenario_text_ = config::ReadTextFile(a_.scenario_file);
      scenario_ = config::ParseScenario(scenario_text_, a_.scenario_file, crit);
    }
    rig_ = a_.rig_file.empty() ? DefaultRigConfig() : LoadRigConfig(a_.rig_file);
    ShiftLockstepCpus(rig_, a_.cpu_slot);
    if (a_.mode.empty()) lockstep_mode_ = scenario_.mode == config::ScenarioMode::kLockstep;
    else lockstep_mode_ = a_.mode == "lockstep";
    for (std::size_t i = 0; i < scenario_.faults.size(); ++i)
      if (lockstep_mode_ && config::IsNodeFault(scenario_.faults[i].kind))
        throw RunError("faults[" + std::to_string(i) + "] (" +
                           std::string(config::FaultKindName(scenario_.faults[i].kind)) +
                           ") needs real time: in lockstep the rig's time stops with a node that stops; run it with "
                           "--mode realtime",
                       2);
    for (const RoleConfig& r : rig_.roles)
      if (lockstep_mode_ && !r.lockstep)
        throw RunError("role " + r.role + " (" + r.name +
                           ") does not take part in lockstep; run the scenario with --mode realtime",
                       2);
    step_period_ = time::FromSeconds(params_.rates.speed_period_s);
    truth_every_ = std::llround(rig_.truth_period_s / params_.rates.speed_period_s);
    if (truth_every_ < 1 || std::abs(truth_every_ * params_.rates.speed_period_s - rig_.truth_period_s) > 1e-9)
      throw RunError(rig_.source + ": key 'truth_period_s': value '" + FormatG(rig_.truth_period_s) +
                         "' is not a multiple of rates.speed_period_s; expected a multiple of " +
                         FormatG(params_.rates.speed_period_s) + " s",
                     2);
    // A scenario with DDS faults puts the plant (hil-simulator) on a DDS domain of its own, the one
    // after the cabinet's, with hil-faultbox's bridge between the two.
    const config::FaultSpec* dds_fault = nullptr;
    for (const config::FaultSpec& f : scenario_.faults)
      if (config::IsDdsFault(f.kind) && dds_fault == nullptr) dds_fault = &f;
    if (dds_fault != nullptr && !rig_.faultbox)
      throw RunError(rig_.source + ": key 'roles.faultbox' is missing; the scenario's DDS fault (" +
                         std::string(config::FaultKindName(dds_fault->kind)) +
                         ") needs hil-faultbox's bridge between the plant's domain and the cabinet's "
                         "(docs/operating.md, \"The fault box\")",
                     2);
    if (a_.domain >= 0) {
      domain_ = a_.domain;
      if (dds_fault != nullptr && domain_ + 1 > dds::kMaxDomainId)
        throw RunError("--domain: value '" + std::to_string(domain_) +
                           "' leaves no domain for the plant; the scenario's DDS faults need --domain and the one "
                           "after it, expected 0.." +
                           std::to_string(dds::kMaxDomainId - 1),
                       2);
    } else {  // domains no other run or test on this host holds, kept until the run ends
      try {
        dds::DomainLeaseOptions lease;
        lease.count = dds_fault != nullptr ? 2 : 1;
        if (!rig_.dds_security.empty()) {  // within the PKI's documents' domains
          std::pair<int, int> d;
          try {
            d = PkiDomains(rig_.dds_security);
          } catch (const std::invalid_argument& e) {
            throw RunError(rig_.source + ": key 'dds.security': " + e.what(), 2);
          }
          lease.lowest = std::max(lease.lowest, d.first);
          lease.highest = std::min(lease.highest, d.second);
        }
        domain_lease_.emplace(dds::DomainLease::Acquire(lease));
      } catch (const std::exception& e) {
        throw RunError(std::string("--domain not given and none free: ") + e.what(), 2);
      }
      domain_ = domain_lease_->first();
    }
    plant_domain_ = dds_fault != nullptr ? domain_ + 1 : domain_;
    out_ = a_.out_dir;
    scenario_path_ = fs::absolute(fs::path(out_) / "scenario.yaml").string();
    // CAN wiring: the nodes are separate processes, so an in-process bus cannot join them. A
    // scenario with CAN faults puts hil-faultbox between the simulator's link and the speed
    // controller's: two UDP pairs, or the rig file's two interfaces.
    const config::FaultSpec* bus_fault = nullptr;
    for (const config::FaultSpec& f : scenario_.faults)
      if (config::IsBusFault(f.kind) && bus_fault == nullptr) bus_fault = &f;
    if (bus_fault != nullptr && !rig_.faultbox)
      throw RunError(rig_.source + ": key 'roles.faultbox' is missing; the scenario's CAN fault (" +
                         std::string(config::FaultKindName(bus_fault->kind)) +
                         ") needs hil-faultbox on the wire (docs/operating.md, \"The fault box\")",
                     2);
    if (!a_.can_uri.empty()) {
      CheckCanUri(a_.can_uri, "--can: value '" + a_.can_uri + "'");
      if (bus_fault != nullptr)
        throw RunError("--can: value '" + a_.can_uri +
                           "' puts both sides on one bus; the scenario's CAN faults need two links with hil-faultbox "
                           "between them (the rig file's can: udp, or {simulator: URI, controllers: URI})",
                       2);
      can_sim_ = can_ctrl_ = a_.can_uri;
    } else if (rig_.can.kind == "udp") {
      const int base = a_.udp_port_base > 0 ? a_.udp_port_base : 20000 + 4 * domain_;
      const auto link = [](int local, int remote) {
        return "udp://" + std::to_string(local) + "@127.0.0.1:" + std::to_string(remote);
      };
      can_sim_ = link(base, base + 1);
      if (bus_fault != nullptr) {  // simulator <-> faultbox (plant side), faultbox (cabinet side) <-> controllers
        can_plant_ = link(base + 1, base);
        can_cabinet_ = link(base + 2, base + 3);
        can_ctrl_ = link(base + 3, base + 2);
      } else {
        can_ctrl_ = link(base + 1, base);
      }
    } else {
      can_sim_ = rig_.can.simulator_uri;
      can_ctrl_ = rig_.can.controllers_uri;
      CheckCanUri(can_sim_, rig_.source + ": key 'can' (the simulator's side): value '" + can_sim_ + "'");
      CheckCanUri(can_ctrl_, rig_.source + ": key 'can' (the controllers' side): value '" + can_ctrl_ + "'");
      if (bus_fault != nullptr) {  // the fault box bridges the two interfaces
        if (can_sim_ == can_ctrl_)
          throw RunError(rig_.source + ": key 'can': both sides on '" + can_sim_ +
                             "'; the scenario's CAN faults need two links with hil-faultbox between them",
                         2);
        can_plant_ = can_sim_;
        can_cabinet_ = can_ctrl_;
      }
    }
    try {
      dds::ValidateDdsConfig(dds::DdsConfig{domain_, rig_.dds_profile});
    } catch (const std::invalid_argument& e) {
      throw RunError(rig_.source + ": " + e.what(), 2);  // names the key, the value and the forms
    }
    std::vector<RoleConfig> started;
    if (bus_fault != nullptr || dds_fault != nullptr) started.push_back(*rig_.faultbox);
    started.insert(started.end(), rig_.roles.begin(), rig_.roles.end());
    if (!rig_.dds_security.empty()) CheckSecurity(started);
    std::string participants;
    for (const RoleConfig& r : rig_.roles)
      if (r.role != "simulator" && r.lockstep) participants += r.name + ",";
    participants += kRigNodeName;
    // The fault box first: its links are open before the others' first frames.
    for (const RoleConfig& r : started) {
      Node n;
      n.cfg = r;
      const std::map<std::string, std::string> vars{
          {"name", r.name},
          {"mode", lockstep_mode_ ? "lockstep" : "realtime"},
          {"domain", std::to_string(r.role == "simulator" ? plant_domain_ : domain_)},
          {"plant_domain", std::to_string(plant_domain_)},
          {"dds_profile", rig_.dds_security.empty() ? rig_.dds_profile : SecuredProfilePath(r.role)},
          {"can", r.role == "simulator" ? can_sim_ : can_ctrl_},
          {"can_plant", can_plant_},
          {"can_cabinet", can_cabinet_},
          {"scenario", scenario_path_},
          {"participants", participants},
          {"out", fs::absolute(out_).string()},
          {"truth_period", FormatG(rig_.truth_period_s)},
          {"panel_port", std::to_string(a_.panel_port)},
          {"foxglove_port", std::to_string(a_.foxglove_port)},
          {"start_ns", std::to_string(start_wall_ns_)},
          {"time0_wall_ns", std::to_string(Time0WallNs())}};
      if (!r.external) {
        const std::string exe = FindProgram(r.exec);
        if (exe.empty())
          throw RunError(rig_.source + ": key 'roles." + r.role + ".exec': value '" + r.exec +
                             "' is not an executable; expected a path, or a program next to hil-rig or in PATH",
                         2);
        for (const std::string& w : r.wrap) n.argv.push_back(Expand(w, vars));
        if (!n.argv.empty()) {
          const std::string w0 = FindProgram(n.argv[0]);
          if (w0.empty())
            throw RunError(rig_.source + ": key 'roles." + r.role + ".wrap': value '" + n.argv[0] +
                               "' is not an executable; expected a program in PATH",
                           2);
          n.argv[0] = w0;
        }
        n.argv.push_back(exe);
        for (const std::string& x : r.args) n.argv.push_back(Expand(x, vars));
        if (!lockstep_mode_)
          for (const std::string& x : r.realtime_args) n.argv.push_back(Expand(x, vars));
        if (!a_.params_file.empty()) {
          n.argv.push_back("--params");
          n.argv.push_back(fs::absolute(a_.params_file).string());
        }
        // The monitor this run starts reports its verdict on a pipe only it holds (the DDS
        // topic hil/verdict is writable by any participant of the domain).
        if (r.role == "monitor") {
          verdict_channel_.emplace();
          n.pass_fds.push_back(verdict_channel_->write_fd());
          n.argv.push_back("--verdict-fd");
          n.argv.push_back(std::to_string(verdict_channel_->write_fd()));
        }
      }
      nodes_.push_back(std::move(n));
    }
    try {
      part_.emplace(dds::DdsConfig{domain_, rig_.dds_profile, security_dir_, rig_.dds_security.empty() ? "" : "rig"});
    } catch (const std::exception& e) {
      throw RunError(rig_.source + ": key 'dds.profile': value '" + rig_.dds_profile +
                         "' does not start a DDS participant (" + e.what() +
                         "); expected loopback, multihost or a Cyclone XML file (docs/operating.md)",
                     2);
    }
    ws_.emplace(*part_);
    t_health_.emplace(*part_);
    t_status_.emplace(*part_);
    t_ack_.emplace(*part_);
    t_verdict_.emplace(*part_);
    t_alarm_.emplace(*part_);
    t_fault_.emplace(*part_);
    t_truth_.emplace(*part_);
    t_cmd_.emplace(*part_);
    r_health_.emplace(*part_, *t_health_);
    r_status_.emplace(*part_, *t_status_);
    r_ack_.emplace(*part_, *t_ack_);
    if (!verdict_channel_) {
      r_verdict_.emplace(*part_, *t_verdict_);
      std::printf(
          "the monitor is external: its verdict comes over DDS (hil/verdict), which any participant "
          "of domain %d can write\n",
          domain_);
    }
    r_alarm_.emplace(*part_, *t_alarm_);
    r_fault_.emplace(*part_, *t_fault_);
    // Validated here (BadTruth), not by the reader: the awaited step's own ground truth out of
    // range ends the step; another one is only counted.
    r_truth_.emplace(*part_, *t_truth_,
                     dds::Qos(lockstep_mode_ ? dds::TopicKind::kStreamReliable : dds::TopicKind::kStream),
                     dds::ReaderOptions{false});

    w_cmd_.emplace(*part_, *t_cmd_);
    w_fault_.emplace(*part_, *t_fault_);
    ws_->Attach(*r_health_, kHealth);
    ws_->Attach(*r_status_, kStatus);
    ws_->Attach(*r_ack_, kAck);
    if (r_verdict_) ws_->Attach(*r_verdict_, kVerdict);
    ws_->Attach(*r_alarm_, kAlarm);
    ws_->Attach(*r_truth_, kTruth);
    if (lockstep_mode_) lockstep_.emplace(*part_, kRigNodeName);
    // The output folder (cleared of an earlier run's results by RunScenarioCommand).
    try {
      fs::create_directories(fs::path(out_) / "logs");
      file::WriteFileAtomically(scenario_path_, scenario_text_);
      for (const auto& [path, xml] : secured_profiles_) {
        fs::create_directories(fs::path(path).parent_path());
        file::WriteFileAtomically(path, xml);
      }
    } catch (const std::exception& e) {
      throw RunError(std::string("--out: ") + e.what(), 2);
    }
    const std::string plant_domain =
        plant_domain_ != domain_ ? " (the plant on " + std::to_string(plant_domain_) + ", bridged by hil-faultbox)"
                                 : "";
    std::printf("scenario '%s' (%s), %s mode, DDS domain %d%s (%s), CAN %s | %s; output in %s\n",
                scenario_.name.c_str(), scenario_.source.c_str(), lockstep_mode_ ? "lockstep" : "real-time", domain_,
                plant_domain.c_str(), rig_.dds_profile.c_str(), can_sim_.c_str(), can_ctrl_.c_str(), out_.c_str());
  }

  // dds.security: every identity the run uses (each started role's and hil-rig's own) has its
  // files in order (certificate, key, signed documents, validity), both DDS domains are within
  // the PKI's documents, and each role's secured profile is made (written with the outputs).
  void CheckSecurity(const std::vector<RoleConfig>& started) {
    const std::string key = rig_.source + ": key 'dds.security': ";
    security_dir_ = fs::absolute(rig_.dds_security).lexically_normal().string();
    const auto now = std::chrono::system_clock::time_point(
        std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::nanoseconds(start_wall_ns_)));
    try {
      const auto [lo, hi] = PkiDomains(security_dir_);
      for (int d : {domain_, plant_domain_})
        if (d < lo || d > hi)
          throw std::invalid_argument("DDS domain " + std::to_string(d) + " is outside the PKI's domains " +
                                      std::to_string(lo) + ".." + std::to_string(hi) +
                                      " (hil-rig pki init --domains; or run on a domain within them, --domain)");
      dds::CheckSecurityFiles(dds::FilesOf(security_dir_, "rig"), now);
      const std::string base = dds::ProfileXml(dds::DdsConfig{domain_, rig_.dds_profile});
      for (const RoleConfig& r : started) {
        if (r.external) continue;  // configured where it runs
        if (dds::FindIdentity(r.role) == nullptr)
          throw std::invalid_argument("role '" + r.role + "' has no identity in the PKI");
        dds::CheckSecurityFiles(dds::FilesOf(security_dir_, r.role), now);
        secured_profiles_[SecuredProfilePath(r.role)] = SecuredProfile(security_dir_, r.role, base);
      }
    } catch (const std::invalid_argument& e) {
      throw RunError(key + e.what(), 2);
    }
  }
  std::string SecuredProfilePath(const std::string& role) const {
    return (fs::absolute(out_) / "dds" / (role + ".xml")).string();
  }

  // The rig's nodes step layer 2 and layer 3 together (one lockstep step per SYNC period): the
  // speed period must be the DBC's SYNC period, and layer 2's period the same.
  void CheckRigParams() const {
    const std::string file = a_.params_file.empty() ? "built-in params.yaml" : a_.params_file;
    const double sync_s = static_cast<double>(can::kSyncPeriodNs) * 1e-9;
    if (std::llround(params_.rates.speed_period_s * 1e9) != can::kSyncPeriodNs)
      throw config::ConfigError(file, "rates.speed_period_s", config::FormatNumber(params_.rates.speed_period_s),
                                "is not the CAN network's SYNC period",
                                config::FormatNumber(sync_s) + " s (interfaces/can/hil.dbc)");
    if (std::llround(params_.rates.sync_period_s * 1e9) != can::kSyncPeriodNs)
      throw config::ConfigError(
          file, "rates.sync_period_s", config::FormatNumber(params_.rates.sync_period_s),
          "differs from rates.speed_period_s",
          config::FormatNumber(sync_s) + " s: on the rig layer 2 runs once per SYNC period, with layer 3");
  }

  // A CAN URI both rig processes can open: well formed, and not the in-process virtual:// bus.
  static void CheckCanUri(const std::string& uri, const std::string& where) {
    if (const std::string why = can::CheckBusUri(uri); !why.empty()) throw RunError(where + ": " + why, 2);
    if (uri.rfind("virtual://", 0) == 0)
      throw RunError(where +
                         " is an in-process bus, which the rig's nodes (separate processes) cannot share; "
                         "expected udp://LOCAL_PORT@REMOTE_HOST:REMOTE_PORT or socketcan://IFACE",
                     2);
  }

  void StartNodes() {
    std::string cmds;  // every command line, for the record
    for (const Node& n : nodes_) {
      if (n.cfg.external) continue;
      for (const std::string& x : n.argv) cmds += x + ' ';
      cmds += '\n';
    }
    try {
      file::WriteFileAtomically(fs::path(out_) / "commands.txt", cmds);
    } catch (const file::WriteError& e) {
      throw RunError(std::string("--out: ") + e.what(), 1);
    }
    for (Node& n : nodes_) {
      if (n.cfg.external) {
        std::printf("  %-16s %s: external, waiting for it\n", n.cfg.role.c_str(), n.cfg.name.c_str());
        continue;
      }
      // A new, empty log: PrepareOutputFolder removed an earlier run's.
      const std::string log = (fs::path(out_) / "logs" / (n.cfg.name + ".log")).string();
      // Pinning (roles.X.lockstep_cpus), in lockstep only: the CPUs this host offers; none of
      // them, no pinning.
      const std::vector<int> cpus = lockstep_mode_ ? UsableCpus(n.cfg.lockstep_cpus) : std::vector<int>{};
      std::string placement;
      for (const int c : cpus) placement += (placement.empty() ? ", CPU " : ",") + std::to_string(c);
      if (lockstep_mode_ && !n.cfg.lockstep_cpus.empty() && cpus.empty()) {
        std::string wanted;
        for (const int c : n.cfg.lockstep_cpus) wanted += (wanted.empty() ? "" : ",") + std::to_string(c);
        placement = ", not pinned (roles." + n.cfg.role + ".lockstep_cpus" +
                    (a_.cpu_slot > 0 ? " of CPU slot " + std::to_string(a_.cpu_slot) : std::string()) + ": CPU " +
                    wanted + ", none of them here)";
      }
      // Scheduling policy (roles.X.lockstep_sched), in lockstep only.
      const bool batch = lockstep_mode_ && n.cfg.lockstep_batch;
      if (batch) placement += ", SCHED_BATCH";
      try {
        n.proc.emplace(n.argv, log, cpus, batch, n.pass_fds);
      } catch (const std::exception& e) {
        throw RunError("role " + n.cfg.role + ": " + e.what(), 1);
      }
      // The monitor holds the verdict channel's write end now; this copy would keep it open.
      if (!n.pass_fds.empty() && verdict_channel_) verdict_channel_->CloseWriteEnd();
      std::printf("  %-16s %s: pid %d%s, log %s\n", n.cfg.role.c_str(), n.cfg.name.c_str(), n.proc->pid(),
                  placement.c_str(), log.c_str());
    }
    std::fflush(stdout);
  }

  // --- watching ------------------------------------------------------------------------------
  /// Polls the children; a node that ended is a failure (named with its exit status).
  void CheckChildren() {
    // Peak memory is read from /proc at most every kRssSamplePeriod of wall time (and at the
    // stop): this runs at every wake of the waits, hundreds of times a second in lockstep, and
    // reading /proc/PID/status that often cost a few percent of a core. VmHWM is a peak, so
    // sampling it late loses nothing, except the last 200 ms of a node that dies.
    const nanoseconds now = mono_.Now();
    const bool sample_rss = now - last_rss_sample_ >= kRssSamplePeriod;
    if (sample_rss) last_rss_sample_ = now;
    for (Node& n : nodes_) {
      if (!n.proc || n.exit) continue;
      if (sample_rss) n.peak_rss = std::max(n.peak_rss, n.proc->PeakResidentBytes());
      if (auto st = n.proc->Poll()) {
        n.exit = st;
        if (n.down_by_plan) continue;  // the plan killed it (a node fault)
        death_seen_ = true;
        const fs::path log = fs::path(out_) / "logs" / (n.cfg.name + ".log");
        // Exit code 2 before the run began: the node refused what it was given (docs/operating.md,
        // exit codes), a configuration error of the run like any other.
        if (!started_ && st->exited && st->code == 2) {
          refused_configuration_ = true;
          Fail("node " + n.cfg.name + " (role " + n.cfg.role + ") refused its configuration: " + LastLine(log) +
               " (its log: " + log.string() + ")");
        } else if (st->exited && st->code == node::kExitWatchdog) {
          // A lockstep watchdog: the node that was waited for, as its alarm names it.
          PollAll();
          const auto it = stuck_.find(n.cfg.name);
          Fail("node " + n.cfg.name + " (role " + n.cfg.role + ") ended the run at t = " + FormatG(sim_time_s_) +
               " s with its lockstep watchdog: " + (it != stuck_.end() ? it->second : std::string("(no alarm came)")) +
               "; its log: " + log.string());
        } else {
          Fail("node " + n.cfg.name + " (role " + n.cfg.role + ") died: " + st->ToString() +
               " at t = " + FormatG(sim_time_s_) + " s; its log: " + log.string());
        }
      }
    }
    if (g_signal.load()) throw RunError("interrupted", 1);
    if (refused_configuration_) throw RunError("a node died", 2);
    if (death_seen_) throw RunError("a node died", 1);
  }

  // The last non-empty line of a log (its error message), at most kLineMax bytes.
  static std::string LastLine(const fs::path& log) {
    constexpr std::size_t kLineMax = 400;
    std::ifstream f(log, std::ios::binary);
    std::string line, last;
    while (std::getline(f, line))
      if (!line.empty()) last = line;
    if (last.size() > kLineMax) last = last.substr(0, kLineMax) + "...";
    return last.empty() ? std::string("(its log is empty)") : last;
  }

  void Fail(const std::string& why) {
    for (const std::string& f : failures_)
      if (f == why) return;
    if (why == "a node died" || why == "interrupted") return;  // already said, with the detail
    failures_.push_back(why);
    std::fprintf(stderr, "\nhil-rig: %s\n", why.c_str());
  }

  /// Takes every reader's samples (a wait must leave none behind).
  void PollAll() {
    hil_NodeHealth h;
    while (r_health_->TakeOne(h)) {
      for (Node& n : nodes_)
        if (n.cfg.name == h.node_name && h.state == hil_NODE_RUNNING) n.ready = true;
      last_health_[h.node_name] = h;
    }
    hil_MissionStatus st;
    while (r_status_->TakeOne(st)) status_ = st;
    // Every command hil-master answered, whoever issued it (the summary lists them all); this
    // run's own are matched to their command.
    hil_MissionAck ack;
    while (r_ack_->TakeOne(ack)) {
      if (std::strcmp(ack.issuer, kRigNodeName) == 0) acks_[ack.command_id] = ack;
      if (acted_on_.size() < kMaxActedOn)
        acted_on_.push_back({{"t_s", ack.sample_time_ns * 1e-9},
                             {"issuer", ack.issuer},
                             {"command_id", ack.command_id},
                             {"accepted", static_cast<bool>(ack.accepted)},
                             {"reason", ack.reason}});
      ++acks_seen_;
    }
    if (verdict_channel_ && verdict_channel_->Poll()) {
      verdict_ = verdict_channel_->latest()->verdict;
      have_verdict_ = true;
    }
    hil_Verdict v;
    while (r_verdict_ && r_verdict_->TakeOne(v)) {
      verdict_ = v;
      have_verdict_ = true;
    }
    hil_FaultEvent fe;
    while (r_fault_->TakeOne(fe))
      if (fault_events_.size() < kMaxFaultEvents) fault_events_.push_back(fe);
    hil_Alarm al;
    while (r_alarm_->TakeOne(al)) {
      if (alarms_.size() < kMaxAlarms) alarms_.push_back(al);
      if (al.code == kAlarmLockstepStuck) stuck_[al.source] = al.text;
      if (al.severity >= hil_SEVERITY_ERROR)
        std::fprintf(stderr, "\nalarm [%s] %s: %s\n", al.severity == hil_SEVERITY_CRITICAL ? "critical" : "error",
                     al.source, al.text);
    }
    // Real time: the latest ground truth (for the progress line). Lockstep: only the one of
    // the step hil-rig is due at next (by its time, the first to come): no other can move the
    // run's time on (hil-rig takes part at the mission's steps only, and sees every other).
    hil_GroundTruth g;
    while (r_truth_->TakeOne(g)) {
      const dds::Validation v = dds::Validate(g);
      if (lockstep_mode_ && g.sample_time_ns != awaited_truth_ns_) {
        if (!v.ok()) ++malformed_truth_;
        // The steps between hil-rig's own show how far the run is (the progress line and the
        // watchdog, which waits for simulated time to move): on the ground truth's grid,
        // forward, and not beyond the step awaited.
        const std::int64_t grid = truth_every_ * step_period_.count();
        if (v.ok() && g.sample_time_ns % grid == 0 && g.sample_time_ns < awaited_truth_ns_ &&
            g.sample_time_ns * 1e-9 > sim_time_s_)
          sim_time_s_ = g.sample_time_ns * 1e-9;
        continue;
      }
      if (!v.ok()) {
        bad_truth_ = true;
        bad_truth_why_ = v.ToString();
        continue;
      }
      if (lockstep_mode_ && awaited_truth_) continue;  // a second one of that time
      if (lockstep_mode_) awaited_truth_ = g;
      truth_ = g;
      if (!have_truth_) first_truth_ns_ = g.sample_time_ns;
      have_truth_ = true;
    }
  }

  /// Waits for a condition; the watchdog fires after `timeout_s` of wall time without the
  /// simulated time moving on (a long lockstep run is not a stuck one).
  template <typename Ready>
  void WaitFor(Ready ready, const std::string& what, double timeout_s) {
    time::Deadline watchdog(mono_, time::FromSeconds(timeout_s));
    double seen = sim_time_s_;
    for (;;) {
      PollAll();
      if (ready()) return;
      CheckChildren();
      if (sim_time_s_ != seen) {
        seen = sim_time_s_;
        watchdog.Restart(time::FromSeconds(timeout_s));
      }
      if (watchdog.Expired())
        throw RunError("waited " + FormatG(timeout_s) + " s (simulated time standing at " + FormatG(sim_time_s_) +
                           " s) for " + what,
                       1);
      ws_->Wait(std::chrono::milliseconds(50));
      Progress(false);
    }
  }

  void WaitReady() {
    std::string missing;
    const auto all = [&] {
      missing.clear();
      for (const Node& n : nodes_)
        if (!n.ready) missing += (missing.empty() ? "" : ", ") + n.cfg.name + " (" + n.cfg.role + ")";
      return missing.empty();
    };
    const time::Deadline ready_by(mono_, time::FromSeconds(rig_.ready_timeout_s));
    for (;;) {
      PollAll();
      if (all()) break;
      CheckChildren();
      if (ready_by.Expired())
        throw RunError("not ready after " + FormatG(rig_.ready_timeout_s) + " s: " + missing +
                           " never reported its health on hil/node_health",
                       1);
      ws_->Wait(std::chrono::milliseconds(50));
    }
    if (!w_cmd_->WaitForReaders(1, time::FromSeconds(rig_.ready_timeout_s)))
      throw RunError("no reader of hil/mission_command (is the master running?)", 1);
    started_ = true;
    std::printf("every node is ready\n");
    PrintPanel();
    std::fflush(stdout);
  }

  // hil-monitor's web panel, if the rig file gives it a --panel-file in the output folder.
  void PrintPanel() const {
    const std::string file = (fs::path(out_) / "panel.json").string();
    std::ifstream f(file);
    if (!f) return;
    const Json p = Json::parse(f, nullptr, false);
    if (p.is_object() && p.contains("url"))
      std::printf("panel: %s (operator token in %s)\n", p.value("url", "").c_str(), file.c_str());
    if (p.is_object() && p.contains("foxglove_url"))
      std::printf("foxglove: %s (Foxglove: Open connection, Foxglove WebSocket)\n",
                  p.value("foxglove_url", "").c_str());
  }

  // --- the mission ---------------------------------------------------------------------------
  /// Sends a mission command stamped `sample_time` and waits for its answer; `shown_s` is its
  /// time as the console line shows it (the scenario's time: real time counts from the start).
  void Command(const config::MissionStep& m, nanoseconds sample_time, double shown_s) {
    hil_MissionCommand c{};
    c.sample_time_ns = sample_time.count();
    c.command_id = ++command_id_;
    std::strncpy(c.issuer, kRigNodeName, sizeof(c.issuer) - 1);
    c.kind = static_cast<hil_CommandKind>(m.kind);
    c.target_depth_m = m.target_depth_m;
    c.speed_m_per_min = m.speed_m_per_min;
    w_cmd_->Publish(c, mono_.Now());
    const std::uint64_t id = c.command_id;
    WaitFor([&] { return acks_.count(id) > 0; }, "hil-master's answer to command " + std::to_string(id), 30.0);
    const hil_MissionAck& a = acks_[id];
    std::string line = std::string(config::MissionStepName(m.kind)) + " at t = " + FormatG(shown_s) +
                       " s: " + (a.accepted ? "accepted" : std::string("REFUSED (") + a.reason + ")");
    if (progress_tty_) std::printf("\r\033[K");
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);
    commands_.push_back({sample_time.count(), m});
    commands_log_.push_back({{"command", config::MissionStepName(m.kind)},
                             {"t_s", sample_time.count() * 1e-9},
                             {"accepted", static_cast<bool>(a.accepted)},
                             {"reason", a.reason}});
    if (!a.accepted) Fail(std::string("hil-master refused '") + config::MissionStepName(m.kind) + "': " + a.reason);
  }

  std::int64_t EventStep(const config::MissionStep& m) const {
    const double periods = std::ceil(m.at_s / rig_.truth_period_s - 1e-9);
    return static_cast<std::int64_t>(periods) * truth_every_;
  }

  void PlayLockstep() {
    const std::int64_t final_step =
        static_cast<std::int64_t>(std::ceil(scenario_.duration_s / rig_.truth_period_s - 1e-9)) * truth_every_;
    final_time_ = time::StepTime(final_step, step_period_);
    std::size_t next_event = 0;
    const auto next_wanted = [&] {
      return next_event < scenario_.mission.size() ? std::min(EventStep(scenario_.mission[next_event]), final_step)
                                                   : final_step;
    };
    Await(next_wanted());
    lockstep_->Join(mono_.Now(), next_wanted());
    for (;;) {
      const std::int64_t want = next_wanted();
      const nanoseconds t = time::StepTime(want, step_period_);
      // The step's ground truth, by its time; one out of its documented range (the plant
      // left them) stands for the step: hil-monitor raises the alarm that fails the run.
      WaitFor(
          [&] {
            if (bad_truth_) {
              bad_truth_ = false;
              Fail("hil/ground_truth of t = " + FormatG(t.count() * 1e-9) + " s out of its range: " + bad_truth_why_);
              sim_time_s_ = t.count() * 1e-9;
              return true;
            }
            if (!awaited_truth_) return false;
            sim_time_s_ = t.count() * 1e-9;
            return true;
          },
          "hil/ground_truth of step " + std::to_string(want) + " (t = " + FormatG(t.count() * 1e-9) + " s)", 60.0);
      while (next_event < scenario_.mission.size() && EventStep(scenario_.mission[next_event]) <= want) {
        Command(scenario_.mission[next_event], t, t.count() * 1e-9);
        ++next_event;
      }
      if (want >= final_step) break;
      // The next step's ground truth is awaited before this step is reported done: it cannot
      // come before (the simulator waits for that report).
      Await(next_wanted());
      lockstep_->DoneAt(want, t.count(), next_wanted(), 0, mono_.Now());
    }
    WaitFor([&] { return have_verdict_ && verdict_.sample_time_ns >= final_time_.count(); },
            "hil-monitor's verdict at the end (t = " + FormatG(final_time_.count() * 1e-9) + " s)", 60.0);
    sim_time_s_ = final_time_.count() * 1e-9;
    Progress(true);
  }

  void Await(std::int64_t step) {
    awaited_truth_ns_ = time::StepTime(step, step_period_).count();
    awaited_truth_.reset();
  }

  // Node faults (real time only): at a fault's start hil-rig kills or stops the node's process,
  // at its end continues it or starts it again, and publishes each change on hil/fault_event.
  void ActOnNodes(double t_s) {
    node_fault_state_.resize(scenario_.faults.size(), 0);
    for (std::size_t i = 0; i < scenario_.faults.size(); ++i) {
      const config::FaultSpec& f = scenario_.faults[i];
      int& state = node_fault_state_[i];
      if (!config::IsNodeFault(f.kind) || state == 2) continue;
      Node* n = nullptr;
      for (Node& x : nodes_)
        if (x.cfg.role == f.target) n = &x;
      if (n == nullptr || !n->proc) continue;  // external: nothing of it to act on
      if (state == 0 && t_s >= f.start_s) {
        if (f.kind == config::FaultKind::kNodeStop) {
          n->proc->Signal(SIGSTOP);
        } else {
          n->down_by_plan = true;
          n->proc->Signal(SIGKILL);
        }
        state = f.kind == config::FaultKind::kNodeKill ? 2 : 1;
        PublishFaultEvent(i, true);
      } else if (state == 1 && t_s >= f.end_s) {
        if (f.kind == config::FaultKind::kNodeStop) {
          n->proc->Signal(SIGCONT);
        } else {
          if (!n->exit) n->exit = n->proc->Stop(std::chrono::milliseconds(1000));  // reaped
          const std::string log = (fs::path(out_) / "logs" / (n->cfg.name + ".log")).string();
          n->proc.emplace(n->argv, log, std::vector<int>{}, false, n->pass_fds);
          n->exit.reset();
          n->down_by_plan = false;
        }
        state = 2;
        PublishFaultEvent(i, false);
      }
    }
  }

  void PublishFaultEvent(std::size_t i, bool active) {
    const config::FaultSpec& f = scenario_.faults[i];
    hil_FaultEvent e{};
    e.seq = ++fault_seq_;
    e.sample_time_ns = mono_.Now().count();
    std::strncpy(e.source, kRigNodeName, sizeof(e.source) - 1);
    e.fault_index = static_cast<std::uint32_t>(i);
    std::strncpy(e.kind, std::string(config::FaultKindName(f.kind)).c_str(), sizeof(e.kind) - 1);
    std::strncpy(e.target, f.target.c_str(), sizeof(e.target) - 1);
    e.active = active;
    w_fault_->Publish(e, mono_.Now());
    const char* what = f.kind == config::FaultKind::kNodeStop ? (active ? "stopped" : "continued")
                       : active                               ? "killed"
                                                              : "started again";
    if (progress_tty_) std::printf("\r\033[K");
    std::printf("fault %zu (%s): %s %s at t = %s s\n", i, std::string(config::FaultKindName(f.kind)).c_str(),
                f.target.c_str(), what, FormatG(sim_time_s_).c_str());
    std::fflush(stdout);
  }

  void PlayRealTime() {
    const nanoseconds t0 = mono_.Now();
    std::size_t next_event = 0;
    final_time_ = time::FromSeconds(scenario_.duration_s);
    for (;;) {
      PollAll();
      CheckChildren();
      const nanoseconds now = mono_.Now();
      sim_time_s_ = (now - t0).count() * 1e-9;
      while (next_event < scenario_.mission.size() &&
             now - t0 >= time::FromSeconds(scenario_.mission[next_event].at_s)) {
        // A command due before hil-master has seen the plant's first sensor sample (t = 0 comes
        // when every node reported its health, discovery may take longer) waits until it has:
        // hil-master would refuse it ("plant not seen yet").
        WaitFor([&] { return status_.state != hil_MISSION_IDLE; },
                "hil-master to see the plant (its mission state leaving idle) before the first command",
                rig_.ready_timeout_s);
        const nanoseconds sent = mono_.Now();
        Command(scenario_.mission[next_event], sent, time::ToSeconds(sent - t0));
        ++next_event;
      }
      ActOnNodes(time::ToSeconds(now - t0));
      if (now - t0 >= final_time_) break;
      ws_->Wait(std::chrono::milliseconds(50));
      Progress(false);
    }
    // The verdict of the last ground-truth sample.
    const std::int64_t end = mono_.Now().count();
    WaitFor([&] { return have_verdict_ && verdict_.sample_time_ns >= end - time::FromSeconds(1.0).count(); },
            "hil-monitor's verdict at the end", 10.0);
    sim_time_s_ = scenario_.duration_s;
    Progress(true);
  }

  void Progress(bool final) {
    const bool tty = a_.progress && ::isatty(STDOUT_FILENO);
    progress_tty_ = tty;
    const nanoseconds now = mono_.Now();
    if (!final && now - last_progress_ < (tty ? std::chrono::milliseconds(250) : std::chrono::milliseconds(10000)))
      return;
    if (!final && !tty && !a_.progress) return;
    last_progress_ = now;
    const double total = scenario_.duration_s;
    const double elapsed = progress_watch_.ElapsedSeconds();
    const double left = sim_time_s_ > 1.0 ? elapsed * (total - sim_time_s_) / sim_time_s_ : 0.0;
    char line[256];
    std::snprintf(line, sizeof line, "t = %7.1f / %.0f s | depth %6.2f m | %s | %5.1fx real time | %4.0f s left",
                  sim_time_s_, total, have_truth_ ? truth_.depth_m : 0.0, control_state_name(),
                  elapsed > 0 ? sim_time_s_ / elapsed : 0.0, final ? 0.0 : left);
    if (tty) std::printf("\r\033[K%s%s", line, final ? "\n" : "");
    else std::printf("%s\n", line);
    std::fflush(stdout);
  }
  const char* control_state_name() const {
    static const char* names[] = {"idle", "ready", "diving", "holding", "surfacing", "aborted", "emergency stop"};
    const int s = static_cast<int>(status_.state);
    return s >= 0 && s < 7 ? names[s] : "?";
  }

  // --- the end -------------------------------------------------------------------------------
  void Drain() {
    // Let the surviving nodes run a little (a drive's heartbeat timeout, the simulator's report).
    const time::Deadline until(mono_, time::FromSeconds(a_.drain_s));
    while (!until.Expired()) {
      PollAll();
      ws_->Wait(std::chrono::milliseconds(50));
    }
  }

  void StopNodes() {
    // Every node is asked at once (each stops within a second, docs/operating.md), the
    // controllers and the monitor first, the simulator last; each then gets stop_timeout_s
    // before it is killed.
    const auto grace = std::chrono::milliseconds(static_cast<int>(rig_.stop_timeout_s * 1000));
    for (int pass = 0; pass < 2; ++pass) {
      const auto in_pass = [pass](const Node& n) { return (n.cfg.role == "simulator") == (pass == 1); };
      for (Node& n : nodes_)
        if (in_pass(n) && n.proc && !n.exit) n.proc->Signal(SIGTERM);
      for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
        Node& n = *it;
        if (!in_pass(n) || !n.proc) continue;
        n.peak_rss = std::max(n.peak_rss, n.proc->PeakResidentBytes());
        if (n.exit) continue;
        n.exit = n.proc->Stop(grace);
        if (n.exit->exited && n.exit->code == node::kExitOutputError)
          Fail("node " + n.cfg.name + " could not write one of its output files (exit code " +
               std::to_string(node::kExitOutputError) + "; its alarms and log say which)");
        else if (!(n.exit->exited && n.exit->code == 0) && !death_seen_)
          Fail("node " + n.cfg.name + " did not stop cleanly: " + n.exit->ToString());
      }
    }
  }

  static Json Stats(const hil_AbsStats& s, double scale = 1.0) {
    return Json{{"avg", s.avg * scale}, {"max", s.max * scale}, {"min", s.min * scale}};
  }

  // summary.json's "faults": each fault of the plan, when it began and ended as hil-simulator
  // published it (null: not seen), and the reactions the scenario expects of it as judged.
  Json FaultsJson(const Json& criteria) const {
    Json out = Json::array();
    for (std::size_t i = 0; i < scenario_.faults.size(); ++i) {
      const config::FaultSpec& f = scenario_.faults[i];
      Json began = nullptr, ended = nullptr;
      for (const hil_FaultEvent& e : fault_events_) {
        if (e.fault_index != i) continue;
        if (e.active && began.is_null()) began = e.sample_time_ns * 1e-9;
        if (!e.active && ended.is_null()) ended = e.sample_time_ns * 1e-9;
      }
      Json reactions = Json::array();
      for (std::size_t r = 0; r < scenario_.reactions.size(); ++r) {
        if (static_cast<std::size_t>(scenario_.reactions[r].fault) != i &&
            scenario_.reactions[r].kind != config::ReactionKind::kNoAlarm)
          continue;
        const std::string name = scenario_.reactions[r].Name(r);
        for (const Json& c : criteria)
          if (c["name"] == name) reactions.push_back(c);
      }
      out.push_back({{"index", i},
                     {"kind", std::string(config::FaultKindName(f.kind))},
                     {"target", f.target},
                     {"at_s", f.start_s},
                     {"until_s", std::isinf(f.end_s) ? Json(nullptr) : Json(f.end_s)},
                     {"began_s", began},
                     {"ended_s", ended},
                     {"reactions", reactions}});
    }
    return out;
  }

  int Report() {
    // What the monitor could not write (its recording, its series) fails the run like any
    // other failure; hil/verdict samples from elsewhere were ignored, and are counted.
    std::uint64_t foreign_verdicts = 0;
    if (verdict_channel_ && verdict_channel_->latest()) {
      for (const std::string& e : verdict_channel_->latest()->output_errors) Fail("hil-monitor: " + e);
      foreign_verdicts = verdict_channel_->latest()->foreign_verdicts;
    }
    const bool have = have_verdict_;
    Json criteria = Json::array();
    if (have) {
      for (std::uint32_t i = 0; i < verdict_.criteria_count && i < std::size(verdict_.criteria); ++i) {
        const hil_Criterion& c = verdict_.criteria[i];
        criteria.push_back({{"name", c.name},
                            {"value", c.value},
                            {"limit", c.limit},
                            {"evaluated", static_cast<bool>(c.evaluated)},
                            {"passed", static_cast<bool>(c.passed)},
                            {"at_s", c.at_s}});
      }
    } else {
      Fail(verdict_channel_ ? "no verdict from hil-monitor (on its verdict channel)" : "no verdict from hil-monitor");
    }
    // The report first: a report that could not be written fails the run before its verdict
    // files say anything.
    if (const std::string why = WriteHtmlReport(have && verdict_.passed && failures_.empty(), criteria); !why.empty())
      Fail(why);
    bool passed = have && verdict_.passed && failures_.empty();
    const std::vector<std::string> failing = Failing(criteria, have);
    const bool criteria_passed = have && verdict_.passed;

    double target = scenario_.initial_depth_m, speed = 0.0;
    for (const config::MissionStep& m : scenario_.mission)
      if (m.kind == config::MissionStep::Kind::kStart) {
        target = m.target_depth_m;
        speed = m.speed_m_per_min;
      }
    Json j;
    j["scenario"] = scenario_.name;
    j["scenario_file"] = a_.scenario_file.empty() ? std::string("built-in default.yaml") : a_.scenario_file;
    j["mode"] = lockstep_mode_ ? "lockstep" : "realtime";
    j["outcome"] = OutcomeName(DecideOutcome(criteria_passed, !failures_.empty(), scenario_.expected_fail));
    j["passed"] = passed;
    j["failing"] = failing;
    j["errors"] = failures_;
    j["tags"] = scenario_.tags;
    j["expected"] = {{"fail", scenario_.expected_fail}, {"reason", scenario_.expected_reason}};
    j["seed"] = scenario_.seed;
    j["version"] = build::Version();
    j["commit"] = build::Commit();
    j["params_sha256"] = params_sha256_;
    j["scenario_sha256"] = file::Sha256Hex(scenario_text_);
    j["hostname"] = Hostname();
    j["from_m"] = scenario_.initial_depth_m;
    j["to_m"] = target;
    j["speed_m_per_min"] = speed;
    j["depth_error_m"] = Stats(verdict_.depth_error_m);
    j["velocity_error_m_per_min"] = Stats(verdict_.speed_error_m_per_min);
    j["velocity_error_pct"] = Stats(verdict_.speed_error_pct);
    j["alpha_deg"] = Stats(verdict_.heel_rad, kDegPerRad);
    j["beta_deg"] = Stats(verdict_.trim_rad, kDegPerRad);
    j["final_depth_error_m"] = verdict_.final_depth_error_m;
    const auto crit = [&](const char* name) {
      for (std::uint32_t i = 0; i < verdict_.criteria_count && i < std::size(verdict_.criteria); ++i)
        if (std::strcmp(verdict_.criteria[i].name, name) == 0)
          return verdict_.criteria[i].evaluated && verdict_.criteria[i].passed;
      return false;
    };
    j["requirements"] = {{"depth", crit("final_depth_error_m")},
                         {"speed", crit("speed_error_avg_pct")},
                         {"attitude", crit("heel_max_deg") && crit("trim_max_deg")}};
    j["criteria"] = criteria;
    j["samples"] = verdict_.samples;
    j["critical_alarms"] = verdict_.critical_alarms;
    j["faults"] = FaultsJson(criteria);
    j["commands"] = commands_log_;
    j["commands_acted_on"] = acted_on_;  // hil-master's answer to every command it saw, whoever issued it
    j["commands_acted_on_count"] = acks_seen_;
    j["inputs"] = Inputs();
    j["foreign_verdicts"] = foreign_verdicts;
    j["sim_time_s"] = sim_time_s_;
    j["wall_time_s"] = wall_s_;
    Json nodes = Json::object();
    for (const Node& n : nodes_)
      nodes[n.cfg.name] = {{"role", n.cfg.role},
                           {"external", n.cfg.external},
                           {"exit", n.exit ? n.exit->ToString() : std::string("external")},
                           {"peak_rss_bytes", n.peak_rss}};
    j["wall"] = {{"real_time_factor", wall_s_ > 0 ? sim_time_s_ / wall_s_ : 0.0},
                 {"start_unix_ns", start_wall_ns_},
                 {"started_at", JUnitTimestamp(start_wall_ns_)},
                 {"time0_wall_ns", Time0WallNs()},
                 {"nodes", nodes}};

    // The verdict files, each whole or not at all; one that cannot be written fails the run,
    // and takes the report with it (so that no file in the folder claims a pass).
    bool written = true;
    try {
      file::WriteFileAtomically(fs::path(out_) / "summary.json",
                                j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
      const std::string stem =
          a_.scenario_file.empty() ? std::string("default") : fs::path(a_.scenario_file).stem().string();
      WriteJUnit(fs::path(out_) / "junit.xml", {ScenarioSuite(stem, j, out_, out_)});
    } catch (const file::WriteError& e) {
      Fail(e.what());
      passed = written = false;
      std::error_code ec;
      for (const char* f : {"summary.json", "junit.xml", "report.html"}) fs::remove(fs::path(out_) / f, ec);
    }
    const Outcome outcome =
        written ? DecideOutcome(criteria_passed, !failures_.empty(), scenario_.expected_fail) : Outcome::kError;
    PrintVerdict(have, passed, written);
    if (scenario_.expected_fail && written)
      std::printf("expected to fail (%s): %s\n", scenario_.expected_reason.c_str(),
                  outcome == Outcome::kExpectedFailure ? "it failed, as expected (exit 0)"
                  : outcome == Outcome::kUnexpectedPass
                      ? "but it passed: a known failure is gone, remove expected: fail"
                      : "the run had errors, which no expectation covers");
    if (config_error_) return 2;
    if (g_signal.load()) return 128 + g_signal.load();
    return OutcomeIsGreen(outcome) ? 0 : 1;
  }

  // What every node's ports received and did not use (their last health), and hil-rig's own.
  Json Inputs() const {
    Json all = Json::object();
    for (const auto& [name, h] : last_health_) {
      Json ports = Json::array();
      for (std::uint32_t i = 0; i < h.input_port_count && i < 6; ++i) {
        const hil_PortInput& p = h.input_ports[i];
        ports.push_back({{"port", p.port},
                         {"foreign", p.foreign},
                         {"malformed", p.malformed},
                         {"extra", p.extra},
                         {"lost", p.lost}});
      }
      all[name] = ports;
    }
    all[kRigNodeName] = Json::array(
        {{{"port", "hil/ground_truth"}, {"foreign", 0}, {"malformed", malformed_truth_}, {"extra", 0}, {"lost", 0}}});
    return all;
  }

  // The criteria that failed or were not evaluated, then every failure of the run.
  std::vector<std::string> Failing(const Json& criteria, bool have) const {
    std::vector<std::string> failing;
    if (!have) failing.push_back("verdict");
    for (const Json& c : criteria)
      if (!c["evaluated"].get<bool>() || !c["passed"].get<bool>()) failing.push_back(c["name"].get<std::string>());
    for (const std::string& f : failures_) failing.push_back("run: " + f);
    return failing;
  }

  void PrintVerdict(bool have, bool passed, bool written) const {
    if (have) {
      // Rig time: simulated in lockstep, since the first ground truth in real time.
      const std::int64_t origin = lockstep_mode_ || !have_truth_ ? 0 : first_truth_ns_;
      std::printf("\nverdict of '%s' at t = %.1f s (hil-monitor, %llu samples):\n", scenario_.name.c_str(),
                  (verdict_.sample_time_ns - origin) * 1e-9, static_cast<unsigned long long>(verdict_.samples));
      const std::uint32_t n = std::min<std::uint32_t>(verdict_.criteria_count, std::size(verdict_.criteria));
      int width = 22;  // the widest name (a reaction's is longer than Section II.E's)
      for (std::uint32_t i = 0; i < n; ++i)
        width = std::max(width, static_cast<int>(std::strlen(verdict_.criteria[i].name)));
      std::printf("  %-*s %14s %12s %9s  %s\n", width, "criterion", "value", "limit", "at (s)", "result");
      for (std::uint32_t i = 0; i < n; ++i) {
        const hil_Criterion& c = verdict_.criteria[i];
        const char* res = !c.evaluated ? "not evaluated" : c.passed ? "pass" : "FAIL";
        char at[32] = "";
        if (c.at_s >= 0.0) std::snprintf(at, sizeof at, "%.1f", c.at_s);
        std::printf("  %-*s %14.6g %12.6g %9s  %s\n", width, c.name, c.value, c.limit, at, res);
      }
    }
    std::printf("%s: %s\n", scenario_.name.c_str(), passed ? "PASSED" : "FAILED");
    if (written) std::printf("summary: %s/summary.json, JUnit: %s/junit.xml\n", out_.c_str(), out_.c_str());
    else std::printf("no summary.json or junit.xml: they could not be written (above)\n");
  }

  // The run's HTML report and PNG figures (rig/report/run_report.hpp), from the verdict, the
  // nodes' last health, the alarms and hil-monitor's series.csv. Returns what went wrong (the
  // run then fails), empty if it was written.
  std::string WriteHtmlReport(bool passed, const Json& criteria) {
    report::RunReportInput in;
    in.scenario_name = scenario_.name;
    in.scenario_file = scenario_path_;
    in.rig_version = build::Version();
    in.rig_commit = build::Commit();
    in.date = UtcDate(start_wall_ns_);
    in.host = Hostname();
    in.seed = scenario_.seed;
    in.mode = lockstep_mode_ ? "lockstep" : "realtime";
    const config::Criteria& crit = scenario_.criteria;
    in.limits = {crit.final_depth_error_m,
                 crit.speed_error_avg_pct,
                 crit.heel_max_deg,
                 crit.trim_max_deg,
                 params_.planner.safe_heel_rad * kDegPerRad,
                 params_.planner.safe_trim_rad * kDegPerRad};
    in.passed = passed;
    in.simulated_s = sim_time_s_;
    in.wall_s = wall_s_;
    for (const Json& c : criteria)
      in.criteria.push_back({c["name"].get<std::string>(), c["value"].get<double>(), c["limit"].get<double>(),
                             c["evaluated"].get<bool>(), c["passed"].get<bool>()});
    static constexpr const char* kStates[] = {"starting", "running", "degraded", "stopping", "failed"};
    for (const Node& n : nodes_) {
      report::ReportNode r;
      r.name = n.cfg.name;
      const auto it = last_health_.find(n.cfg.name);
      if (it != last_health_.end()) {
        const hil_NodeHealth& h = it->second;
        const auto st = static_cast<std::size_t>(h.state);
        r.state = st < std::size(kStates) ? kStates[st] : "?";
        r.period_ms = h.loop_period_ns * 1e-6;
        r.latency_p99_us = h.jitter_p99_ns * 1e-3;
        r.latency_max_us = h.jitter_max_ns * 1e-3;
        r.overruns = h.overruns;
        r.messages_received = h.messages_received;
        r.messages_sent = h.messages_sent;
        r.errors = h.errors + h.rejected_samples;
      } else {
        r.state = "never reported";
      }
      r.alive = n.exit ? n.exit->ToString() == "exit code 0" : it != last_health_.end();
      if (n.exit) r.state += " (" + n.exit->ToString() + ")";
      in.nodes.push_back(r);
    }
    static constexpr const char* kSeverities[] = {"info", "warning", "error", "critical"};
    for (const hil_Alarm& al : alarms_) {  // (at most kMaxAlarms kept)
      const auto sv = static_cast<std::size_t>(al.severity);
      in.alarms.push_back({al.sample_time_ns * 1e-9, al.source, sv < std::size(kSeverities) ? kSeverities[sv] : "?",
                           al.code, al.text, false});
    }
    // Faults on the series' time axis: simulated in lockstep, since the first ground truth in
    // real time (the stamps are the nodes' CLOCK_MONOTONIC there).
    const auto series_s = [&](std::int64_t t_ns) {
      return lockstep_mode_ ? t_ns * 1e-9 : static_cast<double>(t_ns - first_truth_ns_) * 1e-9;
    };
    for (std::size_t i = 0; i < scenario_.faults.size(); ++i) {
      report::ReportFault rf;
      rf.index = i;
      rf.kind = std::string(config::FaultKindName(scenario_.faults[i].kind));
      rf.target = scenario_.faults[i].target;
      for (const hil_FaultEvent& e : fault_events_) {
        if (e.fault_index != i) continue;
        if (e.active && std::isnan(rf.began_s)) rf.began_s = series_s(e.sample_time_ns);
        if (!e.active && std::isnan(rf.ended_s)) rf.ended_s = series_s(e.sample_time_ns);
      }
      in.faults.push_back(rf);
    }
    for (const auto& [t_ns, m] : commands_) {
      std::string text = config::MissionStepName(m.kind);
      if (m.kind == config::MissionStep::Kind::kStart)
        text += " " + FormatG(m.target_depth_m) + " m at " + FormatG(m.speed_m_per_min) + " m/min";
      const bool start = m.kind == config::MissionStep::Kind::kStart;
      in.commands.push_back({series_s(t_ns), text, start ? m.speed_m_per_min : 0.0, start ? m.target_depth_m : 0.0});
    }
    in.series_csv = fs::path(out_) / "series.csv";
    try {
      const report::RunReportFiles f = report::WriteRunReport(in, out_);
      std::printf("report: %s\n", f.html.c_str());
    } catch (const std::exception& e) {
      return std::string("the HTML report was not written: ") + e.what();
    }
    return {};
  }

  RunArgs a_;
  config::Params params_;
  config::Scenario scenario_;
  RigConfig rig_;
  bool lockstep_mode_ = true;
  nanoseconds step_period_{0}, final_time_{0};
  std::int64_t truth_every_ = 20;
  int domain_ = 0;        ///< the cabinet's (and hil-rig's, hil-monitor's) DDS domain
  int plant_domain_ = 0;  ///< hil-simulator's: domain_, or the next one with hil-faultbox's bridge between
  std::optional<dds::DomainLease> domain_lease_;  ///< held while the run lasts when no --domain was given
  std::string out_, scenario_path_, scenario_text_, can_sim_, can_ctrl_;
  std::string params_sha256_;            ///< of the parameter file's bytes (summary.json, JUnit)
  std::string can_plant_, can_cabinet_;  ///< hil-faultbox's links (a scenario with CAN faults)
  std::vector<Node> nodes_;
  time::MonotonicClock mono_;
  static constexpr nanoseconds kRssSamplePeriod{200'000'000};  ///< VmHWM sampling, wall time
  nanoseconds last_rss_sample_{std::numeric_limits<std::int64_t>::min() / 2};
  std::optional<dds::Participant> part_;
  std::optional<dds::WaitSet> ws_;
  std::optional<dds::Topic<hil_NodeHealth>> t_health_;
  std::optional<dds::Topic<hil_MissionStatus>> t_status_;
  std::optional<dds::Topic<hil_MissionAck>> t_ack_;
  std::optional<dds::Topic<hil_Verdict>> t_verdict_;
  std::optional<dds::Topic<hil_Alarm>> t_alarm_;
  std::optional<dds::Topic<hil_FaultEvent>> t_fault_;
  std::optional<dds::Topic<hil_GroundTruth>> t_truth_;
  std::optional<dds::Topic<hil_MissionCommand>> t_cmd_;
  std::optional<dds::Reader<hil_NodeHealth>> r_health_;
  std::optional<dds::Reader<hil_MissionStatus>> r_status_;
  std::optional<dds::Reader<hil_MissionAck>> r_ack_;
  std::optional<dds::Reader<hil_Verdict>> r_verdict_;
  std::optional<dds::Reader<hil_Alarm>> r_alarm_;
  std::optional<dds::Reader<hil_FaultEvent>> r_fault_;
  std::optional<dds::Reader<hil_GroundTruth>> r_truth_;
  std::optional<dds::Writer<hil_MissionCommand>> w_cmd_;
  std::optional<dds::Writer<hil_FaultEvent>> w_fault_;  ///< node faults: hil-rig says when it acted
  std::vector<int> node_fault_state_;                   ///< per fault: 0 to come, 1 acting, 2 done
  std::uint64_t fault_seq_ = 0;
  std::optional<node::LockstepParticipant> lockstep_;
  std::optional<VerdictChannelReader> verdict_channel_;  ///< the monitor this run started reports here
  hil_MissionStatus status_{};
  hil_Verdict verdict_{};
  hil_GroundTruth truth_{};
  bool have_verdict_ = false, have_truth_ = false;
  /// The first ground truth's time: in real time the origin of the series (hil-monitor's too).
  std::int64_t first_truth_ns_ = 0;
  /// Lockstep: the time of the ground truth awaited, that one once in, one of that time out of
  /// range (and why), and bad ones of other times (counted).
  std::int64_t awaited_truth_ns_ = -1;
  std::optional<hil_GroundTruth> awaited_truth_;
  bool bad_truth_ = false;
  std::string bad_truth_why_;
  std::uint64_t malformed_truth_ = 0;
  std::map<std::uint64_t, hil_MissionAck> acks_;
  static constexpr std::size_t kMaxAlarms = 10000;      ///< kept for the report; the rest are counted by hil-monitor
  static constexpr std::size_t kMaxFaultEvents = 1000;  ///< two per fault of the plan (at most 64)
  std::vector<hil_FaultEvent> fault_events_;
  std::vector<hil_Alarm> alarms_;
  std::map<std::string, hil_NodeHealth> last_health_;
  static constexpr std::size_t kMaxActedOn = 1000;  ///< answers kept for the summary (all are counted)
  Json acted_on_ = Json::array();
  std::uint64_t acks_seen_ = 0;
  static constexpr std::uint32_t kAlarmLockstepStuck = 90;  ///< a node's lockstep watchdog (docs/icd.md, "Alarms")
  std::map<std::string, std::string> stuck_;                ///< per node: its watchdog alarm's text
  Json commands_log_ = Json::array();
  std::vector<std::pair<std::int64_t, config::MissionStep>> commands_;  ///< sent: sample time (ns), the step
  std::string security_dir_;                                            ///< dds.security, absolute ("" : off)
  std::map<std::string, std::string> secured_profiles_;                 ///< file -> Cyclone XML of each role's identity
  std::int64_t start_wall_ns_ = 0;                                      ///< the run's wall-clock start, ns since 1970
  std::int64_t start_mono_ns_ = 0;  ///< CLOCK_MONOTONIC when start_wall_ns_ was read
  /// The wall-clock time of rig time 0: the start in lockstep (simulated time starts at 0); in
  /// real time, where rig time is CLOCK_MONOTONIC, the wall-clock time of its 0. can.log's
  /// stamps are rig time plus this, and the recording's CAN channel takes it off again.
  std::int64_t Time0WallNs() const { return lockstep_mode_ ? start_wall_ns_ : start_wall_ns_ - start_mono_ns_; }
  std::uint64_t command_id_ = 0;
  std::vector<std::string> failures_;
  bool death_seen_ = false, config_error_ = false, progress_tty_ = false;
  bool started_ = false;                ///< every node reported ready
  bool refused_configuration_ = false;  ///< a node exited with code 2 before that
  double sim_time_s_ = 0.0, wall_s_ = 0.0;
  nanoseconds last_progress_{0};           ///< on mono_: the last progress line
  time::Stopwatch progress_watch_{mono_};  ///< wall time since the run began, for the rate
};

void InstallRigSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnRigSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

}  // namespace

int RunScenarioCommand(const RunArgs& a) {
  InstallRigSignals();
  try {
    // First of all, before any input is read: an earlier run's results leave the folder, so
    // that whatever happens next (a configuration error, a kill) it never shows them as this
    // run's.
    try {
      PrepareOutputFolder(a.out_dir, RunOutputFiles(), /*logs=*/true);
    } catch (const OutputError& e) {
      throw RunError(std::string("--out: ") + e.what(), 2);
    }
    Run r(a);
    return r.Execute();
  } catch (const RunError& e) {
    std::fprintf(stderr, "hil-rig: %s\n", e.what());
    return e.exit_code;
  }
}

}  // namespace hil::rig
