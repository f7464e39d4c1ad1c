#include "rig/launch/process.hpp"

#include <fcntl.h>
#include <linux/close_range.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include "interfaces/time/deadline.hpp"

namespace hil::rig {

std::string ExitStatus::ToString() const {
  if (exited) return "exit code " + std::to_string(code);
  if (signaled) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
  return "still running";
}

namespace {
ExitStatus Decode(int st) {
  ExitStatus e;
  if (WIFEXITED(st)) {
    e.exited = true;
    e.code = WEXITSTATUS(st);
  } else if (WIFSIGNALED(st)) {
    e.signaled = true;
    e.signal = WTERMSIG(st);
  }
  return e;
}

bool IsExecutable(const std::string& p) {
  struct stat s {};
  return ::stat(p.c_str(), &s) == 0 && S_ISREG(s.st_mode) && ::access(p.c_str(), X_OK) == 0;
}
}  // namespace

ChildProcess::ChildProcess(std::vector<std::string> argv, const std::string& log_path, const std::vector<int>& cpus,
                           bool batch, const std::vector<int>& pass_fds)
    : argv_(std::move(argv)) {
  if (argv_.empty()) throw std::runtime_error("no program to start");
  cpu_set_t cpu_set;
  CPU_ZERO(&cpu_set);
  for (const int c : cpus)
    if (c >= 0 && c < CPU_SETSIZE) CPU_SET(c, &cpu_set);
  const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) throw std::runtime_error("cannot open " + log_path + ": " + std::strerror(errno));
  std::vector<char*> args;
  for (std::string& a : argv_) args.push_back(a.data());
  args.push_back(nullptr);
  int err_pipe[2];
  if (::pipe2(err_pipe, O_CLOEXEC) != 0) {
    ::close(log);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(log);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    // Child: its own process group, killed when hil-rig goes, output to the log.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, STDIN_FILENO);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    ::signal(SIGPIPE, SIG_DFL);
    // hil-rig's own descriptors (its DDS sockets above all) must not leak into the node: close
    // them on exec (the error pipe is close-on-exec already).
    ::close_range(3, ~0U, CLOSE_RANGE_CLOEXEC);
    for (const int fd : pass_fds)
      if (fd > STDERR_FILENO) ::fcntl(fd, F_SETFD, 0);  // these reach the program
    if (!cpus.empty() && ::sched_setaffinity(0, sizeof cpu_set, &cpu_set) != 0) {
      const int e = errno;
      (void)!::write(err_pipe[1], &e, sizeof e);
      ::_exit(127);
    }
    const sched_param no_priority{};  // SCHED_BATCH takes priority 0
    if (batch && ::sched_setscheduler(0, SCHED_BATCH, &no_priority) != 0) {
      const int e = errno;
      (void)!::write(err_pipe[1], &e, sizeof e);
      ::_exit(127);
    }
    ::execv(args[0], args.data());
    const int e = errno;
    (void)!::write(err_pipe[1], &e, sizeof e);
    ::_exit(127);
  }
  ::setpgid(pid_, pid_);
  ::close(log);
  ::close(err_pipe[1]);
  int e = 0;
  const ssize_t r = ::read(err_pipe[0], &e, sizeof e);
  ::close(err_pipe[0]);
  if (r == sizeof e) {
    ::waitpid(pid_, nullptr, 0);
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv_[0] + ": " + std::strerror(e));
  }
}

ChildProcess::ChildProcess(ChildProcess&& o) noexcept
    : argv_(std::move(o.argv_)), pid_(std::exchange(o.pid_, -1)), status_(o.status_) {}

ChildProcess::~ChildProcess() {
  if (running()) Stop(std::chrono::milliseconds(2000));
}

std::optional<ExitStatus> ChildProcess::Poll() {
  if (status_ || pid_ <= 0) return status_;
  int st = 0;
  const pid_t r = ::waitpid(pid_, &st, WNOHANG);
  if (r == pid_) status_ = Decode(st);
  return status_;
}

void ChildProcess::Signal(int sig) {
  if (running()) ::kill(-pid_, sig);
}

ExitStatus ChildProcess::Stop(std::chrono::milliseconds grace) {
  if (Poll()) return *status_;
  if (pid_ <= 0) return ExitStatus{};
  ::kill(-pid_, SIGTERM);
  const time::Deadline deadline(grace);
  while (!Poll() && !deadline.Expired())
    std::this_thread::sleep_for(std::chrono::milliseconds(10));  // polling a child's exit: no event to wait on
  if (!status_) {
    ::kill(-pid_, SIGKILL);
    int st = 0;
    ::waitpid(pid_, &st, 0);
    status_ = Decode(st);
  }
  return *status_;
}

std::uint64_t ChildProcess::PeakResidentBytes() const {
  if (pid_ <= 0) return 0;
  std::ifstream f("/proc/" + std::to_string(pid_) + "/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) {
      std::istringstream in(line.substr(6));
      std::uint64_t kb = 0;
      in >> kb;
      return kb * 1024;
    }
  return 0;
}

std::vector<int> UsableCpus(const std::vector<int>& wanted) {
  cpu_set_t mine;
  CPU_ZERO(&mine);
  std::vector<int> out;
  if (::sched_getaffinity(0, sizeof mine, &mine) != 0) return out;
  for (const int c : wanted)
    if (c >= 0 && c < CPU_SETSIZE && CPU_ISSET(c, &mine)) out.push_back(c);
  return out;
}

std::string ExecutableDir() {
  char buf[4096];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string p(buf, static_cast<std::size_t>(n));
  return p.substr(0, p.rfind('/'));
}

std::string FindProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return IsExecutable(name) ? name : std::string();
  const std::string dir = ExecutableDir();
  for (const std::string& c : {dir + "/" + name, dir + "/../bin/" + name})
    if (IsExecutable(c)) return c;
  if (const char* path = std::getenv("PATH")) {
    std::istringstream in(path);
    std::string d;
    while (std::getline(in, d, ':'))
      if (!d.empty() && IsExecutable(d + "/" + name)) return d + "/" + name;
  }
  return {};
}

}  // namespace hil::rig
