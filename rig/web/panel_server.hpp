// The monitoring center's web server (Boost.Beast over Boost.Asio, on a thread of its own):
// serves the panel's files from a web root over HTTP and speaks the panel protocol
// (rig/web/panel_protocol.hpp) on the WebSocket at /ws. It knows nothing of DDS: hil-monitor
// hands it JSON text to broadcast and gets the clients' messages back through a callback.
//
// Security (docs/operating.md, "The panel"):
// - it listens on 127.0.0.1 unless told otherwise; with a certificate and key (tls) it serves
//   HTTPS and WSS (TLS 1.2 or later) only, and without them it refuses an address that is not
//   the loopback's; with tls.client_ca, a client may present a certificate signed by that CA
//   whose common name is an operator's name: its sessions are that operator's from the start
//   (no token needed), and one whose certificate does not verify fails the handshake;
// - a WebSocket whose Origin is not the server's own (or one configured) is refused with 403;
//   a client that sends no Origin (not a browser) may connect;
// - "auth" messages are answered here: the token is compared in constant time with every
//   operator's (rig/web/operators.hpp) and a session that gave one is marked with that operator's
//   name; every other message is passed on with that name (empty: a viewer);
// - each session may send messages_per_s messages a second (a token bucket of message_burst):
//   one beyond is refused with a reason and counted, and the session is not read again until
//   the bucket holds a message, so a client that floods is paced and cannot starve the others;
//   an operator's emergency stop is never refused for the rate;
// - requests are bounded (8 KiB of HTTP header, 4 KiB per WebSocket message, max_clients);
// - slots: sessions without the token (viewers) hold at most max_clients -
//   reserved_operator_slots; a connection beyond them is on probation and must give the token
//   within auth_deadline_ms or is closed; a connection that finds every slot taken closes the
//   oldest unauthorised one (on probation first), so only max_clients authorised sessions can
//   fill the server;
// - a connection that sends nothing (no message, no answer to the server's pings) for
//   idle_timeout_ms is closed; a browser answers pings by itself, so an open panel stays;
// - a wrong token on a session without the token pauses its reading for
//   auth_failure_delay_ms, and the max_auth_failures-th closes it;
// - no exception from a client's message leaves its session: the message is answered with
//   {"type":"error"} and the session goes on.
//
// Threads: every public function may be called from any thread; the message callback runs on
// the server's thread and must not block.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rig/web/operators.hpp"
#include "rig/web/tls.hpp"

