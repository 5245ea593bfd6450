#pragma once
// Where sources (a run observed over DDS, a recording played back) meet the connected viewers:
// the channels on offer, the samples fanned out to every client subscribed to their channel,
// the time, and the parameters a source exposes (a recording's playback controls). Every
// method may be called from any thread; none blocks on a client.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "maglev/live/protocol.hpp"

namespace maglev::live {

struct OutgoingSample {
  std::uint32_t channel_id = 0;
  std::uint64_t time_ns = 0;  // simulated time of the sample
  std::span<const std::uint8_t> payload;
};

// One connected viewer, as the hub sees it. Implementations queue and return at once.
class ClientSink {
 public:
  virtual ~ClientSink() = default;
  virtual void deliver(std::span<const OutgoingSample> samples) = 0;
  virtual void deliver_time(std::uint64_t time_ns) = 0;
  // A control message (advertise, status, parameter values): never dropped.
  virtual void deliver_text(std::string text) = 0;
  virtual nlohmann::json stats() const = 0;
};

// Parameters a source offers (the spec's `parameters` capability).
class ParameterProvider {
 public:
  virtual ~ParameterProvider() = default;
  // Every parameter when `names` is empty; unknown names are left out.
  virtual std::vector<Parameter> get(const std::vector<std::string>& names) = 0;
  // Applies them; throws ProtocolError naming a parameter that is unknown, read-only or of the
  // wrong type. Returns the parameters' values after the change.
  virtual std::vector<Parameter> set(const std::vector<Parameter>& parameters) = 0;
};

class Hub {
 public:
  struct Identity {
    std::string name;                             // serverInfo.name
    std::map<std::string, std::string> metadata;  // serverInfo.metadata
    bool allow_client_publish = false;
  };
  explicit Hub(Identity identity);

  // A new channel (its id assigned here), advertised to every connected client.
  std::uint32_t add_channel(Channel channel);
  void remove_channel(std::uint32_t channel_id);
  std::vector<Channel> channels() const;
  std::optional<Channel> channel(std::uint32_t channel_id) const;

  void publish(std::span<const OutgoingSample> samples);
  void publish(const OutgoingSample& sample) { publish(std::span(&sample, 1)); }
  void publish_time(std::uint64_t time_ns);
  void broadcast_text(const std::string& text);
  std::optional<std::uint64_t> latest_time() const;

  // The first messages of a connection: serverInfo, then the advertisement of every channel.
  std::vector<std::string> greeting() const;
  void attach(std::shared_ptr<ClientSink> client);
  void detach(const ClientSink* client);
  std::size_t client_count() const;
  nlohmann::json client_stats() const;

  void set_parameter_provider(ParameterProvider* provider);  // must outlive the hub's use
  ParameterProvider* parameter_provider() const;
  const Identity& identity() const { return identity_; }
  std::vector<std::string> capabilities() const;

  // What the built-in page reads over HTTP (/api/run.json): set by the source.
  void set_description(nlohmann::json description);
  nlohmann::json description() const;

 private:
  std::vector<std::shared_ptr<ClientSink>> clients_snapshot() const;

  Identity identity_;
  std::string session_id_;
  mutable std::mutex mutex_;
  std::map<std::uint32_t, Channel> channels_;
  std::uint32_t next_channel_id_ = 1;
  std::vector<std::shared_ptr<ClientSink>> clients_;
  std::optional<std::uint64_t> latest_time_;
  ParameterProvider* parameters_ = nullptr;
  nlohmann::json description_ = nlohmann::json::object();
};

}  // namespace maglev::live
