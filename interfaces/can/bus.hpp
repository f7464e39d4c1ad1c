// The CAN bus seen by the nodes, with transports chosen by URI. Code above this interface does
// not know the transport.
//
//   virtual://NAME                              in-process; every bus opened with the same NAME
//                                               receives the frames the others send (not its own)
//   udp://LOCAL_PORT@REMOTE_HOST:REMOTE_PORT    cannelloni's UDP format (docs/icd.md (part 2, CAN)), so a
//                                               real cannelloni can bridge a physical bus
//   socketcan://IFACE                           Linux CAN_RAW socket on IFACE (e.g. vcan0, can0)
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include <boost/asio/io_context.hpp>

#include "interfaces/can/codec.hpp"
#include "interfaces/time/deadline.hpp"

namespace hil::can {

struct BusCounters {
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::uint64_t errors = 0;    ///< error frames received, send/receive failures, malformed input
  std::uint64_t dropped = 0;   ///< frames lost: receive queue full, send given up (ENOBUFS)
  std::uint64_t bus_off = 0;   ///< bus-off error frames seen
  std::uint64_t restarts = 0;  ///< controller-restarted error frames seen
  /// UDP: datagrams from another sender than the configured remote, dropped unread (a
  /// cannelloni link is point to point; anything else on the port is from outside the rig).
  std::uint64_t foreign = 0;
  /// Datagrams (UDP) or reads (SocketCAN) that were not frames (also counted in `errors`).
  std::uint64_t malformed = 0;
  /// Datagrams or frames the kernel dropped because the socket's receive buffer was full (the
  /// socket's drop count, SO_MEMINFO): a flood, or a reader that fell behind.
  std::uint64_t kernel_dropped = 0;
};

enum class SendResult : std::uint8_t { kOk, kDropped, kError };

/// One receive filter: a frame passes if (frame.id & mask) == (id & mask). Same as can_filter.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

/// One bus endpoint. Send may be called from any thread; receive either synchronously
/// (Receive/ReceiveUntil) or through StartReceive, not both at once, from one thread.
class CanBus {
 public:
  using Handler = std::function<void(const CanFrame&)>;
  virtual ~CanBus() = default;

  /// Sends one frame (error frames cannot be sent).
  virtual SendResult Send(const CanFrame& frame) = 0;
  /// Sends frames in order; returns how many were sent. A transport that can carry several
  /// frames in one packet (UDP: one cannelloni datagram) does so; others send them one by one.
  virtual std::size_t SendBatch(std::span<const CanFrame> frames) {
    std::size_t n = 0;
    for (const CanFrame& f : frames)
      if (Send(f) == SendResult::kOk) ++n;
    return n;
  }
  /// Waits up to `timeout` for a frame; true and fills `out` if one arrived. stamp_ns is the
  /// receive time, CLOCK_REALTIME ns: the kernel's (SO_TIMESTAMPNS) for socketcan and udp, the
  /// time of the send for virtual.
  virtual bool Receive(CanFrame& out, std::chrono::nanoseconds timeout) = 0;
  /// Waits until `deadline` for a frame (a deadline in the past polls once).
  bool ReceiveUntil(CanFrame& out, const time::Deadline& deadline) { return Receive(out, deadline.Left()); }
  /// Calls `handler` on `io`'s thread for every frame received from now on, until Stop() or the
  /// bus is destroyed (destroy the bus before `io`).
  virtual void StartReceive(boost::asio::io_context& io, Handler handler) = 0;
  virtual void Stop() = 0;
  /// Replaces the receive filters (empty = accept all). Error frames are always delivered.
  virtual bool SetFilters(std::span<const CanFilter> filters) = 0;

  virtual BusCounters counters() const = 0;
  /// The URI it was opened with.
  virtual const std::string& uri() const = 0;
  /// The interface name for candump logs: NAME, IFACE or "udpLOCAL_PORT".
  virtual const std::string& name() const = 0;
};

struct OpenResult {
  std::unique_ptr<CanBus> bus;  ///< null on error
  std::string error;            ///< names the URI and the expected forms
};

/// Opens a bus by URI (forms above). Never throws.
OpenResult OpenBus(std::string_view uri);

/// Checks a URI's form as OpenBus does, without opening anything (no socket, no name lookup):
/// empty if it is well formed, else the message OpenBus would give for it.
std::string CheckBusUri(std::string_view uri);

/// The forms OpenBus accepts, for messages.
inline constexpr const char* kBusUriForms =
    "virtual://NAME, udp://LOCAL_PORT@REMOTE_HOST:REMOTE_PORT or socketcan://IFACE";

// --- cannelloni UDP format (exposed for tests) -------------------------------------------------
inline constexpr std::uint8_t kCannelloniVersion = 2;
inline constexpr std::uint8_t kCannelloniOpData = 0;
inline constexpr std::size_t kCannelloniHeaderSize = 5;

/// Writes a cannelloni data packet with `frames` into buf; returns its size, 0 if buf is small.
std::size_t PackCannelloni(std::span<const CanFrame> frames, std::uint8_t seq, std::uint8_t* buf, std::size_t size);
/// Parses a cannelloni packet; calls `sink` per frame; returns the number of frames, or -1 (with
/// `reason`) when the packet is malformed (frames before the error are delivered).
int UnpackCannelloni(const std::uint8_t* buf, std::size_t size, const std::function<void(const CanFrame&)>& sink,
                     const char** reason);

}  // namespace hil::can
