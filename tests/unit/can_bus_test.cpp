// Unit tests of the bus interface (interfaces/can/bus.*): the URI factory, the virtual bus,
// the cannelloni UDP transport over loopback, and socketcan:// failing cleanly on a kernel
// without AF_CAN.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include "interfaces/can/bus.hpp"
#include "interfaces/time/deadline.hpp"

namespace hil::can {
namespace {

using namespace std::chrono_literals;

CanFrame Frame(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  int i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  return f;
}

TEST(CanBusUri, RejectsBadUrisNamingTheUriAndTheForms) {
  for (const char* uri : {"", "vcan0", "virtual://", "virtual://a b", "udp://", "udp://x@h:1", "udp://1234",
                          "udp://1234@host", "udp://1234@:99", "udp://70000@h:1", "udp://1234@127.0.0.1:0",
                          "socketcan://", "socketcan://waytoolongname16c", "tcp://x", "socketcan://vcan0/x"}) {
    const OpenResult r = OpenBus(uri);
    EXPECT_EQ(r.bus, nullptr) << uri;
    EXPECT_NE(r.error.find(std::string("\"") + uri + "\""), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("virtual://NAME"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("udp://LOCAL_PORT@REMOTE_HOST:REMOTE_PORT"), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("socketcan://IFACE"), std::string::npos) << r.error;
  }
}

// CheckBusUri judges a URI as OpenBus does, opening nothing (hil-rig checks the rig's URIs
// before it starts a node).
TEST(CanBusUri, CheckBusUriAgreesWithOpenBusAndOpensNothing) {
  for (const char* uri : {"", "vcan0", "virtual://", "virtual://a b", "udp://", "udp://x@h:1", "udp://1234",
                          "udp://1234@host", "udp://1234@:99", "udp://70000@h:1", "udp://1234@127.0.0.1:0",
                          "socketcan://", "socketcan://waytoolongname16c", "tcp://x", "socketcan://vcan0/x"})
    EXPECT_EQ(CheckBusUri(uri), OpenBus(uri).error) << uri;
  for (const char* uri :
       {"virtual://rig", "udp://20000@127.0.0.1:20001", "udp://1@no-such-host.invalid:2", "socketcan://vcan0"})
    EXPECT_EQ(CheckBusUri(uri), "") << uri;  // well formed; opening may still fail (no AF_CAN, no host)
}

TEST(CanBusSocketCan, FailsClearlyWithoutAfCan) {
  const int probe = ::socket(PF_CAN, SOCK_RAW, 1 /*CAN_RAW*/);
  const int err = errno;
  if (probe >= 0) {
    ::close(probe);
    GTEST_SKIP() << "this kernel has SocketCAN; can_socketcan_test covers it";
  }
  ASSERT_EQ(err, EAFNOSUPPORT);
  const OpenResult r = OpenBus("socketcan://vcan0");
  ASSERT_EQ(r.bus, nullptr);
  EXPECT_NE(r.error.find("socketcan://vcan0: this kernel has no SocketCAN (AF_CAN): "), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("EAFNOSUPPORT"), std::string::npos) << r.error;
}

TEST(CanBusVirtual, EveryBusOfTheSameNameSeesTheOthersFrames) {
  OpenResult a = OpenBus("virtual://net1"), b = OpenBus("virtual://net1"), c = OpenBus("virtual://net1"),
             other = OpenBus("virtual://net2");
  ASSERT_TRUE(a.bus && b.bus && c.bus && other.bus) << a.error;
  EXPECT_EQ(a.bus->name(), "net1");
  ASSERT_EQ(a.bus->Send(Frame(0x181, {1, 2, 3})), SendResult::kOk);
  CanFrame f;
  ASSERT_TRUE(b.bus->Receive(f, 100ms));
  EXPECT_EQ(f.id, 0x181u);
  EXPECT_EQ(f.dlc, 3);
  EXPECT_EQ(f.data[2], 3);
  EXPECT_GT(f.stamp_ns, 0);
  ASSERT_TRUE(c.bus->Receive(f, 100ms));
  EXPECT_FALSE(a.bus->Receive(f, 1ms)) << "a bus does not receive its own frames";
  const time::MonotonicClock mono;
  const time::Stopwatch waited(mono);
  EXPECT_FALSE(a.bus->ReceiveUntil(f, time::Deadline(mono, 20ms)));
  EXPECT_GE(waited.Elapsed(), 19ms) << "waits until the deadline";
  EXPECT_FALSE(a.bus->ReceiveUntil(f, time::Deadline(mono, -1s))) << "a past deadline polls once";
  EXPECT_FALSE(other.bus->Receive(f, 1ms)) << "another name is another network";
  EXPECT_EQ(a.bus->counters().sent, 1u);
  EXPECT_EQ(b.bus->counters().received, 1u);
  // Filters.
  const CanFilter only_tpdo[] = {{0x180, 0x780}};
  ASSERT_TRUE(b.bus->SetFilters(only_tpdo));
  a.bus->Send(Frame(0x201, {0, 0, 0, 0, 0, 0}));
  a.bus->Send(Frame(0x182, {9}));
  ASSERT_TRUE(b.bus->Receive(f, 100ms));
  EXPECT_EQ(f.id, 0x182u);
  // Error frames cannot be sent.
  CanFrame e;
  e.error = true;
  EXPECT_EQ(a.bus->Send(e), SendResult::kError);
  EXPECT_EQ(a.bus->counters().errors, 1u);
}

TEST(CanBusVirtual, OverflowIsCountedAsDropped) {
  OpenResult a = OpenBus("virtual://overflow"), b = OpenBus("virtual://overflow");
  for (int i = 0; i < 5000; ++i) a.bus->Send(Frame(0x181, {1}));
  EXPECT_EQ(b.bus->counters().received + b.bus->counters().dropped, 5000u);
  EXPECT_GT(b.bus->counters().dropped, 0u);
}

TEST(CanBusVirtual, CallbackOnIoContext) {
  boost::asio::io_context io;
  OpenResult a = OpenBus("virtual://async"), b = OpenBus("virtual://async");
  std::vector<std::uint32_t> got;
  b.bus->StartReceive(io, [&](const CanFrame& f) { got.push_back(f.id); });
  std::thread sender([&] {
    for (std::uint32_t id = 0x181; id <= 0x188; ++id) a.bus->Send(Frame(id, {0}));
  });
  sender.join();
  io.run_for(200ms);
  ASSERT_EQ(got.size(), 8u);
  EXPECT_EQ(got.front(), 0x181u);
  EXPECT_EQ(got.back(), 0x188u);
  b.bus->Stop();
}

TEST(CanCannelloni, PacksTheDocumentedFormat) {
  CanFrame frames[3] = {Frame(0x181, {0xAA, 0xBB}), Frame(kEffFlag | 0x12345678, {1}), Frame(kRtrFlag | 0x701, {})};
  frames[2].dlc = 1;
  std::uint8_t buf[64];
  const std::size_t n = PackCannelloni(frames, 42, buf, sizeof buf);
  const std::uint8_t want[] = {2,    0,    42,   0,    3,              // version, DATA, seq, count
                               0x00, 0x00, 0x01, 0x81, 2, 0xAA, 0xBB,  // SFF
                               0x92, 0x34, 0x56, 0x78, 1, 0x01,        // EFF flag
                               0x40, 0x00, 0x07, 0x01, 1};             // RTR: no data bytes
  ASSERT_EQ(n, sizeof want);
  EXPECT_EQ(std::memcmp(buf, want, n), 0);
  std::vector<CanFrame> out;
  const char* reason = nullptr;
  ASSERT_EQ(UnpackCannelloni(
                buf, n, [&](const CanFrame& f) { out.push_back(f); }, &reason),
            3);
  EXPECT_EQ(out[1].id, kEffFlag | 0x12345678u);
  EXPECT_EQ(out[2].id, kRtrFlag | 0x701u);
  // Malformed packets.
  EXPECT_EQ(UnpackCannelloni(
                buf, 3, [](const CanFrame&) {}, &reason),
            -1);
  EXPECT_STREQ(reason, "cannelloni: packet shorter than its header");
  EXPECT_EQ(UnpackCannelloni(
                buf, n - 2, [](const CanFrame&) {}, &reason),
            -1);
  std::uint8_t bad[64];
  std::memcpy(bad, buf, n);
  bad[0] = 9;
  EXPECT_EQ(UnpackCannelloni(
                bad, n, [](const CanFrame&) {}, &reason),
            -1);
  EXPECT_STREQ(reason, "cannelloni: unsupported version");
  std::memcpy(bad, buf, n);
  bad[9] = 12;
  EXPECT_EQ(UnpackCannelloni(
                bad, n, [](const CanFrame&) {}, &reason),
            -1);
}

// UDP ports of this process (ctest runs each test in its own), above those of the rig's CAN
// links (20000 + 4 x domain and the next, up to 20929).
// 16 ports of its own per test process (each test case runs in a process of its own under ctest,
// so processes with neighbouring pids run at once: their blocks must not overlap).
int PortBase() { return 21000 + 16 * (::getpid() % 2500); }

namespace {
// CLOCK_REALTIME, the clock of the kernel's receive stamps.
std::int64_t RealtimeNowNs() { return time::WallClock{}.Now().count(); }
}  // namespace

// A frame is stamped with the kernel's receive time of its datagram, not with the time it is
// read: the frame sits in the socket for 20 ms here (that gap is what is tested, not a wait),
// and its stamp still lies between the send and the send's return.
TEST(CanBusUdp, AFrameCarriesTheKernelsReceiveTimeNotTheTimeItWasRead) {
  const int pa = PortBase() + 10, pb = pa + 1;
  OpenResult a = OpenBus("udp://" + std::to_string(pa) + "@127.0.0.1:" + std::to_string(pb));
  OpenResult b = OpenBus("udp://" + std::to_string(pb) + "@127.0.0.1:" + std::to_string(pa));
  ASSERT_TRUE(a.bus) << a.error;
  ASSERT_TRUE(b.bus) << b.error;
  // The kernel turns receive stamping on for the whole host a moment after the first socket
  // asks for it (net_enable_timestamp defers it to a work item); until then it stamps at the
  // read. Wait for that, with a deadline: a frame left 5 ms in the socket is stamped early.
  CanFrame f, g;
  bool stamping = false;
  for (int attempt = 0; attempt < 200 && !stamping; ++attempt) {
    ASSERT_EQ(a.bus->Send(Frame(0x700, {0})), SendResult::kOk);
    std::this_thread::sleep_for(5ms);
    ASSERT_TRUE(b.bus->Receive(f, 1s));
    stamping = RealtimeNowNs() - f.stamp_ns >= 5'000'000;
  }
  ASSERT_TRUE(stamping) << "no kernel receive stamps within 1 s";
  const std::int64_t before = RealtimeNowNs();
  const CanFrame two[] = {Frame(0x181, {1}), Frame(0x182, {2})};
  ASSERT_EQ(a.bus->SendBatch(two), 2u);        // one datagram, one stamp
  const std::int64_t after = RealtimeNowNs();  // loopback: the datagram is queued by now
  std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(b.bus->Receive(f, 1s));
  ASSERT_TRUE(b.bus->Receive(g, 1s));
  const std::int64_t read = RealtimeNowNs();
  EXPECT_GE(f.stamp_ns, before);
  EXPECT_LE(f.stamp_ns, after);
  EXPECT_EQ(g.stamp_ns, f.stamp_ns);
  EXPECT_GE(read - f.stamp_ns, 20'000'000) << "stamped when read, not when received";
}

// The link's peer is the only sender heard: well-formed frames from anyone else on the port
// are foreign, the peer's garbage is malformed, and neither reaches the node.
TEST(CanBusUdp, OnlyThePeerIsHeardAndItsGarbageIsCounted) {
  const int pb = PortBase() + 2, peer_port = PortBase() + 3;
  const int peer = ::socket(AF_INET, SOCK_DGRAM, 0);  // plays the configured remote
  sockaddr_in me{};
  me.sin_family = AF_INET;
  me.sin_port = htons(static_cast<std::uint16_t>(peer_port));
  me.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(peer, reinterpret_cast<sockaddr*>(&me), sizeof me), 0) << std::strerror(errno);
  OpenResult b = OpenBus("udp://" + std::to_string(pb) + "@127.0.0.1:" + std::to_string(peer_port));
  ASSERT_TRUE(b.bus) << b.error;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(pb));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::uint8_t good[kCannelloniHeaderSize + 13];
  const CanFrame sync = Frame(0x080, {7});
  const std::size_t n = PackCannelloni(std::span<const CanFrame>(&sync, 1), 0, good, sizeof good);
  const int stranger = ::socket(AF_INET, SOCK_DGRAM, 0);
  for (int i = 0; i < 5; ++i)  // well formed, from outside
    ::sendto(stranger, good, n, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  const std::uint8_t short_header[3] = {2, 0, 0};
  ::sendto(peer, short_header, sizeof short_header, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  ::sendto(peer, good, n, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  CanFrame f;
  ASSERT_TRUE(b.bus->Receive(f, 1s));
  EXPECT_EQ(f.data[0], 7);
  EXPECT_FALSE(b.bus->Receive(f, 50ms)) << "a frame from outside the link reached the node";
  const BusCounters c = b.bus->counters();
  EXPECT_EQ(c.received, 1u);
  EXPECT_EQ(c.foreign, 5u);
  EXPECT_EQ(c.malformed, 1u);
  ::close(stranger);
  ::close(peer);
}

// A flood the socket cannot hold is the kernel's drop, and it is counted (SO_RXQ_OVFL): the
// frames read plus the frames dropped are the frames sent.
TEST(CanBusUdp, FramesTheKernelDroppedAreCounted) {
  const int pa = PortBase() + 4, pb = pa + 1;
  OpenResult a = OpenBus("udp://" + std::to_string(pa) + "@127.0.0.1:" + std::to_string(pb));
  OpenResult b = OpenBus("udp://" + std::to_string(pb) + "@127.0.0.1:" + std::to_string(pa));
  ASSERT_TRUE(a.bus && b.bus) << a.error << b.error;
  constexpr int kSent = 20000;  // one frame a datagram: far more than a receive buffer holds
  int sent = 0;
  for (int i = 0; i < kSent; ++i) sent += a.bus->Send(Frame(0x181, {1})) == SendResult::kOk;
  CanFrame f;
  std::uint64_t read = 0;
  while (b.bus->Receive(f, 20ms)) ++read;
  const BusCounters c = b.bus->counters();
  EXPECT_GT(c.kernel_dropped, 0u) << "the buffer held " << read << " of " << sent;
  EXPECT_EQ(read + c.kernel_dropped, static_cast<std::uint64_t>(sent));
}

TEST(CanBusUdp, TwoEndsExchangeFramesOverLoopback) {
  const int pa = PortBase(), pb = pa + 1;
  OpenResult a = OpenBus("udp://" + std::to_string(pa) + "@127.0.0.1:" + std::to_string(pb));
  OpenResult b = OpenBus("udp://" + std::to_string(pb) + "@127.0.0.1:" + std::to_string(pa));
  ASSERT_TRUE(a.bus) << a.error;
  ASSERT_TRUE(b.bus) << b.error;
  for (std::uint8_t i = 0; i < 20; ++i)
    ASSERT_EQ(a.bus->Send(Frame(0x181 + (i % 8), {i, 1, 2, 3, 4, 5, 6, 7})), SendResult::kOk);
  for (std::uint8_t i = 0; i < 20; ++i) {
    CanFrame f;
    ASSERT_TRUE(b.bus->Receive(f, 1s)) << i;
    EXPECT_EQ(f.id, 0x181u + (i % 8));
    EXPECT_EQ(f.data[0], i);
    EXPECT_EQ(f.dlc, 8);
  }
  EXPECT_EQ(b.bus->counters().received, 20u);
  // A datagram from another sender than the link's peer: dropped unread and counted as
  // foreign; the bus goes on.
  const int raw = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(pb));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const char junk[] = "junk";
  ::sendto(raw, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  ::close(raw);
  a.bus->Send(Frame(0x080, {1}));
  CanFrame f;
  ASSERT_TRUE(b.bus->Receive(f, 1s));
  EXPECT_EQ(f.id, 0x080u);
  EXPECT_EQ(b.bus->counters().foreign, 1u);
  EXPECT_EQ(b.bus->counters().errors, 0u);
  // Async on an io_context.
  boost::asio::io_context io;
  int n = 0;
  a.bus->StartReceive(io, [&](const CanFrame&) { ++n; });
  b.bus->Send(Frame(0x701, {5}));
  b.bus->Send(Frame(0x702, {5}));
  const time::Deadline until(2s);
  while (n < 2 && !until.Expired()) io.run_for(10ms);
  EXPECT_EQ(n, 2);
  a.bus->Stop();
  // Port in use.
  OpenResult c = OpenBus("udp://" + std::to_string(pa) + "@127.0.0.1:9");
  EXPECT_EQ(c.bus, nullptr);
  EXPECT_NE(c.error.find("cannot bind UDP port"), std::string::npos) << c.error;
}

// An error frame crosses the link (CAN_ERR_FLAG in cannelloni's id, as the fault box reports bus
// errors to both sides) and the receiver counts it as an error, bus-off as such.
TEST(CanBusUdp, ErrorFramesCrossAndAreCounted) {
  const int pa = PortBase() + 12, pb = pa + 1;
  OpenResult a = OpenBus("udp://" + std::to_string(pa) + "@127.0.0.1:" + std::to_string(pb));
  OpenResult b = OpenBus("udp://" + std::to_string(pb) + "@127.0.0.1:" + std::to_string(pa));
  ASSERT_TRUE(a.bus && b.bus) << a.error << b.error;
  CanFrame e;
  e.error = true;
  e.id = kErrProt | kErrBusError | kErrBusOff;
  e.dlc = 8;
  e.data[2] = 0x04;
  e.data[7] = 9;
  ASSERT_EQ(a.bus->Send(e), SendResult::kOk);
  CanFrame f;
  ASSERT_TRUE(b.bus->Receive(f, 1s));
  EXPECT_TRUE(f.error);
  EXPECT_EQ(f.id, e.id);
  EXPECT_EQ(f.data[2], 0x04);
  EXPECT_EQ(f.data[7], 9);
  EXPECT_EQ(b.bus->counters().errors, 1u);
  EXPECT_EQ(b.bus->counters().bus_off, 1u);
}

}  // namespace
}  // namespace hil::can
