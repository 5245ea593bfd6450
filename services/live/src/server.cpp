#include "maglev/live/server.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <boost/asio/dispatch.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "maglev/live/frame_queue.hpp"

namespace maglev::live {

namespace {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using error_code = beast::error_code;

// Errors that only mean the peer went away.
bool is_disconnect(const error_code& ec) {
  return ec == websocket::error::closed || ec == net::error::eof ||
         ec == net::error::connection_reset || ec == net::error::operation_aborted ||
         ec == net::error::broken_pipe || ec == beast::error::timeout ||
         ec == http::error::end_of_stream;
}

std::string mime_type(const std::filesystem::path& path) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"}};
  const auto found = types.find(path.extension().string());
  return found == types.end() ? std::string() : found->second;
}

std::optional<std::string> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string endpoint_text(const tcp::endpoint& endpoint) {
  const auto address = endpoint.address();
  const std::string host = address.is_v6() ? "[" + address.to_string() + "]" : address.to_string();
  return host + ":" + std::to_string(endpoint.port());
}

tcp::endpoint make_endpoint(const ListenAddress& listen) {
  error_code ec;
  const auto address = net::ip::make_address(listen.address, ec);
  if (ec)
    throw ServerError("listen address '" + listen.address +
                      "': expected an IPv4 or IPv6 address (127.0.0.1, 0.0.0.0, ::1)");
  return {address, listen.port};
}

// Opens, binds and listens; throws ServerError naming the address.
void open_acceptor(tcp::acceptor& acceptor, const tcp::endpoint& endpoint) {
  error_code ec;
  const auto fail = [&](const char* what) {
    throw ServerError("cannot listen on " + endpoint_text(endpoint) + ": " + what + ": " +
                      ec.message());
  };
  acceptor.open(endpoint.protocol(), ec);
  if (ec) fail("open");
  acceptor.set_option(net::socket_base::reuse_address(true), ec);
  if (ec) fail("SO_REUSEADDR");
  acceptor.bind(endpoint, ec);
  if (ec) fail("bind");
  acceptor.listen(net::socket_base::max_listen_connections, ec);
  if (ec) fail("listen");
}

struct Shared;

// One Foxglove WebSocket client.
class WsSession final : public ClientSink, public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, Shared& shared, std::uint64_t id);
  void run(http::request<http::string_body> request);
  void close(websocket::close_code code);

  // From the I/O thread's flush timer: writes what the data queue holds.
  void flush();

  void deliver(std::span<const OutgoingSample> samples) override;
  void deliver_time(std::uint64_t time_ns) override;
  void deliver_text(std::string text) override;
  nlohmann::json stats() const override;

 private:
  void on_accept(error_code ec);
  void do_read();
  void on_read(error_code ec, std::size_t bytes);
  void handle_text(const std::string& text);
  void handle_binary(std::span<const std::uint8_t> frame);
  void reply_error(const std::string& message);
  void schedule_write_locked();
  void write_next();
  void on_write(error_code ec, std::size_t bytes);
  void end(const std::string& why);

  websocket::stream<beast::tcp_stream> ws_;
  Shared& shared_;
  const std::uint64_t id_;
  std::string peer_;
  beast::flat_buffer read_buffer_;

  mutable std::mutex mutex_;
  std::map<std::uint32_t, std::uint32_t> subscription_of_channel_;  // channel -> subscription
  std::deque<std::string> control_;
  FrameQueue data_;
  std::vector<std::uint8_t> writing_frame_;
  std::string writing_text_;
  bool writing_ = false;
  bool write_posted_ = false;
  bool open_ = false;
  bool ended_ = false;
  bool closing_ = false;
  std::uint64_t sent_messages_ = 0;
  std::uint64_t sent_bytes_ = 0;
  std::uint64_t protocol_errors_ = 0;
  std::uint64_t refused_publishes_ = 0;
  std::uint64_t decimated_ = 0;
  std::int64_t min_interval_ns_ = 0;                    // from max_rate_hz
  std::map<std::uint32_t, std::int64_t> last_sent_ns_;  // channel -> when its last sample went
  std::int64_t last_time_frame_ns_ = 0;
  std::map<std::uint32_t, std::uint32_t> relay_of_client_channel_;  // client -> server channel
};

