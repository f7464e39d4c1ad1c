// OpenBus, the virtual bus, the file-descriptor base and the cannelloni UDP transport.
#include "interfaces/can/bus.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/sock_diag.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <condition_variable>
#include <cstring>
#include <ctime>
#include <map>
#include <mutex>
#include <vector>

#include <boost/asio/post.hpp>

#include "interfaces/can/bus_fd.hpp"
#include "interfaces/time/clock.hpp"

namespace hil::can {

std::size_t PackCannelloni(std::span<const CanFrame> frames, std::uint8_t seq, std::uint8_t* buf, std::size_t size) {
  std::size_t need = kCannelloniHeaderSize;
  for (const CanFrame& f : frames) need += 5 + std::min<std::size_t>(f.dlc, 8);
  if (need > size || frames.size() > 0xFFFF) return 0;
  buf[0] = kCannelloniVersion;
  buf[1] = kCannelloniOpData;
  buf[2] = seq;
  buf[3] = static_cast<std::uint8_t>(frames.size() >> 8);
  buf[4] = static_cast<std::uint8_t>(frames.size());
  std::size_t p = kCannelloniHeaderSize;
  for (const CanFrame& f : frames) {
    const std::uint32_t id = htonl(ToLinuxId(f));
    std::memcpy(buf + p, &id, 4);
    const std::uint8_t len = std::min<std::uint8_t>(f.dlc, 8);
    buf[p + 4] = len;
    p += 5;
    if (!(f.id & kRtrFlag) || f.error) {  // cannelloni sends no data bytes for a remote frame
      std::memcpy(buf + p, f.data, len);
      p += len;
    }
  }
  return p;
}

int UnpackCannelloni(const std::uint8_t* buf, std::size_t size, const std::function<void(const CanFrame&)>& sink,
                     const char** reason) {
  auto fail = [&](const char* r) {
    if (reason) *reason = r;
    return -1;
  };
  if (size < kCannelloniHeaderSize) return fail("cannelloni: packet shorter than its header");
  if (buf[0] != kCannelloniVersion) return fail("cannelloni: unsupported version");
  if (buf[1] != kCannelloniOpData) return fail("cannelloni: not a DATA packet");
  const std::size_t count = (static_cast<std::size_t>(buf[3]) << 8) | buf[4];
  std::size_t p = kCannelloniHeaderSize;
  for (std::size_t i = 0; i < count; ++i) {
    if (p + 5 > size) return fail("cannelloni: truncated frame header");
    std::uint32_t id;
    std::memcpy(&id, buf + p, 4);
    id = ntohl(id);
    const std::uint8_t len = buf[p + 4];
    p += 5;
    if (len & 0x80) return fail("cannelloni: CAN FD frame not supported");
    if (len > 8) return fail("cannelloni: length above 8");
    CanFrame f;
    FromLinuxId(id, f);
    f.dlc = len;
    const bool rtr = (id & kLinuxRtrFlag) && !(id & kLinuxErrFlag);
    if (!rtr) {
      if (p + len > size) return fail("cannelloni: truncated frame data");
      std::memcpy(f.data, buf + p, len);
      p += len;
    }
    sink(f);
  }
  if (reason) *reason = "";
  return static_cast<int>(count);
}

namespace detail {

std::int64_t RealtimeNs() { return time::WallClock{}.Now().count(); }

std::int64_t KernelStampNs(msghdr& msg) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    }
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// FdBus
// ---------------------------------------------------------------------------------------------
FdBus::FdBus(int fd, std::string uri, std::string name)
    : fd_(fd), uri_(std::move(uri)), name_(std::move(name)), alive_(std::make_shared<char>(0)) {}

FdBus::~FdBus() {
  Stop();
  alive_.reset();
  if (fd_ >= 0) ::close(fd_);
}

bool EnableReceiveStamps(int fd) {
  const int one = 1;
  return ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one) == 0;
}

