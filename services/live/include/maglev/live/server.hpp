#pragma once
// The live server's network side (Boost.Beast): one TCP port that speaks the Foxglove
// WebSocket protocol to clients that ask for it (subprotocol foxglove.websocket.v1) and plain
// HTTP to the rest — the built-in page's files and /api/run.json. One I/O thread; each
// client's data frames wait in a bounded queue (drop-oldest, counted), so a slow or stalled
// client costs bounded memory and nothing upstream.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "maglev/live/hub.hpp"

namespace maglev::live {

class ServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ServerOptions {
  std::string address = "127.0.0.1";  // loopback unless told otherwise
  std::uint16_t port = 8765;          // 0: any free port (port() says which)
  std::filesystem::path web_root;     // the built-in page's files
  std::size_t queue_frames = 16384;   // per client
  std::size_t queue_bytes = 32u << 20;
  // At most this many samples per second of each channel to each client (0: every sample). A
  // run makes 10 000 samples per second and topic, more than a screen shows and, multiplied
  // by the viewers, more than two cores can deliver without slowing the run; the ones left
  // out are counted ("decimated"), evenly spread (the first of each batch goes).
  double max_rate_hz = 200;
};

class LiveServer {
 public:
  // Binds and listens at once: throws ServerError naming the address and the reason
  // ("cannot listen on 127.0.0.1:8765: Address already in use").
  LiveServer(ServerOptions options, Hub& hub);
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  std::uint16_t port() const;
  std::string url() const;  // http://ADDRESS:PORT/
  // Runs the I/O thread (accepting, serving) until stop().
  void start();
  // Closes every connection (WebSocket close "going away") and joins the I/O thread.
  void stop();

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// "127.0.0.1:8765", "0.0.0.0:0", "[::1]:8765" -> address and port. Throws ServerError saying
// what is wrong.
struct ListenAddress {
  std::string address;
  std::uint16_t port = 0;
};
ListenAddress parse_listen_address(const std::string& text);

// Binds and closes a TCP socket at `address`, so a caller can refuse a bad address before it
// starts anything else. Throws ServerError as LiveServer does.
void check_can_listen(const ListenAddress& address);

}  // namespace maglev::live
