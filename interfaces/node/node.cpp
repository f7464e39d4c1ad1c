#include "interfaces/node/node.hpp"

#include "config/params_loader.hpp"
#include "interfaces/node/build_info.hpp"

#include <pthread.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace hil::node {
namespace {
std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) { g_stop.store(true); }
}  // namespace

CLI::Validator NumberIn(double lo, double hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& s) -> std::string {
        double v = 0;
        std::size_t used = 0;
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != s.size()) return "value '" + s + "' is not a number; expected " + what;
        if (!(v >= lo && v <= hi)) return "value '" + s + "' is out of range; expected " + what;
        return {};
      },
      what);
}

CLI::Validator OneOf(const std::vector<std::string>& choices, bool ignore_case) {
  std::string list = "{";
  for (std::size_t i = 0; i < choices.size(); ++i) list += (i ? ", " : "") + choices[i];
  list += "}";
  const auto lower = [](std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
  };
  return CLI::Validator(
      [choices, ignore_case, list, lower](std::string& s) -> std::string {
        for (const std::string& c : choices) {
          if (s == c || (ignore_case && lower(s) == lower(c))) {
            s = c;
            return {};
          }
        }
        return "value '" + s + "' is not one of " + list;
      },
      list);
}

const char* ModeName(Mode m) { return m == Mode::kLockstep ? "lockstep" : "realtime"; }

std::string VersionLine(const std::string& binary) {
  return binary + " " + build::Version() + " (" + build::Commit() + ")";
}

void AddCommonOptions(CLI::App& app, NodeOptions& o, const std::string& default_name, bool uses_can) {
  o.name = default_name;
  app.set_version_flag("--version", VersionLine(app.get_name().empty() ? default_name : app.get_name()),
                       "print the binary's name, version and commit, and exit");
  app.set_config("--config", "", "TOML file of these options (long names as keys); flags win");
  app.add_option("--name", o.name, "node name (health key, lockstep participant)")->capture_default_str();
  app.add_option_function<std::string>(
         "--mode", [&o](const std::string& m) { o.mode = m == "lockstep" ? Mode::kLockstep : Mode::kRealTime; },
         "realtime or lockstep")
      ->transform(OneOf({"realtime", "lockstep"}, true))
      ->default_str("realtime");
  app.add_option("--domain", o.dds.domain_id, "DDS domain id")
      ->check(CLI::Range(0, dds::kMaxDomainId))
      ->capture_default_str();
  app.add_option("--dds-profile", o.dds.profile, "Cyclone configuration: loopback, multihost or an XML file")
      ->capture_default_str();
  if (uses_can) app.add_option("--can", o.can_uri, "CAN transport URI (virtual://, udp://, socketcan://)")->required();
  app.add_option("--params", o.params_path, "parameter file (default: the built-in params.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn or error")
      ->check(OneOf({"trace", "debug", "info", "warn", "error"}))
      ->capture_default_str();
  app.add_option("--rt-priority", o.rt_priority,
                 "real-time mode: SCHED_FIFO priority and mlockall (0: ask for neither)")
      ->check(CLI::Range(0, 99))
      ->capture_default_str();
  app.add_option("--watchdog", o.watchdog_s, "lockstep: seconds a wait may take before the stuck node is reported")
      ->check(NumberIn(0.1, 3600.0, "seconds in [0.1, 3600]"))
      ->capture_default_str();
  app.add_option("--health-period", o.health_period_s, "seconds between NodeHealth samples")
      ->check(NumberIn(0.01, 60.0, "seconds in [0.01, 60]"))
      ->capture_default_str();
}

void ValidateCommonOptions(const NodeOptions& o) {
  try {
    dds::ValidateDdsConfig(o.dds);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(e.what());
  }
}

NodeConfig StartNode(const NodeOptions& o, const std::string& scenario_path) {
  ValidateCommonOptions(o);
  SetUpLogging(o);
  EnterRealTime(o);
  InstallStopHandlers();
  NodeConfig c;
  c.params = o.params_path.empty() ? config::DefaultParams() : config::LoadParams(o.params_path);
  c.scenario = config::LoadScenarioOrDefault(scenario_path, config::DefaultCriteria(c.params));
  return c;
}