BusCounters FdBus::counters() const {
  BusCounters c{sent_.load(), received_.load(), errors_.load(), dropped_.load(), bus_off_.load(), restarts_.load()};
  c.foreign = foreign_.load();
  c.malformed = malformed_.load();
  // The socket's own count of what it dropped for a full receive buffer (sk_drops): readable at
  // any time, also after the last packet (a packet's SO_RXQ_OVFL would only tell a later one).
  std::uint32_t mem[SK_MEMINFO_VARS] = {};
  socklen_t len = sizeof mem;
  if (::getsockopt(fd_, SOL_SOCKET, SO_MEMINFO, mem, &len) == 0 && len > SK_MEMINFO_DROPS * sizeof mem[0])
    c.kernel_dropped = mem[SK_MEMINFO_DROPS];
  return c;
}

void FdBus::Deliver(const CanFrame& f) {
  ++received_;
  if (f.error) {
    ++errors_;
    if (f.id & kErrBusOff) ++bus_off_;
    if (f.id & kErrRestarted) ++restarts_;
  }
  PushPending(f);
}

void FdBus::PushPending(const CanFrame& f) {
  if (count_ == kPending) {
    ++dropped_;
    return;
  }
  pending_[(head_ + count_) % kPending] = f;
  ++count_;
}

bool FdBus::PopPending(CanFrame& f) {
  if (count_ == 0) return false;
  f = pending_[head_];
  head_ = (head_ + 1) % kPending;
  --count_;
  return true;
}

bool FdBus::PassesFilters(const CanFrame& f) const {
  if (f.error || filters_.empty()) return true;
  for (const CanFilter& flt : filters_)
    if ((f.id & flt.mask) == (flt.id & flt.mask)) return true;
  return false;
}

bool FdBus::Receive(CanFrame& out, std::chrono::nanoseconds timeout) {
  const time::Deadline deadline(timeout);
  for (;;) {
    if (PopPending(out)) return true;
    while (ReadSome()) {
    }
    if (PopPending(out)) return true;
    const time::Nanoseconds left = deadline.Left();
    if (left.count() == 0) return false;
    pollfd p{fd_, POLLIN, 0};
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(left).count();
    const int r = ::poll(&p, 1, static_cast<int>(std::max<std::int64_t>(ms, 1)));
    if (r < 0 && errno != EINTR) {
      ++errors_;
      return false;
    }
  }
}

void FdBus::StartReceive(boost::asio::io_context& io, Handler handler) {
  Stop();
  handler_ = std::move(handler);
  const int dup_fd = ::dup(fd_);
  if (dup_fd < 0) {
    ++errors_;
    return;
  }
  sd_.emplace(io, dup_fd);
  Arm();
}

void FdBus::Arm() {
  if (!sd_) return;
  std::weak_ptr<char> alive = alive_;
  sd_->async_wait(boost::asio::posix::stream_descriptor::wait_read, [this, alive](const boost::system::error_code& ec) {
    if (alive.expired() || ec) return;
    while (ReadSome()) {
    }
    CanFrame f;
    while (PopPending(f)) handler_(f);
    Arm();
  });
}

void FdBus::Stop() {
  if (sd_) {
    boost::system::error_code ec;
    sd_->cancel(ec);
    sd_->close(ec);
    sd_.reset();
  }
  // Handlers already queued see the token expire.
  alive_ = std::make_shared<char>(0);
}

// ---------------------------------------------------------------------------------------------
// UDP (cannelloni)
// ---------------------------------------------------------------------------------------------
class UdpBus final : public FdBus {
 public:
  UdpBus(int fd, sockaddr_storage remote, socklen_t remote_len, std::string uri, std::string name)
      : FdBus(fd, std::move(uri), std::move(name)), remote_(remote), remote_len_(remote_len) {}

