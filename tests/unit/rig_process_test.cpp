// Unit tests of rig/launch/process: ChildProcess start, exit status, Stop (SIGTERM, then SIGKILL
// after the grace), start errors, the log file; ExitStatus texts; FindProgram. Waits poll the
// child with a deadline; nothing sleeps a fixed time and expects the child to be done.
#include "interfaces/time/deadline.hpp"
#include "rig/launch/process.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace hil::rig {
namespace {

using namespace std::chrono_literals;
const hil::time::MonotonicClock g_mono;

// Generous: only a hung child or a broken Stop takes this long, never a slow machine.
constexpr auto kDeadline = 20s;

std::string LogPath() {
  const auto* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(HIL_RIG_UNIT_TMP) / "process";
  std::filesystem::create_directories(dir);
  const std::filesystem::path p = dir / (std::string(t->name()) + ".log");
  std::filesystem::remove(p);
  return p.string();
}

std::string ReadAll(const std::string& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// Polls `cond` until it holds or the deadline passes (the only thing to wait on is a child's
// state, which has no event here); true if it held.
bool WaitFor(const std::function<bool()>& cond, std::chrono::nanoseconds deadline = kDeadline) {
  const hil::time::Deadline end(g_mono, deadline);
  while (!cond()) {
    if (end.Expired()) return false;
    std::this_thread::sleep_for(2ms);
  }
  return true;
}

std::optional<ExitStatus> WaitExit(ChildProcess& c) {
  std::optional<ExitStatus> st;
  WaitFor([&] { return (st = c.Poll()).has_value(); });
  return st;
}

bool Alive(pid_t pid) { return ::kill(pid, 0) == 0; }

TEST(ChildProcess, ExitCodeIsReported) {
  ChildProcess c({"/bin/sh", "-c", "exit 3"}, LogPath());
  EXPECT_GT(c.pid(), 0);
  const auto st = WaitExit(c);
  ASSERT_TRUE(st.has_value()) << "child did not exit";
  EXPECT_TRUE(st->exited);
  EXPECT_EQ(st->code, 3);
  EXPECT_FALSE(st->signaled);
  EXPECT_EQ(st->ToString(), "exit code 3");
  EXPECT_FALSE(c.running());
  // Polling again returns the same status (reaped once).
  const auto again = c.Poll();
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->code, 3);
  // Stop after the end is a no-op returning the status.
  const ExitStatus s = c.Stop(100ms);
  EXPECT_TRUE(s.exited);
  EXPECT_EQ(s.code, 3);
}

TEST(ChildProcess, ExitZero) {
  ChildProcess c({"/bin/sh", "-c", "exit 0"}, LogPath());
  const auto st = WaitExit(c);
  ASSERT_TRUE(st.has_value());
  EXPECT_TRUE(st->exited);
  EXPECT_EQ(st->code, 0);
}

TEST(ChildProcess, RunningChildPollsEmpty) {
  ChildProcess c({"/bin/sleep", "30"}, LogPath());
  EXPECT_TRUE(c.running());
  EXPECT_FALSE(c.Poll().has_value());
  EXPECT_TRUE(Alive(c.pid()));
  // Its own process group.
  EXPECT_EQ(::getpgid(c.pid()), c.pid());
}

TEST(ChildProcess, StopEndsASleepWithSigterm) {
  ChildProcess c({"/bin/sleep", "30"}, LogPath());
  const pid_t pid = c.pid();
  ASSERT_TRUE(c.running());
  const hil::time::Stopwatch t0(g_mono);
  const ExitStatus st = c.Stop(15000ms);
  const auto took = t0.Elapsed();
  EXPECT_TRUE(st.signaled) << st.ToString();
  EXPECT_EQ(st.signal, SIGTERM) << st.ToString();  // not the SIGKILL after the grace
  EXPECT_FALSE(st.exited);
  EXPECT_LT(took, 15000ms) << "Stop waited out the whole grace";
  EXPECT_FALSE(c.running());
  EXPECT_FALSE(Alive(pid)) << "reaped, so the pid is gone";
  EXPECT_EQ(st.ToString(), "killed by signal 15 (Terminated)");
}

TEST(ChildProcess, StopWithAHalfSecondGraceEndsBySigterm) {
  ChildProcess c({"/bin/sleep", "30"}, LogPath());
  const hil::time::Stopwatch t0(g_mono);
  const ExitStatus st = c.Stop(500ms);
  EXPECT_TRUE(st.signaled) << st.ToString();
  EXPECT_EQ(st.signal, SIGTERM) << st.ToString();
  EXPECT_LT(t0.Elapsed(), 25s) << "far less than the child's 30 s";
  EXPECT_FALSE(c.running());
}

TEST(ChildProcess, ChildIgnoringSigtermIsKilledAfterTheGrace) {
  const std::string log = LogPath();
  ChildProcess c({"/bin/sh", "-c", "trap '' TERM; echo trapped; exec sleep 30"}, log);
  // Stop only once the trap is in place, or SIGTERM could land before it.
  ASSERT_TRUE(WaitFor([&] { return ReadAll(log).find("trapped") != std::string::npos; }))
      << "the shell never set its trap";
  const hil::time::Stopwatch t0(g_mono);
  const ExitStatus st = c.Stop(300ms);
  const auto took = t0.Elapsed();
  EXPECT_TRUE(st.signaled) << st.ToString();
  EXPECT_EQ(st.signal, SIGKILL) << st.ToString();
  EXPECT_GE(took, 300ms) << "SIGKILL came before the grace was over";
  EXPECT_LT(took, kDeadline);
  EXPECT_EQ(st.ToString(), "killed by signal 9 (Killed)");
}

TEST(ChildProcess, SignalGoesToTheProcessGroup) {
  ChildProcess c({"/bin/sh", "-c", "sleep 30 & wait"}, LogPath());
  c.Signal(SIGKILL);
  const auto st = WaitExit(c);
  ASSERT_TRUE(st.has_value());
  EXPECT_TRUE(st->signaled);
  EXPECT_EQ(st->signal, SIGKILL);
}

TEST(ChildProcess, DestructorStopsTheChild) {
  pid_t pid = -1;
  {
    ChildProcess c({"/bin/sleep", "30"}, LogPath());
    pid = c.pid();
    ASSERT_TRUE(Alive(pid));
  }
  EXPECT_FALSE(Alive(pid));
}

TEST(ChildProcess, MovedFromOwnsNothing) {
  ChildProcess a({"/bin/sleep", "30"}, LogPath());
  const pid_t pid = a.pid();
  ChildProcess b(std::move(a));
  EXPECT_EQ(b.pid(), pid);
  EXPECT_FALSE(a.running());  // NOLINT(bugprone-use-after-move): the moved-from state is specified
  EXPECT_TRUE(b.running());
  const ExitStatus st = b.Stop(5000ms);
  EXPECT_TRUE(st.signaled);
}

TEST(ChildProcess, NonexistentProgramThrowsNamingIt) {
  const std::string log = LogPath();
  try {
    ChildProcess c({"/nonexistent/no-such-program-xyz", "--flag"}, log);
    FAIL() << "started";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/nonexistent/no-such-program-xyz"), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}

TEST(ChildProcess, NonExecutableFileThrows) {
  const std::string log = LogPath();
  const std::string file = log + ".txt";
  { std::ofstream(file) << "not a program\n"; }
  EXPECT_THROW(ChildProcess({file}, log), std::runtime_error);
}

TEST(ChildProcess, EmptyArgvThrows) { EXPECT_THROW(ChildProcess({}, LogPath()), std::runtime_error); }

TEST(ChildProcess, UnwritableLogThrowsNamingIt) {
  try {
    ChildProcess c({"/bin/sh", "-c", "exit 0"}, "/nonexistent/dir/child.log");
    FAIL() << "started";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/child.log"), std::string::npos) << e.what();
  }
}

TEST(ChildProcess, OutputAndErrorsGoToTheLogAppended) {
  const std::string log = LogPath();
  { std::ofstream(log) << "earlier line\n"; }
  ChildProcess c({"/bin/sh", "-c", "echo to-stdout; echo to-stderr >&2; read x || echo stdin-empty"}, log);
  const auto st = WaitExit(c);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 0);
  const std::string text = ReadAll(log);
  EXPECT_EQ(text.rfind("earlier line\n", 0), 0u) << text;
  EXPECT_NE(text.find("to-stdout\n"), std::string::npos) << text;
  EXPECT_NE(text.find("to-stderr\n"), std::string::npos) << text;
  EXPECT_NE(text.find("stdin-empty\n"), std::string::npos) << "stdin is /dev/null: " << text;
}

TEST(ChildProcess, ArgumentsArePassedVerbatim) {
  const std::string log = LogPath();
  ChildProcess c({"/bin/sh", "-c", "printf '<%s>' \"$@\"", "sh", "a b", "", "{name}"}, log);
  const auto st = WaitExit(c);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(ReadAll(log), "<a b><><{name}>");
  EXPECT_EQ(c.argv().size(), 7u);
}

// The CPUs this test may run on (its own affinity), lowest first.
std::vector<int> MyCpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> out;
  if (::sched_getaffinity(0, sizeof set, &set) == 0)
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &set)) out.push_back(c);
  return out;
}

