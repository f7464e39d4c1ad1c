// What every node shell shares: the common command line (`--config`, `--name`, `--mode`, DDS and
// CAN selection, `--params`, logging), SIGINT/SIGTERM handling, the exit-code convention and the
// process's resident memory. Nothing here knows the platform.
//
// Exit codes of every node: 0 clean stop, 1 runtime failure, 2 bad configuration or command
// line (one line naming the file or flag, the value and what was expected), 3 lockstep watchdog
// (a participant stuck: the message names it), 4 an output file (recording, series, CAN log)
// could not be written (an alarm and the log name the file and the reason).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "config/config_error.hpp"
#include "config/params.hpp"
#include "config/scenario.hpp"
#include "interfaces/dds/config.hpp"
#include "interfaces/dds/reader_thread.hpp"
#include "interfaces/dds/writer_thread.hpp"
#include "interfaces/time/loop_stats.hpp"

namespace CLI {
class App;
class Validator;
}  // namespace CLI

namespace hil::node {

/// The exit codes above.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitConfiguration = 2;
inline constexpr int kExitWatchdog = 3;
inline constexpr int kExitOutputError = 4;

/// How a node keeps time (docs/operating.md).
enum class Mode : std::uint8_t {
  kRealTime,  ///< CLOCK_MONOTONIC, absolute-deadline loops
  kLockstep,  ///< simulated time, advanced by hil-simulator's ticks
};

/// "realtime" / "lockstep".
const char* ModeName(Mode m);

/// The options every node takes.
struct NodeOptions {
  std::string name;  ///< node name (NodeHealth key, lockstep participant name)
  Mode mode = Mode::kRealTime;
  dds::DdsConfig dds;              ///< --domain, --dds-profile
  std::string can_uri;             ///< --can (roles that use CAN)
  std::string params_path;         ///< --params: a params.yaml; empty = the built-in defaults
  std::string log_level = "info";  ///< trace, debug, info, warn, error
  int rt_priority = 0;             ///< --rt-priority: SCHED_FIFO priority, 0 = none asked
  double watchdog_s = 10.0;        ///< lockstep: wall-clock seconds before a stuck wait is reported
  double health_period_s = 1.0;    ///< NodeHealth period (wall clock in real time, simulated in lockstep)
};

/// How long a lockstep participant (every node but the time master) waits in one step before
/// its own watchdog ends it: three times --watchdog, so that the time master's watchdog, which
/// names the participant it is waiting for, fires first; this one is the backstop for a time
/// master that is itself stuck.
inline std::chrono::nanoseconds ParticipantWatchdog(const NodeOptions& o) {
  return std::chrono::nanoseconds(static_cast<std::int64_t>(3.0 * o.watchdog_s * 1e9));
}

/// "<binary> <version> (<commit>)", what `--version` prints (build_info.hpp).
std::string VersionLine(const std::string& binary);

/// Adds the common options to `app` (with `default_name` as --name's default), including
/// `--config FILE`: a TOML file whose keys are these long option names (the command line wins),
/// and `--version`, which prints VersionLine(the app's name, else `default_name`) and exits 0.
void AddCommonOptions(CLI::App& app, NodeOptions& o, const std::string& default_name, bool uses_can);

/// A CLI11 check that an option's value is a number in [lo, hi]; its message names the value
/// and `what` ("seconds in [0.1, 3600]"). CLI::Range lets "nan" through (every comparison with
/// NaN is false); this refuses NaN and the infinities.
CLI::Validator NumberIn(double lo, double hi, const std::string& what);

/// A CLI11 check that an option's value is one of `choices`; with `ignore_case` any case is
/// taken and the value becomes the choice as spelled here (use it with ->transform). --help
/// shows the choices as "{a, b, c}" (CLI::IsMember's text is "{a,b,c}", and its text for a map
/// or an enumeration is unreadable); the error names the value and the choices.
CLI::Validator OneOf(const std::vector<std::string>& choices, bool ignore_case = false);

/// Validates what CLI11 cannot (DDS domain and profile); throws std::invalid_argument naming
/// the flag, the value and the expected form.
void ValidateCommonOptions(const NodeOptions& o);

/// Sets up spdlog: "<time> [<name>] [<level>] message" on stderr.
void SetUpLogging(const NodeOptions& o);

/// Real time with --rt-priority P: mlockall, and SCHED_FIFO at P - 1 for the whole process
/// before any thread exists (DDS, CAN receive, the writer), so that every thread inherits it;
/// the loop and its CAN receive thread raise themselves to P (RaiseToLoopPriority). A refusal
/// is a logged warning and the run goes on. Call after SetUpLogging, before building the node.
void EnterRealTime(const NodeOptions& o);
/// Real time with SCHED_FIFO obtained: puts the calling thread at the loop's priority P (the
/// node's loop, at the start of its run; the CAN receive thread). Otherwise does nothing.
void RaiseToLoopPriority();
/// What EnterRealTime obtained (all false if it was not asked for).
time::RealTimeResult RealTimeStatus();

/// What a node starts from: the parameters of --params (the built-in ones without) and a
/// scenario (the built-in default without a path) judged by Section II.E's criteria from those
/// parameters unless it says otherwise.
struct NodeConfig {
  config::Params params;
  config::Scenario scenario;
};

/// The start of every node's main, in this order: the common options checked, logging set up,
/// real time entered (EnterRealTime), the stop handlers installed, the parameters and the
/// scenario of `scenario_path` loaded. A bad option or file throws config::ConfigError.
NodeConfig StartNode(const NodeOptions& o, const std::string& scenario_path = "");

/// Real time: starts the node's writer thread and, if it has one, its reader thread
/// (StartWriterThread, StartReaderThread), then raises the calling thread, the loop, to the
/// loop's priority (RaiseToLoopPriority).
void StartRealTimeLoop(const NodeOptions& o, dds::WriterThread& writer, dds::ReaderThread* reader);

/// Starts a real-time node's DDS writer thread (dds/writer_thread.hpp) one SCHED_FIFO priority
/// below the loop (with the DDS threads) when EnterRealTime obtained SCHED_FIFO, else at
/// SCHED_OTHER; logs which.
void StartWriterThread(dds::WriterThread& thread, const NodeOptions& o);
/// Starts a real-time node's DDS reader thread (dds/reader_thread.hpp) at the same priority as
/// its writer thread; logs which.
void StartReaderThread(dds::ReaderThread& thread, const NodeOptions& o);

/// Installs SIGINT/SIGTERM handlers that set StopRequested(); SIGPIPE is ignored.
void InstallStopHandlers();
/// True once SIGINT or SIGTERM has arrived.
bool StopRequested();
/// Requests a stop from code (tests, fatal conditions).
void RequestStop();

/// Resident set size of this process, bytes (from /proc/self/statm); 0 if unknown.
std::uint64_t ResidentBytes();

/// Runs a node's main: parses `argv` with `app`, turns configuration errors into exit code 2
/// with one line on stderr, other exceptions into exit code 1, and returns `body()`'s code.
int RunMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body);

}  // namespace hil::node
