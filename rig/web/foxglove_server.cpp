#include "rig/web/foxglove_server.hpp"

#include "rig/web/listen.hpp"
#include "rig/web/tls.hpp"

#include <spdlog/spdlog.h>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

namespace hil::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {
constexpr std::size_t kMaxHeaderBytes = 8192;
constexpr std::size_t kMaxClientMessageBytes = 64 * 1024;
constexpr auto kHttpTimeout = std::chrono::seconds(30);
constexpr std::uint8_t kOpMessageData = 0x01;  ///< binary server message: a channel's message
constexpr std::uint8_t kOpTime = 0x02;         ///< binary server message: the server's time
constexpr int kStatusWarning = 1;              ///< status message levels: 0 info, 1 warning, 2 error

std::string Dump(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

void PutLe(std::byte* p, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) p[i] = static_cast<std::byte>(v >> (8 * i));
}

/// Whether a Sec-WebSocket-Protocol header (a comma-separated list) offers `protocol`.
bool Offers(std::string_view header, std::string_view protocol) {
  while (!header.empty()) {
    const std::size_t comma = header.find(',');
    std::string_view item = header.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == protocol) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

/// A frame queued for a client: text (JSON) or binary.
struct Frame {
  bool binary = false;
  std::vector<std::byte> bytes;
};
}  // namespace

class FoxgloveSession;
class FoxgloveHttp;

struct FoxgloveServer::Impl {
  explicit Impl(FoxgloveServerConfig c) : cfg(std::move(c)), acceptor(ioc) {
    for (const FoxgloveChannel& ch : cfg.channels) subscribers[ch.id] = std::make_unique<std::atomic<int>>(0);
  }
  void Accept();

  FoxgloveServerConfig cfg;
  net::io_context ioc;
  tcp::acceptor acceptor;
  std::thread thread;
  std::uint16_t port = 0;
  std::string advertise;    ///< the advertise message, sent to every new client
  std::string server_info;  ///< the serverInfo message
  /// Per channel: how many subscriptions (every client) it has now; read from any thread.
  std::map<std::uint32_t, std::unique_ptr<std::atomic<int>>> subscribers;
  std::map<std::uint64_t, std::weak_ptr<FoxgloveSession>> sessions;  ///< on the server's thread only
  std::map<std::uint64_t, std::weak_ptr<FoxgloveHttp>> http;         ///< connections before their upgrade
  std::uint64_t next_session = 1, next_http = 1;
  /// The sessions alive now (a session that ends while it is handed a message erases itself
  /// from `sessions`: the caller iterates over this copy).
  std::vector<std::shared_ptr<FoxgloveSession>> Live() {
    std::vector<std::shared_ptr<FoxgloveSession>> v;
    for (auto& [key, weak] : sessions)
      if (auto s = weak.lock()) v.push_back(std::move(s));
    return v;
  }
  std::atomic<std::size_t> clients{0};
  std::atomic<std::uint64_t> dropped{0};
  std::uint64_t last_time_ns = 0;  ///< on the server's thread only
};

// One client: the WebSocket after the handshake. Asynchronous operations own it
// (shared_from_this): it lives until its last operation ends.
class FoxgloveSession : public std::enable_shared_from_this<FoxgloveSession> {
 public:
  FoxgloveSession(tcp::socket&& s, FoxgloveServer::Impl& server, std::uint64_t key)
      : ws_(std::move(s)), server_(server), key_(key) {}
  ~FoxgloveSession() {
    for (const auto& [sub, channel] : subscriptions_) --*server_.subscribers.at(channel);
    server_.sessions.erase(key_);
    --server_.clients;
  }