TEST(ChildProcess, PinnedToTheGivenCpus) {
  const std::vector<int> mine = MyCpus();
  ASSERT_FALSE(mine.empty());
  const int cpu = mine.back();
  const std::string log = LogPath();
  // The kernel's own view of the child's affinity, printed by the child.
  ChildProcess c({"/bin/sh", "-c", "grep Cpus_allowed_list /proc/self/status"}, log, {cpu});
  const auto st = WaitExit(c);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->code, 0);
  EXPECT_EQ(ReadAll(log), "Cpus_allowed_list:\t" + std::to_string(cpu) + "\n");
}

TEST(ChildProcess, NotPinnedWithoutCpus) {
  // Without cpus the child keeps this process's affinity.
  std::string mine;
  {
    std::ifstream f("/proc/self/status");
    for (std::string line; std::getline(f, line);)
      if (line.rfind("Cpus_allowed_list:", 0) == 0) mine = line + "\n";
  }
  ASSERT_FALSE(mine.empty());
  const std::string log = LogPath();
  ChildProcess c({"/bin/sh", "-c", "grep Cpus_allowed_list /proc/self/status"}, log);
  ASSERT_TRUE(WaitExit(c).has_value());
  EXPECT_EQ(ReadAll(log), mine);
}

// The child's scheduling policy as the kernel reports it: field 41 of /proc/self/stat, read by
// `cut`, which inherits it from the shell (SCHED_OTHER 0, SCHED_BATCH 3).
TEST(ChildProcess, BatchStartsTheChildUnderSchedBatch) {
  const std::string cmd = "cut -d' ' -f41 /proc/self/stat";
  const std::string batch_log = LogPath();
  ChildProcess b({"/bin/sh", "-c", cmd}, batch_log, {}, /*batch=*/true);
  ASSERT_TRUE(WaitExit(b).has_value());
  EXPECT_EQ(ReadAll(batch_log), std::to_string(SCHED_BATCH) + "\n");
  const std::string normal_log = LogPath();
  ChildProcess n({"/bin/sh", "-c", cmd}, normal_log);
  ASSERT_TRUE(WaitExit(n).has_value());
  EXPECT_EQ(ReadAll(normal_log), std::to_string(::sched_getscheduler(0)) + "\n");  // this process's
}