  // An error frame goes too (CAN_ERR_FLAG in its id, as cannelloni carries it): on this
  // point-to-point link the sender plays the bus, e.g. hil-faultbox reporting bus errors to both
  // sides as their controllers would.
  SendResult Send(const CanFrame& f) override {
    if (f.dlc > 8) {
      ++errors_;
      return SendResult::kError;
    }
    std::uint8_t buf[kCannelloniHeaderSize + 13];
    const std::size_t n = PackCannelloni(std::span<const CanFrame>(&f, 1), seq_++, buf, sizeof buf);
    for (int attempt = 0; attempt < 3; ++attempt) {
      const ssize_t r = ::sendto(fd_, buf, n, 0, reinterpret_cast<const sockaddr*>(&remote_), remote_len_);
      if (r == static_cast<ssize_t>(n)) {
        ++sent_;
        return SendResult::kOk;
      }
      if (r < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EINTR)) continue;
      if (r < 0 && errno == ECONNREFUSED) continue;  // a previous ICMP error; try again
      break;
    }
    ++dropped_;
    return SendResult::kDropped;
  }

  // Up to kBatch frames per datagram (13 bytes each at most: well inside one UDP packet).
  std::size_t SendBatch(std::span<const CanFrame> frames) override {
    constexpr std::size_t kBatch = 64;
    std::size_t sent = 0;
    while (!frames.empty()) {
      std::size_t n = 0;
      while (n < frames.size() && n < kBatch && !frames[n].error && frames[n].dlc <= 8) ++n;
      if (n == 0) {  // an unsendable frame: count it like Send does, skip it
        Send(frames[0]);
        frames = frames.subspan(1);
        continue;
      }
      std::uint8_t buf[kCannelloniHeaderSize + kBatch * 13];
      const std::size_t len = PackCannelloni(frames.first(n), seq_++, buf, sizeof buf);
      bool ok = false;
      for (int attempt = 0; attempt < 3 && len > 0; ++attempt) {
        const ssize_t r = ::sendto(fd_, buf, len, 0, reinterpret_cast<const sockaddr*>(&remote_), remote_len_);
        if (r == static_cast<ssize_t>(len)) {
          ok = true;
          break;
        }
        if (r < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EINTR || errno == ECONNREFUSED)) continue;
        break;
      }
      if (ok) {
        sent_ += n;
        sent += n;
      } else {
        dropped_ += n;
      }
      frames = frames.subspan(n);
    }
    return sent;
  }

  bool SetFilters(std::span<const CanFilter> filters) override {
    filters_.assign(filters.begin(), filters.end());
    return true;
  }

 protected:
  // One recvmmsg takes up to kRxBatch datagrams: in lockstep a node drains its socket several
  // times a step, and one datagram per recv (plus the recv that finds the socket empty) was the
  // larger part of the simulator's system calls. Buffers are members: nothing is allocated here.
  // Each frame is stamped with the kernel's receive time of its datagram (SO_TIMESTAMPNS, set
  // at open), as SocketCAN stamps a frame off the bus, not with the time it was read.
  bool ReadSome() override {
    // Never more datagrams than the pending queue can take whole: what is not read stays in
    // the socket (where a flood is the kernel's drop, counted), not half-delivered here.
    const std::size_t batch = std::min(kRxBatch, PendingRoom() / kMaxFramesPerDatagram);
    if (batch == 0) return false;
    for (std::size_t i = 0; i < batch; ++i) {
      rx_iov_[i] = iovec{rx_buf_[i], sizeof rx_buf_[i]};
      rx_msgs_[i] = mmsghdr{};
      rx_msgs_[i].msg_hdr.msg_name = &rx_from_[i];
      rx_msgs_[i].msg_hdr.msg_namelen = sizeof rx_from_[i];
      rx_msgs_[i].msg_hdr.msg_iov = &rx_iov_[i];
      rx_msgs_[i].msg_hdr.msg_iovlen = 1;
      rx_msgs_[i].msg_hdr.msg_control = rx_ctl_[i];
      rx_msgs_[i].msg_hdr.msg_controllen = sizeof rx_ctl_[i];
    }
    const int got = ::recvmmsg(fd_, rx_msgs_, static_cast<unsigned>(batch), MSG_DONTWAIT, nullptr);
    if (got < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR && errno != ECONNREFUSED) ++errors_;
      return false;
    }
    const std::int64_t now = RealtimeNs();
    for (int i = 0; i < got; ++i) {
      msghdr& m = rx_msgs_[i].msg_hdr;
      if (!FromRemote(rx_from_[i], m.msg_namelen)) {
        ++foreign_;  // not the link's peer: from outside the rig
        continue;
      }
      std::int64_t stamp = KernelStampNs(m);
      if (stamp == 0) stamp = now;  // no kernel stamp (not expected): the time it was read
      const char* reason = "";
      const int n = UnpackCannelloni(
          rx_buf_[i], rx_msgs_[i].msg_len,
          [this, stamp](const CanFrame& in) {
            CanFrame f = in;
            f.stamp_ns = stamp;
            if (PassesFilters(f)) Deliver(f);
          },
          &reason);
      if (n < 0) {
        ++errors_;
        ++malformed_;
      }
    }
    // A short batch emptied the socket; a full one may have left more.
    return static_cast<std::size_t>(got) == batch;
  }

 private:
  // The largest number of frames one datagram of rx_buf_'s size can carry (5 bytes per frame
  // without data after the header).
  static constexpr std::size_t kMaxFramesPerDatagram = (1600 - kCannelloniHeaderSize) / 5;
  bool FromRemote(const sockaddr_storage& from, socklen_t len) const {
    if (remote_.ss_family != AF_INET || from.ss_family != AF_INET || len < sizeof(sockaddr_in)) return false;
    const auto& a = reinterpret_cast<const sockaddr_in&>(from);
    const auto& b = reinterpret_cast<const sockaddr_in&>(remote_);
    return a.sin_port == b.sin_port && a.sin_addr.s_addr == b.sin_addr.s_addr;
  }
  static constexpr std::size_t kRxBatch = 16;
  sockaddr_storage remote_;
  socklen_t remote_len_;
  std::uint8_t seq_ = 0;
  std::uint8_t rx_buf_[kRxBatch][1600];
  alignas(cmsghdr) char rx_ctl_[kRxBatch][kRxControlBytes];
  sockaddr_storage rx_from_[kRxBatch];
  iovec rx_iov_[kRxBatch];
  mmsghdr rx_msgs_[kRxBatch];
};

