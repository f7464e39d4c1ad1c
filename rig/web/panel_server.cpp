#include "rig/web/panel_server.hpp"

#include "interfaces/time/deadline.hpp"
#include "rig/web/listen.hpp"
#include "rig/web/panel_protocol.hpp"

#include <spdlog/spdlog.h>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <nlohmann/json.hpp>

#include <deque>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>
#include <type_traits>

namespace hil::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Message = std::shared_ptr<const std::string>;      // one buffer shared by every client's queue
using PlainStream = beast::tcp_stream;                   // http and ws
using TlsStream = beast::ssl_stream<beast::tcp_stream>;  // https and wss

namespace {
std::string_view Sv(beast::string_view s) { return {s.data(), s.size()}; }
constexpr std::size_t kMaxHeaderBytes = 8192;
constexpr std::size_t kMaxQueuedMessages = 64;        ///< per client; beyond it, new messages are dropped
constexpr std::size_t kMaxMessageBytesOnWire = 4096;  ///< a larger WebSocket message closes the connection
constexpr auto kHttpTimeout = std::chrono::seconds(30);
/// The WebSocket's opening handshake (and Beast's wait for the peer's close frame).
constexpr auto kWsHandshakeTimeout = std::chrono::seconds(5);
/// After the server sent its close frame, how long the peer has to answer before the TCP
/// connection is dropped.
constexpr auto kCloseGrace = std::chrono::seconds(1);
/// The longest close reason a close frame carries (RFC 6455: 125 bytes of payload, 2 of them the code).
constexpr std::size_t kMaxCloseReasonBytes = 123;
constexpr const char* kServerName = "hil-monitor";
// Same-origin only; uPlot sets styles from script (allowed), the panel has no inline script.
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; connect-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'";

/// JSON text of `j`; a string that is not UTF-8 has its bad bytes replaced (never throws type_error 316).
std::string Dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

/// `{"type":"error","reason":...}`.
std::string ErrorText(std::string_view reason) { return Dump({{"type", "error"}, {"reason", reason}}); }

/// Milliseconds of a duration, for messages.
long long Ms(std::chrono::milliseconds d) { return static_cast<long long>(d.count()); }

/// A message's "type" ("" if it is not an object with a string type).
std::string TypeOf(const nlohmann::json& j) {
  if (!j.is_object()) return {};
  const auto t = j.find("type");
  return t != j.end() && t->is_string() ? t->get<std::string>() : std::string();
}

/// A string field of a message ("" if it is missing, not a string or longer than `max`).
std::string StringField(const nlohmann::json& j, const char* key, std::size_t max) {
  if (!j.is_object()) return {};
  const auto f = j.find(key);
  if (f == j.end() || !f->is_string() || f->get_ref<const std::string&>().size() > max) return {};
  return f->get<std::string>();
}

/// True for the n-th event worth a log line when events may come by the thousand: 1, 10, 100, ...
bool PowerOfTen(std::uint64_t n) {
  while (n >= 10 && n % 10 == 0) n /= 10;
  return n == 1;
}

/// A session's place among max_clients (PanelServerConfig).
enum class Slot : std::uint8_t {
  kNone,       ///< holds none: closing, or closed
  kViewer,     ///< without the token, in one of max_clients - reserved_operator_slots
  kProbation,  ///< without the token, beyond the viewers' slots: must authenticate by its deadline
  kOperator,   ///< gave the token
};
}  // namespace

const char* MimeTypeOf(const std::filesystem::path& p) {
  const std::string e = p.extension().string();
  if (e == ".html") return "text/html; charset=utf-8";
  if (e == ".js" || e == ".mjs") return "text/javascript; charset=utf-8";
  if (e == ".css") return "text/css; charset=utf-8";
  if (e == ".json") return "application/json";
  if (e == ".png") return "image/png";
  if (e == ".svg") return "image/svg+xml";
  if (e == ".ico") return "image/x-icon";
  return "application/octet-stream";
}

std::filesystem::path ResolveTarget(const std::filesystem::path& root, std::string_view target) {
  target = target.substr(0, target.find_first_of("?#"));
  if (target.empty() || target.front() != '/') return {};
  if (target.find("..") != std::string_view::npos || target.find('\\') != std::string_view::npos ||
      target.find('\0') != std::string_view::npos || target.find('%') != std::string_view::npos ||
      target.find("//") != std::string_view::npos)
    return {};
  std::string rel(target.substr(1));
  if (rel.empty() || rel.back() == '/') rel += "index.html";
  std::filesystem::path p = root / rel;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) return {};
  return p;
}

bool TokenMatches(std::string_view offered, std::string_view expected) {
  if (expected.empty()) return false;
  unsigned char diff = offered.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < expected.size(); ++i)
    diff |= static_cast<unsigned char>(expected[i] ^ (i < offered.size() ? offered[i] : 0));
  return diff == 0;
}

