// socketcan://IFACE: a CAN_RAW socket (Linux), non-blocking, with kernel receive timestamps
// (SO_TIMESTAMPNS), error frames enabled (CAN_RAW_ERR_FILTER = all classes) and kernel filters.
//
// Send policy on ENOBUFS (the interface's TX queue is full, common on real controllers at high
// load): wait up to 1 ms for the socket to become writable and retry, at most 3 attempts, then
// drop the frame (counted in `dropped`). The control loop never blocks longer than ~3 ms.
#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "interfaces/can/bus_fd.hpp"

namespace hil::can::detail {
namespace {

static_assert(CAN_EFF_FLAG == kLinuxEffFlag && CAN_RTR_FLAG == kLinuxRtrFlag && CAN_ERR_FLAG == kLinuxErrFlag);
static_assert(CAN_ERR_BUSOFF == kErrBusOff && CAN_ERR_RESTARTED == kErrRestarted && CAN_ERR_CRTL == kErrCrtl &&
              CAN_ERR_CRTL_TX_PASSIVE == kErrCrtlTxPassive);

class SocketCanBus final : public FdBus {
 public:
  using FdBus::FdBus;

  SendResult Send(const CanFrame& f) override {
    if (f.error || f.dlc > 8) {
      ++errors_;
      return SendResult::kError;
    }
    can_frame cf{};
    cf.can_id = ToLinuxId(f);
    cf.can_dlc = f.dlc;
    std::memcpy(cf.data, f.data, 8);
    for (int attempt = 0; attempt < 3; ++attempt) {
      const ssize_t r = ::write(fd_, &cf, sizeof cf);
      if (r == static_cast<ssize_t>(sizeof cf)) {
        ++sent_;
        return SendResult::kOk;
      }
      if (r < 0 && errno == EINTR) continue;
      if (r < 0 && (errno == ENOBUFS || errno == EAGAIN)) {
        pollfd p{fd_, POLLOUT, 0};
        ::poll(&p, 1, 1);
        continue;
      }
      ++errors_;
      return SendResult::kError;  // e.g. ENETDOWN: interface down
    }
    ++dropped_;
    return SendResult::kDropped;
  }

  bool SetFilters(std::span<const CanFilter> filters) override {
    can_filter kf[64];
    if (filters.size() > 64) return false;
    for (std::size_t i = 0; i < filters.size(); ++i) {
      CanFrame tmp;
      tmp.id = filters[i].id;
      kf[i].can_id = ToLinuxId(tmp);
      // The mask of an 11-bit filter also compares the EFF and RTR flags (exact standard frames).
      kf[i].can_mask = (filters[i].mask & kEffMask) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    }
    // An empty filter list receives all frames (kernel default filter: id 0 mask 0).
    can_filter all{0, 0};
    const void* p = filters.empty() ? static_cast<const void*>(&all) : kf;
    const socklen_t n = static_cast<socklen_t>((filters.empty() ? 1 : filters.size()) * sizeof(can_filter));
    return ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, p, n) == 0;
  }

 protected:
  bool ReadSome() override {
    can_frame cf{};
    iovec iov{&cf, sizeof cf};
    alignas(cmsghdr) char control[kRxControlBytes + 64];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t r = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (r < 0) {
      if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) ++errors_;
      return false;
    }
    if (r != static_cast<ssize_t>(sizeof cf)) {
      ++errors_;  // a CAN FD frame (not enabled) or garbage
      ++malformed_;
      return true;
    }
    CanFrame f;
    FromLinuxId(cf.can_id, f);
    f.dlc = cf.can_dlc > 8 ? 8 : cf.can_dlc;
    std::memcpy(f.data, cf.data, 8);
    f.stamp_ns = KernelStampNs(msg);
    if (f.stamp_ns == 0) f.stamp_ns = RealtimeNs();
    Deliver(f);
    return true;
  }
};

}  // namespace

OpenResult OpenSocketCan(std::string_view iface, std::string_view uri) {
  const std::string u(uri), name(iface);
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int e = errno;
    if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT)
      return {nullptr, u +
                           ": this kernel has no SocketCAN (AF_CAN): socket(PF_CAN, SOCK_RAW, "
                           "CAN_RAW) failed with " +
                           std::string(e == EAFNOSUPPORT ? "EAFNOSUPPORT" : "EPROTONOSUPPORT") + " (" +
                           std::strerror(e) +
                           "); load the can and can-raw modules (and vcan for a virtual bus), "
                           "or use virtual://NAME or udp://LOCAL_PORT@REMOTE_HOST:REMOTE_PORT"};
    return {nullptr, u + ": socket(PF_CAN) failed: " + std::strerror(e)};
  }
  auto fail = [&](const std::string& what) {
    const int e = errno;
    ::close(fd);
    return OpenResult{nullptr, u + ": " + what + ": " + std::strerror(e)};
  };
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, name.data(), name.size());
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) != 0) return fail("no CAN interface \"" + name + "\" (ioctl SIOCGIFINDEX)");
  const can_err_mask_t err_mask = CAN_ERR_MASK;  // every error class
  if (::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0)
    return fail("setsockopt CAN_RAW_ERR_FILTER");
  if (!EnableReceiveStamps(fd)) return fail("setsockopt SO_TIMESTAMPNS");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) return fail("bind to \"" + name + "\"");
  return OpenResult{std::make_unique<SocketCanBus>(fd, u, name), {}};
}

}  // namespace hil::can::detail
