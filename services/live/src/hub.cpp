#include "maglev/live/hub.hpp"

#include <algorithm>
#include <chrono>

namespace maglev::live {

Hub::Hub(Identity identity)
    : identity_(std::move(identity)),
      // Lets a client tell a reconnection from a new server (serverInfo.sessionId).
      session_id_(std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count())) {}

std::uint32_t Hub::add_channel(Channel channel) {
  std::vector<std::shared_ptr<ClientSink>> clients;
  {
    const std::lock_guard lock(mutex_);
    channel.id = next_channel_id_++;
    channels_[channel.id] = channel;
    clients = clients_;
  }
  const std::string text = advertise({channel});
  for (const auto& client : clients) client->deliver_text(text);
  return channel.id;
}

void Hub::remove_channel(std::uint32_t channel_id) {
  std::vector<std::shared_ptr<ClientSink>> clients;
  {
    const std::lock_guard lock(mutex_);
    if (channels_.erase(channel_id) == 0) return;
    clients = clients_;
  }
  const std::string text = unadvertise({channel_id});
  for (const auto& client : clients) client->deliver_text(text);
}

std::vector<Channel> Hub::channels() const {
  const std::lock_guard lock(mutex_);
  std::vector<Channel> list;
  for (const auto& [id, channel] : channels_) list.push_back(channel);
  return list;
}

std::optional<Channel> Hub::channel(std::uint32_t channel_id) const {
  const std::lock_guard lock(mutex_);
  const auto found = channels_.find(channel_id);
  if (found == channels_.end()) return std::nullopt;
  return found->second;
}

std::vector<std::shared_ptr<ClientSink>> Hub::clients_snapshot() const {
  const std::lock_guard lock(mutex_);
  return clients_;
}

void Hub::publish(std::span<const OutgoingSample> samples) {
  if (samples.empty()) return;
  for (const auto& client : clients_snapshot()) client->deliver(samples);
}

void Hub::publish_time(std::uint64_t time_ns) {
  {
    const std::lock_guard lock(mutex_);
    latest_time_ = time_ns;
  }
  for (const auto& client : clients_snapshot()) client->deliver_time(time_ns);
}

void Hub::broadcast_text(const std::string& text) {
  for (const auto& client : clients_snapshot()) client->deliver_text(text);
}

std::optional<std::uint64_t> Hub::latest_time() const {
  const std::lock_guard lock(mutex_);
  return latest_time_;
}

std::vector<std::string> Hub::capabilities() const {
  std::vector<std::string> list = {"time"};
  if (parameter_provider() != nullptr) list.emplace_back("parameters");
  if (identity_.allow_client_publish) list.emplace_back("clientPublish");
  return list;
}

std::vector<std::string> Hub::greeting() const {
  const std::vector<std::string> encodings = identity_.allow_client_publish
                                                 ? std::vector<std::string>{"json"}
                                                 : std::vector<std::string>{};
  return {server_info(identity_.name, capabilities(), encodings, identity_.metadata, session_id_),
          advertise(channels())};
}

void Hub::attach(std::shared_ptr<ClientSink> client) {
  const std::lock_guard lock(mutex_);
  clients_.push_back(std::move(client));
}

void Hub::detach(const ClientSink* client) {
  const std::lock_guard lock(mutex_);
  clients_.erase(std::remove_if(clients_.begin(), clients_.end(),
                                [&](const auto& c) { return c.get() == client; }),
                 clients_.end());
}

std::size_t Hub::client_count() const {
  const std::lock_guard lock(mutex_);
  return clients_.size();
}

nlohmann::json Hub::client_stats() const {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& client : clients_snapshot()) list.push_back(client->stats());
  return list;
}

void Hub::set_parameter_provider(ParameterProvider* provider) {
  const std::lock_guard lock(mutex_);
  parameters_ = provider;
}

ParameterProvider* Hub::parameter_provider() const {
  const std::lock_guard lock(mutex_);
  return parameters_;
}

void Hub::set_description(nlohmann::json description) {
  const std::lock_guard lock(mutex_);
  description_ = std::move(description);
}

nlohmann::json Hub::description() const {
  const std::lock_guard lock(mutex_);
  return description_;
}

}  // namespace maglev::live
