// The panel's web server (rig/web/panel_server.hpp) over loopback TCP, with Beast clients:
// static files and what it refuses, the WebSocket's Origin check, the token, broadcasts,
// per-message limits and a prompt shutdown with clients connected.
#include "rig/web/panel_server.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <unistd.h>

namespace hil::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;
using namespace std::chrono_literals;

/// A web root with an index.html and a script, removed at the end.
struct WebRoot {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("panel_test_" + std::to_string(::getpid()));
  WebRoot() {
    std::filesystem::create_directories(dir / "vendor");
    std::ofstream(dir / "index.html") << "<!doctype html><title>panel</title>";
    std::ofstream(dir / "app.js") << "console.log(1);";
    std::ofstream(dir.parent_path() / ("secret_" + std::to_string(::getpid()))) << "secret";
  }
  ~WebRoot() {
    std::filesystem::remove_all(dir);
    std::filesystem::remove(dir.parent_path() / ("secret_" + std::to_string(::getpid())));
  }
};

/// What the server handed to the message callback, waited for with a deadline.
struct Inbox {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::tuple<std::string, bool, std::string>> got;
  PanelMessageHandler Handler() {
    return [this](const std::string& c, bool a, std::string t) {
      std::lock_guard<std::mutex> l(mu);
      got.emplace_back(c, a, std::move(t));
      cv.notify_all();
    };
  }
  bool WaitFor(std::size_t n) {
    std::unique_lock<std::mutex> l(mu);
    return cv.wait_for(l, 5s, [&] { return got.size() >= n; });
  }
};