namespace hil::web {

/// Where and how the server listens, and how it guards its slots against idle or hostile clients.
struct PanelServerConfig {
  std::string address = "127.0.0.1";  ///< listen address (IPv4 or IPv6 literal)
  std::uint16_t port = 8080;          ///< 0: any free port (see PanelServer::port())
  std::filesystem::path web_root;     ///< the panel's files (index.html, app.js, vendor/, ...)
  /// Given: https and wss only (and clients' certificates with tls.client_ca); none: plain
  /// http, on a loopback address only.
  TlsFiles tls;
  std::string token;                         ///< one more operator's token, named kDefaultOperatorName ("": none)
  std::vector<Operator> operators;           ///< who may command, each with a token of their own
  std::vector<std::string> allowed_origins;  ///< Origins accepted besides http://{127.0.0.1,localhost,address}:port
  std::string hello_json = "{}";             ///< sent to every new client, with "client_id" added
  std::size_t max_clients = 64;  ///< WebSocket sessions at once; more are refused (503) only when all are authorised
  /// Of max_clients, the slots a session without the token cannot keep: a connection that finds
  /// the other slots taken by viewers is on probation and must authenticate within auth_deadline_ms.
  std::size_t reserved_operator_slots = 8;
  /// How long a connection on probation has to give the token before it is closed (unless a
  /// viewer slot has come free by then: it then stays as a viewer).
  std::chrono::milliseconds auth_deadline_ms{10'000};
  /// The server pings every connection every idle_timeout_ms / 2 and closes one that sent
  /// nothing (no message, no pong) from one ping to the next: a silent connection is closed
  /// within idle_timeout_ms, a browser (which answers pings by itself) never. 0: never.
  std::chrono::milliseconds idle_timeout_ms{60'000};
  /// Wrong tokens a session without the token may send; the last one closes the connection (0 counts as 1).
  std::size_t max_auth_failures = 5;
  /// After a wrong token, a session without the token is not read for this long (its next
  /// message, right or wrong, waits), so a connection tries at most one token per delay.
  std::chrono::milliseconds auth_failure_delay_ms{1'000};
  /// Messages a second each session may send (the token bucket's refill); 0: no limit.
  double messages_per_s = 10.0;
  /// Messages a session may send at once (the bucket's size; at least 1).
  std::size_t message_burst = 20;
};

/// What the server refused or closed, since it started (each counter only grows).
struct PanelServerCounters {
  std::uint64_t auth_failures = 0;         ///< wrong tokens (every session, authorised or not)
  std::uint64_t closed_auth_failures = 0;  ///< connections closed at their max_auth_failures-th wrong token
  std::uint64_t closed_auth_deadline = 0;  ///< connections on probation closed for not authenticating in time
  std::uint64_t closed_idle = 0;           ///< connections closed after idle_timeout_ms of silence
  std::uint64_t evicted = 0;               ///< unauthorised sessions closed to let a new connection in
  std::uint64_t refused_full = 0;          ///< upgrades refused with 503 (every slot held by an authorised session)
  std::uint64_t bad_messages = 0;          ///< messages that raised an error in the server or the callback
  std::uint64_t rate_limited = 0;          ///< messages refused for their session's rate (messages_per_s)
};

/// Why a PanelServer could not start, and which setting was at fault.
class PanelServerError : public std::runtime_error {
 public:
  /// kInsecureAddress: an address that is not the loopback's, without TLS.
  enum class Setting : std::uint8_t { kAddress, kPort, kWebRoot, kTlsCert, kTlsKey, kTlsClientCa, kInsecureAddress };
  PanelServerError(Setting s, const std::string& what) : std::runtime_error(what), setting_(s) {}
  Setting setting() const { return setting_; }

 private:
  Setting setting_;
};

/// A message from a client: its id ("c1", ...), the operator whose token its session gave
/// ("" for a viewer), the text.
using PanelMessageHandler =
    std::function<void(const std::string& client, const std::string& operator_name, std::string text)>;

class PanelServer {
 public:
  /// Binds and starts serving on its own thread; throws PanelServerError naming the address and
  /// port if it cannot listen (or may not: not the loopback's, without TLS), the web root if it
  /// has no index.html, or the certificate or key file that cannot be used.
  PanelServer(PanelServerConfig config, PanelMessageHandler on_message);
  /// Closes every connection and joins the thread.
  ~PanelServer();
  PanelServer(const PanelServer&) = delete;
  PanelServer& operator=(const PanelServer&) = delete;

  /// The port listened on (the chosen one when configured with 0).
  std::uint16_t port() const;
  /// "http://address:port/" ("https://" with TLS).
  std::string url() const;

  /// Sends `json` to every client now.
  void Broadcast(std::string json);
  /// Keeps `json` as the latest message of kind `key` (sent to each new client after hello) and
  /// broadcasts it.
  void Retain(const std::string& key, std::string json);
  /// Sends `json` to one client (nothing if it has gone).
  void SendTo(const std::string& client, std::string json);

  /// WebSocket clients connected now.
  std::size_t clients() const;
  /// Messages not sent because a client's queue was full (a client too slow to keep up).
  std::uint64_t dropped() const;
  /// Authorised WebSocket sessions (operators') now.
  std::size_t operators() const;
  /// What was refused or closed so far.
  PanelServerCounters counters() const;

  struct Impl;  ///< the server's state (panel_server.cpp); public for its sessions only

 private:
  std::unique_ptr<Impl> impl_;
};

/// The Content-Type of a file served from the web root, by its extension.
const char* MimeTypeOf(const std::filesystem::path& p);
/// The file under `root` that `target` (an HTTP request target) names, or empty if it names
/// none or tries to leave the root ("..", a NUL, a backslash); "/" is index.html.
std::filesystem::path ResolveTarget(const std::filesystem::path& root, std::string_view target);
/// Constant-time equality of a token offered and the expected one.
bool TokenMatches(std::string_view offered, std::string_view expected);

}  // namespace hil::web
