// Internal: a CanBus over a non-blocking file descriptor (UDP and SocketCAN share it).
// Synchronous receive polls the descriptor; asynchronous receive waits for readability with a
// boost::asio::posix::stream_descriptor on a dup() of it, on the caller's io_context.
#pragma once

#include <sys/socket.h>

#include <time.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <boost/asio/posix/stream_descriptor.hpp>

#include "interfaces/can/bus.hpp"

namespace hil::can::detail {

std::int64_t RealtimeNs();
/// The kernel receive stamp (SO_TIMESTAMPNS, CLOCK_REALTIME ns) in a received message's control
/// data; 0 if it carries none.
std::int64_t KernelStampNs(msghdr& msg);
/// Room for the control message above.
inline constexpr std::size_t kRxControlBytes = CMSG_SPACE(sizeof(timespec));
/// Asks the kernel for receive stamps on `fd` (SO_TIMESTAMPNS); false with errno set if it refuses.
bool EnableReceiveStamps(int fd);

class FdBus : public CanBus {
 public:
  FdBus(int fd, std::string uri, std::string name);
  ~FdBus() override;

  bool Receive(CanFrame& out, std::chrono::nanoseconds timeout) override;
  void StartReceive(boost::asio::io_context& io, Handler handler) override;
  void Stop() override;
  BusCounters counters() const override;
  const std::string& uri() const override { return uri_; }
  const std::string& name() const override { return name_; }

 protected:
  /// Reads what is readable without blocking into the pending queue (PushPending); returns false
  /// when nothing more can be read now (a transport that reads a batch at once returns false
  /// after a batch that was not full: the socket is empty).
  virtual bool ReadSome() = 0;
  void PushPending(const CanFrame& f);
  /// Frames the pending queue can still take.
  std::size_t PendingRoom() const { return kPending - count_; }
  /// Counts a frame that passed the filters (received; errors, bus-off and restarts for an
  /// error frame) and queues it: the one place every fd transport accounts for what it reads.
  void Deliver(const CanFrame& f);
  bool PopPending(CanFrame& f);
  bool PassesFilters(const CanFrame& f) const;

  int fd_;
  std::string uri_, name_;
  std::vector<CanFilter> filters_;  // software filters (UDP); set before traffic
  std::atomic<std::uint64_t> sent_{0}, received_{0}, errors_{0}, dropped_{0}, bus_off_{0}, restarts_{0}, foreign_{0},
      malformed_{0};

 private:
  void Arm();
  static constexpr std::size_t kPending = 1024;
  CanFrame pending_[kPending];
  std::size_t head_ = 0, count_ = 0;
  std::optional<boost::asio::posix::stream_descriptor> sd_;
  Handler handler_;
  std::shared_ptr<char> alive_;
};

OpenResult OpenSocketCan(std::string_view iface, std::string_view uri);

}  // namespace hil::can::detail
