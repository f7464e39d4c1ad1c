// The operator panel's WebSocket protocol (docs/icd.md, part 3 "Panel WebSocket"): what a
// browser may send to hil-monitor and how it is checked, and the JSON the monitor sends back.
// Pure: no I/O, no clock; the monitor node and the tests call it with text and samples.
//
// Every client message is one JSON object with a "type": "auth", "command" or "ack_alarm".
// ParseClientMessage checks every field (type, kind, finite numbers inside the panel's limits,
// bounded strings) and names what is wrong, so that the server refuses with a reason the panel
// shows and nothing malformed reaches hil-master.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

#include "hil.h"

namespace hil::web {

/// What an operator may start from the panel (params.yaml `panel`, whose defaults, Section II.E's,
/// are repeated here for tests). hil-master checks its own, wider limits again.
struct PanelLimits {
  double min_depth_m = 40.0;
  double max_depth_m = 100.0;
  double min_speed_m_per_min = 1.5;
  double max_speed_m_per_min = 2.5;
};

/// The operator commands of the panel, as on the wire (hil/mission_command's CommandKind).
enum class PanelCommandKind : std::uint8_t { kStart, kHold, kResume, kAbort, kEmergencyStop };

/// "start", "hold", "resume", "abort", "emergency_stop".
const char* PanelCommandKindName(PanelCommandKind k);
/// The IDL's CommandKind of a panel command.
hil_CommandKind ToIdl(PanelCommandKind k);

/// `{"type":"auth","token":...}`.
struct AuthRequest {
  std::string token;
};
/// `{"type":"command","request_id":...,"kind":...}`, checked against PanelLimits.
struct PanelCommand {
  std::string request_id;
  PanelCommandKind kind = PanelCommandKind::kHold;
  double target_depth_m = 0.0;   ///< start only
  double speed_m_per_min = 0.0;  ///< start only
};
/// `{"type":"ack_alarm","id":N}`.
struct AlarmAcknowledgement {
  std::string request_id;
  std::uint64_t alarm_id = 0;
};
/// One checked client message.
using ClientMessage = std::variant<AuthRequest, PanelCommand, AlarmAcknowledgement>;

/// The outcome of ParseClientMessage: a message, or why not (with the request id, when one
/// could be read, so that the refusal reaches the right line of the panel).
struct ParseResult {
  std::optional<ClientMessage> message;
  std::string error;       ///< empty when `message` is set
  std::string request_id;  ///< as sent, if it was a string of at most kMaxRequestId bytes (valid UTF-8: it was parsed)
  std::string type;        ///< the "type" sent, if it was a known one
  std::string kind;        ///< a command's "kind" as sent, through EchoText (at most kMaxEchoBytes), for the log
};

inline constexpr std::size_t kMaxRequestId = 32;         ///< bytes of a request_id
inline constexpr std::size_t kMaxTokenLength = 128;      ///< bytes of a token
inline constexpr std::size_t kMaxMessageBytes = 4096;    ///< a client message larger than this is refused
inline constexpr std::size_t kMaxEchoBytes = 32;         ///< bytes of client text quoted back (a type, a kind, a value)
inline constexpr std::size_t kMaxErrorDetailBytes = 96;  ///< bytes of an internal error's text in a refusal

/// `text` made safe to quote back: cut to at most `max_bytes` bytes at a character boundary,
/// each byte that is not part of a valid UTF-8 character and each control character replaced
/// by U+FFFD.
std::string EchoText(std::string_view text, std::size_t max_bytes = kMaxEchoBytes);

/// Parses and checks one client message (docs/icd.md lists every rule). Never throws: whatever
/// `text` holds, the result is a message or an error; every text in the result is valid UTF-8
/// (quotes of the client's text go through EchoText).
ParseResult ParseClientMessage(std::string_view text, const PanelLimits& limits);

// The reply builders below take any bytes: a string that is not UTF-8 has its bad bytes
// replaced by U+FFFD, so that they never throw (hil-monitor's loop calls them with fields of
// ParseResult and with hil-master's reasons).

/// `{"type":"command_result",...}`: the panel's or the master's answer to a command.
std::string CommandResultJson(std::string_view request_id, std::uint64_t command_id, bool accepted,
                              std::string_view stage, std::string_view reason);
/// `{"type":"error","reason":...}`: a message that could not be understood.
std::string ErrorJson(std::string_view reason);
/// `{"type":"auth_result","ok":...,"reason":...}`.
std::string AuthResultJson(bool ok, std::string_view reason);
/// `{"type":"ack_result","request_id":...,"id":...,"ok":...,"reason":...}`: the answer to ack_alarm.
std::string AckResultJson(std::string_view request_id, std::uint64_t alarm_id, bool ok, std::string_view reason);

/// "idle", "ready", "diving", ... of the IDL's MissionState ("unknown" out of range).
const char* MissionStateText(hil_MissionState s);
/// "idle", "accelerating", ... of the IDL's DivePhase.
const char* DivePhaseText(hil_DivePhase p);
/// "info", "warning", "error", "critical".
const char* SeverityText(hil_Severity s);
/// "simulator", "master", ... of the IDL's NodeRole.
const char* RoleText(hil_NodeRole r);
/// "starting", "running", ... of the IDL's NodeState.
const char* NodeStateText(hil_NodeState s);

/// Layer 2's synchronization error as shown: the largest minus the smallest measured speed of
/// the four winches from `first` (0: tension, 4: mooring), m/min. The panel and the report's
/// series both use it.
double SyncErrorMPerMin(const hil_WinchStates& s, int first);

/// One node as the monitor last saw it.
struct NodeView {
  const hil_NodeHealth* health = nullptr;
  bool alive = false;
};

/// What the live view shows at one instant; a null pointer is "not received yet".
struct SnapshotInput {
  double t_s = 0.0;  ///< rig time: simulated in lockstep, since the first ground truth in real time
  const hil_MissionStatus* status = nullptr;
  const hil_SensorReadings* sensors = nullptr;
  const hil_WinchSpeedInstructions* instructions = nullptr;
  const hil_WinchStates* states = nullptr;
  std::optional<double> can_bus_load_pct;
  std::uint64_t samples_received = 0;
  std::uint64_t samples_dropped = 0;  ///< gaps in the seq of the streams the monitor takes
  std::uint64_t updates_dropped = 0;  ///< messages not sent to a client too slow to take them
  std::size_t clients = 0;
};

/// `{"type":"snapshot",...}` of the live view; `nodes` is filled by AddNode.
class SnapshotBuilder {
 public:
  /// Starts a snapshot from the samples in `in`.
  explicit SnapshotBuilder(const SnapshotInput& in);
  /// Adds one node's health row.
  void AddNode(const NodeView& n);
  /// The snapshot as text (a node name that is not UTF-8 has its bad bytes replaced by U+FFFD).
  std::string Dump() const;