/// A session kind's stream: TLS over TCP, or TCP.
template <class Stream>
constexpr bool kIsTls = std::is_same_v<Stream, TlsStream>;

// What the server reaches of a WebSocket session, whatever its stream.
class WsSession {
 public:
  virtual ~WsSession() = default;
  /// Queues `m` for the client (dropped, and counted, when its queue is full).
  virtual void Send(const Message& m) = 0;
  /// Drops the connection at once.
  virtual void Close() = 0;
  /// Ends the session for `why` with a close frame (code 1008), counted in `counter`.
  virtual void Shut(std::atomic<std::uint64_t>& counter, const std::string& why) = 0;
  /// Ends a probation: the session now holds a viewer's slot.
  virtual void BecomeViewer() = 0;
  virtual Slot slot() const = 0;
  virtual std::uint64_t serial() const = 0;
};

// What the server reaches of an HTTP connection (to close it at shutdown).
class HttpSession {
 public:
  virtual ~HttpSession() = default;
  /// Closes the connection: every pending operation ends with an error.
  virtual void Close() = 0;
};

struct PanelServer::Impl {
  Impl(PanelServerConfig c, PanelMessageHandler h) : cfg(std::move(c)), on_message(std::move(h)) {
    ops = cfg.operators;
    if (!cfg.token.empty()) ops.push_back(OperatorWithToken(kDefaultOperatorName, cfg.token));
  }

  PanelServerConfig cfg;
  std::vector<Operator> ops;  ///< every operator: cfg.operators and cfg.token's
  PanelMessageHandler on_message;
  net::io_context ioc{1};                  // first: destroyed last, after everything that uses it
  std::unique_ptr<net::ssl::context> tls;  ///< https and wss; none: http and ws
  tcp::acceptor acceptor{ioc};
  std::uint16_t port = 0;
  std::vector<std::string> origins;
  // The members below belong to the server thread.
  std::map<std::string, std::weak_ptr<WsSession>> sessions;  ///< every WebSocket session, from its upgrade to its end
  std::map<std::uint64_t, std::weak_ptr<HttpSession>> http_sessions;  ///< to close them at shutdown
  std::uint64_t next_http = 1;
  std::map<std::string, Message> retained;
  std::uint64_t next_client = 1;
  std::size_t viewers = 0;       ///< sessions in Slot::kViewer
  std::size_t on_probation = 0;  ///< sessions in Slot::kProbation
  // Read by any thread.
  std::atomic<std::size_t> clients{0};    ///< slots held (viewers, on probation, operators)
  std::atomic<std::size_t> operators{0};  ///< sessions in Slot::kOperator
  std::atomic<std::uint64_t> dropped{0};
  struct AtomicCounters {
    std::atomic<std::uint64_t> auth_failures{0}, closed_auth_failures{0}, closed_auth_deadline{0}, closed_idle{0},
        evicted{0}, refused_full{0}, bad_messages{0}, rate_limited{0};
  } counters;
  std::thread thread;

  void Accept();
  /// Runs the server's handlers until every connection has closed; a handler's exception is
  /// logged and the loop goes on (no client can end the process through it).
  void Run();
  bool OriginAllowed(std::string_view origin) const {
    if (origin.empty()) return true;  // not a browser: it may watch; commanding needs the token
    for (const std::string& o : origins)
      if (o == origin) return true;
    return false;
  }
  /// The slots sessions without the token may hold without a deadline.
  std::size_t ViewerSlots() const { return cfg.max_clients - std::min(cfg.reserved_operator_slots, cfg.max_clients); }
  /// The slot of a new connection: an operator's for one whose certificate named an operator,
  /// else a viewer's while there is one, else on probation; when every slot is held, the oldest
  /// session without the token is closed first; none when all are operators.
  std::optional<Slot> Admit(bool is_operator);
  /// Counts a session into `to` and out of `from`; a viewer's slot that comes free goes to the
  /// oldest session on probation.
  void Move(Slot from, Slot to);

 private:
  /// The oldest session (first connected) in `slot`, if any.
  std::shared_ptr<WsSession> Oldest(Slot slot);
  /// Counts one session into (`in`) or out of `s`.
  void Count(Slot s, bool in);
};

// A WebSocket client. Asynchronous operations own it (shared_from_this): it lives until the
// last of its handlers has run, which only the operations themselves know; the server keeps
// weak references to reach it. Its deadline and close-grace timers hold weak references, so
// that a pending deadline does not keep a finished session alive; the pause after a wrong token
// holds a strong one (it is then the session's only operation).
template <class Stream>
class WsSessionOn final : public WsSession, public std::enable_shared_from_this<WsSessionOn<Stream>> {
 public:
  using Clock = std::chrono::steady_clock;

