// pid-speed-controller: a stand-alone speed controller for the rig's role "speed_controller".
//
// A plain PID speed loop per winch and the CANopen master of the drive network, written against
// the rig's contract only:
//   - the DDS types idlc generates from hil.idl (hil.h),
//   - the CAN ids and scalings generated from hil.dbc (hil_dbc.h),
//   - Cyclone DDS's C API, the C/C++ standard library and POSIX sockets.
// It uses none of the project's libraries or headers.
//
//   in:  hil/winch_speed_instructions over DDS;
//        TPDO1 (speed, pressure, status word) and heartbeats of the 8 drives over CAN
//   out: NMT, SYNC, heartbeat, RPDO1 (valve command, control word) over CAN;
//        hil/winch_states, hil/node_health, hil/lockstep_done (lockstep) over DDS
//
// Lockstep (the drives get every frame sent during step k at t_k+1): this node reads no
// lockstep ticks. It counts t_k = k * 5 ms itself, sends the SYNC of step k+1 at the end of
// step k (the SYNC of step 0 on joining), begins step k when the eight TPDO1s answering that
// SYNC are in, and uses layer 2's instruction of the previous step (stamped t_k-1).
#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "dds/dds.h"
#include "hil.h"
#include "hil_dbc.h"

namespace {

// ------------------------------------------------------------------------------------------------
// Constants
// ------------------------------------------------------------------------------------------------
const char* const kProgram = "pid-speed-controller";

// The controller cabinet's own parameters of the winches.
constexpr double kDrumRadiusM = 0.768;         // R: drum radius, m
constexpr double kReductionRatio = 536.0;      // n: reducer ratio motor : drum, 1
constexpr double kValveLimitV = 10.0;          // valve command saturation, V
constexpr double kDefaultKpVPerRadS = 0.0476;  // proportional gain, V/(rad/s)
constexpr double kDefaultKiVPerRad = 0.143;    // integral gain, V/rad

// Timing.
constexpr std::int64_t kMs = 1000000;
constexpr std::int64_t kPeriodNs = 5 * kMs;                // SYNC and layer-3 period, ns
constexpr double kPeriodS = 0.005;                         // the same, s
constexpr std::int64_t kHeartbeatPeriodNs = 100 * kMs;     // our heartbeat, ns
constexpr std::int64_t kHealthPeriodNs = 1000 * kMs;       // hil/node_health, real time, ns
constexpr std::int64_t kHealthEverySteps = 200;            // hil/node_health, lockstep, steps
constexpr std::int64_t kWatchdogNs = 30000 * kMs;          // lockstep: longest wait of a step (3 x the simulator's), ns
constexpr std::int64_t kInstructionTimeoutNs = 100 * kMs;  // real time: instructions lost, ns
constexpr std::int64_t kDriveTimeoutNs = 100 * kMs;        // real time: TPDO1 lost, ns
constexpr std::int64_t kTpdoWaitNs = kPeriodNs / 2;        // real time: wait for the TPDO1s, ns
constexpr std::int64_t kPollSliceNs = 50 * kMs;            // longest single blocking wait, ns
constexpr int kInstructionDepth = 4;  // lockstep: instructions kept, by step (reader history and ring)

// CANopen bits not in the DBC (CiA 408-like drive profile of the rig).
constexpr std::uint16_t kControlWordEnable = 0x0001;  // RPDO1 ControlWord bit 0: enable
constexpr std::uint16_t kStatusWordEnabled = 0x0002;  // TPDO1 StatusWord bit 1: running
constexpr std::uint32_t kCobHeartbeatBase = 0x700;    // heartbeat COB-ID = 0x700 + node id

constexpr int kN = hil_dbc::kNumDrives;
static_assert(kN == 8, "hil.idl's arrays are of 8 winches");

volatile sig_atomic_t g_stop = 0;
extern "C" void OnSignal(int) { g_stop = 1; }

std::int64_t MonoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

timespec ToTimespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}

[[noreturn]] void Usage(int code, const std::string& error = {}) {
  if (!error.empty()) {
    std::fprintf(stderr, "%s: %s (see --help)\n", kProgram, error.c_str());
    std::exit(code);
  }
  std::printf(
      "%s: stand-alone PID speed controller for the 8 winches, CANopen master of the drive network\n"
      "Usage: %s --name NAME --mode lockstep|realtime --domain N --can URI [--dds-xml FILE]\n"
      "          [--kp V_PER_RAD_S] [--ki V_PER_RAD] [--help]\n"
      "  --name NAME       node name (1..63 characters; hil/node_health, hil/lockstep_done key)\n"
      "  --mode MODE       lockstep (hil-simulator is the time master) or realtime (5 ms loop)\n"
      "  --domain N        DDS domain id, 0..232\n"
      "  --can URI         udp://LOCAL_PORT@REMOTE_HOST:REMOTE_PORT (cannelloni) or socketcan://IFACE\n"
      "  --dds-xml FILE    Cyclone DDS XML configuration for the domain (default: Cyclone's own)\n"
      "  --kp VALUE        proportional gain, V/(rad/s) (default %g)\n"
      "  --ki VALUE        integral gain, V/rad (default %g)\n"
      "  --help            this text\n"
      "Exit codes: 0 stopped by SIGINT/SIGTERM, 1 runtime error, 2 bad command line, 3 lockstep watchdog.\n",
      kProgram, kProgram, kDefaultKpVPerRadS, kDefaultKiVPerRad);
  std::exit(code);
}

// ------------------------------------------------------------------------------------------------
// DBC signals (little-endian)
// ------------------------------------------------------------------------------------------------
struct Frame {
  std::uint32_t id = 0;  // Linux can_id: bit 31 EFF, bit 30 RTR, bit 29 ERR
  std::uint8_t len = 0;
  std::uint8_t data[8] = {};
};

std::uint64_t LoadLe(const Frame& f) {
  std::uint64_t v = 0;
  for (int b = 0; b < 8; ++b) v |= static_cast<std::uint64_t>(b < f.len ? f.data[b] : 0) << (8 * b);
  return v;
}

