// The panel's web server (rig/web/panel_server.hpp) over loopback TCP, with Beast clients:
// static files and what it refuses, the WebSocket's Origin check, the token, broadcasts,
// per-message limits and a prompt shutdown with clients connected; and hostile clients (issue
// 16): messages that threw out of the session, idle sockets that took every slot, floods of
// wrong tokens.
#include "rig/web/panel_server.hpp"
#include "interfaces/time/deadline.hpp"

#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <nlohmann/json.hpp>

#include <unistd.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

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

/// PEM files in a temporary folder removed at the end (EC P-256 keys, certificates valid for a
/// day): a self-signed server certificate for 127.0.0.1 and its key, a second key that is not
/// the certificate's; a CA, and client certificates: "alice" and "nobody" signed by the CA,
/// "alice" self-signed (a stranger's, not the CA's).
struct TestCertificate {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("panel_tls_test_" + std::to_string(::getpid()));
  std::filesystem::path cert = dir / "cert.pem", key = dir / "key.pem", other_key = dir / "other_key.pem";
  std::filesystem::path ca = dir / "ca.pem";
  std::filesystem::path alice = dir / "alice.pem", alice_key = dir / "alice_key.pem";
  std::filesystem::path nobody = dir / "nobody.pem", nobody_key = dir / "nobody_key.pem";
  std::filesystem::path stranger = dir / "stranger.pem", stranger_key = dir / "stranger_key.pem";
  TestCertificate() {
    std::filesystem::create_directories(dir);
    EVP_PKEY* other = EVP_EC_gen("P-256");
    WriteKey(other_key, other);
    EVP_PKEY_free(other);
    EVP_PKEY* ca_key = EVP_EC_gen("P-256");
    X509* ca_cert = Make("test CA", ca_key, nullptr, nullptr);
    Write(ca, [&](BIO* b) { return PEM_write_bio_X509(b, ca_cert); });
    Issue("127.0.0.1", nullptr, nullptr, cert, key);
    Issue("alice", ca_cert, ca_key, alice, alice_key);
    Issue("nobody", ca_cert, ca_key, nobody, nobody_key);
    Issue("alice", nullptr, nullptr, stranger, stranger_key);
    X509_free(ca_cert);
    EVP_PKEY_free(ca_key);
  }
  ~TestCertificate() { std::filesystem::remove_all(dir); }

 private:
  static void Write(const std::filesystem::path& f, const std::function<int(BIO*)>& write) {
    BIO* b = BIO_new_file(f.c_str(), "w");
    if (b == nullptr || write(b) != 1) throw std::runtime_error("cannot write " + f.string());
    BIO_free(b);
  }
  static void WriteKey(const std::filesystem::path& f, EVP_PKEY* k) {
    Write(f, [&](BIO* b) { return PEM_write_bio_PrivateKey(b, k, nullptr, nullptr, 0, nullptr, nullptr); });
  }
  /// A certificate for `cn` with `k`'s public key, signed by `issuer` (self-signed if null).
  static X509* Make(const char* cn, EVP_PKEY* k, X509* issuer, EVP_PKEY* issuer_key) {
    static long serial = 1;
    X509* x = X509_new();
    ASN1_INTEGER_set(X509_get_serialNumber(x), serial++);
    X509_gmtime_adj(X509_getm_notBefore(x), 0);
    X509_gmtime_adj(X509_getm_notAfter(x), 24L * 3600L);
    X509_set_pubkey(x, k);
    X509_NAME* n = X509_get_subject_name(x);
    X509_NAME_add_entry_by_txt(n, "CN", MBSTRING_ASC, reinterpret_cast<const unsigned char*>(cn), -1, -1, 0);
    X509_set_issuer_name(x, issuer ? X509_get_subject_name(issuer) : n);
    X509_sign(x, issuer_key ? issuer_key : k, EVP_sha256());
    return x;
  }
  static void Issue(const char* cn, X509* issuer, EVP_PKEY* issuer_key, const std::filesystem::path& cert_file,
                    const std::filesystem::path& key_file) {
    EVP_PKEY* k = EVP_EC_gen("P-256");
    X509* x = Make(cn, k, issuer, issuer_key);
    Write(cert_file, [&](BIO* b) { return PEM_write_bio_X509(b, x); });
    WriteKey(key_file, k);
    X509_free(x);
    EVP_PKEY_free(k);
  }
};

/// What the server handed to the message callback, waited for with a deadline.
struct Inbox {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<std::tuple<std::string, std::string, std::string>> got;  ///< client, operator, text
  PanelMessageHandler Handler() {
    return [this](const std::string& c, const std::string& a, std::string t) {
      std::lock_guard<std::mutex> l(mu);
      got.emplace_back(c, a, std::move(t));
      cv.notify_all();
    };
  }
  bool WaitFor(std::size_t n) {
    std::unique_lock<std::mutex> l(mu);
    return cv.wait_for(l, 5s, [&] { return got.size() >= n; });
  }
  std::size_t size() {
    std::lock_guard<std::mutex> l(mu);
    return got.size();
  }
};

using Ws = websocket::stream<tcp::socket>;

/// What a client read until the server closed the connection, or until a deadline.
struct ReadOutcome {
  std::vector<json> messages;
  bool closed = false;             ///< the server ended the connection (close frame, EOF or reset)
  websocket::close_reason reason;  ///< the close frame's code and reason, if one came
  hil::time::Nanoseconds after{};  ///< when it closed, from the start of the read
};

/// How long the handlers of cancelled reads get to run (they are due at once).
constexpr std::chrono::milliseconds kCancelGrace{2000};