// What every connection of one server shares.
struct Shared {
  Shared(Hub& h, ServerOptions o) : hub(h), options(std::move(o)) {}
  Hub& hub;
  ServerOptions options;
  std::mutex mutex;
  std::map<std::uint64_t, std::weak_ptr<WsSession>> sessions;
  std::atomic<std::uint64_t> next_id{1};
  std::atomic<bool> stopping{false};
};

WsSession::WsSession(tcp::socket&& socket, Shared& shared, std::uint64_t id)
    : ws_(std::move(socket)),
      shared_(shared),
      id_(id),
      data_(shared.options.queue_frames, shared.options.queue_bytes) {
  if (shared.options.max_rate_hz > 0)
    min_interval_ns_ = static_cast<std::int64_t>(1e9 / shared.options.max_rate_hz);
  error_code ec;
  const auto remote = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
  peer_ = ec ? std::string("?") : endpoint_text(remote);
}

void WsSession::run(http::request<http::string_body> request) {
  beast::get_lowest_layer(ws_).expires_never();  // the websocket stream keeps its own timeouts
  websocket::stream_base::timeout timeout{};
  timeout.handshake_timeout = std::chrono::seconds(10);
  // A client that reads nothing for this long (a stalled browser) is dropped; pings keep a
  // quiet but healthy connection alive.
  timeout.idle_timeout = std::chrono::seconds(20);
  timeout.keep_alive_pings = true;
  ws_.set_option(timeout);
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& response) {
    response.set(http::field::sec_websocket_protocol, kSubprotocol);
    response.set(http::field::server, "maglev-live");
  }));
  ws_.read_message_max(1u << 20);
  ws_.async_accept(request, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
}

void WsSession::on_accept(error_code ec) {
  if (ec) {
    spdlog::debug("live: WebSocket handshake with {} failed: {}", peer_, ec.message());
    return;
  }
  {
    const std::lock_guard lock(mutex_);
    open_ = true;
    for (auto& text : shared_.hub.greeting()) control_.push_back(std::move(text));
  }
  shared_.hub.attach(shared_from_this());
  if (const auto time = shared_.hub.latest_time()) deliver_time(*time);
  {
    const std::lock_guard lock(shared_.mutex);
    shared_.sessions[id_] = weak_from_this();
  }
  spdlog::info("live: client {} connected ({}), {} connected", id_, peer_,
               shared_.hub.client_count());
  {
    const std::lock_guard lock(mutex_);
    schedule_write_locked();
  }
  do_read();
}