std::uint64_t Mask(unsigned length) { return length >= 64 ? ~0ull : ((1ull << length) - 1); }

/// Physical value of signal s in frame f (nullopt-like: false if the frame is too short).
bool Decode(const hil_dbc::SignalDef& s, const Frame& f, double& out) {
  if (s.start + s.length > 8u * f.len) return false;
  std::uint64_t raw = (LoadLe(f) >> s.start) & Mask(s.length);
  double v;
  if (s.is_signed && s.length < 64 && (raw >> (s.length - 1)) & 1u) {
    v = static_cast<double>(static_cast<std::int64_t>(raw | ~Mask(s.length)));
  } else if (s.is_signed) {
    v = static_cast<double>(static_cast<std::int64_t>(raw));
  } else {
    v = static_cast<double>(raw);
  }
  out = v * s.factor + s.offset;
  return true;
}

/// Writes physical value `phys` into signal s of f (rounded to the raw step, clamped to the
/// raw range of the signal's bits).
void Encode(const hil_dbc::SignalDef& s, double phys, Frame& f) {
  double raw_d = std::round((phys - s.offset) / s.factor);
  const double lo = s.is_signed ? -std::ldexp(1.0, static_cast<int>(s.length) - 1) : 0.0;
  const double hi = s.is_signed ? std::ldexp(1.0, static_cast<int>(s.length) - 1) - 1.0
                                : std::ldexp(1.0, static_cast<int>(s.length)) - 1.0;
  if (!std::isfinite(raw_d)) raw_d = 0.0;
  raw_d = std::clamp(raw_d, lo, hi);
  const std::uint64_t raw = static_cast<std::uint64_t>(static_cast<std::int64_t>(raw_d)) & Mask(s.length);
  std::uint64_t v = LoadLe(f);
  v &= ~(Mask(s.length) << s.start);
  v |= raw << s.start;
  for (int b = 0; b < 8; ++b) f.data[b] = static_cast<std::uint8_t>(v >> (8 * b));
}

Frame MakeFrame(std::uint32_t id, unsigned dlc) {
  Frame f;
  f.id = id;
  f.len = static_cast<std::uint8_t>(dlc);
  return f;
}

// ------------------------------------------------------------------------------------------------
// CAN transports
// ------------------------------------------------------------------------------------------------
class CanLink {
 public:
  virtual ~CanLink() = default;
  virtual int fd() const = 0;
  /// Sends the frames in order; returns how many were sent.
  virtual std::size_t Send(const std::vector<Frame>& frames) = 0;
  /// Appends every frame waiting in the socket to `out`, without blocking.
  virtual void Receive(std::vector<Frame>& out) = 0;
  std::uint64_t errors = 0;
};

bool ParsePort(const std::string& s, int& port) {
  if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  port = std::atoi(s.c_str());
  return port >= 1 && port <= 65535;
}

/// cannelloni over UDP: [version 2, op 0 (DATA), seq, count (u16 BE)] then per frame
/// [can_id (u32 BE), len, data...].
class UdpLink final : public CanLink {
 public:
  static constexpr std::uint8_t kVersion = 2, kOpData = 0;
  static constexpr std::size_t kHeader = 5, kBatch = 64;