/// Reads `ws` on `ioc` (answering pings, as a browser does) until the server closes it or
/// `deadline` passes; `on_message` may stop the read early by returning false. A read stopped
/// by the deadline is cancelled, which leaves `ws` unusable: use it where a close is expected.
ReadOutcome ReadUntilClosed(net::io_context& ioc, Ws& ws, std::chrono::milliseconds deadline,
                            const std::function<bool(const json&)>& on_message = {}) {
  ReadOutcome out;
  beast::flat_buffer b;
  bool done = false;
  bool stop = false;  // set at the deadline: a read that completes then is not followed by another
  const hil::time::Stopwatch t0(hil::time::Monotonic());
  const hil::time::Deadline until(deadline);
  std::function<void()> next = [&] {
    ws.async_read(b, [&](beast::error_code ec, std::size_t) {
      if (ec) {
        out.closed = ec != net::error::operation_aborted;
        out.reason = ws.reason();
        out.after = t0.Elapsed();
        done = true;
        return;
      }
      json j = json::parse(beast::buffers_to_string(b.data()), nullptr, false);
      b.consume(b.size());
      out.messages.push_back(j);
      if (stop || (on_message && !on_message(j))) {
        done = true;  // no further read: the stream stays usable
        return;
      }
      next();
    });
  };
  next();
  ioc.restart();
  ioc.run_for(until.Left());
  if (!done) {  // the deadline: no close seen
    stop = true;
    beast::get_lowest_layer(ws).cancel();
  }
  ioc.restart();
  ioc.run_for(kCancelGrace);  // the cancelled read's handler
  return out;
}

/// The "type" of a server message ("" if it has none).
std::string TypeOf(const json& j) { return j.is_object() ? j.value("type", "") : ""; }

/// True when `ws` is still served after `d`: nothing closed it meanwhile, and a broadcast sent
/// then reaches it.
bool StaysOpen(net::io_context& ioc, Ws& ws, PanelServer& s, std::chrono::milliseconds d) {
  net::steady_timer t(ioc, d);
  t.async_wait([&](beast::error_code) { s.Broadcast(R"({"type":"still_there"})"); });
  const ReadOutcome r = ReadUntilClosed(ioc, ws, d + 5000ms, [](const json& j) { return TypeOf(j) != "still_there"; });
  return !r.closed && !r.messages.empty() && TypeOf(r.messages.back()) == "still_there";
}

/// Waits until `condition` holds, up to `deadline`, running `ioc` meanwhile (clients' reads).
bool WaitUntil(net::io_context& ioc, const std::function<bool()>& condition,
               std::chrono::milliseconds deadline = 5000ms) {
  const hil::time::Deadline end(deadline);
  while (!condition()) {
    if (end.Expired()) return false;
    ioc.restart();
    ioc.run_for(5ms);
  }
  return true;
}