  /// `operator_name`: the operator the client's certificate named ("": none; the slot is then not kOperator).
  WsSessionOn(Stream&& s, PanelServer::Impl& server, std::uint64_t serial, std::string peer, Slot slot,
              std::string operator_name)
      : ws_(std::move(s)),
        deadline_(ws_.get_executor()),
        pause_(ws_.get_executor()),
        grace_(ws_.get_executor()),
        server_(server),
        serial_(serial),
        id_("c" + std::to_string(serial)),
        peer_(std::move(peer)),
        slot_(slot),
        operator_(std::move(operator_name)),
        bucket_(static_cast<double>(std::max<std::size_t>(server.cfg.message_burst, 1))),
        bucket_time_(time::Monotonic().Now()) {}

  /// Registers with the server and answers the upgrade `req`.
  void Start(http::request<http::string_body> req) {
    server_.sessions[id_] = this->weak_from_this();
    websocket::stream_base::timeout t{};
    t.handshake_timeout = kWsHandshakeTimeout;
    t.idle_timeout = server_.cfg.idle_timeout_ms.count() > 0
                         ? std::chrono::duration_cast<websocket::stream_base::duration>(server_.cfg.idle_timeout_ms)
                         : websocket::stream_base::none();
    t.keep_alive_pings = true;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& r) { r.set(http::field::server, kServerName); }));
    ws_.read_message_max(kMaxMessageBytesOnWire);
    if (slot_ == Slot::kProbation) ArmDeadline();
    ws_.async_accept(req, [self = this->shared_from_this()](beast::error_code ec) { self->OnAccept(ec); });
  }

  void Send(const Message& m) override {
    if (!open_ || closing_ || closed_) return;
    if (queue_.size() >= kMaxQueuedMessages) {
      ++server_.dropped;
      return;
    }
    queue_.push_back(m);
    if (queue_.size() == 1) Write();
  }

  /// Drops the connection at once: every pending operation ends with an error.
  void Close() override {
    if (closed_) return;
    closed_ = true;
    ReleaseSlot();
    beast::error_code ec;
    deadline_.cancel();
    pause_.cancel();
    grace_.cancel();
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  /// Ends the session for `why` (counted in `counter`): its slot is given back now, a close
  /// frame with code 1008 (policy) and `why` is sent, and the connection is dropped if the peer
  /// has not answered it within kCloseGrace.
  void Shut(std::atomic<std::uint64_t>& counter, const std::string& why) override {
    if (closing_ || closed_) return;
    closing_ = true;
    ++counter;
    spdlog::warn("panel client {} ({}): closed: {}", id_, peer_, why);
    ReleaseSlot();
    deadline_.cancel();
    if (!open_) return Close();  // still in the opening handshake: nothing to say
    if (queue_.size() > 1) queue_.erase(queue_.begin() + 1, queue_.end());  // keep the one being written
    ws_.async_close(websocket::close_reason(websocket::close_code::policy_error, why.substr(0, kMaxCloseReasonBytes)),
                    [w = this->weak_from_this()](beast::error_code ec) {
                      if (auto self = w.lock(); self && ec) self->Close();
                    });
    grace_.expires_after(kCloseGrace);
    grace_.async_wait([w = this->weak_from_this()](beast::error_code ec) {
      if (auto self = w.lock(); self && !ec) self->Close();
    });
    // A session paused after a wrong token reads again, to take the peer's close frame.
    pause_.cancel();
  }

  /// Ends a probation: the session now holds a viewer's slot (no deadline).
  void BecomeViewer() override {
    if (slot_ != Slot::kProbation) return;
    slot_ = Slot::kViewer;
    deadline_.cancel();
    server_.Move(Slot::kProbation, Slot::kViewer);
    spdlog::info("panel client {} ({}): a viewer's slot came free: no deadline to authenticate", id_, peer_);
  }

  Slot slot() const override { return slot_; }
  std::uint64_t serial() const override { return serial_; }

  ~WsSessionOn() override {
    ReleaseSlot();
    server_.sessions.erase(id_);
    if (open_) spdlog::info("panel client {} ({}) left", id_, peer_);
  }

 private:
  void OnAccept(beast::error_code ec) {
    if (ec || closing_ || closed_) return Close();
    open_ = true;
    spdlog::info("panel client {} connected from {}{}", id_, peer_,
                 slot_ == Slot::kProbation
                     ? fmt::format(" (every viewer slot taken: it must authenticate within {} ms)",
                                   Ms(server_.cfg.auth_deadline_ms))
                     : std::string());
    nlohmann::json hello = nlohmann::json::parse(server_.cfg.hello_json, nullptr, false);
    if (!hello.is_object()) hello = nlohmann::json::object();
    hello["type"] = "hello";
    hello["client_id"] = id_;
    if (slot_ == Slot::kOperator) hello["operator"] = operator_;  // by its certificate
    Send(std::make_shared<const std::string>(Dump(hello)));
    for (const auto& [key, m] : server_.retained) Send(m);
    Read();
  }

  void Read() {
    if (closed_) return;
    ws_.async_read(buffer_, [self = this->shared_from_this()](beast::error_code ec, std::size_t) { self->OnRead(ec); });
  }

  void OnRead(beast::error_code ec) {
    if (ec) {
      if (ec == beast::error::timeout && !closing_ && !closed_) {
        ++server_.counters.closed_idle;
        spdlog::warn("panel client {} ({}): closed: nothing received for {} ms", id_, peer_,
                     Ms(server_.cfg.idle_timeout_ms));
      }
      return Close();  // closed, timed out or a message over the limit: the session ends here
    }
    std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (closing_) return Read();  // waiting for the peer's close frame: nothing more is taken
    const Clock::duration pause = Take(std::move(text));
    if (pause > Clock::duration::zero() && !closing_) return Pause(pause);
    Read();
  }

  // Handles one message; returns how long the session must wait before its next read (zero:
  // it reads on at once). No exception leaves it: the message is then answered with an error.
  Clock::duration Take(std::string text) {
    try {
      const bool is_text = ws_.got_text();
      const nlohmann::json j = is_text ? nlohmann::json::parse(text, nullptr, false) : nlohmann::json();
      const std::string type = TypeOf(j);
      // An operator's emergency stop always passes; it still takes from the bucket.
      const bool estop =
          slot_ == Slot::kOperator && type == "command" &&
          StringField(j, "kind", kMaxEchoBytes) == PanelCommandKindName(PanelCommandKind::kEmergencyStop);
      if (!TakeFromBucket() && !estop) return RefuseForRate(j, type);
      if (!is_text) {
        Send(std::make_shared<const std::string>(ErrorText("binary messages are not understood")));
        return Clock::duration::zero();
      }
      if (type == "auth") return Authenticate(StringField(j, "token", kMaxOperatorTokenBytes));
      server_.on_message(id_, slot_ == Slot::kOperator ? operator_ : std::string(), std::move(text));
    } catch (const std::exception& e) {
      Refuse(e.what());
    } catch (...) {
      Refuse("unknown exception");
    }
    return Clock::duration::zero();
  }

  // Refills the session's bucket for the time since the last message and takes one message
  // from it; false when it was empty (the message is over the rate).
  bool TakeFromBucket() {
    const double rate = server_.cfg.messages_per_s;
    if (rate <= 0.0) return true;
    const double size = static_cast<double>(std::max<std::size_t>(server_.cfg.message_burst, 1));
    const time::Nanoseconds now = time::Monotonic().Now();
    bucket_ = std::min(size, bucket_ + time::ToSeconds(now - bucket_time_) * rate);
    bucket_time_ = now;
    if (bucket_ < 1.0) return false;
    bucket_ -= 1.0;
    return true;
  }

  // Refuses a message over the session's rate with the reason (a command_result for a command,
  // an ack_result for an acknowledgement, else an error); the session is read again when its
  // bucket holds a message.
  Clock::duration RefuseForRate(const nlohmann::json& j, const std::string& type) {
    ++server_.counters.rate_limited;
    ++rate_refused_;
    const double rate = server_.cfg.messages_per_s;
    if (PowerOfTen(rate_refused_))
      spdlog::warn("panel client {} ({}{}): {} message(s) refused so far: over {:g} a second", id_, peer_,
                   operator_.empty() ? std::string() : ", operator " + operator_, rate_refused_, rate);
    const std::string reason = fmt::format("too many messages: at most {:g} a second on one connection", rate);
    const std::string rid = StringField(j, "request_id", kMaxRequestId);
    if (type == "command") {
      Send(std::make_shared<const std::string>(CommandResultJson(rid, 0, false, "panel", reason)));
    } else if (type == "ack_alarm") {
      const auto id = j.find("id");
      const std::uint64_t alarm = id != j.end() && id->is_number_unsigned() ? id->get<std::uint64_t>() : 0;
      Send(std::make_shared<const std::string>(AckResultJson(rid, alarm, false, reason)));
    } else {
      Send(std::make_shared<const std::string>(ErrorText(reason)));
    }
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>((1.0 - bucket_) / rate));
  }

  void Refuse(std::string_view what) {
    ++server_.counters.bad_messages;
    spdlog::warn("panel client {} ({}): a message raised an error: {}", id_, peer_, what);
    Send(std::make_shared<const std::string>(ErrorText("the server could not take this message")));
  }

  // Answers an "auth" message here, where the session's mark lives; returns the pause before
  // the next read.
  Clock::duration Authenticate(const std::string& token) {
    const PanelServerConfig& cfg = server_.cfg;
    if (const Operator* op = MatchOperator(server_.ops, token)) {
      if (slot_ != Slot::kOperator && slot_ != Slot::kNone) {
        const Slot from = slot_;
        slot_ = Slot::kOperator;
        deadline_.cancel();
        server_.Move(from, Slot::kOperator);
      }
      operator_ = op->name;
      spdlog::info("panel client {} ({}): token accepted: operator {} may command", id_, peer_, operator_);
      Send(std::make_shared<const std::string>(
          Dump({{"type", "auth_result"}, {"ok", true}, {"reason", "authorised"}, {"operator", operator_}})));
      return Clock::duration::zero();
    }
    ++server_.counters.auth_failures;
    if (slot_ == Slot::kOperator) {  // already authorised: a typo is no attack, and it must not delay a command
      spdlog::info("panel client {} ({}): a wrong token (the session stays authorised as operator {})", id_, peer_,
                   operator_);
      Send(std::make_shared<const std::string>(
          Dump({{"type", "auth_result"}, {"ok", false}, {"reason", "wrong token"}, {"operator", operator_}})));
      return Clock::duration::zero();
    }
    ++auth_failures_;
    const std::size_t allowed = std::max<std::size_t>(cfg.max_auth_failures, 1);
    spdlog::warn("panel client {} ({}): token refused ({} of {} on this connection)", id_, peer_, auth_failures_,
                 allowed);
    const std::string reason = fmt::format("wrong token ({} of {} tries on this connection)", auth_failures_, allowed);
    Send(std::make_shared<const std::string>(Dump({{"type", "auth_result"}, {"ok", false}, {"reason", reason}})));
    if (auth_failures_ >= allowed) {
      Shut(server_.counters.closed_auth_failures, fmt::format("{} wrong tokens", auth_failures_));
      return Clock::duration::zero();
    }
    return cfg.auth_failure_delay_ms;
  }

  // Reads again after `d` (at once if the session is shut meanwhile, to take the peer's close
  // frame). The timer holds the session: no other operation may be pending.
  void Pause(Clock::duration d) {
    pause_.expires_after(d);
    pause_.async_wait([self = this->shared_from_this()](beast::error_code) { self->Read(); });
  }

  void ArmDeadline() {
    deadline_.expires_after(server_.cfg.auth_deadline_ms);
    deadline_.async_wait([w = this->weak_from_this()](beast::error_code ec) {
      auto self = w.lock();
      if (ec || !self || self->slot_ != Slot::kProbation) return;
      if (self->server_.viewers < self->server_.ViewerSlots()) return self->BecomeViewer();
      self->Shut(self->server_.counters.closed_auth_deadline,
                 fmt::format("no token within {} ms while every viewer slot is taken",
                             Ms(self->server_.cfg.auth_deadline_ms)));
    });
  }

  void ReleaseSlot() {
    const Slot from = slot_;
    slot_ = Slot::kNone;
    if (from != Slot::kNone) server_.Move(from, Slot::kNone);
  }

  void Write() {
    ws_.text(true);
    ws_.async_write(net::buffer(*queue_.front()), [self = this->shared_from_this()](beast::error_code ec, std::size_t) {
      self->queue_.pop_front();
      if (ec) {
        self->queue_.clear();
        return self->Close();
      }
      if (!self->queue_.empty() && !self->closing_) self->Write();
    });
  }

  websocket::stream<Stream> ws_;
  net::steady_timer deadline_;  ///< the end of a probation
  net::steady_timer pause_;     ///< the wait after a wrong token
  net::steady_timer grace_;     ///< the peer's time to answer the server's close frame
  PanelServer::Impl& server_;
  std::uint64_t serial_;
  std::string id_, peer_;
  Slot slot_;
  beast::flat_buffer buffer_;
  std::deque<Message> queue_;
  std::size_t auth_failures_ = 0;   ///< wrong tokens while not authorised
  std::string operator_;            ///< the operator its certificate or token named ("": none yet)
  double bucket_;                   ///< messages the session may send now (the token bucket)
  time::Nanoseconds bucket_time_;   ///< when bucket_ was last refilled
  std::uint64_t rate_refused_ = 0;  ///< messages refused for the rate on this connection
  bool open_ = false;               ///< the opening handshake is done
  bool closing_ = false;            ///< shut: its close frame is sent or queued
  bool closed_ = false;             ///< the socket is closed
};