class PanelServerTest : public ::testing::Test {
 protected:
  PanelServerConfig Config() {
    PanelServerConfig c;
    c.port = 0;
    c.web_root = root_.dir;
    c.token = "s3cret-token";
    c.hello_json = R"({"scenario":"test"})";
    return c;
  }
  http::response<http::string_body> Get(std::uint16_t port, const std::string& target,
                                        http::verb verb = http::verb::get) {
    tcp::socket s(ioc_);
    s.connect({net::ip::make_address("127.0.0.1"), port});
    http::request<http::string_body> req{verb, target, 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(s, req);
    beast::flat_buffer b;
    http::response_parser<http::string_body> p;
    p.skip(verb == http::verb::head);  // a reply to HEAD has a Content-Length but no body
    http::read(s, b, p);
    return p.release();
  }
  /// A connected WebSocket client (throws if the handshake is refused).
  std::unique_ptr<websocket::stream<tcp::socket>> Connect(std::uint16_t port, const std::string& origin) {
    auto ws = std::make_unique<websocket::stream<tcp::socket>>(ioc_);
    ws->next_layer().connect({net::ip::make_address("127.0.0.1"), port});
    ws->set_option(websocket::stream_base::decorator([origin](websocket::request_type& r) {
      if (!origin.empty()) r.set(http::field::origin, origin);
    }));
    ws->handshake("127.0.0.1:" + std::to_string(port), "/ws");
    return ws;
  }
  static json Next(websocket::stream<tcp::socket>& ws) {
    beast::flat_buffer b;
    ws.read(b);
    return json::parse(beast::buffers_to_string(b.data()));
  }
  /// The next message of `type`, skipping others (retained lists, snapshots).
  static json NextOf(websocket::stream<tcp::socket>& ws, const std::string& type) {
    for (int i = 0; i < 20; ++i) {
      json j = Next(ws);
      if (j["type"] == type) return j;
    }
    return {};
  }
  WebRoot root_;
  net::io_context ioc_;
};

TEST_F(PanelServerTest, ServesFilesAndRefusesTheRest) {
  Inbox in;
  PanelServer s(Config(), in.Handler());
  ASSERT_GT(s.port(), 0);
  EXPECT_EQ(s.url(), "http://127.0.0.1:" + std::to_string(s.port()) + "/");
  auto r = Get(s.port(), "/");
  EXPECT_EQ(r.result(), http::status::ok);
  EXPECT_NE(r.body().find("<title>panel</title>"), std::string::npos);
  EXPECT_EQ(r[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_NE(r["Content-Security-Policy"].find("default-src 'self'"), std::string::npos);
  r = Get(s.port(), "/app.js?v=1");
  EXPECT_EQ(r.result(), http::status::ok);
  EXPECT_EQ(r[http::field::content_type], "text/javascript; charset=utf-8");
  EXPECT_EQ(Get(s.port(), "/missing.js").result(), http::status::not_found);
  EXPECT_EQ(Get(s.port(), "/../secret_" + std::to_string(::getpid())).result(), http::status::not_found);
  EXPECT_EQ(Get(s.port(), "/%2e%2e/secret_" + std::to_string(::getpid())).result(), http::status::not_found);
  EXPECT_EQ(Get(s.port(), "/", http::verb::post).result(), http::status::method_not_allowed);
  EXPECT_EQ(Get(s.port(), "/", http::verb::head).result(), http::status::ok);
}

TEST_F(PanelServerTest, ResolveTargetStaysInsideTheRoot) {
  EXPECT_EQ(ResolveTarget(root_.dir, "/"), root_.dir / "index.html");
  EXPECT_EQ(ResolveTarget(root_.dir, "/app.js#x"), root_.dir / "app.js");
  EXPECT_TRUE(ResolveTarget(root_.dir, "/vendor/").empty());  // no index.html there
  EXPECT_TRUE(ResolveTarget(root_.dir, "").empty());
  EXPECT_TRUE(ResolveTarget(root_.dir, "app.js").empty());
  EXPECT_TRUE(ResolveTarget(root_.dir, "/..").empty());
  EXPECT_TRUE(ResolveTarget(root_.dir, "//etc/passwd").empty());
  EXPECT_TRUE(ResolveTarget(root_.dir, "/a\\b").empty());
  EXPECT_STREQ(MimeTypeOf("x.css"), "text/css; charset=utf-8");
  EXPECT_STREQ(MimeTypeOf("x.bin"), "application/octet-stream");
}

TEST_F(PanelServerTest, RefusesAForeignOrigin) {
  Inbox in;
  PanelServer s(Config(), in.Handler());
  try {
    Connect(s.port(), "http://evil.example");
    FAIL() << "a foreign Origin was accepted";
  } catch (const beast::system_error& e) {
    EXPECT_EQ(e.code(), websocket::error::upgrade_declined);
  }
  EXPECT_NO_THROW(Connect(s.port(), "http://127.0.0.1:" + std::to_string(s.port())));
  EXPECT_NO_THROW(Connect(s.port(), "http://localhost:" + std::to_string(s.port())));
  EXPECT_NO_THROW(Connect(s.port(), ""));  // not a browser: may watch
}

TEST_F(PanelServerTest, AcceptsAConfiguredOrigin) {
  Inbox in;
  PanelServerConfig c = Config();
  c.allowed_origins = {"http://rig-bench:8080"};
  PanelServer s(c, in.Handler());
  EXPECT_NO_THROW(Connect(s.port(), "http://rig-bench:8080"));
}

TEST_F(PanelServerTest, HelloThenRetainedThenTokenMarksTheSession) {
  Inbox in;
  PanelServer s(Config(), in.Handler());
  s.Retain("alarms", R"({"type":"alarms","alarms":[]})");
  auto ws = Connect(s.port(), "");
  const json hello = Next(*ws);
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["scenario"], "test");
  const std::string id = hello["client_id"];
  EXPECT_EQ(id.rfind("c", 0), 0u);
  EXPECT_EQ(Next(*ws)["type"], "alarms");  // the retained list, at once

  ws->write(net::buffer(std::string(R"({"type":"command","kind":"hold"})")));
  ws->write(net::buffer(std::string(R"({"type":"auth","token":"wrong"})")));
  EXPECT_EQ(NextOf(*ws, "auth_result")["ok"], false);
  ws->write(net::buffer(std::string(R"({"type":"auth","token":"s3cret-token"})")));
  EXPECT_EQ(NextOf(*ws, "auth_result")["ok"], true);
  ws->write(net::buffer(std::string(R"({"type":"command","kind":"hold"})")));
  ASSERT_TRUE(in.WaitFor(2));
  std::lock_guard<std::mutex> l(in.mu);
  EXPECT_EQ(std::get<0>(in.got[0]), id);
  EXPECT_FALSE(std::get<1>(in.got[0]));  // before the token
  EXPECT_TRUE(std::get<1>(in.got[1]));   // after it
  EXPECT_EQ(std::get<2>(in.got[1]), R"({"type":"command","kind":"hold"})");
}

TEST_F(PanelServerTest, BroadcastReachesEveryClientAndSendToOne) {
  Inbox in;
  PanelServer s(Config(), in.Handler());
  auto a = Connect(s.port(), "");
  auto b = Connect(s.port(), "");
  const std::string ida = Next(*a)["client_id"];
  Next(*b);
  ASSERT_EQ(s.clients(), 2u);  // a client is registered before its hello is sent
  s.SendTo(ida, R"({"type":"only_a"})");
  s.Broadcast(R"({"type":"snapshot","t_s":1})");
  EXPECT_EQ(NextOf(*a, "only_a")["type"], "only_a");
  EXPECT_EQ(NextOf(*a, "snapshot")["t_s"], 1);
  EXPECT_EQ(Next(*b)["type"], "snapshot");  // b got no only_a before it
}

TEST_F(PanelServerTest, AnOversizedMessageClosesTheConnection) {
  Inbox in;
  PanelServer s(Config(), in.Handler());
  auto ws = Connect(s.port(), "");
  Next(*ws);
  ws->write(net::buffer(std::string(8192, 'x')));
  beast::flat_buffer b;
  beast::error_code ec;
  for (int i = 0; i < 10 && !ec; ++i) ws->read(b, ec), b.consume(b.size());
  EXPECT_TRUE(ec);  // closed by the server
  std::lock_guard<std::mutex> l(in.mu);
  EXPECT_TRUE(in.got.empty());
}

TEST_F(PanelServerTest, RefusesABadAddressABusyPortAndAMissingWebRoot) {
  Inbox in;
  PanelServerConfig c = Config();
  c.address = "not-an-ip";
  EXPECT_THROW(PanelServer(c, in.Handler()), PanelServerError);
  PanelServer first(Config(), in.Handler());
  c = Config();
  c.port = first.port();
  try {
    PanelServer second(c, in.Handler());
    FAIL() << "two servers on one port";
  } catch (const PanelServerError& e) {
    EXPECT_EQ(e.setting(), PanelServerError::Setting::kPort);
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(first.port())), std::string::npos)
        << e.what();
  }
  c = Config();
  c.web_root = "/nonexistent";
  EXPECT_THROW(PanelServer(c, in.Handler()), PanelServerError);
}

TEST_F(PanelServerTest, StopsPromptlyWithClientsConnected) {
  Inbox in;
  auto s = std::make_unique<PanelServer>(Config(), in.Handler());
  auto ws = Connect(s->port(), "");
  Next(*ws);
  tcp::socket idle(ioc_);  // an HTTP connection that never sends a request
  idle.connect({net::ip::make_address("127.0.0.1"), s->port()});
  const auto t0 = std::chrono::steady_clock::now();
  s.reset();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 2s);
  beast::flat_buffer b;
  beast::error_code ec;
  ws->read(b, ec);
  EXPECT_TRUE(ec);
}

TEST(PanelToken, ComparesWholeTokens) {
  EXPECT_TRUE(TokenMatches("abc", "abc"));
  EXPECT_FALSE(TokenMatches("ab", "abc"));
  EXPECT_FALSE(TokenMatches("abcd", "abc"));
  EXPECT_FALSE(TokenMatches("abd", "abc"));
  EXPECT_FALSE(TokenMatches("", ""));  // no token configured: nobody is authorised
}

}  // namespace
}  // namespace hil::web