class PanelServerTest : public ::testing::Test {
 protected:
  PanelServerConfig Config() {
    PanelServerConfig c;
    c.port = 0;
    c.web_root = root_.dir;
    c.token = "s3cret-token";
    c.hello_json = R"({"scenario":"test"})";
    c.auth_failure_delay_ms = 20ms;  // the tests of the rate limit set their own
    c.messages_per_s = 0.0;          // no message rate limit but in the tests of it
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
  /// Sends one text message.
  static void SendText(Ws& ws, const std::string& text) {
    ws.text(true);
    ws.write(net::buffer(text));
  }
  /// Sends the token and returns the auth_result's "ok".
  static bool Authenticate(Ws& ws, const std::string& token) {
    SendText(ws, json{{"type", "auth"}, {"token", token}}.dump());
    return NextOf(ws, "auth_result").value("ok", false);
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
  EXPECT_EQ(std::get<1>(in.got[0]), "");          // before the token: a viewer
  EXPECT_EQ(std::get<1>(in.got[1]), "operator");  // after it: --token's operator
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
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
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
  const hil::time::Stopwatch t0(hil::time::Monotonic());
  s.reset();
  EXPECT_LT(t0.Elapsed(), 2s);
  beast::flat_buffer b;
  beast::error_code ec;
  ws->read(b, ec);
  EXPECT_TRUE(ec);
}

// No message, however malformed, may end a session or the server (a message such as
// {"type":5} makes nlohmann's json throw type_error 302 when read as text).
TEST_F(PanelServerTest, HostileMessagesNeverEndTheSessionOrTheServer) {
  Inbox in;
  PanelServerConfig c = Config();
  c.max_auth_failures = 1000;  // this test is about exceptions, not the rate limit
  c.auth_failure_delay_ms = 0ms;
  PanelServer s(c, in.Handler());
  auto ws = Connect(s.port(), "");
  Next(*ws);  // hello
  std::string deep;
  while (deep.size() < 4000) deep += "[";
  const std::string passed_on[] = {R"({"type":5})",
                                   R"({"type":null})",
                                   R"({"type":true})",
                                   R"({"type":1.5})",
                                   R"({"type":[]})",
                                   R"({"type":{}})",
                                   R"({"type":-1})",
                                   R"({"type":18446744073709551615})",
                                   R"({"kind":"hold"})",
                                   "[]",
                                   "5",
                                   "null",
                                   "\"auth\"",
                                   "",
                                   "{",
                                   R"({"type":"au)",
                                   deep,
                                   R"({"type":"command","kind":5})",
                                   "{\"type\":\"" + std::string(31, 'a') + "\u20ac\"}",
                                   R"({"type":"\u0000"})"};
  const std::string auth_refused[] = {R"({"type":"auth"})",
                                      R"({"type":"auth","token":5})",
                                      R"({"type":"auth","token":null})",
                                      R"({"type":"auth","token":[]})",
                                      R"({"type":"auth","token":{"a":1}})",
                                      R"({"type":"auth","token":"\u0000"})",
                                      R"({"type":"auth","token":true})"};
  for (const std::string& m : passed_on) SendText(*ws, m);
  for (const std::string& m : auth_refused) {
    SendText(*ws, m);
    const json r = NextOf(*ws, "auth_result");
    EXPECT_EQ(r.value("ok", true), false) << m;
  }
  ws->binary(true);
  ws->write(net::buffer(std::string(R"({"type":"auth","token":"s3cret-token"})")));  // binary: not taken
  EXPECT_EQ(NextOf(*ws, "error").value("reason", ""), "binary messages are not understood");
  ASSERT_TRUE(in.WaitFor(std::size(passed_on)));
  // The session still works: the token is taken and marks what follows.
  EXPECT_TRUE(Authenticate(*ws, "s3cret-token"));
  SendText(*ws, R"({"type":"command","kind":"hold"})");
  ASSERT_TRUE(in.WaitFor(std::size(passed_on) + 1));
  {
    std::lock_guard<std::mutex> l(in.mu);
    EXPECT_EQ(std::get<2>(in.got[0]), R"({"type":5})");
    EXPECT_EQ(std::get<1>(in.got[0]), "");
    EXPECT_EQ(std::get<2>(in.got.back()), R"({"type":"command","kind":"hold"})");
    EXPECT_EQ(std::get<1>(in.got.back()), "operator");
  }
  EXPECT_EQ(s.counters().auth_failures, std::size(auth_refused));
  // Ill-formed UTF-8 in a text frame closes that connection (RFC 6455), and only that one.
  auto bad = Connect(s.port(), "");
  Next(*bad);
  SendText(*bad, std::string("{\"type\":\"\xff\"}"));
  EXPECT_TRUE(ReadUntilClosed(ioc_, *bad, 5000ms).closed);
  auto again = Connect(s.port(), "");
  EXPECT_EQ(Next(*again)["type"], "hello");
  EXPECT_TRUE(Authenticate(*ws, "s3cret-token"));  // the first session is untouched
}

// An exception from the message callback (hil-monitor's) is answered, not fatal.
TEST_F(PanelServerTest, AnExceptionFromTheCallbackIsAnsweredAndTheSessionGoesOn) {
  Inbox in;
  PanelServer s(Config(), [&in](const std::string& c, const std::string& a, std::string t) {
    if (t == "throw") throw std::runtime_error("the callback failed");
    if (t == "throw int") throw 7;
    in.Handler()(c, a, std::move(t));
  });
  auto ws = Connect(s.port(), "");
  Next(*ws);
  SendText(*ws, "throw");
  EXPECT_EQ(NextOf(*ws, "error")["type"], "error");
  SendText(*ws, "throw int");
  EXPECT_EQ(NextOf(*ws, "error")["type"], "error");
  SendText(*ws, "after");
  ASSERT_TRUE(in.WaitFor(1));
  EXPECT_EQ(std::get<2>(in.got[0]), "after");
  EXPECT_EQ(s.counters().bad_messages, 2u);
}

// Idle unauthenticated WebSockets cannot take every slot: 1000 of them, opened before the
// operator and never read, cannot keep an operator out (no 503).
TEST_F(PanelServerTest, AThousandIdleSocketsCannotLockAnOperatorOut) {
  Inbox in;
  PanelServerConfig c = Config();  // max_clients 64, reserved_operator_slots 8
  c.auth_deadline_ms = 60000ms;    // no deadline passes during the test: what frees a slot is the operator's arrival
  PanelServer s(c, in.Handler());
  constexpr std::size_t kIdle = 1000;
  std::vector<std::unique_ptr<Ws>> idle;
  for (std::size_t i = 0; i < kIdle; ++i) {
    ASSERT_NO_THROW(idle.push_back(Connect(s.port(), ""))) << "connection " << i;
    ASSERT_LE(s.clients(), c.max_clients);
  }
  EXPECT_EQ(s.clients(), c.max_clients);
  EXPECT_EQ(s.counters().evicted, kIdle - c.max_clients);
  auto op = Connect(s.port(), "http://127.0.0.1:" + std::to_string(s.port()));
  EXPECT_EQ(Next(*op)["type"], "hello");
  EXPECT_TRUE(Authenticate(*op, "s3cret-token"));
  EXPECT_EQ(s.operators(), 1u);
  // A second and a third operator, while the idle sockets stay.
  std::vector<std::unique_ptr<Ws>> more;
  for (int i = 0; i < 2; ++i) {
    more.push_back(Connect(s.port(), ""));
    Next(*more.back());
    EXPECT_TRUE(Authenticate(*more.back(), "s3cret-token"));
  }
  EXPECT_EQ(s.operators(), 3u);
  EXPECT_EQ(s.clients(), c.max_clients);
  // The first viewers (the oldest idle sockets) were never the ones closed.
  EXPECT_EQ(Next(*idle[0])["type"], "hello");
}

// Only authorised sessions can fill the server: a new connection then gets 503, and not before.
TEST_F(PanelServerTest, OnlyAuthorisedSessionsCanFillTheServer) {
  Inbox in;
  PanelServerConfig c = Config();
  c.max_clients = 4;
  c.reserved_operator_slots = 1;
  PanelServer s(c, in.Handler());
  std::vector<std::unique_ptr<Ws>> viewers;
  for (int i = 0; i < 3; ++i) viewers.push_back(Connect(s.port(), ""));
  std::vector<std::unique_ptr<Ws>> ops;
  for (int i = 0; i < 4; ++i) {
    ops.push_back(Connect(s.port(), ""));
    Next(*ops.back());
    ASSERT_TRUE(Authenticate(*ops.back(), "s3cret-token")) << i;
  }
  EXPECT_EQ(s.operators(), 4u);
  EXPECT_EQ(s.counters().evicted, 3u);  // the viewers, oldest first, to let operators in
  try {
    Connect(s.port(), "");
    FAIL() << "a fifth connection was let in beside four operators";
  } catch (const beast::system_error& e) {
    EXPECT_EQ(e.code(), websocket::error::upgrade_declined);
  }
  EXPECT_EQ(s.counters().refused_full, 1u);
}

// A connection beyond the viewer slots must give the token within auth_deadline_ms; one that
// does stays, and the viewers stay.
TEST_F(PanelServerTest, AConnectionOnProbationMustAuthenticateInTime) {
  Inbox in;
  PanelServerConfig c = Config();
  c.max_clients = 4;
  c.reserved_operator_slots = 2;
  c.auth_deadline_ms = 200ms;
  PanelServer s(c, in.Handler());
  auto v1 = Connect(s.port(), "");
  auto v2 = Connect(s.port(), "");
  const hil::time::Stopwatch t0(hil::time::Monotonic());
  auto late = Connect(s.port(), "");  // on probation: both viewer slots are taken
  auto op = Connect(s.port(), "");    // on probation too, but gives the token
  Next(*op);
  EXPECT_TRUE(Authenticate(*op, "s3cret-token"));
  const ReadOutcome r = ReadUntilClosed(ioc_, *late, 5000ms);
  ASSERT_TRUE(r.closed) << "a connection on probation was not closed";
  EXPECT_GE(t0.Elapsed(), c.auth_deadline_ms);
  EXPECT_EQ(r.reason.code, websocket::close_code::policy_error);
  EXPECT_NE(std::string(r.reason.reason.c_str()).find("token"), std::string::npos) << r.reason.reason.c_str();
  EXPECT_EQ(s.counters().closed_auth_deadline, 1u);
  // The operator and the viewers are still served, after several deadlines.
  EXPECT_TRUE(StaysOpen(ioc_, *op, s, 3 * c.auth_deadline_ms));
  s.Broadcast(R"({"type":"snapshot","t_s":2})");
  EXPECT_EQ(NextOf(*op, "snapshot")["t_s"], 2);
  EXPECT_EQ(NextOf(*v1, "snapshot")["t_s"], 2);
  EXPECT_EQ(NextOf(*v2, "snapshot")["t_s"], 2);
  EXPECT_EQ(s.clients(), 3u);
}

// A viewer slot that comes free is given to the oldest connection on probation: it then stays.
TEST_F(PanelServerTest, AViewerSlotComingFreeEndsAProbation) {
  Inbox in;
  PanelServerConfig c = Config();
  c.max_clients = 3;
  c.reserved_operator_slots = 1;
  c.auth_deadline_ms = 300ms;
  PanelServer s(c, in.Handler());
  auto v1 = Connect(s.port(), "");
  auto v2 = Connect(s.port(), "");
  auto third = Connect(s.port(), "");  // on probation
  Next(*third);
  v1->close(websocket::close_code::normal);
  ASSERT_TRUE(WaitUntil(ioc_, [&] { return s.clients() == 2; }));
  EXPECT_TRUE(StaysOpen(ioc_, *third, s, 3 * c.auth_deadline_ms));
  EXPECT_EQ(s.counters().closed_auth_deadline, 0u);
}

// A connection that answers nothing (no message, no pong) for idle_timeout_ms is closed; one
// that answers the server's pings, as every browser does, stays however long it only watches.
TEST_F(PanelServerTest, ASilentConnectionIsClosedAndOneThatAnswersPingsStays) {
  Inbox in;
  PanelServerConfig c = Config();
  // A ping every 500 ms; a reader answers it within 1 s even on a loaded machine (with 300 ms
  // a test process descheduled by a parallel ctest job had its watcher closed).
  c.idle_timeout_ms = 1000ms;
  PanelServer s(c, in.Handler());
  auto watcher = Connect(s.port(), "");
  auto silent = Connect(s.port(), "");  // never read: it answers no ping
  auto op = Connect(s.port(), "");
  Next(*op);
  ASSERT_TRUE(Authenticate(*op, "s3cret-token"));
  int pings = 0;
  watcher->control_callback(
      [&](websocket::frame_type k, beast::string_view) { pings += k == websocket::frame_type::ping; });
  op->control_callback([&](websocket::frame_type k, beast::string_view) { pings += k == websocket::frame_type::ping; });
  // Both readers answer pings while reading; run until the silent one is gone and each of the
  // other two has been pinged at least three times (longer than two idle timeouts).
  beast::flat_buffer bw, bo;
  beast::error_code ew, eo;
  bool stop = false;  // set at the end: a read that completes then is not followed by another
  std::function<void()> rw = [&] {
    watcher->async_read(bw, [&](beast::error_code e, std::size_t) {
      bw.consume(bw.size());
      if (e) ew = e;
      else if (!stop) rw();
    });
  };
  std::function<void()> ro = [&] {
    op->async_read(bo, [&](beast::error_code e, std::size_t) {
      bo.consume(bo.size());
      if (e) eo = e;
      else if (!stop) ro();
    });
  };
  rw();
  ro();
  ASSERT_TRUE(WaitUntil(
      ioc_, [&] { return s.counters().closed_idle >= 1 && pings >= 6; }, 10000ms))
      << pings << " pings";
  EXPECT_EQ(s.counters().closed_idle, 1u);
  EXPECT_FALSE(ew) << ew.message();
  EXPECT_FALSE(eo) << eo.message();
  EXPECT_EQ(s.clients(), 2u);
  EXPECT_EQ(s.operators(), 1u);
  stop = true;
  beast::get_lowest_layer(*watcher).cancel();
  beast::get_lowest_layer(*op).cancel();
  ioc_.restart();
  ioc_.run_for(kCancelGrace);  // the cancelled reads' handlers
  EXPECT_TRUE(ReadUntilClosed(ioc_, *silent, 5000ms).closed);
}

// Wrong tokens are paced: a connection without the token gets one try per
// auth_failure_delay_ms and is closed at its max_auth_failures-th wrong token.
TEST_F(PanelServerTest, WrongTokensAreRateLimitedAndCounted) {
  Inbox in;
  PanelServerConfig c = Config();
  c.max_auth_failures = 5;
  c.auth_failure_delay_ms = 50ms;
  PanelServer s(c, in.Handler());
  auto ws = Connect(s.port(), "");
  Next(*ws);
  const hil::time::Stopwatch t0(hil::time::Monotonic());
  constexpr int kTries = 2000;
  beast::error_code ec;
  ws->text(true);
  for (int i = 0; i < kTries && !ec; ++i)
    ws->write(net::buffer(json{{"type", "auth"}, {"token", "guess-" + std::to_string(i)}}.dump()), ec);
  const ReadOutcome r = ReadUntilClosed(ioc_, *ws, 10000ms);
  ASSERT_TRUE(r.closed) << "still open after " << kTries << " wrong tokens";
  int answers = 0;
  for (const json& m : r.messages) {
    if (TypeOf(m) != "auth_result") continue;
    ++answers;
    EXPECT_EQ(m.value("ok", true), false);
  }
  EXPECT_EQ(answers, 5);
  EXPECT_GE(t0.Elapsed(), 4 * c.auth_failure_delay_ms);  // one try per delay
  EXPECT_EQ(r.reason.code, websocket::close_code::policy_error);
  EXPECT_EQ(s.counters().auth_failures, 5u);
  EXPECT_EQ(s.counters().closed_auth_failures, 1u);
  // The operator, on another connection, is not held back by them.
  auto op = Connect(s.port(), "");
  Next(*op);
  EXPECT_TRUE(Authenticate(*op, "s3cret-token"));
  // An authorised session that mistypes the token is answered, not paused nor closed.
  EXPECT_FALSE(Authenticate(*op, "typo"));
  SendText(*op, R"({"type":"command","kind":"emergency_stop"})");
  ASSERT_TRUE(in.WaitFor(1));
  EXPECT_EQ(std::get<1>(in.got[0]), "operator");
}

// Each operator has a token of their own (as the operators file gives it: the token, or only its
// digest); the session that gave one is marked with the operator's name, and a session may
// change who it is by giving another operator's token.
TEST_F(PanelServerTest, EachOperatorIsKnownByTheirOwnToken) {
  Inbox in;
  PanelServerConfig c = Config();
  c.operators = {OperatorWithToken("alice", "alice-token-0123456789"), Operator{"bob", Sha256("bob-token-0123456789")}};
  PanelServer s(c, in.Handler());
  auto a = Connect(s.port(), "");
  auto b = Connect(s.port(), "");
  Next(*a);
  Next(*b);
  SendText(*a, json{{"type", "auth"}, {"token", "alice-token-0123456789"}}.dump());
  const json ra = NextOf(*a, "auth_result");
  EXPECT_EQ(ra.value("ok", false), true);
  EXPECT_EQ(ra.value("operator", ""), "alice");
  EXPECT_FALSE(Authenticate(*b, "alice-token-012345678"));                    // one byte short
  EXPECT_FALSE(Authenticate(*b, DigestHex(Sha256("bob-token-0123456789"))));  // the digest is no token
  SendText(*b, R"({"type":"command","kind":"hold"})");                        // still a viewer
  EXPECT_TRUE(Authenticate(*b, "bob-token-0123456789"));
  SendText(*a, R"({"type":"command","kind":"hold"})");
  SendText(*b, R"({"type":"command","kind":"resume"})");
  ASSERT_TRUE(in.WaitFor(3));
  EXPECT_EQ(s.operators(), 2u);
  EXPECT_TRUE(Authenticate(*a, "s3cret-token"));  // --token's operator now
  SendText(*a, R"({"type":"command","kind":"abort"})");
  ASSERT_TRUE(in.WaitFor(4));
  std::lock_guard<std::mutex> l(in.mu);
  std::multiset<std::pair<std::string, std::string>> got;  // operator, text
  for (const auto& [client, op, text] : in.got) got.emplace(op, text);
  const std::multiset<std::pair<std::string, std::string>> want{{"", R"({"type":"command","kind":"hold"})"},
                                                                {"alice", R"({"type":"command","kind":"hold"})"},
                                                                {"bob", R"({"type":"command","kind":"resume"})"},
                                                                {"operator", R"({"type":"command","kind":"abort"})"}};
  EXPECT_EQ(got, want);
  EXPECT_EQ(s.counters().auth_failures, 2u);
}

// Messages over a session's rate are refused with the reason (a command_result for a command,
// with its request id) and counted; an operator's emergency stop passes even then.
TEST_F(PanelServerTest, MessagesOverTheRateAreRefusedButNotAnEmergencyStop) {
  Inbox in;
  PanelServerConfig c = Config();
  c.messages_per_s = 0.1;  // one message refilled per 10 s: none during the test
  c.message_burst = 3;
  PanelServer s(c, in.Handler());
  auto ws = Connect(s.port(), "");
  Next(*ws);
  EXPECT_TRUE(Authenticate(*ws, "s3cret-token"));  // the 1st message of the bucket
  SendText(*ws, R"({"type":"command","request_id":"r1","kind":"hold"})");
  SendText(*ws, R"({"type":"command","request_id":"r2","kind":"resume"})");  // the bucket is empty now
  SendText(*ws, R"({"type":"command","request_id":"r3","kind":"emergency_stop"})");
  SendText(*ws, R"({"type":"command","request_id":"r4","kind":"hold"})");
  const json refused = NextOf(*ws, "command_result");
  EXPECT_EQ(refused.value("request_id", ""), "r4");
  EXPECT_EQ(refused.value("accepted", true), false);
  EXPECT_EQ(refused.value("stage", ""), "panel");
  EXPECT_NE(refused.value("reason", "").find("too many messages: at most 0.1 a second"), std::string::npos)
      << refused.dump();
  ASSERT_TRUE(in.WaitFor(3));
  EXPECT_EQ(s.counters().rate_limited, 1u);
  std::lock_guard<std::mutex> l(in.mu);
  ASSERT_EQ(in.got.size(), 3u);
  EXPECT_EQ(std::get<2>(in.got[2]), R"({"type":"command","request_id":"r3","kind":"emergency_stop"})");
}

// One client floods the server with commands as fast as it can; an operator on another
// connection still has each command answered within 500 ms, and the flooder is paced to its
// rate: its messages beyond the burst and the rate are refused, not handed on.
TEST_F(PanelServerTest, AFloodingClientIsPacedAndAnOperatorStaysAnswered) {
  constexpr auto kAnswerLimit = 500ms;  // the operator's command to its answer, while the flood runs
  constexpr int kCommands = 10;         // the operator's commands during the flood
  std::atomic<PanelServer*> server{nullptr};
  std::mutex mu;
  std::map<std::string, std::uint64_t> handed_on;  // messages handed to the callback, by operator
  PanelServerConfig c = Config();
  c.operators = {OperatorWithToken("alice", "alice-token-0123456789"),
                 OperatorWithToken("mallory", "mallory-token-0123456789")};
  c.messages_per_s = 10.0;
  c.message_burst = 20;
  // As hil-monitor does (through hil-master), every command is answered to its sender.
  PanelServer s(c, [&](const std::string& client, const std::string& op, std::string text) {
    {
      std::lock_guard<std::mutex> l(mu);
      ++handed_on[op];
    }
    const json j = json::parse(text, nullptr, false);
    if (PanelServer* p = server.load(); p && j.is_object())
      p->SendTo(client,
                json{{"type", "command_result"}, {"request_id", j.value("request_id", "")}, {"accepted", true}}.dump());
  });
  server = &s;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> flood_sent{0};
  const hil::time::Stopwatch flood_time(hil::time::Monotonic());
  std::thread flooder([&] {
    net::io_context ioc;
    Ws ws(ioc);
    ws.next_layer().connect({net::ip::make_address("127.0.0.1"), s.port()});
    ws.handshake("127.0.0.1:" + std::to_string(s.port()), "/ws");
    ws.text(true);
    ws.write(net::buffer(json{{"type", "auth"}, {"token", "mallory-token-0123456789"}}.dump()));
    // One write after the other, as fast as the connection takes them; it never reads, so the
    // server's answers pile up unread too. Asynchronous, so that it stops when told even while
    // a write waits for the server to read.
    const std::string command = R"({"type":"command","request_id":"f","kind":"hold"})";
    std::function<void()> next = [&] {
      ws.async_write(net::buffer(command), [&](beast::error_code ec, std::size_t) {
        if (ec) return;
        ++flood_sent;
        next();
      });
    };
    next();
    while (!stop.load()) ioc.run_for(10ms);
    beast::error_code ec;
    beast::get_lowest_layer(ws).close(ec);
    ioc.run_for(kCancelGrace);  // the cancelled write's handler
  });
  auto op = Connect(s.port(), "");
  Next(*op);
  EXPECT_TRUE(Authenticate(*op, "alice-token-0123456789"));
  // The flood is under way: the flooder has sent more than its burst.
  ASSERT_TRUE(WaitUntil(ioc_, [&] { return flood_sent.load() > 2 * c.message_burst; }));
  std::vector<double> answers_ms;
  for (int i = 0; i < kCommands; ++i) {
    // Spread over the flood: each command once the server has refused two more of the flooder's
    // messages (it reads one of them each 1 / messages_per_s), about 2 s for all.
    ASSERT_TRUE(WaitUntil(ioc_, [&] { return s.counters().rate_limited >= 2u * (i + 1); }))
        << "the flooder was not refused " << 2 * (i + 1) << " times within 5 s";
    const std::string id = "op" + std::to_string(i);
    const hil::time::Stopwatch t0(hil::time::Monotonic());
    SendText(*op, json{{"type", "command"}, {"request_id", id}, {"kind", "hold"}}.dump());
    const ReadOutcome r = ReadUntilClosed(ioc_, *op, 5000ms, [&](const json& j) {
      return !(TypeOf(j) == "command_result" && j.value("request_id", "") == id);
    });
    ASSERT_FALSE(r.closed);
    ASSERT_FALSE(r.messages.empty());
    ASSERT_EQ(r.messages.back().value("request_id", ""), id) << "no answer to " << id << " within 5 s";
    answers_ms.push_back(std::chrono::duration<double, std::milli>(t0.Elapsed()).count());
    EXPECT_LT(t0.Elapsed(), kAnswerLimit) << id;
  }
  stop = true;
  flooder.join();
  const double flood_s = std::chrono::duration<double>(flood_time.Elapsed()).count();
  std::lock_guard<std::mutex> l(mu);
  const double allowed = static_cast<double>(c.message_burst) + c.messages_per_s * flood_s + 1;  // +1: the auth
  EXPECT_LE(static_cast<double>(handed_on["mallory"]), allowed) << "in " << flood_s << " s";
  EXPECT_EQ(handed_on["alice"], static_cast<std::uint64_t>(kCommands));
  EXPECT_GT(s.counters().rate_limited, 0u);
  EXPECT_GT(flood_sent.load(), handed_on["mallory"]);
  std::printf(
      "flood: %llu messages sent in %.2f s, %llu handed on, %llu refused; operator answered in %.1f-%.1f ms\n",
      static_cast<unsigned long long>(flood_sent.load()), flood_s,
      static_cast<unsigned long long>(handed_on["mallory"]), static_cast<unsigned long long>(s.counters().rate_limited),
      *std::min_element(answers_ms.begin(), answers_ms.end()), *std::max_element(answers_ms.begin(), answers_ms.end()));
}

// Over TLS the panel is https and wss only: files and the WebSocket (Origin https://...) work
// through TLS, a plain http request to the port gets no answer, and the tokens work as over TCP.
TEST_F(PanelServerTest, ServesHttpsAndWssWithACertificate) {
  const TestCertificate tc;
  Inbox in;
  PanelServerConfig c = Config();
  c.tls = {tc.cert, tc.key};
  PanelServer s(c, in.Handler());
  EXPECT_EQ(s.url(), "https://127.0.0.1:" + std::to_string(s.port()) + "/");
  net::ssl::context client(net::ssl::context::tls_client);
  client.set_verify_mode(net::ssl::verify_none);  // self-signed: the test checks the transport, not trust
  {
    beast::ssl_stream<tcp::socket> tls(ioc_, client);
    tls.next_layer().connect({net::ip::make_address("127.0.0.1"), s.port()});
    tls.handshake(net::ssl::stream_base::client);
    http::request<http::string_body> req{http::verb::get, "/", 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(tls, req);
    beast::flat_buffer b;
    http::response<http::string_body> r;
    http::read(tls, b, r);
    EXPECT_EQ(r.result(), http::status::ok);
    EXPECT_NE(r.body().find("<title>panel</title>"), std::string::npos);
  }
  websocket::stream<beast::ssl_stream<tcp::socket>> ws(ioc_, client);
  ws.next_layer().next_layer().connect({net::ip::make_address("127.0.0.1"), s.port()});
  ws.next_layer().handshake(net::ssl::stream_base::client);
  const std::string origin = "https://127.0.0.1:" + std::to_string(s.port());
  ws.set_option(
      websocket::stream_base::decorator([&](websocket::request_type& r) { r.set(http::field::origin, origin); }));
  ws.handshake("127.0.0.1:" + std::to_string(s.port()), "/ws");
  beast::flat_buffer b;
  ws.read(b);
  EXPECT_EQ(json::parse(beast::buffers_to_string(b.data())).value("type", ""), "hello");
  ws.text(true);
  ws.write(net::buffer(json{{"type", "auth"}, {"token", "s3cret-token"}}.dump()));
  ws.write(net::buffer(std::string(R"({"type":"command","kind":"hold"})")));
  ASSERT_TRUE(in.WaitFor(1));
  EXPECT_EQ(std::get<1>(in.got[0]), "operator");
  // Plain http to the TLS port: the handshake fails and the connection is dropped, unanswered.
  tcp::socket plain(ioc_);
  plain.connect({net::ip::make_address("127.0.0.1"), s.port()});
  net::write(plain, net::buffer(std::string("GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n")));
  std::string got(64, '\0');
  beast::error_code ec;
  const std::size_t n = plain.read_some(net::buffer(got), ec);
  EXPECT_EQ(got.substr(0, std::min<std::size_t>(n, 4)).find("HTTP"), std::string::npos) << got.substr(0, n);
}

// Without TLS only a loopback address is served; with it, any; a certificate or key that cannot
// be used is refused naming its file.
TEST_F(PanelServerTest, ServesOtherAddressesOnlyOverTlsAndNamesABadCertificate) {
  const TestCertificate tc;
  Inbox in;
  const auto error_of = [&](const PanelServerConfig& c) -> std::optional<PanelServerError> {
    try {
      PanelServer s(c, in.Handler());
    } catch (const PanelServerError& e) {
      return e;
    }
    return std::nullopt;
  };
  PanelServerConfig c = Config();
  c.address = "0.0.0.0";
  auto e = error_of(c);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->setting(), PanelServerError::Setting::kInsecureAddress);
  EXPECT_STREQ(e->what(), "'0.0.0.0' is not a loopback address: the panel is served to other machines over TLS only");
  c.address = "::1";
  EXPECT_FALSE(error_of(c)) << "the IPv6 loopback without TLS";
  c.address = "0.0.0.0";
  c.tls = {tc.cert, tc.key};
  EXPECT_FALSE(error_of(c)) << "0.0.0.0 with TLS";
  c.address = "127.0.0.1";
  c.tls = {tc.cert, tc.other_key};
  e = error_of(c);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->setting(), PanelServerError::Setting::kTlsKey);
  EXPECT_NE(std::string(e->what()).find("is not the key of the certificate"), std::string::npos) << e->what();
  c.tls = {tc.key, tc.key};  // a key where the certificate belongs
  e = error_of(c);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->setting(), PanelServerError::Setting::kTlsCert);
  EXPECT_NE(std::string(e->what()).find("'" + tc.key.string() + "' is not a PEM certificate"), std::string::npos)
      << e->what();
  c.tls = {tc.cert, tc.cert};  // a certificate where the key belongs
  e = error_of(c);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->setting(), PanelServerError::Setting::kTlsKey);
  c.tls = {tc.cert, {}};
  e = error_of(c);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->setting(), PanelServerError::Setting::kTlsKey);
}

