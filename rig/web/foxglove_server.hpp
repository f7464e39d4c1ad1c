// A Foxglove WebSocket server (protocol foxglove.websocket.v1,
// https://github.com/foxglove/ws-protocol): hil-monitor's live view for Foxglove and any client of
// that protocol. Boost.Beast over Boost.Asio, on a thread of its own; it knows nothing of DDS:
// hil-monitor hands it each message's bytes (the CDR DDS carries) for a channel it advertised.
//
// - On connect a client gets `serverInfo` (capability `time`: the server sends the rig's time,
//   simulated time in lockstep) and `advertise` with every channel (topic, encoding `cdr`, the
//   IDL type's name, `idl/hil.idl` as the schema, schema encoding `omgidl`).
// - A client `subscribe`s to channels with ids of its own and gets, per message, a binary frame:
//   opcode 0x01, its subscription id (uint32 LE), the message's log time (uint64 LE, ns), the
//   bytes, one subscription per channel (a second one is refused). `unsubscribe` stops them.
//   Other operations are answered with a `status` warning.
// - Read only: no client publishing, no services, no parameters. It has no TLS, so it listens
//   on a loopback address only (127.0.0.1 unless told otherwise; docs/operating.md, "Foxglove").
// - Bounded: at most max_clients connections (one more is refused with 503), 64 KiB per
//   client message, and queue_bytes of frames per client: a client too slow to keep up loses
//   frames (counted in dropped()), never the monitor its pace.
//
// Threads: every public function may be called from any thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace hil::web {

/// The WebSocket subprotocol a client must ask for.
inline constexpr char kFoxgloveSubprotocol[] = "foxglove.websocket.v1";

/// One channel the server advertises.
struct FoxgloveChannel {
  std::uint32_t id = 0;         ///< the server's channel id (unique, any value)
  std::string topic;            ///< e.g. "hil/ground_truth"
  std::string encoding;         ///< message encoding, e.g. "cdr"
  std::string schema_name;      ///< e.g. "hil::GroundTruth"
  std::string schema;           ///< the schema's text (idl/hil.idl)
  std::string schema_encoding;  ///< e.g. "omgidl"
};

/// Where the server listens and what it offers.
struct FoxgloveServerConfig {
  std::string address = "127.0.0.1";  ///< listen address (IPv4 or IPv6 literal of the loopback)
  std::uint16_t port = 8765;          ///< Foxglove's default; 0: any free port (see port())
  std::string name = "hil-monitor";   ///< serverInfo's name
  std::vector<FoxgloveChannel> channels;
  std::size_t max_clients = 16;
  std::size_t queue_bytes = 16u << 20;  ///< frames queued per client before it loses them
};

/// Why a FoxgloveServer could not start (the address or port named), and which setting was at fault.
class FoxgloveServerError : public std::runtime_error {
 public:
  /// kInsecureAddress: an address that is not the loopback's (the server has no TLS).
  enum class Setting : std::uint8_t { kAddress, kPort, kChannels, kInsecureAddress };
  FoxgloveServerError(Setting s, const std::string& what) : std::runtime_error(what), setting_(s) {}
  Setting setting() const { return setting_; }

 private:
  Setting setting_;
};

class FoxgloveServer {
 public:
  /// Binds and starts serving on its own thread; throws FoxgloveServerError naming the address
  /// and port if it cannot listen (or may not: not the loopback's), or a channel id given twice.
  explicit FoxgloveServer(FoxgloveServerConfig config);
  /// Closes every connection and joins the thread.
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// The port listened on (the chosen one when configured with 0).
  std::uint16_t port() const;
  /// "ws://address:port".
  std::string url() const;

  /// True while some client subscribes to `channel` (cheap: an atomic load), so that the caller
  /// serializes a message only when someone takes it.
  bool Subscribed(std::uint32_t channel) const noexcept;
  /// Sends `bytes` as a message of `channel` stamped `log_time_ns` to every client subscribed
  /// to it (nothing for an unknown channel or with no subscriber).
  void Publish(std::uint32_t channel, std::uint64_t log_time_ns, std::span<const std::byte> bytes);
  /// Sends the rig's time to every client (capability `time`), when it moved on.
  void PublishTime(std::uint64_t time_ns);

  /// Connections now.
  std::size_t clients() const;
  /// Frames not sent because a client's queue was full.
  std::uint64_t dropped() const;

  struct Impl;  ///< the server's state (foxglove_server.cpp); public for its sessions only

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace hil::web
