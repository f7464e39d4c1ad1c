// A child process of hil-rig, owned: started with fork/exec into its own process group with
// PR_SET_PDEATHSIG(SIGKILL), so that it dies with hil-rig even when hil-rig is killed; its
// standard output and error go to a log file. The destructor stops it (SIGTERM, then SIGKILL)
// and reaps it: no child outlives its ChildProcess.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace hil::rig {

/// How a child ended.
struct ExitStatus {
  bool exited = false;  ///< exited normally with `code`
  int code = 0;
  bool signaled = false;  ///< killed by `signal`
  int signal = 0;
  /// "exit code 1", "killed by signal 9 (Killed)".
  std::string ToString() const;
};

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with argv; output appended to log_path. With `cpus`, the child is
  /// pinned to those CPUs before exec (they must be CPUs this process may run on: see
  /// UsableCpus); with `batch`, it runs under SCHED_BATCH (inherited by its threads). Of this
  /// process's descriptors only `pass_fds` reach the child (under the same numbers); every other
  /// one is closed on exec. Throws std::runtime_error (naming the program) if it cannot be started.
  ChildProcess(std::vector<std::string> argv, const std::string& log_path, const std::vector<int>& cpus = {},
               bool batch = false, const std::vector<int>& pass_fds = {});
  ~ChildProcess();
  ChildProcess(ChildProcess&& o) noexcept;
  ChildProcess& operator=(ChildProcess&&) = delete;
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Non-blocking: the exit status once the child has ended (reaped).
  std::optional<ExitStatus> Poll();
  /// SIGTERM, wait up to `grace`, then SIGKILL; returns the exit status.
  ExitStatus Stop(std::chrono::milliseconds grace);
  /// Sends a signal to the child's process group.
  void Signal(int sig);
  pid_t pid() const { return pid_; }
  bool running() const { return pid_ > 0 && !status_; }
  /// Peak resident memory (VmHWM) while it runs, bytes; 0 if unknown.
  std::uint64_t PeakResidentBytes() const;
  const std::vector<std::string>& argv() const { return argv_; }

 private:
  std::vector<std::string> argv_;
  pid_t pid_ = -1;
  std::optional<ExitStatus> status_;
};

/// Those of `wanted` that this process may run on (sched_getaffinity), in the given order.
std::vector<int> UsableCpus(const std::vector<int>& wanted);

/// The directory of the running executable (/proc/self/exe).
std::string ExecutableDir();
/// Resolves a program name: a path with '/' as is; else next to hil-rig, in ../bin, then PATH.
/// Empty if not found.
std::string FindProgram(const std::string& name);

}  // namespace hil::rig