std::shared_ptr<WsSession> PanelServer::Impl::Oldest(Slot slot) {
  std::shared_ptr<WsSession> oldest;
  for (auto& [id, w] : sessions) {
    auto s = w.lock();
    if (s && s->slot() == slot && (!oldest || s->serial() < oldest->serial())) oldest = std::move(s);
  }
  return oldest;
}

std::optional<Slot> PanelServer::Impl::Admit(bool is_operator) {
  if (clients.load() >= cfg.max_clients) {
    std::shared_ptr<WsSession> victim = Oldest(Slot::kProbation);
    if (!victim) victim = Oldest(Slot::kViewer);
    if (!victim) return std::nullopt;  // every slot is an operator's
    victim->Shut(counters.evicted,
                 "every panel slot is taken: this session without the token made room for a new connection");
  }
  const Slot slot = is_operator ? Slot::kOperator : viewers < ViewerSlots() ? Slot::kViewer : Slot::kProbation;
  Move(Slot::kNone, slot);
  return slot;
}

void PanelServer::Impl::Count(Slot s, bool in) {
  switch (s) {
    case Slot::kNone:
      return;
    case Slot::kViewer:
      in ? ++viewers : --viewers;
      break;
    case Slot::kProbation:
      in ? ++on_probation : --on_probation;
      break;
    case Slot::kOperator:
      in ? ++operators : --operators;
      break;
  }
  in ? ++clients : --clients;
}

