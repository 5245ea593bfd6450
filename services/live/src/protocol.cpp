#include "maglev/live/protocol.hpp"

namespace maglev::live {

namespace {

using nlohmann::json;

void put_le(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

std::uint32_t get_u32(std::span<const std::uint8_t> bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (std::size_t i = 0; i < 4; ++i) value |= static_cast<std::uint32_t>(bytes[at + i]) << (8 * i);
  return value;
}

const json& field(const json& object, const char* name, const std::string& where) {
  const auto found = object.find(name);
  if (found == object.end()) throw ProtocolError(where + ": missing field '" + name + "'");
  return *found;
}

std::uint32_t id_field(const json& object, const char* name, const std::string& where) {
  const json& value = field(object, name, where);
  if (!value.is_number_integer() || value.get<std::int64_t>() < 0 ||
      value.get<std::int64_t>() > 0xffffffffLL)
    throw ProtocolError(where + "." + name + ": expected a non-negative integer, got " +
                        value.dump());
  return value.get<std::uint32_t>();
}

std::string string_field(const json& object, const char* name, const std::string& where,
                         bool required = true) {
  const auto found = object.find(name);
  if (found == object.end()) {
    if (required) throw ProtocolError(where + ": missing field '" + name + "'");
    return {};
  }
  if (!found->is_string())
    throw ProtocolError(where + "." + name + ": expected a string, got " + found->dump());
  return found->get<std::string>();
}

const json& array_field(const json& object, const char* name, const std::string& where) {
  const json& value = field(object, name, where);
  if (!value.is_array()) throw ProtocolError(where + "." + name + ": expected an array");
  return value;
}

std::optional<std::string> request_id(const json& object, const std::string& where) {
  if (!object.contains("id")) return std::nullopt;
  return string_field(object, "id", where);
}

std::vector<std::uint32_t> id_list(const json& object, const char* name, const std::string& op) {
  std::vector<std::uint32_t> ids;
  const json& list = array_field(object, name, op);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& value = list[i];
    if (!value.is_number_integer() || value.get<std::int64_t>() < 0 ||
        value.get<std::int64_t>() > 0xffffffffLL)
      throw ProtocolError(op + "." + name + "[" + std::to_string(i) +
                          "]: expected a non-negative integer, got " + value.dump());
    ids.push_back(value.get<std::uint32_t>());
  }
  return ids;
}

}  // namespace

std::string server_info(const std::string& name, const std::vector<std::string>& capabilities,
                        const std::vector<std::string>& supported_encodings,
                        const std::map<std::string, std::string>& metadata,
                        const std::string& session_id) {
  json message = {{"op", "serverInfo"},
                  {"name", name},
                  {"capabilities", capabilities},
                  {"metadata", metadata},
                  {"sessionId", session_id}};
  if (!supported_encodings.empty()) message["supportedEncodings"] = supported_encodings;
  return message.dump();
}

std::string advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    json channel = {{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema}};
    if (!c.schema_encoding.empty()) channel["schemaEncoding"] = c.schema_encoding;
    list.push_back(std::move(channel));
  }
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string unadvertise(const std::vector<std::uint32_t>& channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", channel_ids}}.dump();
}

std::string status(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump(
      -1, ' ', false, json::error_handler_t::replace);
}

std::string parameter_values(const std::vector<Parameter>& parameters,
                             const std::optional<std::string>& id) {
  json list = json::array();
  for (const auto& p : parameters) {
    json item = {{"name", p.name}, {"value", p.value}};
    if (!p.type.empty()) item["type"] = p.type;
    list.push_back(std::move(item));
  }
  json message = {{"op", "parameterValues"}, {"parameters", std::move(list)}};
  if (id) message["id"] = *id;
  return message.dump();
}