// ---------------------------------------------------------------------------------------------
// virtual://
// ---------------------------------------------------------------------------------------------
struct Endpoint {
  static constexpr std::size_t kQueue = 4096;
  std::mutex mu;
  std::condition_variable cv;
  std::unique_ptr<CanFrame[]> ring{new CanFrame[kQueue]};
  std::size_t head = 0, count = 0;
  std::vector<CanFilter> filters;
  boost::asio::io_context* io = nullptr;
  CanBus::Handler handler;
  bool drain_posted = false;
  std::atomic<std::uint64_t> received{0}, dropped{0}, errors{0};
};

struct Hub {
  std::mutex mu;
  std::vector<std::shared_ptr<Endpoint>> members;
};

std::mutex g_hubs_mu;
std::map<std::string, std::weak_ptr<Hub>, std::less<>> g_hubs;

void Drain(const std::weak_ptr<Endpoint>& weak) {
  std::shared_ptr<Endpoint> ep = weak.lock();
  if (!ep) return;
  for (;;) {
    CanFrame f;
    CanBus::Handler h;
    {
      std::lock_guard lk(ep->mu);
      if (ep->count == 0 || !ep->handler) {
        ep->drain_posted = false;
        return;
      }
      f = ep->ring[ep->head];
      ep->head = (ep->head + 1) % Endpoint::kQueue;
      --ep->count;
    }
    ep->handler(f);
  }
}

class VirtualBus final : public CanBus {
 public:
  VirtualBus(std::shared_ptr<Hub> hub, std::string uri, std::string name)
      : hub_(std::move(hub)), ep_(std::make_shared<Endpoint>()), uri_(std::move(uri)), name_(std::move(name)) {
    std::lock_guard lk(hub_->mu);
    hub_->members.push_back(ep_);
  }
  ~VirtualBus() override {
    std::lock_guard lk(hub_->mu);
    std::erase(hub_->members, ep_);
  }

  SendResult Send(const CanFrame& frame) override {
    if (frame.error || frame.dlc > 8) {
      ++errors_;
      return SendResult::kError;
    }
    CanFrame f = frame;
    f.stamp_ns = RealtimeNs();
    {
      std::lock_guard lk(hub_->mu);
      for (const auto& m : hub_->members)
        if (m != ep_) Deliver(*m, m, f);
    }
    ++sent_;
    return SendResult::kOk;
  }