void PanelServer::Impl::Move(Slot from, Slot to) {
  Count(from, false);
  Count(to, true);
  if (from == Slot::kViewer && viewers < ViewerSlots())
    if (std::shared_ptr<WsSession> next = Oldest(Slot::kProbation)) next->BecomeViewer();
}

void PanelServer::Impl::Run() {
  for (;;) {
    try {
      ioc.run();
      return;
    } catch (const std::exception& e) {
      spdlog::error("panel: a handler raised an error (the server goes on): {}", e.what());
    } catch (...) {
      spdlog::error("panel: a handler raised an unknown exception (the server goes on)");
    }
  }
}

// One HTTP connection: static files, or the upgrade to a WebSocket at /ws.
// Over TLS, the connection's TLS handshake comes first (within kHttpTimeout); one that fails
// (a plain http request, a client that does not trust the certificate) drops the connection.
template <class Stream>
class HttpSessionOn final : public HttpSession, public std::enable_shared_from_this<HttpSessionOn<Stream>> {
 public:
  HttpSessionOn(Stream&& s, PanelServer::Impl& server)
      : stream_(std::move(s)), server_(server), key_(server.next_http++) {}
  ~HttpSessionOn() override { server_.http_sessions.erase(key_); }

  /// Registers with the server (for Close at shutdown), then (TLS) shakes hands and reads the first request.
  void Start() {
    server_.http_sessions[key_] = this->weak_from_this();
    if constexpr (kIsTls<Stream>) {
      beast::get_lowest_layer(stream_).expires_after(kHttpTimeout);
      stream_.async_handshake(net::ssl::stream_base::server, [self = this->shared_from_this()](beast::error_code ec) {
        if (ec) {
          spdlog::debug("panel: TLS handshake with {} failed: {}", self->Peer(), ec.message());
          return;  // dropped
        }
        self->TakeCertificate();
        self->Read();
      });
    } else {
      Read();
    }
  }