void WsSession::do_read() {
  ws_.async_read(read_buffer_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
}

void WsSession::on_read(error_code ec, std::size_t) {
  if (ec) {
    end(is_disconnect(ec) ? "disconnected" : ec.message());
    return;
  }
  if (ws_.got_text()) {
    handle_text(beast::buffers_to_string(read_buffer_.data()));
  } else {
    const auto data = read_buffer_.data();
    handle_binary({static_cast<const std::uint8_t*>(data.data()), data.size()});
  }
  read_buffer_.consume(read_buffer_.size());
  do_read();
}

void WsSession::reply_error(const std::string& message) {
  {
    const std::lock_guard lock(mutex_);
    ++protocol_errors_;
  }
  spdlog::debug("live: client {}: {}", id_, message);
  deliver_text(status(StatusLevel::kError, message));
}

void WsSession::handle_text(const std::string& text) {
  ClientMessage message;
  try {
    message = parse_client_text(text);
  } catch (const ProtocolError& error) {
    reply_error(error.what());
    return;
  }
  Hub& hub = shared_.hub;
  try {
    if (const auto* subscribe = std::get_if<Subscribe>(&message)) {
      for (const auto& item : subscribe->subscriptions) {
        if (!hub.channel(item.channel_id))
          throw ProtocolError("subscribe: no channel " + std::to_string(item.channel_id));
        const std::lock_guard lock(mutex_);
        for (const auto& [channel, subscription] : subscription_of_channel_)
          if (subscription == item.id)
            throw ProtocolError("subscribe: subscription id " + std::to_string(item.id) +
                                " is in use");
        if (subscription_of_channel_.count(item.channel_id) > 0)
          throw ProtocolError("subscribe: channel " + std::to_string(item.channel_id) +
                              " is already subscribed");
        subscription_of_channel_[item.channel_id] = item.id;
      }
    } else if (const auto* unsubscribe = std::get_if<Unsubscribe>(&message)) {
      const std::lock_guard lock(mutex_);
      for (const auto id : unsubscribe->subscription_ids)
        std::erase_if(subscription_of_channel_,
                      [&](const auto& entry) { return entry.second == id; });
    } else if (const auto* advertise_message = std::get_if<ClientAdvertise>(&message)) {
      if (!hub.identity().allow_client_publish)
        throw ProtocolError(
            "advertise: this server is read-only (start maglev-live with "
            "--allow-client-publish to let viewers publish to each other)");
      for (const auto& channel : advertise_message->channels) {
        if (channel.encoding != "json")
          throw ProtocolError("advertise: channel " + std::to_string(channel.id) + ": encoding '" +
                              channel.encoding + "', expected json");
        // Relayed to the other viewers only: nothing a client sends reaches the run.
        const std::uint32_t relayed =
            hub.add_channel({0, channel.topic, "json", channel.schema_name, channel.schema,
                             channel.schema.empty() ? std::string() : std::string("jsonschema")});
        const std::lock_guard lock(mutex_);
        relay_of_client_channel_[channel.id] = relayed;
      }
    } else if (const auto* unadvertise_message = std::get_if<ClientUnadvertise>(&message)) {
      for (const auto id : unadvertise_message->channel_ids) {
        std::optional<std::uint32_t> relayed;
        {
          const std::lock_guard lock(mutex_);
          if (const auto found = relay_of_client_channel_.find(id);
              found != relay_of_client_channel_.end()) {
            relayed = found->second;
            relay_of_client_channel_.erase(found);
          }
        }
        if (relayed) hub.remove_channel(*relayed);
      }
    } else if (const auto* get = std::get_if<GetParameters>(&message)) {
      auto* provider = hub.parameter_provider();
      if (provider == nullptr)
        throw ProtocolError("getParameters: this server has no parameters (a live run)");
      deliver_text(parameter_values(provider->get(get->names), get->id));
    } else if (const auto* set = std::get_if<SetParameters>(&message)) {
      auto* provider = hub.parameter_provider();
      if (provider == nullptr)
        throw ProtocolError(
            "setParameters: a live run has no parameters (it is observed, "
            "never steered)");
      const auto values = provider->set(set->parameters);
      if (set->id) deliver_text(parameter_values(values, set->id));
    } else if (const auto* other = std::get_if<UnsupportedOperation>(&message)) {
      throw ProtocolError(other->op + ": not supported by this server");
    }
  } catch (const ProtocolError& error) {
    reply_error(error.what());
  }
}

void WsSession::handle_binary(std::span<const std::uint8_t> frame) {
  try {
    const ClientMessageData data = parse_client_binary(frame);
    std::optional<std::uint32_t> relayed;
    {
      const std::lock_guard lock(mutex_);
      if (const auto found = relay_of_client_channel_.find(data.channel_id);
          found != relay_of_client_channel_.end())
        relayed = found->second;
      else
        ++refused_publishes_;
    }
    if (!relayed)
      throw ProtocolError(
          "client message data on channel " + std::to_string(data.channel_id) +
          ", which this client has not advertised" +
          (shared_.hub.identity().allow_client_publish ? "" : " (this server is read-only)"));
    shared_.hub.publish({*relayed, shared_.hub.latest_time().value_or(0), data.payload});
  } catch (const ProtocolError& error) {
    reply_error(error.what());
  }
}

void WsSession::deliver(std::span<const OutgoingSample> samples) {
  const std::lock_guard lock(mutex_);
  if (!open_ || ended_ || closing_) return;
  const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::steady_clock::now().time_since_epoch())
                                  .count();
  for (const auto& sample : samples) {
    const auto found = subscription_of_channel_.find(sample.channel_id);
    if (found == subscription_of_channel_.end()) continue;
    if (min_interval_ns_ > 0) {
      auto& last = last_sent_ns_[sample.channel_id];
      if (last != 0 && now_ns - last < min_interval_ns_) {
        ++decimated_;
        continue;
      }
      last = now_ns;
    }
    std::vector<std::uint8_t> frame;
    append_message_data(frame, found->second, sample.time_ns, sample.payload);
    data_.push(std::move(frame));
  }
  // Data goes out on the flush timer (every 20 ms, in one burst): waking the I/O thread and
  // the viewer for every batch costs more than the bytes.
}