  bool Receive(CanFrame& out, std::chrono::nanoseconds timeout) override {
    std::unique_lock lk(ep_->mu);
    if (!ep_->cv.wait_for(lk, timeout, [&] { return ep_->count > 0; })) return false;
    out = ep_->ring[ep_->head];
    ep_->head = (ep_->head + 1) % Endpoint::kQueue;
    --ep_->count;
    return true;
  }

  void StartReceive(boost::asio::io_context& io, Handler handler) override {
    std::lock_guard lk(ep_->mu);
    ep_->io = &io;
    ep_->handler = std::move(handler);
    if (ep_->count > 0 && !ep_->drain_posted) {
      ep_->drain_posted = true;
      boost::asio::post(io, [w = std::weak_ptr<Endpoint>(ep_)] { Drain(w); });
    }
  }
  void Stop() override {
    std::lock_guard lk(ep_->mu);
    ep_->io = nullptr;
    ep_->handler = nullptr;
  }
  bool SetFilters(std::span<const CanFilter> filters) override {
    std::lock_guard lk(ep_->mu);
    ep_->filters.assign(filters.begin(), filters.end());
    return true;
  }
  BusCounters counters() const override {
    return BusCounters{
        sent_.load(), ep_->received.load(), errors_.load() + ep_->errors.load(), ep_->dropped.load(), 0, 0};
  }
  const std::string& uri() const override { return uri_; }
  const std::string& name() const override { return name_; }

 private:
  static void Deliver(Endpoint& ep, const std::shared_ptr<Endpoint>& sp, const CanFrame& f) {
    std::lock_guard lk(ep.mu);
    if (!ep.filters.empty()) {
      bool pass = false;
      for (const CanFilter& flt : ep.filters)
        if ((f.id & flt.mask) == (flt.id & flt.mask)) pass = true;
      if (!pass) return;
    }
    if (ep.count == Endpoint::kQueue) {
      ++ep.dropped;
      return;
    }
    ep.ring[(ep.head + ep.count) % Endpoint::kQueue] = f;
    ++ep.count;
    ++ep.received;
    ep.cv.notify_one();
    if (ep.io && ep.handler && !ep.drain_posted) {
      ep.drain_posted = true;
      boost::asio::post(*ep.io, [w = std::weak_ptr<Endpoint>(sp)] { Drain(w); });
    }
  }

  std::shared_ptr<Hub> hub_;
  std::shared_ptr<Endpoint> ep_;
  std::string uri_, name_;
  std::atomic<std::uint64_t> sent_{0}, errors_{0};
};

OpenResult OpenVirtual(std::string_view name, std::string_view uri) {
  std::shared_ptr<Hub> hub;
  {
    std::lock_guard lk(g_hubs_mu);
    auto it = g_hubs.find(name);
    if (it != g_hubs.end()) hub = it->second.lock();
    if (!hub) {
      hub = std::make_shared<Hub>();
      g_hubs[std::string(name)] = hub;
    }
  }
  return OpenResult{std::make_unique<VirtualBus>(hub, std::string(uri), std::string(name)), {}};
}

}  // namespace detail

namespace {

OpenResult Bad(std::string_view uri, const std::string& why) {
  return OpenResult{nullptr, "bad CAN bus URI \"" + std::string(uri) + "\": " + why + "; expected " + kBusUriForms};
}

bool ParsePort(std::string_view s, int& port) {
  if (s.empty() || s.size() > 5) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), port);
  return ec == std::errc() && p == s.data() + s.size() && port >= 1 && port <= 65535;
}

// The parts of udp://LOCAL_PORT@REMOTE_HOST:REMOTE_PORT after the scheme; empty on success,
// else what is wrong.
std::string ParseUdp(std::string_view rest, int& local, std::string& host, int& remote) {
  const auto at = rest.find('@');
  if (at == std::string_view::npos) return "missing '@' between local port and remote";
  if (!ParsePort(rest.substr(0, at), local))
    return "local port \"" + std::string(rest.substr(0, at)) + "\" is not 1..65535";
  const std::string_view hp = rest.substr(at + 1);
  const auto colon = hp.rfind(':');
  if (colon == std::string_view::npos || colon == 0) return "remote must be REMOTE_HOST:REMOTE_PORT";
  if (!ParsePort(hp.substr(colon + 1), remote))
    return "remote port \"" + std::string(hp.substr(colon + 1)) + "\" is not 1..65535";
  host = std::string(hp.substr(0, colon));
  return {};
}