  void Start(http::request<http::string_body> req) {
    server_.sessions[key_] = weak_from_this();
    ++server_.clients;
    ws_.read_message_max(kMaxClientMessageBytes);
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, kFoxgloveSubprotocol);
      res.set(http::field::server, "hil-monitor");
    }));
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->OnAccept(ec); });
  }

  /// A message of `channel` for this client, if it subscribes to it.
  void Deliver(std::uint32_t channel, std::uint64_t log_time_ns, const std::vector<std::byte>& bytes) {
    for (const auto& [sub, ch] : subscriptions_) {
      if (ch != channel) continue;
      Frame f{true, std::vector<std::byte>(1 + 4 + 8 + bytes.size())};
      f.bytes[0] = static_cast<std::byte>(kOpMessageData);
      PutLe(f.bytes.data() + 1, sub, 4);
      PutLe(f.bytes.data() + 5, log_time_ns, 8);
      std::copy(bytes.begin(), bytes.end(), f.bytes.begin() + 13);
      Queue(std::move(f));
    }
  }

  void DeliverTime(std::uint64_t t_ns) {
    if (!accepted_) return;
    Frame f{true, std::vector<std::byte>(1 + 8)};
    f.bytes[0] = static_cast<std::byte>(kOpTime);
    PutLe(f.bytes.data() + 1, t_ns, 8);
    Queue(std::move(f));
  }

  void Close() {
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

 private:
  void OnAccept(beast::error_code ec) {
    if (ec) return;
    accepted_ = true;
    QueueText(server_.server_info);
    QueueText(server_.advertise);
    Read();
  }

  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnRead(ec); });
  }

  void OnRead(beast::error_code ec) {
    if (ec) return;  // closed or broken: the session ends with its last operation
    const bool text = ws_.got_text();
    const std::string msg = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (!text) {
      Status("binary client messages (publishing, services) are not supported: this server is read only");
    } else {
      Handle(msg);
    }
    Read();
  }

  // The client's operations: subscribe and unsubscribe; anything else gets a warning.
  void Handle(const std::string& msg) {
    const nlohmann::json j = nlohmann::json::parse(msg, nullptr, false);
    if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) return Status("not a JSON object with an \"op\"");
    const std::string op = j["op"].get<std::string>();
    if (op == "subscribe") {
      if (!j.contains("subscriptions") || !j["subscriptions"].is_array()) return Status("subscribe: no subscriptions");
      for (const nlohmann::json& s : j["subscriptions"]) {
        if (!s.is_object() || !s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
            !s["channelId"].is_number_unsigned()) {
          Status("subscribe: a subscription without an unsigned id and channelId");
          continue;
        }
        const auto sub = s["id"].get<std::uint64_t>();
        const auto channel = s["channelId"].get<std::uint64_t>();
        const auto it = server_.subscribers.find(static_cast<std::uint32_t>(channel));
        if (sub > 0xFFFFFFFFu || channel > 0xFFFFFFFFu || it == server_.subscribers.end()) {
          Status("subscribe: channel " + std::to_string(channel) + " is not advertised");
          continue;
        }
        if (subscriptions_.count(static_cast<std::uint32_t>(sub))) {
          Status("subscribe: subscription id " + std::to_string(sub) + " is in use");
          continue;
        }
        // One subscription per channel and client: a client cannot have every message sent to
        // it many times over (at most as many subscriptions as channels).
        if (std::any_of(subscriptions_.begin(), subscriptions_.end(),
                        [channel](const auto& e) { return e.second == channel; })) {
          Status("subscribe: channel " + std::to_string(channel) + " is subscribed already");
          continue;
        }
        subscriptions_[static_cast<std::uint32_t>(sub)] = static_cast<std::uint32_t>(channel);
        ++*it->second;
      }
    } else if (op == "unsubscribe") {
      if (!j.contains("subscriptionIds") || !j["subscriptionIds"].is_array())
        return Status("unsubscribe: no subscriptionIds");
      for (const nlohmann::json& s : j["subscriptionIds"]) {
        if (!s.is_number_unsigned()) continue;
        const auto it = subscriptions_.find(static_cast<std::uint32_t>(s.get<std::uint64_t>()));
        if (it == subscriptions_.end()) continue;
        --*server_.subscribers.at(it->second);
        subscriptions_.erase(it);
      }
    } else {
      Status("'" + op + "' is not supported: this server is read only (subscribe, unsubscribe)");
    }
  }

  void Status(const std::string& message) {
    QueueText(Dump({{"op", "status"}, {"level", kStatusWarning}, {"message", message}}));
  }

  void QueueText(const std::string& text) {
    Frame f{false, std::vector<std::byte>(text.size())};
    std::memcpy(f.bytes.data(), text.data(), text.size());
    Queue(std::move(f));
  }

  void Queue(Frame f) {
    if (queued_bytes_ + f.bytes.size() > server_.cfg.queue_bytes) {
      ++server_.dropped;
      return;
    }
    queued_bytes_ += f.bytes.size();
    queue_.push_back(std::move(f));
    if (queue_.size() == 1) Write();
  }

  void Write() {
    ws_.binary(queue_.front().binary);
    ws_.async_write(net::buffer(queue_.front().bytes), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->queued_bytes_ -= self->queue_.front().bytes.size();
      self->queue_.pop_front();
      if (ec) {
        self->queue_.clear();
        self->queued_bytes_ = 0;
        return;
      }
      if (!self->queue_.empty()) self->Write();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  FoxgloveServer::Impl& server_;
  std::uint64_t key_;
  bool accepted_ = false;
  beast::flat_buffer buffer_;
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  std::map<std::uint32_t, std::uint32_t> subscriptions_;  ///< subscription id -> channel id
};

// One HTTP connection until its upgrade request: a WebSocket that offers foxglove.websocket.v1
// becomes a session; anything else is answered and closed.
class FoxgloveHttp : public std::enable_shared_from_this<FoxgloveHttp> {
 public:
  FoxgloveHttp(tcp::socket&& s, FoxgloveServer::Impl& server)
      : stream_(std::move(s)), server_(server), key_(server.next_http++) {}
  ~FoxgloveHttp() { server_.http.erase(key_); }

  void Close() {
    beast::error_code ec;
    stream_.socket().close(ec);
  }

  void Start() {
    server_.http[key_] = weak_from_this();
    parser_.emplace();
    parser_->header_limit(kMaxHeaderBytes);
    parser_->body_limit(kMaxHeaderBytes);
    stream_.expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnRead(ec); });
  }

 private:
  void OnRead(beast::error_code ec) {
    if (ec) return;
    http::request<http::string_body> req = parser_->release();
    if (!websocket::is_upgrade(req))
      return Reply(req, http::status::bad_request,
                   "this is hil-monitor's Foxglove WebSocket (foxglove.websocket.v1): open it in Foxglove\n");
    const beast::string_view offered = req[http::field::sec_websocket_protocol];
    if (!Offers({offered.data(), offered.size()}, kFoxgloveSubprotocol))
      return Reply(req, http::status::bad_request,
                   std::string("the WebSocket subprotocol must be ") + kFoxgloveSubprotocol + "\n");
    if (server_.clients.load() >= server_.cfg.max_clients)
      return Reply(req, http::status::service_unavailable, "too many Foxglove clients\n");
    stream_.expires_never();
    std::make_shared<FoxgloveSession>(stream_.release_socket(), server_, server_.next_session++)->Start(std::move(req));
  }

  void Reply(const http::request<http::string_body>& req, http::status st, const std::string& text) {
    auto res = std::make_shared<http::response<http::string_body>>(st, req.version());
    res->set(http::field::server, "hil-monitor");
    res->set(http::field::content_type, "text/plain; charset=utf-8");
    res->keep_alive(false);
    res->body() = text;
    res->prepare_payload();
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
      beast::error_code e;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, e);
    });
  }

  beast::tcp_stream stream_;
  FoxgloveServer::Impl& server_;
  std::uint64_t key_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void FoxgloveServer::Impl::Accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket s) {
    if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) std::make_shared<FoxgloveHttp>(std::move(s), *this)->Start();
    Accept();
  });
}