  /// rest = LOCAL_PORT@REMOTE_HOST:REMOTE_PORT (or LOCAL_HOST:LOCAL_PORT@...).
  static std::unique_ptr<UdpLink> Open(const std::string& rest, std::string& error) {
    const auto at = rest.find('@');
    if (at == std::string::npos) return error = "missing '@' between the local port and the remote", nullptr;
    std::string local_host = "0.0.0.0", local = rest.substr(0, at);
    if (const auto c = local.rfind(':'); c != std::string::npos) {
      local_host = local.substr(0, c);
      local = local.substr(c + 1);
    }
    int lport = 0, rport = 0;
    if (!ParsePort(local, lport)) return error = "local port '" + local + "' is not 1..65535", nullptr;
    const std::string hp = rest.substr(at + 1);
    const auto colon = hp.rfind(':');
    if (colon == std::string::npos || colon == 0) return error = "the remote must be REMOTE_HOST:REMOTE_PORT", nullptr;
    if (!ParsePort(hp.substr(colon + 1), rport))
      return error = "remote port '" + hp.substr(colon + 1) + "' is not 1..65535", nullptr;
    sockaddr_in remote{}, la{};
    if (!Resolve(hp.substr(0, colon), rport, remote, error)) return nullptr;
    if (!Resolve(local_host, lport, la, error)) return nullptr;
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) return error = std::string("socket: ") + std::strerror(errno), nullptr;
    const int buf = 1 << 20;
    ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buf, sizeof buf);
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &buf, sizeof buf);
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&la), sizeof la) != 0) {
      error = "cannot bind UDP port " + std::to_string(lport) + ": " + std::strerror(errno);
      ::close(fd);
      return nullptr;
    }
    return std::unique_ptr<UdpLink>(new UdpLink(fd, remote));
  }
  ~UdpLink() override { ::close(fd_); }
  int fd() const override { return fd_; }

  std::size_t Send(const std::vector<Frame>& frames) override {
    std::size_t sent = 0;
    for (std::size_t first = 0; first < frames.size(); first += kBatch) {
      const std::size_t n = std::min(kBatch, frames.size() - first);
      std::uint8_t buf[kHeader + kBatch * 13];
      buf[0] = kVersion;
      buf[1] = kOpData;
      buf[2] = seq_++;
      buf[3] = static_cast<std::uint8_t>(n >> 8);
      buf[4] = static_cast<std::uint8_t>(n);
      std::size_t p = kHeader;
      for (std::size_t i = first; i < first + n; ++i) {
        const Frame& f = frames[i];
        const std::uint32_t id = htonl(f.id);
        std::memcpy(buf + p, &id, 4);
        const std::uint8_t len = std::min<std::uint8_t>(f.len, 8);
        buf[p + 4] = len;
        p += 5;
        if (!(f.id & CAN_RTR_FLAG)) {  // a remote frame carries no data bytes
          std::memcpy(buf + p, f.data, len);
          p += len;
        }
      }
      bool ok = false;
      for (int attempt = 0; attempt < 10 && !ok; ++attempt) {
        const ssize_t r = ::sendto(fd_, buf, p, 0, reinterpret_cast<const sockaddr*>(&remote_), sizeof remote_);
        if (r == static_cast<ssize_t>(p)) ok = true;
        else if (r < 0 && (errno == ECONNREFUSED || errno == EINTR || errno == ENOBUFS || errno == EAGAIN)) continue;
        else break;
      }
      if (ok) sent += n;
      else errors += n;
    }
    return sent;
  }

  void Receive(std::vector<Frame>& out) override {
    std::uint8_t buf[2048];
    for (;;) {
      const ssize_t r = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (r < 0) {
        if (errno == EINTR || errno == ECONNREFUSED) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) ++errors;
        return;
      }
      Unpack(buf, static_cast<std::size_t>(r), out);
    }
  }

 private:
  UdpLink(int fd, sockaddr_in remote) : fd_(fd), remote_(remote) {}

  static bool Resolve(const std::string& host, int port, sockaddr_in& out, std::string& error) {
    addrinfo hints{};
    hints.ai_family = AF_INET;
    hints.ai_socktype = SOCK_DGRAM;
    addrinfo* res = nullptr;
    const int g = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res);
    if (g != 0 || res == nullptr) {
      error = "cannot resolve host '" + host + "': " + gai_strerror(g);
      return false;
    }
    std::memcpy(&out, res->ai_addr, sizeof out);
    ::freeaddrinfo(res);
    return true;
  }

  void Unpack(const std::uint8_t* buf, std::size_t size, std::vector<Frame>& out) {
    if (size < kHeader || buf[0] != kVersion || buf[1] != kOpData) {
      ++errors;
      return;
    }
    const std::size_t count = (static_cast<std::size_t>(buf[3]) << 8) | buf[4];
    std::size_t p = kHeader;
    for (std::size_t i = 0; i < count; ++i) {
      if (p + 5 > size) {
        ++errors;
        return;
      }
      std::uint32_t id;
      std::memcpy(&id, buf + p, 4);
      Frame f;
      f.id = ntohl(id);
      const std::uint8_t len = buf[p + 4];
      p += 5;
      if (len > 8) {  // CAN FD (bit 7) or garbage: not ours
        ++errors;
        return;
      }
      f.len = len;
      if (!(f.id & CAN_RTR_FLAG)) {
        if (p + len > size) {
          ++errors;
          return;
        }
        std::memcpy(f.data, buf + p, len);
        p += len;
      }
      out.push_back(f);
    }
  }

  int fd_;
  sockaddr_in remote_;
  std::uint8_t seq_ = 0;
};

/// SocketCAN: a CAN_RAW socket bound to one interface.
class SocketCanLink final : public CanLink {
 public:
  static std::unique_ptr<SocketCanLink> Open(const std::string& iface, std::string& error) {
    if (iface.empty() || iface.size() >= IFNAMSIZ) return error = "IFACE must have 1..15 characters", nullptr;
    const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) return error = std::string("socket(PF_CAN): ") + std::strerror(errno), nullptr;
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, iface.c_str(), IFNAMSIZ - 1);
    if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
      error = "no CAN interface '" + iface + "': " + std::strerror(errno);
      ::close(fd);
      return nullptr;
    }
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      error = "cannot bind to '" + iface + "': " + std::strerror(errno);
      ::close(fd);
      return nullptr;
    }
    return std::unique_ptr<SocketCanLink>(new SocketCanLink(fd));
  }
  ~SocketCanLink() override { ::close(fd_); }
  int fd() const override { return fd_; }

  std::size_t Send(const std::vector<Frame>& frames) override {
    std::size_t sent = 0;
    for (const Frame& f : frames) {
      can_frame cf{};
      cf.can_id = f.id;
      cf.can_dlc = std::min<std::uint8_t>(f.len, 8);
      std::memcpy(cf.data, f.data, cf.can_dlc);
      bool ok = false;
      for (int attempt = 0; attempt < 10 && !ok; ++attempt) {
        const ssize_t r = ::write(fd_, &cf, sizeof cf);
        if (r == static_cast<ssize_t>(sizeof cf)) ok = true;
        else if (r < 0 && (errno == EINTR || errno == ENOBUFS || errno == EAGAIN)) continue;
        else break;
      }
      if (ok) ++sent;
      else ++errors;
    }
    return sent;
  }

  void Receive(std::vector<Frame>& out) override {
    for (;;) {
      can_frame cf{};
      const ssize_t r = ::recv(fd_, &cf, sizeof cf, MSG_DONTWAIT);
      if (r < 0) {
        if (errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) ++errors;
        return;
      }
      if (r != static_cast<ssize_t>(sizeof cf) || (cf.can_id & CAN_ERR_FLAG)) continue;
      Frame f;
      f.id = cf.can_id;
      f.len = std::min<std::uint8_t>(cf.can_dlc, 8);
      std::memcpy(f.data, cf.data, f.len);
      out.push_back(f);
    }
  }

 private:
  explicit SocketCanLink(int fd) : fd_(fd) {}
  int fd_;
};

std::unique_ptr<CanLink> OpenCan(const std::string& uri, std::string& error) {
  const std::string udp = "udp://", scan = "socketcan://";
  if (uri.rfind(udp, 0) == 0) return UdpLink::Open(uri.substr(udp.size()), error);
  if (uri.rfind(scan, 0) == 0) return SocketCanLink::Open(uri.substr(scan.size()), error);
  error = "expected udp://LOCAL_PORT@REMOTE_HOST:REMOTE_PORT or socketcan://IFACE";
  return nullptr;
}

