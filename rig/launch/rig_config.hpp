// The rig configuration file (rig/rig.yaml is the built-in one; docs/operating.md): for each role
// the executable and its arguments, whether it is external or takes part in lockstep, and how
// the nodes meet (DDS profile, CAN transport).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace hil::rig {

/// One role of the rig (simulator, master, speed_controller, monitor).
struct RoleConfig {
  std::string role;               ///< the key under `roles`
  std::string name;               ///< node name (its NodeHealth key); default "hil-<role>"
  std::string exec;               ///< executable: a path, or a name looked up next to hil-rig, then in PATH
  std::vector<std::string> args;  ///< with {placeholders}
  /// Real-time runs only: appended to args (e.g. [--rt-priority, "80"]: SCHED_FIFO where the
  /// host allows it; a node that is refused says so and runs on without).
  std::vector<std::string> realtime_args;
  std::vector<std::string> wrap;  ///< prefix command (e.g. [ip, netns, exec, hostA])
  /// Lockstep runs only: CPUs the process is pinned to (sched_setaffinity before exec); empty:
  /// not pinned. CPUs this host does not offer are left out at start; if none is left, the role
  /// is not pinned. Real-time runs are never pinned (docs/operating.md, "The rig file").
  std::vector<int> lockstep_cpus;
  /// Lockstep runs only: start the process under SCHED_BATCH (key `lockstep_sched: batch`;
  /// default `normal`, SCHED_OTHER). A woken batch thread does not preempt the running one, so
  /// a node that hands a step to another on its core finishes its turn and blocks before the
  /// other runs: one context switch per hand-off instead of two or three (docs/operating.md,
  /// "The rig file"). Real-time runs never change the policy.
  bool lockstep_batch = false;
  bool external = false;  ///< already running elsewhere: not started, waited for
  bool lockstep = true;   ///< takes part in lockstep
};

/// How the CAN side is wired.
struct CanConfig {
  std::string kind = "udp";     ///< "udp" (the rig allocates a loopback UDP pair) or "uri"
  std::string simulator_uri;    ///< kind "uri": the simulator's side
  std::string controllers_uri;  ///< kind "uri": the speed controller's side
};

struct RigConfig {
  std::string dds_profile = "loopback";
  /// dds.security: a PKI directory (`hil-rig pki init`); empty: DDS Security off. Every node then
  /// gets a profile with its own identity's <Security> section (docs/operating.md, "DDS Security").
  std::string dds_security;
  CanConfig can;
  double truth_period_s = 0.1;  ///< the simulator's ground-truth period (lockstep cadence of rig and monitor)
  double ready_timeout_s = 30.0;
  double stop_timeout_s = 5.0;
  std::vector<RoleConfig> roles;  ///< in start order: simulator first
  /// roles.faultbox, optional: hil-faultbox on the CAN wire, started only for a scenario with
  /// CAN faults (docs/operating.md, "The fault box"); it takes no part in lockstep's steps.
  std::optional<RoleConfig> faultbox;
  std::string source;
};

/// True if `s` can name a node: 1..63 of [A-Za-z0-9_.-], not starting with '.'. The name is
/// also its log file's name under --out, so it can hold no '/' and cannot be "." or "..".
bool IsNodeName(std::string_view s);
/// The form IsNodeName accepts, for messages.
inline constexpr const char* kNodeNameForm = "1..63 of letters, digits, '_', '-' and '.', not starting with '.'";

/// The keys a role of the rig file may have (roles.X.KEY), as the parser accepts them.
const std::vector<std::string>& RoleKeys();

/// Parses a rig configuration (strict: unknown keys and roles are errors, naming file and key).
RigConfig ParseRigConfig(const std::string& yaml_text, const std::string& source_name);
/// Reads one.
RigConfig LoadRigConfig(const std::string& path);
/// The built-in rig/rig.yaml.
RigConfig DefaultRigConfig();

/// The role of that key, or nullptr.
const RoleConfig* FindRole(const RigConfig& c, const std::string& role);

/// Moves every role's lockstep_cpus to the `slot`-th copy of the rig's CPU set: each CPU plus
/// slot x the set's width (highest minus lowest CPU of all roles, plus one). `hil-rig test`
/// gives each of its concurrent runs its own slot, so that on a host with more cores than one
/// run pins, parallel runs do not share the same cores. Slot 0, or no pinning: unchanged.
void ShiftLockstepCpus(RigConfig& c, int slot);

}  // namespace hil::rig
