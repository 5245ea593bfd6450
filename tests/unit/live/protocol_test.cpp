// The Foxglove WebSocket protocol as maglev-live speaks it (foxglove/ws-protocol docs/spec.md).
#include "maglev/live/protocol.hpp"

#include <gtest/gtest.h>

namespace maglev::live {
namespace {

using nlohmann::json;

TEST(Protocol, ServerInfoNamesCapabilitiesAndSession) {
  const json info = json::parse(
      server_info("maglev-live x", {"time", "parameters"}, {}, {{"mode", "live"}}, "123"));
  EXPECT_EQ(info["op"], "serverInfo");
  EXPECT_EQ(info["name"], "maglev-live x");
  EXPECT_EQ(info["capabilities"], json({"time", "parameters"}));
  EXPECT_EQ(info["metadata"]["mode"], "live");
  EXPECT_EQ(info["sessionId"], "123");
  EXPECT_FALSE(info.contains("supportedEncodings")) << "only with client publish";
}

TEST(Protocol, AdvertiseCarriesSchemaAndEncodings) {
  const json message = json::parse(advertise(
      {{7, "bogie/truth", "cdr", "maglev::bogie::PlantState", "module m {};", "omgidl"}}));
  ASSERT_EQ(message["op"], "advertise");
  ASSERT_EQ(message["channels"].size(), 1u);
  const json& c = message["channels"][0];
  EXPECT_EQ(c["id"], 7);
  EXPECT_EQ(c["topic"], "bogie/truth");
  EXPECT_EQ(c["encoding"], "cdr");
  EXPECT_EQ(c["schemaName"], "maglev::bogie::PlantState");
  EXPECT_EQ(c["schema"], "module m {};");
  EXPECT_EQ(c["schemaEncoding"], "omgidl");
}

TEST(Protocol, MessageDataFrameIsLittleEndian) {
  std::vector<std::uint8_t> frame;
  const std::vector<std::uint8_t> payload = {0xAA, 0xBB};
  append_message_data(frame, 0x01020304u, 0x0102030405060708ull, payload);
  const std::vector<std::uint8_t> expected = {1,    0x04, 0x03, 0x02, 0x01, 0x08, 0x07, 0x06,
                                              0x05, 0x04, 0x03, 0x02, 0x01, 0xAA, 0xBB};
  EXPECT_EQ(frame, expected);
  EXPECT_EQ(time_frame(0x0102030405060708ull),
            (std::vector<std::uint8_t>{2, 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01}));
}

TEST(Protocol, ParsesSubscribeAndUnsubscribe) {
  const auto message = parse_client_text(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":3},{"id":1,"channelId":5}]})");
  const auto& subscribe = std::get<Subscribe>(message);
  ASSERT_EQ(subscribe.subscriptions.size(), 2u);
  EXPECT_EQ(subscribe.subscriptions[1].id, 1u);
  EXPECT_EQ(subscribe.subscriptions[1].channel_id, 5u);
  const auto un =
      std::get<Unsubscribe>(parse_client_text(R"({"op":"unsubscribe","subscriptionIds":[0,1]})"));
  EXPECT_EQ(un.subscription_ids, (std::vector<std::uint32_t>{0, 1}));
}

TEST(Protocol, ParsesParameters) {
  const auto set = std::get<SetParameters>(parse_client_text(
      R"({"op":"setParameters","parameters":[{"name":"playback.rate","value":2.5,"type":"float64"}],"id":"r1"})"));
  ASSERT_EQ(set.parameters.size(), 1u);
  EXPECT_EQ(set.parameters[0].name, "playback.rate");
  EXPECT_DOUBLE_EQ(set.parameters[0].value.get<double>(), 2.5);
  EXPECT_EQ(set.id, "r1");
  const auto get =
      std::get<GetParameters>(parse_client_text(R"({"op":"getParameters","parameterNames":[]})"));
  EXPECT_TRUE(get.names.empty());
  EXPECT_FALSE(get.id.has_value());
}

TEST(Protocol, BadClientMessagesSayWhatIsWrong) {
  const auto error_of = [](const std::string& text) {
    try {
      parse_client_text(text);
    } catch (const ProtocolError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("{nope").find("not JSON"), std::string::npos);
  EXPECT_NE(error_of("[1]").find("JSON object"), std::string::npos);
  EXPECT_NE(error_of(R"({"x":1})").find("missing field 'op'"), std::string::npos);
  EXPECT_NE(error_of(R"({"op":"launch"})").find("unknown op 'launch'"), std::string::npos);
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":-2}]})"),
            "subscribe: subscriptions[0].channelId: expected a non-negative integer, got -2");
  EXPECT_EQ(error_of(R"({"op":"subscribe","subscriptions":[{"id":0}]})"),
            "subscribe: subscriptions[0]: missing field 'channelId'");
  EXPECT_TRUE(std::holds_alternative<UnsupportedOperation>(
      parse_client_text(R"({"op":"subscribeConnectionGraph"})")));
}

TEST(Protocol, ClientBinary) {
  const std::vector<std::uint8_t> frame = {1, 5, 0, 0, 0, 'h', 'i'};
  const auto data = parse_client_binary(frame);
  EXPECT_EQ(data.channel_id, 5u);
  EXPECT_EQ(data.payload.size(), 2u);
  EXPECT_THROW(parse_client_binary(std::vector<std::uint8_t>{}), ProtocolError);
  EXPECT_THROW(parse_client_binary(std::vector<std::uint8_t>{1, 0}), ProtocolError);
  EXPECT_THROW(parse_client_binary(std::vector<std::uint8_t>{9, 0, 0, 0, 0}), ProtocolError);
}

}  // namespace
}  // namespace maglev::live