void WsSession::deliver_time(std::uint64_t time_ns) {
  const std::lock_guard lock(mutex_);
  if (!open_ || ended_ || closing_) return;
  // Fifty time frames a second are plenty for a viewer's clock.
  const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::steady_clock::now().time_since_epoch())
                                  .count();
  if (min_interval_ns_ > 0 && now_ns - last_time_frame_ns_ < 20'000'000) return;
  last_time_frame_ns_ = now_ns;
  data_.push(time_frame(time_ns));
}

void WsSession::flush() {
  {
    const std::lock_guard lock(mutex_);
    if (writing_ || write_posted_ || ended_ || (data_.empty() && control_.empty())) return;
  }
  write_next();
}

void WsSession::deliver_text(std::string text) {
  const std::lock_guard lock(mutex_);
  if (!open_ || ended_) return;
  control_.push_back(std::move(text));
  schedule_write_locked();
}

nlohmann::json WsSession::stats() const {
  const std::lock_guard lock(mutex_);
  return {{"id", id_},
          {"peer", peer_},
          {"subscriptions", subscription_of_channel_.size()},
          {"sent_messages", sent_messages_},
          {"sent_bytes", sent_bytes_},
          {"queued", data_.size()},
          {"queued_bytes", data_.bytes()},
          {"dropped", data_.dropped()},
          {"decimated", decimated_},
          {"protocol_errors", protocol_errors_}};
}

// Called with mutex_ held, from any thread: one write at a time, started on the I/O thread.
void WsSession::schedule_write_locked() {
  if (writing_ || write_posted_ || ended_) return;
  write_posted_ = true;
  net::post(ws_.get_executor(), [self = shared_from_this()] { self->write_next(); });
}

void WsSession::write_next() {
  std::unique_lock lock(mutex_);
  write_posted_ = false;
  if (writing_ || ended_) return;
  bool text = false;
  if (!control_.empty()) {
    writing_text_ = std::move(control_.front());
    control_.pop_front();
    text = true;
  } else if (auto frame = closing_ ? std::nullopt : data_.pop()) {
    writing_frame_ = std::move(*frame);
  } else {
    if (closing_) {
      lock.unlock();
      close(websocket::close_code::going_away);
    }
    return;
  }
  writing_ = true;
  lock.unlock();
  ws_.text(text);
  const auto buffer = text ? net::buffer(writing_text_) : net::buffer(writing_frame_);
  ws_.async_write(buffer, beast::bind_front_handler(&WsSession::on_write, shared_from_this()));
}

void WsSession::on_write(error_code ec, std::size_t bytes) {
  if (ec) {
    end(is_disconnect(ec) ? "disconnected" : ec.message());
    return;
  }
  {
    const std::lock_guard lock(mutex_);
    writing_ = false;
    ++sent_messages_;
    sent_bytes_ += bytes;
  }
  write_next();
}

// From the I/O thread: a close frame once the control messages already queued are out.
void WsSession::close(websocket::close_code code) {
  {
    const std::lock_guard lock(mutex_);
    if (ended_ || !open_) return;
    if (writing_ || !control_.empty()) {
      closing_ = true;  // write_next closes once the queue is through
      return;
    }
    ended_ = true;
  }
  ws_.async_close(code, [self = shared_from_this()](error_code) { self->end("closed"); });
}

