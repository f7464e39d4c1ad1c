// rig/web/foxglove_server.hpp: the foxglove.websocket.v1 handshake (refused without the
// subprotocol), serverInfo and advertise on connect, subscribe / unsubscribe, message and time
// frames as the protocol lays them out, and warnings for what a read-only server does not do.
// Clients are Boost.Beast WebSockets in the test's thread, with a receive timeout, so a missing
// message fails the test instead of hanging it.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <thread>
#include <vector>

#include "interfaces/time/clock.hpp"
#include "interfaces/time/deadline.hpp"
#include "rig/web/foxglove_server.hpp"

namespace hil::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using json = nlohmann::json;
using Ws = websocket::stream<tcp::socket>;

FoxgloveServerConfig Config() {
  FoxgloveServerConfig c;
  c.port = 0;
  c.channels = {{1, "hil/alarm", "cdr", "hil::Alarm", "module hil { };", "omgidl"},
                {2, "hil/ground_truth", "cdr", "hil::GroundTruth", "module hil { };", "omgidl"}};
  return c;
}

class FoxgloveServerTest : public ::testing::Test {
 protected:
  std::unique_ptr<Ws> Connect(std::uint16_t port, bool offer_subprotocol = true) {
    auto ws = std::make_unique<Ws>(ioc_);
    ws->next_layer().connect({net::ip::make_address("127.0.0.1"), port});
    const timeval tv{5, 0};  // a read that gets nothing within 5 s fails
    ::setsockopt(ws->next_layer().native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    ws->set_option(websocket::stream_base::decorator([offer_subprotocol](websocket::request_type& r) {
      if (offer_subprotocol)
        r.set(http::field::sec_websocket_protocol, std::string("x.other, ") + kFoxgloveSubprotocol);
    }));
    websocket::response_type res;
    ws->handshake(res, "127.0.0.1:" + std::to_string(port), "/");
    EXPECT_EQ(res[http::field::sec_websocket_protocol], kFoxgloveSubprotocol);
    return ws;
  }
  static std::string Read(Ws& ws, bool* binary = nullptr) {
    beast::flat_buffer b;
    ws.read(b);
    if (binary) *binary = ws.got_binary();
    return beast::buffers_to_string(b.data());
  }
  static void Send(Ws& ws, const json& j) {
    ws.text(true);
    ws.write(net::buffer(j.dump()));
  }
  static std::uint64_t Le(const std::string& s, std::size_t at, int bytes) {
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]);
    return v;
  }
  /// Waits until `pred` holds or 5 s have passed (the server acts on its own thread).
  template <typename Pred>
  static bool Eventually(Pred pred) {
    const time::Deadline d(std::chrono::seconds(5));
    while (!pred()) {
      if (d.Expired()) return false;
      std::this_thread::yield();
    }
    return true;
  }
  net::io_context ioc_;
};

TEST_F(FoxgloveServerTest, GreetsWithServerInfoAndTheChannels) {
  FoxgloveServer s(Config());
  auto ws = Connect(s.port());
  const json info = json::parse(Read(*ws));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "hil-monitor");
  EXPECT_EQ(info["capabilities"], json::array({"time"}));
  const json adv = json::parse(Read(*ws));
  ASSERT_EQ(adv["op"], "advertise");
  ASSERT_EQ(adv["channels"].size(), 2u);
  EXPECT_EQ(adv["channels"][1]["topic"], "hil/ground_truth");
  EXPECT_EQ(adv["channels"][1]["schemaName"], "hil::GroundTruth");
  EXPECT_EQ(adv["channels"][1]["schemaEncoding"], "omgidl");
  EXPECT_EQ(adv["channels"][1]["encoding"], "cdr");
  EXPECT_TRUE(Eventually([&] { return s.clients() == 1; }));
  EXPECT_EQ(s.url(), "ws://127.0.0.1:" + std::to_string(s.port()));
}

TEST_F(FoxgloveServerTest, RefusesAWebSocketWithoutTheSubprotocol) {
  FoxgloveServer s(Config());
  EXPECT_THROW(Connect(s.port(), false), beast::system_error);
}