  // The operator the client's verified certificate names by its common name, if any.
  void TakeCertificate() {
    if constexpr (kIsTls<Stream>) {
      const std::string cn = VerifiedPeerCommonName(stream_.native_handle());
      if (cn.empty()) return;
      for (const Operator& o : server_.ops)
        if (o.name == cn) {
          cert_operator_ = cn;
          spdlog::info("panel: {} presented the certificate of operator {}", Peer(), cn);
          return;
        }
      spdlog::warn("panel: {} presented a certificate for '{}', who is no operator: it may watch only", Peer(),
                   EchoText(cn));
    }
  }

  void Close() override {
    if (upgraded_) return;  // the stream is the WebSocket session's now
    beast::error_code ec;
    beast::get_lowest_layer(stream_).socket().close(ec);
  }

  void Read() {
    parser_.emplace();
    parser_->header_limit(kMaxHeaderBytes);
    parser_->body_limit(kMaxHeaderBytes);
    beast::get_lowest_layer(stream_).expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = this->shared_from_this()](beast::error_code ec, std::size_t) { self->OnRead(ec); });
  }

 private:
  void OnRead(beast::error_code ec) {
    if (ec) return;  // closed, timed out, or malformed: drop the connection
    http::request<http::string_body> req = parser_->release();
    if (websocket::is_upgrade(req)) return Upgrade(std::move(req));
    if (req.method() != http::verb::get && req.method() != http::verb::head)
      return Reply(req, http::status::method_not_allowed, "only GET and HEAD\n");
    const std::filesystem::path file = ResolveTarget(server_.cfg.web_root, Sv(req.target()));
    if (file.empty()) return Reply(req, http::status::not_found, "not found\n");
    http::file_body::value_type body;
    beast::error_code fec;
    body.open(file.c_str(), beast::file_mode::scan, fec);
    if (fec) return Reply(req, http::status::not_found, "not found\n");
    const auto size = body.size();
    file_res_.emplace(std::piecewise_construct, std::make_tuple(std::move(body)),
                      std::make_tuple(http::status::ok, req.version()));
    Headers(*file_res_, MimeTypeOf(file), req.keep_alive());
    file_res_->content_length(size);
    if (req.method() == http::verb::head) {
      http::response<http::empty_body> head{http::status::ok, req.version()};
      Headers(head, MimeTypeOf(file), req.keep_alive());
      head.content_length(size);
      return Send(std::move(head));
    }
    http::async_write(stream_, *file_res_, [self = this->shared_from_this()](beast::error_code e, std::size_t) {
      self->AfterWrite(e, self->file_res_->keep_alive());
    });
  }

  void Upgrade(http::request<http::string_body> req) {
    const std::string origin(req[http::field::origin]);
    const std::string peer = Peer();
    if (!IsWsTarget(Sv(req.target()))) return Reply(req, http::status::not_found, "the WebSocket is at /ws\n");
    if (!server_.OriginAllowed(origin)) {
      spdlog::warn("panel: refused a WebSocket from {} with the foreign Origin '{}'", peer, origin);
      return Reply(req, http::status::forbidden, "foreign Origin\n");
    }
    // The slot is taken here, before the handshake, so that clients arriving together cannot
    // all pass the check; the session gives it back when it ends.
    const std::optional<Slot> slot = server_.Admit(!cert_operator_.empty());
    if (!slot) {
      ++server_.counters.refused_full;
      spdlog::warn("panel: refused a WebSocket from {}: all {} slots are held by operators", peer,
                   server_.cfg.max_clients);
      return Reply(req, http::status::service_unavailable, "too many panel clients\n");
    }
    beast::get_lowest_layer(stream_).expires_never();
    upgraded_ = true;
    std::make_shared<WsSessionOn<Stream>>(std::move(stream_), server_, server_.next_client++, peer, *slot,
                                          *slot == Slot::kOperator ? cert_operator_ : std::string())
        ->Start(std::move(req));
  }

  static bool IsWsTarget(std::string_view target) {
    target = target.substr(0, target.find('?'));
    return target == "/ws";
  }

  std::string Peer() {
    beast::error_code ec;
    const tcp::endpoint e = beast::get_lowest_layer(stream_).socket().remote_endpoint(ec);
    return ec ? std::string("?") : e.address().to_string() + ":" + std::to_string(e.port());
  }

  template <class Res>
  static void Headers(Res& r, const char* type, bool keep_alive) {
    r.set(http::field::server, kServerName);
    r.set(http::field::content_type, type);
    r.set(http::field::cache_control, "no-cache");
    r.set("X-Content-Type-Options", "nosniff");
    r.set("Content-Security-Policy", kContentSecurityPolicy);
    r.keep_alive(keep_alive);
  }

  void Reply(const http::request<http::string_body>& req, http::status st, const char* text) {
    http::response<http::string_body> r{st, req.version()};
    Headers(r, "text/plain; charset=utf-8", req.keep_alive());
    r.body() = text;
    r.prepare_payload();
    Send(std::move(r));
  }

  template <class Res>
  void Send(Res&& r) {
    auto res = std::make_shared<std::decay_t<Res>>(std::move(r));
    http::async_write(stream_, *res, [self = this->shared_from_this(), res](beast::error_code e, std::size_t) {
      self->AfterWrite(e, res->keep_alive());
    });
  }

  void AfterWrite(beast::error_code ec, bool keep_alive) {
    file_res_.reset();
    if (ec) return;
    if (!keep_alive) {
      beast::error_code e;
      beast::get_lowest_layer(stream_).socket().shutdown(tcp::socket::shutdown_send, e);
      return;
    }
    Read();
  }

  Stream stream_;
  PanelServer::Impl& server_;
  std::uint64_t key_;
  bool upgraded_ = false;      ///< the stream went to a WebSocket session
  std::string cert_operator_;  ///< the operator the client's certificate named ("": none)
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::file_body>> file_res_;
};