FoxgloveServer::FoxgloveServer(FoxgloveServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  Impl& m = *impl_;
  std::set<std::uint32_t> ids;
  nlohmann::json channels = nlohmann::json::array();
  for (const FoxgloveChannel& c : m.cfg.channels) {
    if (!ids.insert(c.id).second)
      throw FoxgloveServerError(FoxgloveServerError::Setting::kChannels,
                                "Foxglove server: channel id " + std::to_string(c.id) + " given twice");
    channels.push_back({{"id", c.id},
                        {"topic", c.topic},
                        {"encoding", c.encoding},
                        {"schemaName", c.schema_name},
                        {"schema", c.schema},
                        {"schemaEncoding", c.schema_encoding}});
  }
  m.advertise = Dump({{"op", "advertise"}, {"channels", channels}});
  m.server_info = Dump({{"op", "serverInfo"},
                        {"name", m.cfg.name},
                        {"capabilities", nlohmann::json::array({"time"})},
                        {"supportedEncodings", nlohmann::json::array()},
                        {"metadata", nlohmann::json::object()},
                        {"sessionId", std::to_string(::getpid())}});
  if (IsLoopback(m.cfg.address) == false)
    throw FoxgloveServerError(FoxgloveServerError::Setting::kInsecureAddress,
                              "'" + m.cfg.address + "' is not a loopback address: the Foxglove WebSocket has no TLS");
  if (const std::optional<ListenError> e = Listen(m.acceptor, m.cfg.address, m.cfg.port))
    throw FoxgloveServerError(
        e->bad_address ? FoxgloveServerError::Setting::kAddress : FoxgloveServerError::Setting::kPort, e->message);
  m.port = m.acceptor.local_endpoint().port();
  m.Accept();
  m.thread = std::thread([&m] { m.ioc.run(); });
}