void StartRealTimeLoop(const NodeOptions& o, dds::WriterThread& writer, dds::ReaderThread* reader) {
  StartWriterThread(writer, o);
  if (reader != nullptr) StartReaderThread(*reader, o);
  RaiseToLoopPriority();
}

void LimitThreadStacks(const NodeOptions& o) {
  // With mlockall (real time) every page of every thread's stack is resident: glibc's 8 MiB
  // default would make a node with eight threads 64 MiB. 512 KiB is plenty for Cyclone's
  // threads and ours.
  if (o.rt_priority <= 0) return;
  pthread_attr_t a;
  if (pthread_attr_init(&a) != 0) return;
  if (pthread_attr_setstacksize(&a, 512 * 1024) == 0) pthread_setattr_default_np(&a);
  pthread_attr_destroy(&a);
}

void SetUpLogging(const NodeOptions& o) {
  LimitThreadStacks(o);
  auto logger = spdlog::stderr_color_mt(o.name);
  logger->set_pattern("%H:%M:%S.%e [%n] [%l] %v");
  logger->set_level(spdlog::level::from_str(o.log_level));
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

namespace {
time::RealTimeResult g_rt;
int g_loop_priority = 0;  ///< the loop's SCHED_FIFO priority once EnterRealTime obtained it
}  // namespace

void EnterRealTime(const NodeOptions& o) {
  if (o.mode != Mode::kRealTime || o.rt_priority <= 0) return;
  // The process (so every thread created from here on: DDS, the writer) one below the loop;
  // the loop and its CAN receive thread raise themselves (RaiseToLoopPriority), so that a busy
  // helper thread of the same node cannot hold the loop's wake-up back.
  const int helpers = std::max(1, o.rt_priority - 1);
  g_rt = time::EnableRealTime(helpers);
  if (g_rt.fifo) g_loop_priority = o.rt_priority;
  if (!g_rt.fifo)
    spdlog::warn("SCHED_FIFO priority {} refused ({}): running without a real-time priority", helpers,
                 std::strerror(g_rt.fifo_errno));
  else
    spdlog::info("SCHED_FIFO priority {} for the loop and its CAN receive thread, {} for the other threads",
                 o.rt_priority, helpers);
  if (!g_rt.locked) spdlog::warn("mlockall refused ({}): memory may page", std::strerror(g_rt.lock_errno));
}

void RaiseToLoopPriority() {
  if (g_loop_priority <= 0) return;
  sched_param sp{};
  sp.sched_priority = g_loop_priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); rc != 0)
    spdlog::warn("SCHED_FIFO priority {} for the loop refused ({})", g_loop_priority, std::strerror(rc));
}

time::RealTimeResult RealTimeStatus() { return g_rt; }

namespace {
// A DDS helper thread one priority below the loop (SCHED_OTHER without SCHED_FIFO); logs which.
template <typename Thread>
void StartHelper(Thread& thread, const NodeOptions& o, const char* what) {
  const int priority = g_rt.fifo ? std::max(1, o.rt_priority - 1) : 0;
  thread.Start(priority);
  if (!thread.sched_error().empty())
    spdlog::warn("DDS {} thread: scheduling policy refused ({}): it runs with the loop's", what, thread.sched_error());
  else if (priority > 0) spdlog::info("DDS {} thread, SCHED_FIFO priority {} (the loop's minus one)", what, priority);
  else spdlog::info("DDS {} thread (SCHED_OTHER)", what);
}
}  // namespace

void StartWriterThread(dds::WriterThread& thread, const NodeOptions& o) { StartHelper(thread, o, "writer"); }
void StartReaderThread(dds::ReaderThread& thread, const NodeOptions& o) { StartHelper(thread, o, "reader"); }

void InstallStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool StopRequested() { return g_stop.load(std::memory_order_relaxed); }
void RequestStop() { g_stop.store(true); }

std::uint64_t ResidentBytes() {
  std::ifstream f("/proc/self/statm");
  std::uint64_t size = 0, resident = 0;
  if (!(f >> size >> resident)) return 0;
  return resident * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

int RunMain(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), e.what());
    return 2;
  }
  try {
    return body();
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s: %s\n", app.get_name().c_str(), e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: fatal: %s\n", app.get_name().c_str(), e.what());
    return 1;
  }
}

}  // namespace hil::node