void PanelServer::Impl::Accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket s) {
    if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec && tls) std::make_shared<HttpSessionOn<TlsStream>>(TlsStream(std::move(s), *tls), *this)->Start();
    else if (!ec) std::make_shared<HttpSessionOn<PlainStream>>(PlainStream(std::move(s)), *this)->Start();
    Accept();
  });
}

PanelServer::PanelServer(PanelServerConfig config, PanelMessageHandler on_message)
    : impl_(std::make_unique<Impl>(std::move(config), std::move(on_message))) {
  Impl& m = *impl_;
  std::error_code fec;
  if (!std::filesystem::is_regular_file(m.cfg.web_root / "index.html", fec))
    throw PanelServerError(PanelServerError::Setting::kWebRoot,
                           "web root '" + m.cfg.web_root.string() + "' has no index.html");
  if (m.cfg.tls.enabled()) {
    if (const std::optional<TlsError> e = MakeServerTlsContext(m.cfg.tls, m.tls))
      throw PanelServerError(e->file == TlsError::File::kKey        ? PanelServerError::Setting::kTlsKey
                             : e->file == TlsError::File::kClientCa ? PanelServerError::Setting::kTlsClientCa
                                                                    : PanelServerError::Setting::kTlsCert,
                             e->message);
  } else if (!m.cfg.tls.client_ca.empty()) {
    throw PanelServerError(
        PanelServerError::Setting::kTlsClientCa,
        "'" + m.cfg.tls.client_ca.string() + "': clients' certificates need TLS: expected a certificate and key too");
  } else if (IsLoopback(m.cfg.address) == false) {
    throw PanelServerError(
        PanelServerError::Setting::kInsecureAddress,
        "'" + m.cfg.address + "' is not a loopback address: the panel is served to other machines over TLS only");
  }
  if (const std::optional<ListenError> e = Listen(m.acceptor, m.cfg.address, m.cfg.port))
    throw PanelServerError(e->bad_address ? PanelServerError::Setting::kAddress : PanelServerError::Setting::kPort,
                           e->message);
  m.port = m.acceptor.local_endpoint().port();
  const std::string p = std::to_string(m.port);
  const std::string scheme = m.tls ? "https://" : "http://";
  m.origins = {scheme + "127.0.0.1:" + p, scheme + "localhost:" + p, scheme + m.cfg.address + ":" + p,
               scheme + "[" + m.cfg.address + "]:" + p};
  for (const std::string& o : m.cfg.allowed_origins) m.origins.push_back(o);
  m.Accept();
  m.thread = std::thread([&m] { m.Run(); });
}