TEST_F(FoxgloveServerTest, SubscribedChannelsGetMessageFramesAndTheOthersNone) {
  FoxgloveServer s(Config());
  auto ws = Connect(s.port());
  (void)Read(*ws);  // serverInfo
  (void)Read(*ws);  // advertise
  EXPECT_FALSE(s.Subscribed(2));
  Send(*ws, {{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", 2}}}}});
  ASSERT_TRUE(Eventually([&] { return s.Subscribed(2); }));
  EXPECT_FALSE(s.Subscribed(1));
  const std::vector<std::byte> other{std::byte{9}};
  s.Publish(1, 5, other);  // nobody subscribes to channel 1: not sent
  const std::vector<std::byte> payload{std::byte{0}, std::byte{1}, std::byte{0}, std::byte{0}, std::byte{42}};
  s.Publish(2, 123'456'789'012ull, payload);
  bool binary = false;
  const std::string f = Read(*ws, &binary);
  ASSERT_TRUE(binary);
  ASSERT_EQ(f.size(), 1u + 4 + 8 + payload.size());
  EXPECT_EQ(static_cast<unsigned char>(f[0]), 0x01u);
  EXPECT_EQ(Le(f, 1, 4), 7u);
  EXPECT_EQ(Le(f, 5, 8), 123'456'789'012ull);
  EXPECT_EQ(static_cast<unsigned char>(f[13 + 4]), 42u);
  s.PublishTime(77);
  const std::string t = Read(*ws, &binary);
  ASSERT_TRUE(binary);
  ASSERT_EQ(t.size(), 9u);
  EXPECT_EQ(static_cast<unsigned char>(t[0]), 0x02u);
  EXPECT_EQ(Le(t, 1, 8), 77u);
  Send(*ws, {{"op", "unsubscribe"}, {"subscriptionIds", {7}}});
  EXPECT_TRUE(Eventually([&] { return !s.Subscribed(2); }));
}

TEST_F(FoxgloveServerTest, WarnsOfWhatItDoesNotDoAndGoesOn) {
  FoxgloveServer s(Config());
  auto ws = Connect(s.port());
  (void)Read(*ws);
  (void)Read(*ws);
  const auto status = [&](const std::string& text) {
    ws->text(true);
    ws->write(net::buffer(text));
    const json j = json::parse(Read(*ws));
    EXPECT_EQ(j["op"], "status") << text;
    EXPECT_EQ(j["level"], 1) << text;
    return j.value("message", "");
  };
  EXPECT_NE(status("{not json").find("not a JSON object"), std::string::npos);
  EXPECT_NE(status(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})").find("not advertised"),
            std::string::npos);
  EXPECT_NE(status(R"({"op":"advertise","channels":[]})").find("read only"), std::string::npos);
  EXPECT_NE(status(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})").find("unsigned"),
            std::string::npos);
  // The session still works.
  Send(*ws, {{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", 1}}}}});
  EXPECT_TRUE(Eventually([&] { return s.Subscribed(1); }));
  EXPECT_NE(status(R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":2}]})").find("in use"), std::string::npos);
}

TEST_F(FoxgloveServerTest, AChannelIdTwiceOrABadAddressIsAnError) {
  FoxgloveServerConfig c = Config();
  c.channels.push_back(c.channels.front());
  EXPECT_THROW(FoxgloveServer{c}, FoxgloveServerError);
  FoxgloveServerConfig a = Config();
  a.address = "not-an-address";
  try {
    FoxgloveServer s(a);
    ADD_FAILURE() << "no error for a bad address";
  } catch (const FoxgloveServerError& e) {
    EXPECT_NE(std::string(e.what()).find("not-an-address"), std::string::npos) << e.what();
  }
}

TEST_F(FoxgloveServerTest, AClosedClientLeavesNoSubscription) {
  FoxgloveServer s(Config());
  {
    auto ws = Connect(s.port());
    (void)Read(*ws);
    (void)Read(*ws);
    Send(*ws, {{"op", "subscribe"}, {"subscriptions", {{{"id", 3}, {"channelId", 1}}}}});
    ASSERT_TRUE(Eventually([&] { return s.Subscribed(1); }));
    ws->close(websocket::close_code::normal);
  }
  EXPECT_TRUE(Eventually([&] { return !s.Subscribed(1) && s.clients() == 0; }));
}

}  // namespace
}  // namespace hil::web