FoxgloveServer::~FoxgloveServer() {
  Impl& m = *impl_;
  net::post(m.ioc, [&m] {
    beast::error_code ec;
    m.acceptor.close(ec);
    for (const auto& s : m.Live()) s->Close();
    std::vector<std::shared_ptr<FoxgloveHttp>> pending;
    for (auto& [key, weak] : m.http)
      if (auto h = weak.lock()) pending.push_back(std::move(h));
    for (const auto& h : pending) h->Close();
  });
  // Every session and connection ends with its operations; then run() returns.
  m.thread.join();
}

std::uint16_t FoxgloveServer::port() const { return impl_->port; }

std::string FoxgloveServer::url() const {
  const bool v6 = impl_->cfg.address.find(':') != std::string::npos;
  return "ws://" + (v6 ? "[" + impl_->cfg.address + "]" : impl_->cfg.address) + ":" + std::to_string(impl_->port);
}

bool FoxgloveServer::Subscribed(std::uint32_t channel) const noexcept {
  const auto it = impl_->subscribers.find(channel);
  return it != impl_->subscribers.end() && it->second->load(std::memory_order_relaxed) > 0;
}

void FoxgloveServer::Publish(std::uint32_t channel, std::uint64_t log_time_ns, std::span<const std::byte> bytes) {
  if (!Subscribed(channel)) return;
  Impl& m = *impl_;
  net::post(m.ioc, [&m, channel, log_time_ns, data = std::vector<std::byte>(bytes.begin(), bytes.end())] {
    for (const auto& s : m.Live()) s->Deliver(channel, log_time_ns, data);
  });
}

void FoxgloveServer::PublishTime(std::uint64_t time_ns) {
  Impl& m = *impl_;
  if (m.clients.load() == 0) return;
  net::post(m.ioc, [&m, time_ns] {
    if (time_ns == m.last_time_ns) return;
    m.last_time_ns = time_ns;
    for (const auto& s : m.Live()) s->DeliverTime(time_ns);
  });
}

std::size_t FoxgloveServer::clients() const { return impl_->clients.load(); }

std::uint64_t FoxgloveServer::dropped() const { return impl_->dropped.load(); }

}  // namespace hil::web