PanelServer::~PanelServer() {
  Impl& m = *impl_;
  net::post(m.ioc, [&m] {
    beast::error_code ec;
    m.acceptor.close(ec);
    // Closed sockets end every pending operation; the thread's run() then returns by itself,
    // with no handler left behind to outlive the maps it uses.
    for (auto& [id, w] : m.sessions)
      if (auto s = w.lock()) s->Close();
    for (auto& [id, w] : m.http_sessions)
      if (auto s = w.lock()) s->Close();
  });
  if (m.thread.joinable()) m.thread.join();
}

std::uint16_t PanelServer::port() const { return impl_->port; }

std::string PanelServer::url() const {
  const std::string& a = impl_->cfg.address;
  const bool v6 = a.find(':') != std::string::npos;
  return std::string(impl_->tls ? "https://" : "http://") + (v6 ? "[" + a + "]" : a) + ":" +
         std::to_string(impl_->port) + "/";
}

void PanelServer::Broadcast(std::string json) {
  net::post(impl_->ioc, [this, m = std::make_shared<const std::string>(std::move(json))] {
    for (auto& [id, w] : impl_->sessions)
      if (auto s = w.lock()) s->Send(m);
  });
}

void PanelServer::Retain(const std::string& key, std::string json) {
  net::post(impl_->ioc, [this, key, m = std::make_shared<const std::string>(std::move(json))] {
    impl_->retained[key] = m;
    for (auto& [id, w] : impl_->sessions)
      if (auto s = w.lock()) s->Send(m);
  });
}

void PanelServer::SendTo(const std::string& client, std::string json) {
  net::post(impl_->ioc, [this, client, m = std::make_shared<const std::string>(std::move(json))] {
    const auto it = impl_->sessions.find(client);
    if (it == impl_->sessions.end()) return;
    if (auto s = it->second.lock()) s->Send(m);
  });
}

std::size_t PanelServer::clients() const { return impl_->clients.load(); }
std::uint64_t PanelServer::dropped() const { return impl_->dropped.load(); }
std::size_t PanelServer::operators() const { return impl_->operators.load(); }

PanelServerCounters PanelServer::counters() const {
  const Impl::AtomicCounters& c = impl_->counters;
  PanelServerCounters out;
  out.auth_failures = c.auth_failures.load();
  out.closed_auth_failures = c.closed_auth_failures.load();
  out.closed_auth_deadline = c.closed_auth_deadline.load();
  out.closed_idle = c.closed_idle.load();
  out.evicted = c.evicted.load();
  out.refused_full = c.refused_full.load();
  out.bad_messages = c.bad_messages.load();
  out.rate_limited = c.rate_limited.load();
  return out;
}

}  // namespace hil::web