TEST(ChildProcess, ACpuItMayNotUseIsAStartError) {
  // The lowest CPU number this process may not run on: sched_setaffinity fails in the child and
  // the start throws, naming the program.
  const std::vector<int> mine = MyCpus();
  int other = 0;
  while (other < CPU_SETSIZE && std::find(mine.begin(), mine.end(), other) != mine.end()) ++other;
  if (other == CPU_SETSIZE) GTEST_SKIP() << "this process may run on every CPU number there is";
  try {
    ChildProcess c({"/bin/true"}, LogPath(), {other});
    ADD_FAILURE() << "no error pinning to CPU " << other;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/bin/true"), std::string::npos) << e.what();
  }
}

TEST(UsableCpus, KeepsOnlyThisProcessesCpusInOrder) {
  const std::vector<int> mine = MyCpus();
  ASSERT_FALSE(mine.empty());
  EXPECT_EQ(UsableCpus({mine.front()}), std::vector<int>{mine.front()});
  EXPECT_TRUE(UsableCpus({1023, -1, 5000}).empty());
  EXPECT_TRUE(UsableCpus({}).empty());
  if (mine.size() >= 2) {
    EXPECT_EQ(UsableCpus({mine[1], 1023, mine[0]}), (std::vector<int>{mine[1], mine[0]}));
  }
}

TEST(ExitStatus, ToStringTexts) {
  ExitStatus e;
  EXPECT_EQ(e.ToString(), "still running");
  e.exited = true;
  e.code = 1;
  EXPECT_EQ(e.ToString(), "exit code 1");
  e.code = 0;
  EXPECT_EQ(e.ToString(), "exit code 0");
  ExitStatus k;
  k.signaled = true;
  k.signal = SIGKILL;
  EXPECT_EQ(k.ToString(), "killed by signal 9 (Killed)");
  k.signal = SIGSEGV;
  EXPECT_EQ(k.ToString(), "killed by signal 11 (Segmentation fault)");
}

TEST(FindProgram, FindsShAndNotAMissingOne) {
  const std::string sh = FindProgram("sh");
  ASSERT_FALSE(sh.empty());
  EXPECT_EQ(sh.back() == 'h' && sh.size() >= 3 && sh.substr(sh.size() - 3) == "/sh", true) << sh;
  EXPECT_EQ(::access(sh.c_str(), X_OK), 0) << sh;
  EXPECT_EQ(FindProgram("no-such-program-xyz"), "");
  EXPECT_EQ(FindProgram(""), "");
}

TEST(FindProgram, PathsAreTakenAsTheyAre) {
  EXPECT_EQ(FindProgram("/bin/sh"), "/bin/sh");
  EXPECT_EQ(FindProgram("/nonexistent/sh"), "");
  EXPECT_EQ(FindProgram("/bin"), "") << "a directory is not a program";
  const std::string text = LogPath() + ".txt";
  { std::ofstream(text) << "data\n"; }
  EXPECT_EQ(FindProgram(text), "") << "not executable";
}

TEST(FindProgram, ExecutableDirIsThisTestsDirectory) {
  const std::string dir = ExecutableDir();
  EXPECT_TRUE(std::filesystem::exists(dir + "/rig_launch_test")) << dir;
  EXPECT_EQ(FindProgram("rig_launch_test"), dir + "/rig_launch_test");
}

}  // namespace
}  // namespace hil::rig