void append_message_data(std::vector<std::uint8_t>& out, std::uint32_t subscription_id,
                         std::uint64_t timestamp_ns, std::span<const std::uint8_t> payload) {
  out.reserve(out.size() + kMessageDataHeaderBytes + payload.size());
  out.push_back(static_cast<std::uint8_t>(ServerOpcode::kMessageData));
  put_le(out, subscription_id, 4);
  put_le(out, timestamp_ns, 8);
  out.insert(out.end(), payload.begin(), payload.end());
}

std::vector<std::uint8_t> time_frame(std::uint64_t timestamp_ns) {
  std::vector<std::uint8_t> out;
  out.push_back(static_cast<std::uint8_t>(ServerOpcode::kTime));
  put_le(out, timestamp_ns, 8);
  return out;
}

ClientMessage parse_client_text(std::string_view text) {
  json message;
  try {
    message = json::parse(text);
  } catch (const json::parse_error& error) {
    throw ProtocolError(std::string("not JSON: ") + error.what());
  }
  if (!message.is_object()) throw ProtocolError("expected a JSON object with an 'op' field");
  const std::string op = string_field(message, "op", "message");

  if (op == "subscribe") {
    Subscribe subscribe;
    const json& list = array_field(message, "subscriptions", op);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = op + ": subscriptions[" + std::to_string(i) + "]";
      if (!list[i].is_object()) throw ProtocolError(where + ": expected an object");
      subscribe.subscriptions.push_back(
          {id_field(list[i], "id", where), id_field(list[i], "channelId", where)});
    }
    return subscribe;
  }
  if (op == "unsubscribe") return Unsubscribe{id_list(message, "subscriptionIds", op)};
  if (op == "advertise") {
    ClientAdvertise advertise_message;
    const json& list = array_field(message, "channels", op);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = op + ": channels[" + std::to_string(i) + "]";
      if (!list[i].is_object()) throw ProtocolError(where + ": expected an object");
      advertise_message.channels.push_back(
          {id_field(list[i], "id", where), string_field(list[i], "topic", where),
           string_field(list[i], "encoding", where), string_field(list[i], "schemaName", where),
           string_field(list[i], "schema", where, false),
           string_field(list[i], "schemaEncoding", where, false)});
    }
    return advertise_message;
  }
  if (op == "unadvertise") return ClientUnadvertise{id_list(message, "channelIds", op)};
  if (op == "getParameters") {
    GetParameters get;
    const json& names = array_field(message, "parameterNames", op);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (!names[i].is_string())
        throw ProtocolError(op + ".parameterNames[" + std::to_string(i) + "]: expected a string");
      get.names.push_back(names[i].get<std::string>());
    }
    get.id = request_id(message, op);
    return get;
  }
  if (op == "setParameters") {
    SetParameters set;
    const json& list = array_field(message, "parameters", op);
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = op + ": parameters[" + std::to_string(i) + "]";
      if (!list[i].is_object()) throw ProtocolError(where + ": expected an object");
      set.parameters.push_back({string_field(list[i], "name", where),
                                list[i].value("value", json()),
                                string_field(list[i], "type", where, false)});
    }
    set.id = request_id(message, op);
    return set;
  }
  if (op == "subscribeParameterUpdates" || op == "unsubscribeParameterUpdates" ||
      op == "subscribeConnectionGraph" || op == "unsubscribeConnectionGraph" || op == "fetchAsset")
    return UnsupportedOperation{op};
  throw ProtocolError("unknown op '" + op + "'");
}

ClientMessageData parse_client_binary(std::span<const std::uint8_t> frame) {
  if (frame.empty()) throw ProtocolError("empty binary message");
  if (frame[0] == 2) throw ProtocolError("service call request: this server offers no services");
  if (frame[0] != 1)
    throw ProtocolError("unknown binary opcode " + std::to_string(static_cast<int>(frame[0])));
  if (frame.size() < 5)
    throw ProtocolError("client message data: " + std::to_string(frame.size()) +
                        " bytes, expected at least 5 (opcode and channel id)");
  return {get_u32(frame, 1), frame.subspan(5)};
}

}  // namespace maglev::live
