#pragma once
// The Foxglove WebSocket protocol, subprotocol "foxglove.websocket.v1" (foxglove/ws-protocol
// docs/spec.md): the JSON messages the server sends, the binary frames (little-endian), and
// the client's messages parsed with errors that say what is wrong. No I/O here.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace maglev::live {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What a server channel carries: maglev's data channels are `cdr` with an `omgidl` schema (the
// recordings' schemas), its own run-state channel `json` with a `jsonschema`.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
  std::string schema;
  std::string schema_encoding;
};

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

struct Parameter {
  std::string name;
  nlohmann::json value;  // null: unset
  std::string type;      // "", "float64", "float64_array", "byte_array"
};

// Server -> client, JSON (text frames).
std::string server_info(const std::string& name, const std::vector<std::string>& capabilities,
                        const std::vector<std::string>& supported_encodings,
                        const std::map<std::string, std::string>& metadata,
                        const std::string& session_id);
std::string advertise(const std::vector<Channel>& channels);
std::string unadvertise(const std::vector<std::uint32_t>& channel_ids);
std::string status(StatusLevel level, const std::string& message);
std::string parameter_values(const std::vector<Parameter>& parameters,
                             const std::optional<std::string>& request_id);

// Server -> client, binary: opcode 1 (message data) and 2 (time).
enum class ServerOpcode : std::uint8_t { kMessageData = 1, kTime = 2 };
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;
// Appends opcode, subscription id, timestamp (ns) and the payload to `out`.
void append_message_data(std::vector<std::uint8_t>& out, std::uint32_t subscription_id,
                         std::uint64_t timestamp_ns, std::span<const std::uint8_t> payload);
std::vector<std::uint8_t> time_frame(std::uint64_t timestamp_ns);

// Client -> server.
struct Subscribe {
  struct Item {
    std::uint32_t id = 0;
    std::uint32_t channel_id = 0;
  };
  std::vector<Item> subscriptions;
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
  std::string schema;  // may be empty
  std::string schema_encoding;
};
struct ClientAdvertise {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
  std::vector<std::uint32_t> channel_ids;
};
struct GetParameters {
  std::vector<std::string> names;  // empty: all
  std::optional<std::string> id;
};
struct SetParameters {
  std::vector<Parameter> parameters;
  std::optional<std::string> id;
};
// An operation of the spec this server does not offer (services, connection graph, assets,
// parameter subscriptions): answered with an error status naming it.
struct UnsupportedOperation {
  std::string op;
};
using ClientMessage = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise,
                                   GetParameters, SetParameters, UnsupportedOperation>;

// Throws ProtocolError: not JSON, not an object, no `op`, an unknown op, a field missing or of
// the wrong type ("subscribe: subscriptions[1].channelId: expected a non-negative integer").
ClientMessage parse_client_text(std::string_view text);

// Binary opcode 1: client message data (channel id, then the payload).
struct ClientMessageData {
  std::uint32_t channel_id = 0;
  std::span<const std::uint8_t> payload;
};
// Throws ProtocolError for an empty frame, an unknown opcode or a truncated header.
ClientMessageData parse_client_binary(std::span<const std::uint8_t> frame);

}  // namespace maglev::live