OpenResult OpenUdp(std::string_view rest, std::string_view uri) {
  int local = 0, remote = 0;
  std::string host;
  if (const std::string why = ParseUdp(rest, local, host, remote); !why.empty()) return Bad(uri, why);
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  if (const int g = ::getaddrinfo(host.c_str(), std::to_string(remote).c_str(), &hints, &res); g != 0 || res == nullptr)
    return Bad(uri, "cannot resolve remote host \"" + host + "\": " + gai_strerror(g));
  sockaddr_storage rs{};
  std::memcpy(&rs, res->ai_addr, res->ai_addrlen);
  const socklen_t rlen = res->ai_addrlen;
  ::freeaddrinfo(res);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return OpenResult{nullptr, std::string(uri) + ": socket: " + std::strerror(errno)};
  sockaddr_in la{};
  la.sin_family = AF_INET;
  la.sin_port = htons(static_cast<std::uint16_t>(local));
  la.sin_addr.s_addr = htonl(INADDR_ANY);
  if (::bind(fd, reinterpret_cast<sockaddr*>(&la), sizeof la) != 0) {
    const int e = errno;
    ::close(fd);
    return OpenResult{nullptr,
                      std::string(uri) + ": cannot bind UDP port " + std::to_string(local) + ": " + std::strerror(e)};
  }
  if (!detail::EnableReceiveStamps(fd)) {  // kernel receive stamps (ReadSome)
    const int e = errno;
    ::close(fd);
    return OpenResult{nullptr, std::string(uri) + ": setsockopt SO_TIMESTAMPNS: " + std::strerror(e)};
  }
  return OpenResult{std::make_unique<detail::UdpBus>(fd, rs, rlen, std::string(uri), "udp" + std::to_string(local)),
                    {}};
}

bool ValidName(std::string_view s, std::size_t max) {
  if (s.empty() || s.size() > max) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
           c == '.';
  });
}

}  // namespace

std::string CheckBusUri(std::string_view uri) {
  constexpr std::string_view kVirtual = "virtual://", kUdp = "udp://", kSocketCan = "socketcan://";
  const auto bad = [&](const std::string& why) { return Bad(uri, why).error; };
  if (uri.starts_with(kVirtual))
    return ValidName(uri.substr(kVirtual.size()), 64) ? std::string() : bad("NAME must be 1..64 of [A-Za-z0-9_.-]");
  if (uri.starts_with(kUdp)) {
    int local = 0, remote = 0;
    std::string host;
    const std::string why = ParseUdp(uri.substr(kUdp.size()), local, host, remote);
    return why.empty() ? std::string() : bad(why);
  }
  if (uri.starts_with(kSocketCan))
    return ValidName(uri.substr(kSocketCan.size()), 15) ? std::string() : bad("IFACE must be 1..15 of [A-Za-z0-9_.-]");
  return bad("unknown scheme");
}

OpenResult OpenBus(std::string_view uri) {
  try {
    constexpr std::string_view kVirtual = "virtual://", kUdp = "udp://", kSocketCan = "socketcan://";
    if (uri.starts_with(kVirtual)) {
      const auto name = uri.substr(kVirtual.size());
      if (!ValidName(name, 64)) return Bad(uri, "NAME must be 1..64 of [A-Za-z0-9_.-]");
      return detail::OpenVirtual(name, uri);
    }
    if (uri.starts_with(kUdp)) return OpenUdp(uri.substr(kUdp.size()), uri);
    if (uri.starts_with(kSocketCan)) {
      const auto iface = uri.substr(kSocketCan.size());
      if (!ValidName(iface, 15)) return Bad(uri, "IFACE must be 1..15 of [A-Za-z0-9_.-]");
      return detail::OpenSocketCan(iface, uri);
    }
    return Bad(uri, "unknown scheme");
  } catch (const std::exception& e) {
    return OpenResult{nullptr, std::string(uri) + ": " + e.what()};
  }
}

}  // namespace hil::can
