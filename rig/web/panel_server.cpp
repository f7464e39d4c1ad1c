#include "rig/web/panel_server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <deque>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

namespace hil::web {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Message = std::shared_ptr<const std::string>;  // one buffer shared by every client's queue

namespace {
std::string_view Sv(beast::string_view s) { return {s.data(), s.size()}; }
constexpr std::size_t kMaxHeaderBytes = 8192;
constexpr std::size_t kMaxQueuedMessages = 64;  ///< per client; beyond it, new messages are dropped
constexpr auto kHttpTimeout = std::chrono::seconds(30);
constexpr const char* kServerName = "hil-monitor";
// Same-origin only; uPlot sets styles from script (allowed), the panel has no inline script.
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; connect-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'";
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

class WsSession;
class HttpSession;

struct PanelServer::Impl {
  Impl(PanelServerConfig c, PanelMessageHandler h) : cfg(std::move(c)), on_message(std::move(h)) {}

  PanelServerConfig cfg;
  PanelMessageHandler on_message;
  net::io_context ioc{1};  // first: destroyed last, after everything that uses it
  tcp::acceptor acceptor{ioc};
  std::uint16_t port = 0;
  std::vector<std::string> origins;
  // The members below belong to the server thread.
  std::map<std::string, std::weak_ptr<WsSession>> sessions;
  std::map<std::uint64_t, std::weak_ptr<HttpSession>> http_sessions;  ///< to close them at shutdown
  std::uint64_t next_http = 1;
  std::map<std::string, Message> retained;
  std::uint64_t next_client = 1;
  std::atomic<std::size_t> clients{0};
  std::atomic<std::uint64_t> dropped{0};
  std::thread thread;

  void Accept();
  bool OriginAllowed(std::string_view origin) const {
    if (origin.empty()) return true;  // not a browser: it may watch; commanding needs the token
    for (const std::string& o : origins)
      if (o == origin) return true;
    return false;
  }
};

// A WebSocket client. Asynchronous operations own it (shared_from_this): it lives until the
// last of its handlers has run, which only the operations themselves know; the server keeps
// weak references to reach it.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& s, PanelServer::Impl& server, std::string id, std::string peer)
      : ws_(std::move(s)), server_(server), id_(std::move(id)), peer_(std::move(peer)) {}

  void Start(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& r) { r.set(http::field::server, kServerName); }));
    ws_.read_message_max(kMaxMessageBytesOnWire);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) { self->OnAccept(ec); });
  }

  void Send(const Message& m) {
    if (closed_) return;
    if (queue_.size() >= kMaxQueuedMessages) {
      ++server_.dropped;
      return;
    }
    queue_.push_back(m);
    if (queue_.size() == 1) Write();
  }

  void Close() {
    if (closed_) return;
    closed_ = true;
    beast::error_code ec;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).socket().close(ec);
  }

  // The client's slot in max_clients was taken at the upgrade (HttpSession::Upgrade).
  ~WsSession() {
    --server_.clients;
    if (registered_) {
      server_.sessions.erase(id_);
      spdlog::info("panel client {} ({}) left", id_, peer_);
    }
  }

 private:
  static constexpr std::size_t kMaxMessageBytesOnWire = 4096;

  void OnAccept(beast::error_code ec) {
    if (ec) return;
    registered_ = true;
    server_.sessions[id_] = weak_from_this();
    spdlog::info("panel client {} connected from {}", id_, peer_);
    nlohmann::json hello = nlohmann::json::parse(server_.cfg.hello_json, nullptr, false);
    if (!hello.is_object()) hello = nlohmann::json::object();
    hello["type"] = "hello";
    hello["client_id"] = id_;
    Send(std::make_shared<const std::string>(hello.dump()));
    for (const auto& [key, m] : server_.retained) Send(m);
    Read();
  }

  void Read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnRead(ec); });
  }

  void OnRead(beast::error_code ec) {
    if (ec) {
      closed_ = true;
      return;  // closed, timed out or a message over the limit: the session ends here
    }
    std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (!ws_.got_text()) {
      Send(std::make_shared<const std::string>(R"({"type":"error","reason":"binary messages are not understood"})"));
    } else if (!HandleAuth(text)) {
      server_.on_message(id_, authorised_, std::move(text));
    }
    Read();
  }

  // Answers an "auth" message here, where the session's mark lives; false for any other.
  bool HandleAuth(const std::string& text) {
    const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
    if (!j.is_object() || j.value("type", "") != "auth") return false;
    const auto tok = j.find("token");
    const bool ok = tok != j.end() && tok->is_string() && TokenMatches(tok->get<std::string>(), server_.cfg.token);
    authorised_ = authorised_ || ok;
    spdlog::info("panel client {} ({}): token {}", id_, peer_, ok ? "accepted: may command" : "refused");
    nlohmann::json r = {{"type", "auth_result"}, {"ok", ok}, {"reason", ok ? "authorised" : "wrong token"}};
    Send(std::make_shared<const std::string>(r.dump()));
    return true;
  }

  void Write() {
    ws_.text(true);
    ws_.async_write(net::buffer(*queue_.front()), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->queue_.pop_front();
      if (ec) {
        self->closed_ = true;
        self->queue_.clear();
        return;
      }
      if (!self->queue_.empty()) self->Write();
    });
  }

  websocket::stream<beast::tcp_stream> ws_;
  PanelServer::Impl& server_;
  std::string id_, peer_;
  beast::flat_buffer buffer_;
  std::deque<Message> queue_;
  bool authorised_ = false, registered_ = false, closed_ = false;
};