void WsSession::end(const std::string& why) {
  std::uint64_t dropped = 0;
  std::uint64_t sent = 0;
  {
    const std::lock_guard lock(mutex_);
    ended_ = true;
    if (!open_) return;
    open_ = false;
    dropped = data_.dropped();
    sent = sent_messages_;
  }
  shared_.hub.detach(this);
  {
    const std::lock_guard lock(shared_.mutex);
    shared_.sessions.erase(id_);
  }
  std::vector<std::uint32_t> relayed;
  {
    const std::lock_guard lock(mutex_);
    for (const auto& [client, server] : relay_of_client_channel_) relayed.push_back(server);
    relay_of_client_channel_.clear();
  }
  for (const auto channel : relayed) shared_.hub.remove_channel(channel);
  spdlog::info("live: client {} ({}) {}: {} messages sent, {} dropped (queue full)", id_, peer_,
               why, sent, dropped);
  error_code ignored;
  beast::get_lowest_layer(ws_).socket().close(ignored);
}

// An HTTP connection: the page's files and /api/run.json, or the upgrade to a WebSocket.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, Shared& shared) : stream_(std::move(socket)), shared_(shared) {}
  void run() {
    net::dispatch(stream_.get_executor(),
                  beast::bind_front_handler(&HttpSession::do_read, shared_from_this()));
  }

 private:
  void do_read() {
    parser_.emplace();
    parser_->body_limit(64 * 1024);
    parser_->header_limit(16 * 1024);
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_,
                     beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
  }

  void on_read(error_code ec, std::size_t) {
    if (ec) {
      if (!is_disconnect(ec)) spdlog::debug("live: HTTP read: {}", ec.message());
      error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
      return;
    }
    auto request = parser_->release();
    if (websocket::is_upgrade(request)) {
      const std::string offered(request[http::field::sec_websocket_protocol]);
      if (offered.find(kSubprotocol) == std::string::npos) {
        respond(error_response(
            request, http::status::bad_request,
            "WebSocket clients must offer the subprotocol " + std::string(kSubprotocol) + "\n"));
        return;
      }
      if (shared_.stopping.load()) return;
      const std::uint64_t id = shared_.next_id.fetch_add(1);
      std::make_shared<WsSession>(stream_.release_socket(), shared_, id)->run(std::move(request));
      return;
    }
    respond(handle(request));
  }

  using Response = http::response<http::string_body>;

  static Response error_response(const http::request<http::string_body>& request, http::status code,
                                 const std::string& text) {
    Response response{code, request.version()};
    response.set(http::field::content_type, "text/plain; charset=utf-8");
    response.body() = text;
    return response;
  }

  Response handle(const http::request<http::string_body>& request) {
    if (request.method() != http::verb::get && request.method() != http::verb::head)
      return error_response(request, http::status::method_not_allowed, "GET only\n");
    std::string target(request.target());
    if (const auto query = target.find('?'); query != std::string::npos) target.resize(query);
    Response response{http::status::ok, request.version()};
    response.set(http::field::cache_control, "no-store");
    response.set(http::field::server, "maglev-live");
    response.set("X-Content-Type-Options", "nosniff");
    if (target == "/api/run.json") {
      nlohmann::json description = shared_.hub.description();
      description["clients"] = shared_.hub.client_stats();
      response.set(http::field::content_type, "application/json");
      response.body() = description.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
      return response;
    }
    if (target == "/") target = "/index.html";
    // Only plain names under the web root: no "..", no encoded characters, no hidden files.
    if (target.find("..") != std::string::npos || target.find('%') != std::string::npos ||
        target.find("/.") != std::string::npos || target.find('\\') != std::string::npos)
      return error_response(request, http::status::not_found, "not found\n");
    const std::filesystem::path file = shared_.options.web_root / target.substr(1);
    const std::string type = mime_type(file);
    const auto body = type.empty() ? std::nullopt : read_file(file);
    if (!body)
      return error_response(request, http::status::not_found, "not found: " + target + "\n");
    response.set(http::field::content_type, type);
    if (type.rfind("text/html", 0) == 0)
      response.set("Content-Security-Policy",
                   "default-src 'self'; connect-src 'self' ws: wss:; img-src 'self' data:");
    response.body() = *body;
    return response;
  }

  void respond(Response response) {
    response.keep_alive(parser_ ? true : false);
    response.prepare_payload();
    response_ = std::make_shared<Response>(std::move(response));
    http::async_write(stream_, *response_,
                      beast::bind_front_handler(&HttpSession::on_write, shared_from_this()));
  }

  void on_write(error_code ec, std::size_t) {
    if (ec) return;
    do_read();
  }

  beast::tcp_stream stream_;
  Shared& shared_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::shared_ptr<Response> response_;
};

}  // namespace