// ------------------------------------------------------------------------------------------------
// Command line
// ------------------------------------------------------------------------------------------------
struct Options {
  std::string name;
  bool lockstep = true;
  bool mode_set = false;
  long domain = -1;
  std::string can;
  std::string dds_xml;
  std::string dds_xml_text;
  double kp = kDefaultKpVPerRadS;
  double ki = kDefaultKiVPerRad;
};

std::string Quote(const std::string& flag, const std::string& value, const std::string& expected) {
  return flag + ": value '" + value + "' is not valid; expected " + expected;
}

bool ParseDouble(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(s.c_str(), &end);
  return errno == 0 && end && *end == '\0' && std::isfinite(out);
}

Options ParseArgs(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    std::string flag = argv[i], value;
    bool has_value = false;
    if (flag == "--help" || flag == "-h") Usage(0);
    if (const auto eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = flag.substr(eq + 1);
      flag = flag.substr(0, eq);
      has_value = true;
    }
    static const char* const kKnown[] = {"--name", "--mode", "--domain", "--can", "--dds-xml", "--kp", "--ki"};
    if (std::find_if(std::begin(kKnown), std::end(kKnown), [&](const char* k) { return flag == k; }) ==
        std::end(kKnown))
      Usage(2, "unknown flag '" + flag + "'" + (has_value ? " (value '" + value + "')" : std::string()));
    if (!has_value) {
      if (i + 1 >= argc) Usage(2, flag + ": missing value");
      value = argv[++i];
    }
    if (flag == "--name") {
      if (value.empty() || value.size() > 63) Usage(2, Quote(flag, value, "a node name of 1..63 characters"));
      o.name = value;
    } else if (flag == "--mode") {
      if (value != "lockstep" && value != "realtime") Usage(2, Quote(flag, value, "lockstep or realtime"));
      o.lockstep = value == "lockstep";
      o.mode_set = true;
    } else if (flag == "--domain") {
      char* end = nullptr;
      errno = 0;
      const long d = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || errno != 0 || *end != '\0' || d < 0 || d > 232)
        Usage(2, Quote(flag, value, "an integer in 0..232"));
      o.domain = d;
    } else if (flag == "--can") {
      o.can = value;
    } else if (flag == "--dds-xml") {
      std::ifstream in(value);
      if (!in) Usage(2, Quote(flag, value, "a readable Cyclone DDS XML file"));
      std::stringstream ss;
      ss << in.rdbuf();
      o.dds_xml = value;
      o.dds_xml_text = ss.str();
      if (o.dds_xml_text.find("<") == std::string::npos) Usage(2, Quote(flag, value, "a Cyclone DDS XML file"));
    } else if (flag == "--kp" || flag == "--ki") {
      double g = 0;
      if (!ParseDouble(value, g) || g < 0.0 || g > 100.0) Usage(2, Quote(flag, value, "a number in [0, 100]"));
      (flag == "--kp" ? o.kp : o.ki) = g;
    }
  }
  if (o.name.empty()) Usage(2, "--name: missing (required)");
  if (!o.mode_set) Usage(2, "--mode: missing (required)");
  if (o.domain < 0) Usage(2, "--domain: missing (required)");
  if (o.can.empty()) Usage(2, "--can: missing (required)");
  return o;
}

// ------------------------------------------------------------------------------------------------
// DDS helpers
// ------------------------------------------------------------------------------------------------
[[noreturn]] void DdsFail(const char* what, dds_return_t rc) {
  std::fprintf(stderr, "%s: %s failed: %s\n", kProgram, what, dds_strretcode(rc));
  std::exit(1);
}

dds_entity_t Check(dds_entity_t e, const char* what) {
  if (e < 0) DdsFail(what, e);
  return e;
}

/// The keep-last-`depth` (1 unless told), reliable, transient-local base every topic of this
/// node uses.
dds_qos_t* BaseQos(int depth = 1) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}
void AddDurabilityService(dds_qos_t* q) {
  dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, 1, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED);
}

/// Takes every sample of `reader`; the valid ones go to `sink` in order.
template <typename T, typename Sink>
int TakeAll(dds_entity_t reader, Sink sink) {
  constexpr int kMax = 8;
  T buf[kMax];
  void* ptrs[kMax];
  dds_sample_info_t si[kMax];
  for (int i = 0; i < kMax; ++i) ptrs[i] = &buf[i];
  int total = 0;
  for (;;) {
    const dds_return_t n = dds_take(reader, ptrs, si, kMax, kMax);
    if (n <= 0) return total;
    for (int i = 0; i < n; ++i)
      if (si[i].valid_data) {
        sink(buf[i]);
        ++total;
      }
    if (n < kMax) return total;
  }
}

void CopyName(char* dst, std::size_t size, const std::string& s) {
  std::memset(dst, 0, size);
  std::strncpy(dst, s.c_str(), size - 1);
}

// ------------------------------------------------------------------------------------------------
// The node
// ------------------------------------------------------------------------------------------------
struct DriveView {
  bool tpdo_seen = false;
  bool tpdo_fresh = false;        // a TPDO1 arrived since the last SYNC
  std::int64_t tpdo_mono_ns = 0;  // CLOCK_MONOTONIC of the last TPDO1
  double speed_rad_s = 0.0;
  double pressure_pa = 0.0;
  std::uint16_t status_word = 0;
  int nmt_state = -1;  // last heartbeat, -1: none yet
};

struct PidState {
  double integral = 0.0;  // rad
};

class Node {
 public:
  explicit Node(const Options& o) : o_(o) {
    std::string err;
    can_ = OpenCan(o.can, err);
    if (!can_) Usage(2, "--can: value '" + o.can + "': " + err);
    for (int i = 0; i < kN; ++i)
      drive_node_id_[i] = static_cast<std::uint8_t>(hil_dbc::kHeartbeatId[i] - kCobHeartbeatBase);
    SetUpDds();
  }

  int Run() {
    const int rc = o_.lockstep ? RunLockstep() : RunRealTime();
    Leave();
    return rc;
  }

