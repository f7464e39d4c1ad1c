// Cyclone DDS (this project's RAII layer) <-> Fast DDS 2.9 (hil_fastdds_peer, a separate
// process built by fastddsgen from the same idl/hil.idl), on loopback. Every wait has a
// deadline; the peer is killed if it outlives its own.
// Each test runs on a DDS domain of its own, leased (tests/unit/test_domain.hpp).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <string>

#include "interfaces/dds/dds.hpp"
#include "interfaces/time/clock.hpp"
#include "interfaces/time/deadline.hpp"
#include "tests/interop/samples.hpp"
#include "tests/unit/test_domain.hpp"

extern char** environ;

namespace hil::dds {
namespace {

// The tests' clock for publish stamps (the layer reads none of its own).
hil::time::MonotonicClock g_clock;

using namespace std::chrono_literals;

constexpr auto kPeerTimeout = 20s;  // the peer's own deadline
constexpr auto kTestTimeout = 30s;  // ours: the peer is killed after it

class Peer {
 public:
  Peer(const char* mode, int domain) {
    const std::string domain_text = std::to_string(domain);
    const std::string timeout_text = std::to_string(std::chrono::seconds(kPeerTimeout).count());
    const char* argv[] = {HIL_FASTDDS_PEER, mode, domain_text.c_str(), timeout_text.c_str(), nullptr};
    if (posix_spawn(&pid_, HIL_FASTDDS_PEER, nullptr, nullptr, const_cast<char**>(argv), environ) != 0) pid_ = -1;
  }
  ~Peer() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool started() const { return pid_ > 0; }
  /// Non-blocking: true once the peer exited (status in exit_code()).
  bool Exited() {
    if (exited_) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    return exited_;
  }
  int exit_code() const { return code_; }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
};

// Publishes one sample of every topic until the peer exits; returns its exit code (-1: it did
// not finish). corrupt: one field of WinchStates differs from expected.hpp.
int PublishAllToPeer(int kDomain, bool corrupt) {
  Participant p(DdsConfig{kDomain, "loopback"});
  Topic<hil_SensorReadings> t1(p);
  Topic<hil_GroundTruth> t2(p);
  Topic<hil_WinchSpeedInstructions> t3(p);
  Topic<hil_WinchStates> t4(p);
  Topic<hil_MissionCommand> t5(p);
  Topic<hil_MissionAck> t6(p);
  Topic<hil_MissionStatus> t7(p);
  Topic<hil_Alarm> t8(p);
  Topic<hil_NodeHealth> t9(p);
  Topic<hil_CanBusLoad> t10(p);
  Writer<hil_SensorReadings> w1(p, t1);
  Writer<hil_GroundTruth> w2(p, t2);
  Writer<hil_WinchSpeedInstructions> w3(p, t3);
  Writer<hil_WinchStates> w4(p, t4);
  Writer<hil_MissionCommand> w5(p, t5);
  Writer<hil_MissionAck> w6(p, t6);
  Writer<hil_MissionStatus> w7(p, t7);
  Writer<hil_Alarm> w8(p, t8);
  Writer<hil_NodeHealth> w9(p, t9);
  Writer<hil_CanBusLoad> w10(p, t10);
  const auto s1 = interop::MakeSensorReadings();
  const auto s2 = interop::MakeGroundTruth();
  const auto s3 = interop::MakeWinchSpeedInstructions();
  auto s4 = interop::MakeWinchStates();
  if (corrupt) s4.valve_v[5] += 0.001;
  const auto s5 = interop::MakeMissionCommand();
  const auto s6 = interop::MakeMissionAck();
  const auto s7 = interop::MakeMissionStatus();
  const auto s8 = interop::MakeAlarm();
  const auto s9 = interop::MakeNodeHealth();
  const auto s10 = interop::MakeCanBusLoad();

  Peer peer("receive-all", kDomain);
  if (!peer.started()) return -1;
  // Write every topic until the peer has checked them all: best-effort streams and discovery
  // races make a single write insufficient. 20 Hz, bounded by the test's deadline.
  WaitSet pacing(p);
  const time::Deadline deadline(g_clock, kTestTimeout);
  while (!peer.Exited() && !deadline.Expired()) {
    w1.Write(s1);
    w2.Write(s2);
    w3.Write(s3);
    w4.Write(s4);
    w5.Write(s5);
    w6.Write(s6);
    w7.Write(s7);
    w8.Write(s8);
    w9.Write(s9);
    w10.Write(s10);
    pacing.Wait(50ms);  // nothing attached: a bounded pause without sleep()
  }
  return peer.Exited() ? peer.exit_code() : -1;
}

TEST(Interop, FastDdsReceivesEveryTopicFromCyclone) {
  EXPECT_EQ(PublishAllToPeer(hil::testing::TestDomain(), false), 0)
      << "-1: the peer did not finish within its deadline, 1: a field mismatched, 2: a topic "
         "never arrived (see the peer's stderr)";
}

// The peer's checks have teeth: one wrong value in one array element fails it.
TEST(Interop, FastDdsPeerDetectsAWrongField) { EXPECT_EQ(PublishAllToPeer(hil::testing::TestDomain(), true), 1); }

TEST(Interop, CycloneReceivesAMissionCommandFromFastDds) {
  const int kDomain = hil::testing::TestDomain();
  Participant p(DdsConfig{kDomain, "loopback"});
  Topic<hil_MissionCommand> tc(p);
  Topic<hil_MissionAck> ta(p);
  Reader<hil_MissionCommand> reader(p, tc);
  Writer<hil_MissionAck> acks(p, ta);
  Peer peer("send-command", kDomain);
  ASSERT_TRUE(peer.started()) << HIL_FASTDDS_PEER;
  bool received = false;
  hil_MissionCommand got{};
  const time::Deadline deadline(g_clock, kTestTimeout);
  while (!peer.Exited() && !deadline.Expired()) {
    if (!reader.WaitForData(50ms)) continue;
    hil_MissionCommand c{};
    while (reader.TakeOne(c)) {
      if (!received) got = c;
      received = true;
      hil_MissionAck a{};
      a.command_id = c.command_id;
      interop::Copy(a.issuer, c.issuer);
      a.accepted = true;
      interop::Copy(a.reason, "ok");
      a.sample_time_ns = c.sample_time_ns;
      acks.Publish(a, g_clock.Now());
    }
  }
  ASSERT_TRUE(peer.Exited()) << "the Fast DDS peer did not finish within " << kTestTimeout.count() << " s";
  ASSERT_TRUE(received);
  EXPECT_EQ(peer.exit_code(), 0);
  EXPECT_EQ(got.seq, interop::kSeq);
  EXPECT_EQ(got.sample_time_ns, interop::kSampleTimeNs);
  EXPECT_EQ(got.publish_time_ns, interop::kPublishTimeNs);
  EXPECT_EQ(got.command_id, interop::kPeerCmdId);
  EXPECT_STREQ(got.issuer, interop::kPeerCmdIssuer);
  EXPECT_EQ(static_cast<int>(got.kind), interop::kPeerCmdKind);
  EXPECT_EQ(got.target_depth_m, interop::kPeerCmdTarget);
  EXPECT_EQ(got.speed_m_per_min, interop::kPeerCmdSpeed);
  EXPECT_EQ(reader.rejected(), 0u);
}

}  // namespace
}  // namespace hil::dds