// With a client CA, a client certificate whose common name is an operator's makes its
// sessions that operator's without a token; one for a name that is no operator's is a viewer;
// one the CA did not sign fails the handshake; a client without one watches and may give a token.
TEST_F(PanelServerTest, AnOperatorsClientCertificateCommandsWithoutAToken) {
  const TestCertificate tc;
  Inbox in;
  PanelServerConfig c = Config();
  c.operators = {OperatorWithToken("alice", "alice-token-0123456789")};
  c.tls = {tc.cert, tc.key, tc.ca};
  PanelServer s(c, in.Handler());
  const std::string origin = "https://127.0.0.1:" + std::to_string(s.port());
  using Wss = websocket::stream<beast::ssl_stream<tcp::socket>>;
  // A wss client over `ctx` (with a client certificate or none); throws if refused.
  const auto open = [&](net::ssl::context& ctx) {
    auto ws = std::make_unique<Wss>(ioc_, ctx);
    ws->next_layer().next_layer().connect({net::ip::make_address("127.0.0.1"), s.port()});
    ws->next_layer().handshake(net::ssl::stream_base::client);
    ws->set_option(
        websocket::stream_base::decorator([&](websocket::request_type& r) { r.set(http::field::origin, origin); }));
    ws->handshake("127.0.0.1:" + std::to_string(s.port()), "/ws");
    return ws;
  };
  // A client context presenting `cert` and `key` (none if empty).
  const auto context = [](const std::filesystem::path& cert, const std::filesystem::path& key) {
    auto ctx = std::make_unique<net::ssl::context>(net::ssl::context::tls_client);
    ctx->set_verify_mode(net::ssl::verify_none);
    if (!cert.empty()) {
      ctx->use_certificate_file(cert.string(), net::ssl::context::pem);
      ctx->use_private_key_file(key.string(), net::ssl::context::pem);
    }
    return ctx;
  };
  const auto read = [](Wss& ws) {
    beast::flat_buffer b;
    ws.read(b);
    return json::parse(beast::buffers_to_string(b.data()));
  };
  const auto send = [](Wss& ws, const std::string& text) {
    ws.text(true);
    ws.write(net::buffer(text));
  };
  auto alice_ctx = context(tc.alice, tc.alice_key);
  auto alice = open(*alice_ctx);
  const json hello = read(*alice);
  EXPECT_EQ(hello.value("operator", ""), "alice");
  EXPECT_EQ(s.operators(), 1u);
  send(*alice, R"({"type":"command","kind":"hold"})");
  ASSERT_TRUE(in.WaitFor(1));
  EXPECT_EQ(std::get<1>(in.got[0]), "alice");

  auto nobody_ctx = context(tc.nobody, tc.nobody_key);
  auto nobody = open(*nobody_ctx);
  EXPECT_FALSE(read(*nobody).contains("operator"));
  send(*nobody, R"({"type":"command","kind":"resume"})");
  ASSERT_TRUE(in.WaitFor(2));
  EXPECT_EQ(std::get<1>(in.got[1]), "");

  auto stranger_ctx = context(tc.stranger, tc.stranger_key);
  EXPECT_THROW(open(*stranger_ctx), beast::system_error) << "a certificate the CA did not sign";

  auto plain_ctx = context({}, {});
  auto viewer = open(*plain_ctx);
  EXPECT_FALSE(read(*viewer).contains("operator"));
  send(*viewer, json{{"type", "auth"}, {"token", "alice-token-0123456789"}}.dump());
  send(*viewer, R"({"type":"command","kind":"abort"})");
  ASSERT_TRUE(in.WaitFor(3));
  EXPECT_EQ(std::get<1>(in.got[2]), "alice");
  EXPECT_EQ(s.operators(), 2u);
  // A browser resumes its TLS session for its next connection (the WebSocket after the page):
  // the server takes it, with clients' certificates asked too.
  SSL_SESSION* session = SSL_get1_session(viewer->next_layer().native_handle());
  ASSERT_NE(session, nullptr);
  Wss resumed(ioc_, *plain_ctx);
  SSL_set_session(resumed.next_layer().native_handle(), session);
  SSL_SESSION_free(session);
  resumed.next_layer().next_layer().connect({net::ip::make_address("127.0.0.1"), s.port()});
  EXPECT_NO_THROW(resumed.next_layer().handshake(net::ssl::stream_base::client));
  EXPECT_EQ(SSL_session_reused(resumed.next_layer().native_handle()), 1);

  // A client CA needs TLS, and must be PEM.
  PanelServerConfig bad = Config();
  bad.tls = {{}, {}, tc.ca};
  try {
    PanelServer t(bad, in.Handler());
    ADD_FAILURE() << "a client CA without TLS was taken";
  } catch (const PanelServerError& e) {
    EXPECT_EQ(e.setting(), PanelServerError::Setting::kTlsClientCa);
  }
  bad.tls = {tc.cert, tc.key, tc.key};
  try {
    PanelServer t(bad, in.Handler());
    ADD_FAILURE() << "a key as the client CA was taken";
  } catch (const PanelServerError& e) {
    EXPECT_EQ(e.setting(), PanelServerError::Setting::kTlsClientCa);
    EXPECT_NE(std::string(e.what()).find("is not a file of PEM CA certificates"), std::string::npos) << e.what();
  }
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