 private:
  nlohmann::json j_;
};

/// The alarm list of the monitoring center: every alarm seen on hil/alarm (the last
/// kMaxAlarms), each with an id and whether, and by whom, it was acknowledged.
class AlarmList {
 public:
  static constexpr std::size_t kMaxAlarms = 200;
  /// Adds an alarm; returns its id (1, 2, ...).
  std::uint64_t Add(const hil_Alarm& a);
  /// Marks alarm `id` acknowledged by `who`; false if there is no such alarm or it already was.
  bool Acknowledge(std::uint64_t id, std::string_view who);
  /// `{"type":"alarms","alarms":[...]}`, oldest first; times in s since `t0_ns` (the panel's origin);
  /// a source or text that is not UTF-8 has its bad bytes replaced by U+FFFD.
  std::string Json(std::int64_t t0_ns = 0) const;
  std::size_t size() const { return alarms_.size(); }
  /// How many are not acknowledged.
  std::size_t unacknowledged() const;

 private:
  struct Entry {
    std::uint64_t id;
    hil_Alarm alarm;
    bool acknowledged;
    std::string by;
  };
  std::deque<Entry> alarms_;
  std::uint64_t next_id_ = 1;
};

/// The faults of the run as hil/fault_event announced them: each fault's kind, target and when it
/// began and ended (the first kMaxFaults).
class FaultList {
 public:
  static constexpr std::size_t kMaxFaults = 64;
  /// A fault event: a fault began (`active`) or ended.
  void Add(const hil_FaultEvent& e);
  /// `{"type":"faults","faults":[{"index","kind","target","began_s","ended_s"},...]}` in plan
  /// order; times in s since `t0_ns` (null: not yet); kind and target not UTF-8 have their bad
  /// bytes replaced by U+FFFD.
  std::string Json(std::int64_t t0_ns = 0) const;
  std::size_t size() const { return faults_.size(); }

 private:
  struct Entry {
    std::uint32_t index;
    std::string kind, target;
    std::int64_t began_ns = -1, ended_ns = -1;
  };
  std::vector<Entry> faults_;
};

/// The command log: every command from the panel, with its outcome (the last kMaxCommands).
class CommandLog {
 public:
  static constexpr std::size_t kMaxCommands = 50;
  /// A command sent to hil-master (outcome "pending", stage "master").
  void AddSent(std::uint64_t command_id, std::string_view issuer, const PanelCommand& c);
  /// A command the panel refused (command_id 0): `kind` as sent, maybe not a kind at all.
  void AddRefused(std::string_view issuer, std::string_view kind, std::string_view reason);
  /// The master's answer to `command_id`; false if the command is not in the log.
  bool Resolve(std::uint64_t command_id, bool accepted, std::string_view reason);
  /// `{"type":"commands","commands":[...]}`, oldest first (bytes that are not UTF-8: U+FFFD).
  std::string Json() const;

 private:
  std::deque<nlohmann::json> entries_;
};

}  // namespace hil::web