// One HTTP connection: static files, or the upgrade to a WebSocket at /ws.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& s, PanelServer::Impl& server)
      : stream_(std::move(s)), server_(server), key_(server.next_http++) {}
  ~HttpSession() { server_.http_sessions.erase(key_); }

  /// Registers with the server (for Close at shutdown) and reads the first request.
  void Start() {
    server_.http_sessions[key_] = weak_from_this();
    Read();
  }

  /// Closes the connection: every pending operation ends with an error.
  void Close() {
    beast::error_code ec;
    stream_.socket().close(ec);
  }

  void Read() {
    parser_.emplace();
    parser_->header_limit(kMaxHeaderBytes);
    parser_->body_limit(kMaxHeaderBytes);
    stream_.expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) { self->OnRead(ec); });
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
    http::async_write(stream_, *file_res_, [self = shared_from_this()](beast::error_code e, std::size_t) {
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
    if (server_.clients.fetch_add(1) >= server_.cfg.max_clients) {
      --server_.clients;
      return Reply(req, http::status::service_unavailable, "too many panel clients\n");
    }
    stream_.expires_never();
    const std::string id = "c" + std::to_string(server_.next_client++);
    std::make_shared<WsSession>(stream_.release_socket(), server_, id, peer)->Start(std::move(req));
  }

  static bool IsWsTarget(std::string_view target) {
    target = target.substr(0, target.find('?'));
    return target == "/ws";
  }

  std::string Peer() {
    beast::error_code ec;
    const tcp::endpoint e = stream_.socket().remote_endpoint(ec);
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
    http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code e, std::size_t) {
      self->AfterWrite(e, res->keep_alive());
    });
  }

  void AfterWrite(beast::error_code ec, bool keep_alive) {
    file_res_.reset();
    if (ec) return;
    if (!keep_alive) {
      beast::error_code e;
      stream_.socket().shutdown(tcp::socket::shutdown_send, e);
      return;
    }
    Read();
  }

  beast::tcp_stream stream_;
  PanelServer::Impl& server_;
  std::uint64_t key_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::optional<http::response<http::file_body>> file_res_;
};

void PanelServer::Impl::Accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket s) {
    if (ec == net::error::operation_aborted || !acceptor.is_open()) return;
    if (!ec) std::make_shared<HttpSession>(std::move(s), *this)->Start();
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
  beast::error_code ec;
  const net::ip::address addr = net::ip::make_address(m.cfg.address, ec);
  if (ec)
    throw PanelServerError(PanelServerError::Setting::kAddress,
                           "'" + m.cfg.address + "' is not an IP address: " + ec.message());
  const tcp::endpoint ep(addr, m.cfg.port);
  m.acceptor.open(ep.protocol(), ec);
  if (!ec) m.acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (!ec) m.acceptor.bind(ep, ec);
  if (!ec) m.acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec)
    throw PanelServerError(PanelServerError::Setting::kPort, "cannot listen on " + m.cfg.address + ":" +
                                                                 std::to_string(m.cfg.port) + ": " + ec.message());
  m.port = m.acceptor.local_endpoint().port();
  const std::string p = std::to_string(m.port);
  m.origins = {"http://127.0.0.1:" + p, "http://localhost:" + p, "http://" + m.cfg.address + ":" + p,
               "http://[" + m.cfg.address + "]:" + p};
  for (const std::string& o : m.cfg.allowed_origins) m.origins.push_back(o);
  m.Accept();
  m.thread = std::thread([&m] { m.ioc.run(); });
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
  return "http://" + (v6 ? "[" + a + "]" : a) + ":" + std::to_string(impl_->port) + "/";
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

}  // namespace hil::web