ListenAddress parse_listen_address(const std::string& text) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw ServerError("address '" + text + "': expected ADDRESS:PORT (127.0.0.1:8765)");
  std::string host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
    host = host.substr(1, host.size() - 2);
  if (port_text.find_first_not_of("0123456789") != std::string::npos || port_text.size() > 5 ||
      std::stoi(port_text) > 65535)
    throw ServerError("address '" + text + "': port '" + port_text + "': expected 0..65535");
  if (host == "localhost") host = "127.0.0.1";
  ListenAddress address{host, static_cast<std::uint16_t>(std::stoi(port_text))};
  make_endpoint(address);  // checks the address
  return address;
}

void check_can_listen(const ListenAddress& address) {
  net::io_context io;
  tcp::acceptor acceptor(io);
  open_acceptor(acceptor, make_endpoint(address));
}

class LiveServer::Impl {
 public:
  Impl(ServerOptions options, Hub& hub) : shared_(hub, std::move(options)), acceptor_(io_) {
    open_acceptor(acceptor_, make_endpoint({shared_.options.address, shared_.options.port}));
  }
  ~Impl() { stop(); }

  std::uint16_t port() const { return acceptor_.local_endpoint().port(); }
  std::string url() const {
    const auto endpoint = acceptor_.local_endpoint();
    return "http://" + endpoint_text(endpoint) + "/";
  }

  void start() {
    do_accept();
    schedule_flush();
    thread_ = std::thread([this] {
      try {
        io_.run();
      } catch (const std::exception& error) {
        spdlog::error("live: the server's I/O thread stopped: {}", error.what());
      }
    });
  }

  void stop() {
    if (!thread_.joinable()) return;
    shared_.stopping = true;
    net::post(io_, [this] {
      error_code ignored;
      acceptor_.close(ignored);
      flush_timer_.cancel();
      std::vector<std::shared_ptr<WsSession>> open;
      {
        const std::lock_guard lock(shared_.mutex);
        for (auto& [id, weak] : shared_.sessions)
          if (auto session = weak.lock()) open.push_back(session);
      }
      for (auto& session : open) session->close(websocket::close_code::going_away);
    });
    // Let the close frames go out, then end whatever is left.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (std::chrono::steady_clock::now() < deadline && shared_.hub.client_count() > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    io_.stop();
    thread_.join();
  }

 private:
  // Every 20 ms: each client's queued data in one burst.
  void schedule_flush() {
    flush_timer_.expires_after(std::chrono::milliseconds(20));
    flush_timer_.async_wait([this](error_code ec) {
      if (ec || shared_.stopping) return;
      std::vector<std::shared_ptr<WsSession>> open;
      {
        const std::lock_guard lock(shared_.mutex);
        for (auto& [id, weak] : shared_.sessions)
          if (auto session = weak.lock()) open.push_back(session);
      }
      for (auto& session : open) session->flush();
      schedule_flush();
    });
  }

  void do_accept() {
    acceptor_.async_accept(net::make_strand(io_), [this](error_code ec, tcp::socket socket) {
      if (ec) {
        if (ec != net::error::operation_aborted)
          spdlog::warn("live: accept failed: {}", ec.message());
        if (!acceptor_.is_open()) return;
      } else {
        std::make_shared<HttpSession>(std::move(socket), shared_)->run();
      }
      do_accept();
    });
  }

  net::io_context io_{1};
  Shared shared_;
  tcp::acceptor acceptor_;
  net::steady_timer flush_timer_{io_};
  std::thread thread_;
};

LiveServer::LiveServer(ServerOptions options, Hub& hub)
    : impl_(std::make_unique<Impl>(std::move(options), hub)) {}
LiveServer::~LiveServer() = default;
std::uint16_t LiveServer::port() const {
  return impl_->port();
}
std::string LiveServer::url() const {
  return impl_->url();
}
void LiveServer::start() {
  impl_->start();
}
void LiveServer::stop() {
  impl_->stop();
}

}  // namespace maglev::live