 private:
  // --- DDS ---------------------------------------------------------------------------------------
  void SetUpDds() {
    const auto dom = static_cast<dds_domainid_t>(o_.domain);
    if (!o_.dds_xml_text.empty()) {
      domain_ = dds_create_domain(dom, o_.dds_xml_text.c_str());
      if (domain_ < 0)
        Usage(2, "--dds-xml: value '" + o_.dds_xml + "' was rejected by dds_create_domain (" + dds_strretcode(domain_) +
                     "); expected a valid Cyclone DDS XML configuration");
    }
    participant_ = Check(dds_create_participant(dom, nullptr, nullptr), "dds_create_participant");
    t_instr_ = Check(dds_create_topic(participant_, &hil_WinchSpeedInstructions_desc, "hil/winch_speed_instructions",
                                      nullptr, nullptr),
                     "dds_create_topic(hil/winch_speed_instructions)");
    t_states_ = Check(dds_create_topic(participant_, &hil_WinchStates_desc, "hil/winch_states", nullptr, nullptr),
                      "dds_create_topic(hil/winch_states)");
    t_health_ = Check(dds_create_topic(participant_, &hil_NodeHealth_desc, "hil/node_health", nullptr, nullptr),
                      "dds_create_topic(hil/node_health)");
    {
      // Keep-last 4: in lockstep the instruction of step k (t_k) may already be in when this
      // node, at step k, needs that of t_k-1.
      dds_qos_t* q = BaseQos(kInstructionDepth);
      r_instr_ = Check(dds_create_reader(participant_, t_instr_, q, nullptr),
                       "dds_create_reader(hil/winch_speed_instructions)");
      dds_delete_qos(q);
    }
    {
      dds_qos_t* q = BaseQos();
      AddDurabilityService(q);
      dds_qset_deadline(q, DDS_MSECS(100));
      w_states_ = Check(dds_create_writer(participant_, t_states_, q, nullptr), "dds_create_writer(hil/winch_states)");
      dds_delete_qos(q);
      if (o_.lockstep) {
        // The priming sample (docs/icd.md, "Lockstep"): its readers join once it is in.
        hil_WinchStates prime{};
        prime.seq = 0;
        Check(dds_write(w_states_, &prime), "dds_write(hil/winch_states priming sample)");
      }
    }
    {
      dds_qos_t* q = BaseQos();
      AddDurabilityService(q);
      dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(3));
      w_health_ = Check(dds_create_writer(participant_, t_health_, q, nullptr), "dds_create_writer(hil/node_health)");
      dds_delete_qos(q);
    }
    waitset_ = Check(dds_create_waitset(participant_), "dds_create_waitset");
    rc_instr_ = Check(dds_create_readcondition(r_instr_, DDS_ANY_STATE), "dds_create_readcondition");
    Check(dds_waitset_attach(waitset_, rc_instr_, 0), "dds_waitset_attach");
    if (o_.lockstep) {  // no tick reader: the time of a step is counted here (t_k = k * 5 ms)
      t_done_ = Check(dds_create_topic(participant_, &hil_LockstepDone_desc, "hil/lockstep_done", nullptr, nullptr),
                      "dds_create_topic(hil/lockstep_done)");
      dds_qos_t* q = BaseQos();
      AddDurabilityService(q);
      dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
      w_done_ = Check(dds_create_writer(participant_, t_done_, q, nullptr), "dds_create_writer(hil/lockstep_done)");
      dds_delete_qos(q);
    }
    CopyName(health_.node_name, sizeof health_.node_name, o_.name);
    health_.role = hil_ROLE_SPEED_CONTROLLER;
    health_.loop_period_ns = kPeriodNs;
    CopyName(done_.node_name, sizeof done_.node_name, o_.name);
  }

  void Write(dds_entity_t writer, const void* sample, const char* what) {
    const dds_return_t rc = dds_write(writer, sample);
    if (rc < 0) {
      ++errors_;
      std::fprintf(stderr, "%s: dds_write(%s): %s\n", kProgram, what, dds_strretcode(rc));
    } else {
      ++messages_sent_;
    }
  }

  void PublishHealth(std::int64_t sample_time_ns) {
    health_.seq = ++health_seq_;
    health_.sample_time_ns = sample_time_ns;
    health_.publish_time_ns = MonoNs();
    health_.state = hil_NODE_RUNNING;
    health_.messages_received = messages_received_;
    health_.errors = errors_ + can_->errors;
    health_.overruns = overruns_;
    if (jitter_count_ > 0) {
      health_.jitter_min_ns = jitter_min_;
      health_.jitter_max_ns = jitter_max_;
      health_.jitter_p99_ns = jitter_max_;  // no histogram: the maximum bounds the 99th percentile
      health_.jitter_mean_ns = jitter_sum_ / jitter_count_;
    }
    jitter_count_ = jitter_sum_ = jitter_max_ = 0;
    jitter_min_ = INT64_MAX;
    health_.messages_sent = messages_sent_;
    Write(w_health_, &health_, "hil/node_health");
  }

  void PublishDone(std::int64_t step, std::int64_t next_step, std::int64_t sample_time_ns) {
    done_.seq = ++done_seq_;
    done_.sample_time_ns = sample_time_ns;
    done_.publish_time_ns = MonoNs();
    done_.step = step;
    done_.next_step = next_step;
    done_.can_frames_sent = frames_sent_;
    Write(w_done_, &done_, "hil/lockstep_done");
  }

  void Leave() {
    health_.state = hil_NODE_STOPPING;
    health_.publish_time_ns = MonoNs();
    dds_dispose(w_health_, &health_);
    dds_wait_for_acks(w_health_, DDS_MSECS(200));
    dds_delete(participant_);
    if (domain_ > 0) dds_delete(domain_);
  }

  /// Takes every instruction sample, keeping the latest (instr_, real time) and the last few
  /// by their step (ring_, lockstep); true if there was a new one.
  bool TakeInstructions() {
    const int n = TakeAll<hil_WinchSpeedInstructions>(r_instr_, [&](const hil_WinchSpeedInstructions& s) {
      if (s.seq == 0) return;  // a priming sample (docs/icd.md, "Lockstep"): not data
      instr_ = s;
      have_instr_ = true;
      if (s.sample_time_ns >= 0) {
        const std::size_t slot = RingSlot(s.sample_time_ns);
        ring_[slot] = s;
        ring_valid_[slot] = true;
      }
    });
    messages_received_ += static_cast<std::uint64_t>(n);
    return n > 0;
  }
  static std::size_t RingSlot(std::int64_t t_ns) {
    return static_cast<std::size_t>((t_ns / kPeriodNs) % kInstructionDepth);
  }
  /// Lockstep: the instruction stamped exactly t_ns, or nullptr if it is not in (yet).
  const hil_WinchSpeedInstructions* InstructionAt(std::int64_t t_ns) const {
    const std::size_t slot = RingSlot(t_ns);
    return ring_valid_[slot] && ring_[slot].sample_time_ns == t_ns ? &ring_[slot] : nullptr;
  }

  // --- CAN ---------------------------------------------------------------------------------------
  void SendFrames(std::vector<Frame>& frames) {
    if (frames.empty()) return;
    frames_sent_ += can_->Send(frames);
    frames.clear();
  }

  Frame NmtStart(std::uint8_t node) const {
    Frame f = MakeFrame(hil_dbc::kNmtId, hil_dbc::kNmtDlc);
    Encode(hil_dbc::kNmtCommandSpecifier, hil_dbc::kNmtStart, f);
    Encode(hil_dbc::kNmtNodeId, node, f);
    return f;
  }
  Frame Heartbeat() const {
    Frame f = MakeFrame(hil_dbc::kMasterHeartbeatId, hil_dbc::kHeartbeatDlc);
    Encode(hil_dbc::kNmtState, hil_dbc::kNmtStateOperational, f);
    return f;
  }
  Frame Sync() {
    sync_counter_ = sync_counter_ >= static_cast<int>(hil_dbc::kSyncCounter.max)
                        ? static_cast<int>(hil_dbc::kSyncCounter.min)
                        : sync_counter_ + 1;
    Frame f = MakeFrame(hil_dbc::kSyncId, hil_dbc::kSyncDlc);
    Encode(hil_dbc::kSyncCounter, sync_counter_, f);
    return f;
  }

  /// Reads every waiting frame and updates the drives' state; answers a drive that reports
  /// boot-up or pre-operational with an NMT start.
  void PumpCan() {
    rx_.clear();
    can_->Receive(rx_);
    const std::int64_t now = MonoNs();
    for (const Frame& f : rx_) {
      if (f.id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) continue;
      const std::uint32_t id = f.id & CAN_SFF_MASK;
      for (int i = 0; i < kN; ++i) {
        DriveView& d = drive_[i];
        if (id == hil_dbc::kTpdo1Id[i]) {
          double v = 0, p = 0, sw = 0;
          if (!Decode(hil_dbc::kMotorSpeed[i], f, v) || !Decode(hil_dbc::kLoadPressure[i], f, p) ||
              !Decode(hil_dbc::kStatusWord[i], f, sw)) {
            ++errors_;
            break;
          }
          d.speed_rad_s = v;
          d.pressure_pa = p;
          d.status_word = static_cast<std::uint16_t>(sw);
          d.tpdo_seen = d.tpdo_fresh = true;
          d.tpdo_mono_ns = now;
          break;
        }
        if (id == hil_dbc::kHeartbeatId[i]) {
          double st = 0;
          if (!Decode(hil_dbc::kDriveNmtState[i], f, st)) break;
          d.nmt_state = static_cast<int>(st);
          if (d.nmt_state == hil_dbc::kNmtStatePreOperational || d.nmt_state == hil_dbc::kNmtStateBootUp)
            tx_.push_back(NmtStart(drive_node_id_[i]));
          break;
        }
      }
    }
    SendFrames(tx_);
  }

  bool AllFresh() const {
    for (const DriveView& d : drive_)
      if (!d.tpdo_fresh) return false;
    return true;
  }

  // --- the law -----------------------------------------------------------------------------------
  static double MPerMinToRadPerS(double v) { return v / 60.0 * kReductionRatio / kDrumRadiusM; }
  static double RadPerSToMPerMin(double w) { return w * kDrumRadiusM / kReductionRatio * 60.0; }

  /// One cycle: the PID of every winch with the references of instr_, the RPDO1s (sent), the
  /// winch states in `st` (published by the caller, PublishStates). drive_ok[i] false or
  /// !instructions_ok: 0 V with the enable bit clear, the integrator reset.
  void Control(bool instructions_ok, const bool drive_ok[kN], hil_WinchStates& st) {
    st = hil_WinchStates{};
    for (int i = 0; i < kN; ++i) {
      const DriveView& d = drive_[i];
      double u = 0.0;
      bool enable = false;
      if (instructions_ok && drive_ok[i]) {
        const double r = MPerMinToRadPerS(instr_.speed_m_per_min[i]);
        const double e = r - d.speed_rad_s;
        const double integral = pid_[i].integral + e * kPeriodS;
        const double u_raw = o_.kp * e + o_.ki * integral;
        if (std::isfinite(u_raw)) {
          u = std::clamp(u_raw, -kValveLimitV, kValveLimitV);
          if (u == u_raw) pid_[i].integral = integral;  // hold the integrator while saturated
          enable = true;
        } else {
          pid_[i] = PidState{};  // never pass on NaN: 0 V, disabled
        }
      } else {
        pid_[i] = PidState{};
      }
      Frame f = MakeFrame(hil_dbc::kRpdo1Id[i], hil_dbc::kRpdo1Dlc[i]);
      Encode(hil_dbc::kValveCmd[i], u, f);
      Encode(hil_dbc::kControlWord[i], enable ? kControlWordEnable : 0, f);
      tx_.push_back(f);

      const double w = std::isfinite(d.speed_rad_s) ? d.speed_rad_s : 0.0;
      st.speed_rad_per_s[i] = w;
      st.speed_m_per_min[i] = RadPerSToMPerMin(w);
      st.load_pressure_pa[i] = std::isfinite(d.pressure_pa) ? d.pressure_pa : 0.0;
      st.valve_v[i] = u;
      st.drive_state[i] = !d.tpdo_seen                           ? hil_DRIVE_STATE_OFF
                          : (d.status_word & kStatusWordEnabled) ? hil_DRIVE_STATE_RUNNING
                                                                 : hil_DRIVE_STATE_READY;
      st.fault_flags[i] = 0;
    }
    SendFrames(tx_);
  }
  void PublishStates(hil_WinchStates& st, std::int64_t sample_time_ns) {
    st.seq = ++states_seq_;
    st.sample_time_ns = sample_time_ns;
    st.publish_time_ns = MonoNs();
    Write(w_states_, &st, "hil/winch_states");
  }

  // --- lockstep ----------------------------------------------------------------------------------
  enum class WaitOn { kDds, kCan };

  /// Waits until ready() (checked after taking every DDS sample and CAN frame), blocking on the
  /// DDS wait set or on the CAN socket. false: stop requested. Watchdog: exit 3.
  template <typename Ready>
  bool WaitFor(Ready ready, WaitOn on, const char* what, std::int64_t step) {
    const std::int64_t start = MonoNs();
    for (;;) {
      PumpCan();
      if (ready()) return true;
      if (g_stop) return false;
      const std::int64_t waited = MonoNs() - start;
      if (waited > kWatchdogNs) {
        std::fprintf(stderr, "%s: lockstep watchdog: step %lld waited %.1f s for %s; exiting\n", kProgram,
                     static_cast<long long>(step), static_cast<double>(waited) * 1e-9, what);
        std::fflush(stderr);
        dds_delete(participant_);
        std::exit(3);
      }
      if (on == WaitOn::kDds) {
        dds_waitset_wait(waitset_, nullptr, 0, kPollSliceNs);
      } else {
        pollfd p{can_->fd(), POLLIN, 0};
        const timespec ts = ToTimespec(kPollSliceNs);
        ::ppoll(&p, 1, &ts, nullptr);
      }
    }
  }

  /// True once a reader matches the done writer (the simulator's), false at the timeout.
  bool WaitForCoordinator(dds_duration_t timeout_ns) {
    Check(dds_set_status_mask(w_done_, DDS_PUBLICATION_MATCHED_STATUS), "dds_set_status_mask");
    const dds_entity_t ws = Check(dds_create_waitset(participant_), "dds_create_waitset");
    Check(dds_waitset_attach(ws, w_done_, 0), "dds_waitset_attach");
    const dds_time_t until = dds_time() + timeout_ns;
    bool matched = false;
    for (;;) {
      dds_publication_matched_status_t st;
      Check(dds_get_publication_matched_status(w_done_, &st), "dds_get_publication_matched_status");
      if (st.current_count > 0) {
        matched = true;
        break;
      }
      if (dds_time() >= until) break;
      dds_waitset_wait_until(ws, nullptr, 0, until);
    }
    dds_delete(ws);
    return matched;
  }

  /// Lockstep (the drives' "deferred" mode: every frame sent during step k reaches them at
  /// t_k+1). No ticks are read: t_k = k * 5 ms. On joining: NMT start-all, our heartbeat and the
  /// SYNC of step 0, then the join report with that frame count. Step k: the eight TPDO1s
  /// answering the last SYNC (state at t_k); layer 2's instruction stamped t_k-1 (none for k = 0:
  /// every reference 0); the PID; the RPDO1s; the SYNC of step k+1 (and our heartbeat every
  /// 100 ms of t_k+1); hil/winch_states at t_k; hil/lockstep_done with the frames sent so far.
  int RunLockstep() {
    // The time master's reader of done reports first (docs/icd.md, "Lockstep", join): the
    // simulator opens its CAN link before it, so the frames of joining below are not sent into a
    // port nobody has bound yet.
    if (!WaitForCoordinator(30'000'000'000LL)) {
      std::fprintf(stderr, "%s: no reader of hil/lockstep_done (hil-simulator) within 30 s; exiting\n", kProgram);
      return 3;
    }
    for (DriveView& d : drive_) d.tpdo_fresh = false;
    tx_.push_back(NmtStart(0));
    tx_.push_back(Heartbeat());
    tx_.push_back(Sync());  // SYNC of step 0
    SendFrames(tx_);
    PublishHealth(0);
    PublishDone(-1, 0, 0);  // joined, with the count of the frames above
    std::fprintf(stderr, "%s: %s joined lockstep (domain %ld, CAN %s, Kp %g V/(rad/s), Ki %g V/rad)\n", kProgram,
                 o_.name.c_str(), o_.domain, o_.can.c_str(), o_.kp, o_.ki);
    const bool all_ok[kN] = {true, true, true, true, true, true, true, true};
    std::int64_t k = 0;
    for (; !g_stop; ++k) {
      const std::int64_t t = k * kPeriodNs;
      // The TPDO1s answering the SYNC sent at the end of step k-1 (on joining for k = 0).
      if (!WaitFor(
              [&] {
                TakeInstructions();  // keep the reader drained while the drives are awaited
                return AllFresh();
              },
              WaitOn::kCan, "TPDO1 of every drive (CAN, from hil-simulator)", k))
        break;
      for (DriveView& d : drive_) d.tpdo_fresh = false;
      // Layer 2's instruction of the previous step: hil-master computes step k while this node
      // does, so its output of t_k-1 is the one layer 3 uses at t_k.
      if (k == 0) {
        instr_ = hil_WinchSpeedInstructions{};  // no instruction yet: every reference 0
      } else {
        const std::int64_t t_prev = t - kPeriodNs;
        if (!WaitFor(
                [&] {
                  TakeInstructions();
                  return InstructionAt(t_prev) != nullptr;
                },
                WaitOn::kDds, "hil/winch_speed_instructions from hil-master", k))
          break;
        instr_ = *InstructionAt(t_prev);
      }
      hil_WinchStates st;
      Control(true, all_ok, st);  // PID and the RPDO1s
      const std::int64_t t_next = t + kPeriodNs;
      tx_.push_back(Sync());  // SYNC of step k+1
      if (t_next % kHeartbeatPeriodNs == 0) tx_.push_back(Heartbeat());
      SendFrames(tx_);
      PublishStates(st, t);
      if (k % kHealthEverySteps == 0) PublishHealth(t);
      PublishDone(k, k + 1, t);
    }
    std::fprintf(stderr, "%s: stopped after step %lld, %llu CAN frames sent\n", kProgram, static_cast<long long>(k - 1),
                 static_cast<unsigned long long>(frames_sent_));
    return 0;
  }

  // --- real time ---------------------------------------------------------------------------------
  int RunRealTime() {
    std::fprintf(stderr, "%s: %s running in real time (domain %ld, CAN %s, Kp %g V/(rad/s), Ki %g V/rad)\n", kProgram,
                 o_.name.c_str(), o_.domain, o_.can.c_str(), o_.kp, o_.ki);
    std::int64_t next = MonoNs();
    PublishHealth(next);
    std::int64_t next_health = next + kHealthPeriodNs;
    std::int64_t next_heartbeat = next;
    std::int64_t last_instr = 0;
    bool started = false;
    while (!g_stop) {
      const timespec wake = ToTimespec(next);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR && !g_stop) {
      }
      if (g_stop) break;
      const std::int64_t now = MonoNs();
      const std::int64_t late = now - next;
      jitter_min_ = std::min(jitter_min_, late);
      jitter_max_ = std::max(jitter_max_, late);
      jitter_sum_ += late;
      ++jitter_count_;
      PumpCan();
      if (!started) {
        tx_.push_back(NmtStart(0));
        started = true;
      }
      if (now >= next_heartbeat) {
        tx_.push_back(Heartbeat());
        next_heartbeat += kHeartbeatPeriodNs;
        if (next_heartbeat <= now) next_heartbeat = now + kHeartbeatPeriodNs;
      }
      tx_.push_back(Sync());
      for (DriveView& d : drive_) d.tpdo_fresh = false;
      SendFrames(tx_);
      // The drives answer the SYNC at once: wait up to half a period for their TPDO1s.
      const std::int64_t until = now + kTpdoWaitNs;
      for (;;) {
        PumpCan();
        if (AllFresh() || g_stop) break;
        const std::int64_t left = until - MonoNs();
        if (left <= 0) break;
        pollfd p{can_->fd(), POLLIN, 0};
        const timespec ts = ToTimespec(left);
        ::ppoll(&p, 1, &ts, nullptr);
      }
      if (TakeInstructions()) last_instr = MonoNs();
      const std::int64_t t = MonoNs();
      const bool instr_ok = have_instr_ && t - last_instr <= kInstructionTimeoutNs;
      bool drive_ok[kN];
      for (int i = 0; i < kN; ++i) drive_ok[i] = drive_[i].tpdo_seen && t - drive_[i].tpdo_mono_ns <= kDriveTimeoutNs;
      hil_WinchStates st;
      Control(instr_ok, drive_ok, st);
      PublishStates(st, t);
      if (instr_ok != instr_reported_ok_) {
        std::fprintf(stderr, "%s: speed instructions %s\n", kProgram,
                     instr_ok ? "received" : "lost (none for 100 ms): every valve 0 V, drives disabled");
        instr_reported_ok_ = instr_ok;
      }
      if (now >= next_health) {
        PublishHealth(now);
        next_health += kHealthPeriodNs;
        if (next_health <= now) next_health = now + kHealthPeriodNs;
      }
      next += kPeriodNs;
      const std::int64_t after = MonoNs();
      if (next <= after) {  // overrun: skip the periods missed, keep the phase
        const std::int64_t missed = (after - next) / kPeriodNs + 1;
        overruns_ += static_cast<std::uint64_t>(missed);
        next += missed * kPeriodNs;
      }
    }
    std::fprintf(stderr, "%s: stopped, %llu CAN frames sent\n", kProgram,
                 static_cast<unsigned long long>(frames_sent_));
    return 0;
  }

  Options o_;
  std::unique_ptr<CanLink> can_;
  std::uint8_t drive_node_id_[kN] = {};
  DriveView drive_[kN];
  PidState pid_[kN];
  std::vector<Frame> rx_, tx_;
  int sync_counter_ = 0;
  std::uint64_t frames_sent_ = 0;

  dds_entity_t domain_ = 0, participant_ = 0, waitset_ = 0;
  dds_entity_t t_instr_ = 0, t_states_ = 0, t_health_ = 0, t_done_ = 0;
  dds_entity_t r_instr_ = 0, rc_instr_ = 0;
  dds_entity_t w_states_ = 0, w_health_ = 0, w_done_ = 0;
  hil_NodeHealth health_{};
  hil_LockstepDone done_{};
  hil_WinchSpeedInstructions instr_{};
  bool have_instr_ = false;
  hil_WinchSpeedInstructions ring_[kInstructionDepth] = {};  // lockstep: the last few, by step
  bool ring_valid_[kInstructionDepth] = {};
  bool instr_reported_ok_ = false;  // real time: what was last logged about the instructions
  std::uint64_t health_seq_ = 0, done_seq_ = 0, states_seq_ = 0;
  std::uint64_t messages_sent_ = 0, messages_received_ = 0, errors_ = 0, overruns_ = 0;
  std::int64_t jitter_min_ = INT64_MAX, jitter_max_ = 0, jitter_sum_ = 0, jitter_count_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = ParseArgs(argc, argv);
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking wait returns on the signal
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
  Node node(o);
  return node.Run();
}
