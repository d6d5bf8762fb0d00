// DashboardServer over Boost.Beast: see dashboard_server.h. One io_context, run by one thread, owns
// every session and LiveRuns, so nothing here needs a lock; other threads only post to it.

#include <legbench/bench/dashboard/dashboard_server.h>

#include <sys/socket.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <deque>
#include <map>
#include <random>
#include <optional>
#include <stdexcept>
#include <thread>
#include <utility>  // before Boost.Asio: its awaitable.hpp uses std::exchange
#include <variant>
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <legbench/bench/config/data_paths.h>
#include <legbench/bench/dashboard/action_requests.h>
#include <legbench/bench/dashboard/bench_json.h>
#include <legbench/bench/dashboard/confined_directory.h>
#include <legbench/bench/dashboard/foxglove_protocol.h>
#include <legbench/bench/dashboard/http_request_parser.h>
#include <legbench/bench/dashboard/live_runs.h>
#include <legbench/bench/dashboard/outgoing_queue.h>
#include <legbench/bench/dashboard/past_runs.h>
#include <legbench/bench/dashboard/request_target.h>
#include <legbench/bench/dashboard/sample_json.h>
#include <legbench/bench/run/text_escaping.h>

namespace legbench::dashboard {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;
using namespace std::chrono_literals;

namespace fs = std::filesystem;

std::filesystem::path default_web_dir() { return config::data_path("web"); }
std::filesystem::path default_chart_js() { return "/usr/share/javascript/chart.js/chart.min.js"; }
std::filesystem::path default_scenarios_dir() { return config::data_path("scenarios"); }

namespace {

constexpr auto kFlushPeriod = 20ms;  // 50 plot updates a second at most
constexpr auto kClientReportPeriod = 1s;
// Out of file descriptors, accept() fails at once for as long as it lasts: the server tries again
// after this instead of at once (which spun a core until a descriptor was free).
constexpr auto kAcceptBackoff = 100ms;
// After a response that ends the connection, what the client still sends is read and dropped for
// at most this long and this much, so that the close does not reset the connection under the answer.
constexpr auto kLingerTime = 1s;
constexpr std::size_t kLingerBytes = 64 * 1024;
constexpr std::size_t kReadChunkBytes = 4096;
// The service's replies kept for a page that connects later (the service keeps 32 requests' worth).
constexpr std::size_t kKeptReplies = 128;
// The header that carries the operator token (a custom header: a form or a link of another site
// cannot send it).
constexpr const char* kOperatorHeader = "X-Legbench-Operator";

// The JSON of the API and the feed: text from run folders and DDS may be any bytes; what is not
// UTF-8 becomes U+FFFD instead of an exception out of the server's thread.
std::string dump(const json& value) { return bench::json_text(value); }

bool out_of_descriptors(const beast::error_code& error) {
  if (error.category() != boost::system::system_category()) return false;
  const int e = error.value();
  return e == EMFILE || e == ENFILE || e == ENOBUFS || e == ENOMEM;
}

// Over the connection cap: a 503 written without waiting (an empty socket buffer has room for it),
// what the client has sent so far read and dropped (so that the close does not reset the connection
// before the client reads the answer), and closed at once: a refused client holds nothing.
void refuse(tcp::socket& socket) {
  static constexpr std::string_view kBody = "the dashboard has too many connections open: try again\n";
  static const std::string kResponse = "HTTP/1.1 503 Service Unavailable\r\nServer: legbench dashboard\r\n"
                                       "Retry-After: 1\r\nContent-Type: text/plain; charset=utf-8\r\n"
                                       "Content-Length: " + std::to_string(kBody.size()) +
                                       "\r\nConnection: close\r\n\r\n" + std::string(kBody);
  const int fd = socket.native_handle();
  std::array<char, kReadChunkBytes> drain{};
  [[maybe_unused]] const ssize_t taken = ::recv(fd, drain.data(), drain.size(), MSG_DONTWAIT);
  [[maybe_unused]] const ssize_t sent = ::send(fd, kResponse.data(), kResponse.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  beast::error_code ignored;
  socket.shutdown(tcp::socket::shutdown_send, ignored);
  socket.close(ignored);
}

// A connection counted against max_connections for as long as its owner (an HTTP session, then the
// WebSocket session it became) lives.
class ConnectionSlot {
 public:
  explicit ConnectionSlot(std::size_t& open) : open_(&open) { ++*open_; }
  ConnectionSlot(ConnectionSlot&& other) noexcept : open_(std::exchange(other.open_, nullptr)) {}
  ConnectionSlot& operator=(ConnectionSlot&&) = delete;
  ConnectionSlot(const ConnectionSlot&) = delete;
  ConnectionSlot& operator=(const ConnectionSlot&) = delete;
  ~ConnectionSlot() {
    if (open_) --*open_;
  }

 private:
  std::size_t* open_;
};

using StringResponse = http::response<http::string_body>;
using FileResponse = http::response<http::file_body>;
using Response = std::variant<StringResponse, FileResponse>;

// Beast's string_view is Boost's.
std::string_view view(boost::beast::string_view text) { return {text.data(), text.size()}; }

std::string content_type(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".md" || ext == ".csv" || ext == ".log" || ext == ".yaml" || ext == ".gp" || ext == ".txt") {
    return "text/plain; charset=utf-8";
  }
  return "application/octet-stream";
}

// A file that `components` name below `root` (folders, then the file), as ConfinedDirectory opens
// it: inside root, reached without a symlink, a regular file.
std::optional<ConfinedFile> open_below(const fs::path& root, const std::vector<std::string>& components,
                                       OpenRefusal& refusal) {
  std::optional<ConfinedDirectory> dir = ConfinedDirectory::open_root(root, &refusal);
  for (std::size_t i = 0; dir && i + 1 < components.size(); ++i) dir = dir->open_directory(components[i], &refusal);
  if (!dir || components.empty()) return std::nullopt;
  return dir->open_file(components.back(), &refusal);
}

}  // namespace

// ---- the WebSocket sessions ---------------------------------------------------------------------

class Session;

class DashboardServer::Impl {
 public:
  explicit Impl(DashboardOptions options);
  ~Impl();

  void start();
  void stop();
  std::uint16_t port() const { return port_; }
  void deliver(telemetry::ReceivedBatch batch);
  void set_matched_daemons(std::size_t daemons) { matched_daemons_.store(daemons); }
  void deliver_bench(service::BenchStatusMessage status);
  void deliver_reply(service::RunReplyMessage reply);
  void set_actions(BenchActions actions) {
    net::post(io_, [this, actions = std::move(actions)] { actions_ = actions; });
  }

  const DashboardOptions& options() const { return options_; }
  net::io_context& io() { return io_; }

  // Called on the server's thread by the sessions.
  void add_session(const std::shared_ptr<Session>& session);
  void remove_session(int id) { sessions_.erase(id); }
  std::vector<FeedMessage> snapshot() const { return live_.snapshot(); }
  // The benches' last status and the replies kept, for a page that has just connected.
  std::vector<std::string> bench_snapshot() const;
  int next_session_id() { return ++last_session_id_; }
  // `client`: the peer's address, for the requester of a run started from the page.
  Response respond(const http::request<http::string_body>& request, const std::string& client);
  bool authorized(const http::request<http::string_body>& request) const;

 private:
  void accept();
  void accept_later();
  // A file of a folder (the page's, a run's): 404 for anything ConfinedDirectory does not open.
  Response file(const http::request<http::string_body>& request, const fs::path& root,
                const std::vector<std::string>& components, bool from_a_run);
  void flush_timer();
  void report_timer();
  void broadcast(const std::vector<FeedMessage>& messages);
  void broadcast_foxglove(const telemetry::ReceivedBatch& batch);
  json clients() const;
  void broadcast_text(const std::string& text);
  // POST /api/run, /api/cancel, /api/arm and GET /api/operator, once the read token has been checked.
  Response operator_action(const http::request<http::string_body>& request, const std::string& path,
                           const std::string& client);
  std::string new_request_id();

  DashboardOptions options_;
  // Before io_: the sessions that its destructor destroys give their slots back to it.
  std::size_t connections_ = 0;
  std::uint64_t refused_ = 0;      // connections refused over the cap, since the start
  bool accept_starved_ = false;    // accept() is out of descriptors (logged once per episode)
  net::io_context io_;
  tcp::acceptor acceptor_;
  net::steady_timer flush_{io_};
  net::steady_timer report_{io_};
  net::steady_timer accept_backoff_{io_};
  std::uint16_t port_ = 0;
  LiveRuns live_;
  std::map<int, std::weak_ptr<Session>> sessions_;
  int last_session_id_ = 0;
  std::atomic<std::size_t> matched_daemons_{0};
  BenchActions actions_;
  std::map<std::string, std::string> benches_;  // bench -> its last "bench" message
  std::deque<std::string> replies_;             // the newest kKeptReplies "reply" messages
  std::mt19937_64 request_ids_{std::random_device{}()};
  std::uint64_t requests_made_ = 0;
  std::thread thread_;
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  enum class Kind { feed, foxglove };

  Session(tcp::socket&& socket, ConnectionSlot slot, DashboardServer::Impl& server, Kind kind)
      : ws_(std::move(socket)), slot_(std::move(slot)), server_(server), kind_(kind), id_(server.next_session_id()),
        queue_(server.options().client_queue, server.options().client_queue_total) {}

  int id() const { return id_; }
  Kind kind() const { return kind_; }
  const foxglove::Subscriptions& subscriptions() const { return subscriptions_; }
  std::uint64_t drops() const { return queue_.drops(); }
  std::size_t queued() const { return queue_.size(); }
  std::uint64_t sent() const { return sent_; }
  bool closed() const { return closed_; }

  void start(http::request<http::string_body> request) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    // A message (or one frame) larger than this closes the connection with 1009 (message too big)
    // before its payload is read: nothing a client sends is buffered without bound.
    ws_.read_message_max(server_.options().websocket_message_max_bytes);
    const Kind kind = kind_;
    ws_.set_option(websocket::stream_base::decorator([kind](websocket::response_type& response) {
      response.set(http::field::server, "legbench dashboard");
      if (kind == Kind::foxglove) response.set(http::field::sec_websocket_protocol, std::string(foxglove::kSubprotocol));
    }));
    ws_.async_accept(request, [self = shared_from_this()](beast::error_code error) { self->on_accept(error); });
  }

  void send(std::shared_ptr<const std::string> data, bool binary, bool droppable) {
    if (closed_ || !accepted_) return;
    if (queue_.push({std::move(data), binary, droppable}) == OutgoingQueue::Push::overflow) {
      spdlog::warn("dashboard client {} does not read: closed after {} messages queued", id_, queue_.size());
      close();
      return;
    }
    write_next();
  }
  void send_text(const std::string& text, bool droppable) {
    send(std::make_shared<const std::string>(text), false, droppable);
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    server_.remove_session(id_);
    beast::error_code ignored;
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ignored);
    beast::get_lowest_layer(ws_).close();
  }

 private:
  void on_accept(beast::error_code error) {
    if (error) {
      spdlog::debug("dashboard client {}: WebSocket handshake: {}", id_, error.message());
      return;
    }
    accepted_ = true;
    server_.add_session(shared_from_this());
    if (kind_ == Kind::feed) {
      send_text(json{{"type", "hello"}, {"server", "legbench dashboard"}, {"version", LEGBENCH_VERSION},
                     {"client", id_}}.dump(),
                false);
      for (const FeedMessage& m : server_.snapshot()) send_text(m.text, false);
      for (const std::string& m : server_.bench_snapshot()) send_text(m, false);
    } else {
      send_text(foxglove::server_info("legbench-" + std::to_string(id_)), false);
      send_text(foxglove::advertise_all(), false);
    }
    read();
  }

  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code error, std::size_t) {
      self->on_read(error);
    });
  }

  void on_read(beast::error_code error) {
    if (error) {
      close();
      return;
    }
    const std::string text = beast::buffers_to_string(buffer_.data());
    buffer_.consume(buffer_.size());
    if (kind_ == Kind::foxglove && ws_.got_text()) handle_foxglove(text);
    // The page's feed takes nothing from the page: the dashboard is read-only.
    read();
  }

  void handle_foxglove(const std::string& text) {
    const foxglove::ClientMessage message = foxglove::parse_client_message(text);
    if (const auto* subscribe = std::get_if<foxglove::Subscribe>(&message)) {
      for (const std::string& warning : subscriptions_.apply(*subscribe)) send_text(foxglove::status(1, warning), false);
    } else if (const auto* unsubscribe = std::get_if<foxglove::Unsubscribe>(&message)) {
      subscriptions_.apply(*unsubscribe);
    } else if (const auto* unsupported = std::get_if<foxglove::Unsupported>(&message)) {
      send_text(foxglove::status(1, "\"" + unsupported->op + "\" is not supported: the legbench dashboard is read-only"),
                false);
    } else if (const auto* malformed = std::get_if<foxglove::Malformed>(&message)) {
      send_text(foxglove::status(2, "malformed message: " + malformed->reason), false);
    }
  }

  void write_next() {
    if (writing_ || queue_.empty() || closed_) return;
    writing_ = true;
    in_flight_ = queue_.pop();
    ws_.binary(in_flight_.binary);
    ws_.async_write(net::buffer(*in_flight_.data), [self = shared_from_this()](beast::error_code error, std::size_t) {
      self->on_write(error);
    });
  }

  void on_write(beast::error_code error) {
    writing_ = false;
    in_flight_ = {};
    if (error) {
      close();
      return;
    }
    ++sent_;
    write_next();
  }

  websocket::stream<beast::tcp_stream> ws_;
  ConnectionSlot slot_;
  DashboardServer::Impl& server_;
  Kind kind_;
  int id_;
  OutgoingQueue queue_;
  Outgoing in_flight_;
  beast::flat_buffer buffer_;
  foxglove::Subscriptions subscriptions_;
  std::uint64_t sent_ = 0;
  bool writing_ = false;
  bool accepted_ = false;
  bool closed_ = false;
};

// ---- HTTP ---------------------------------------------------------------------------------------

// One connection's requests, one after the other: the head read until parse_http_request has it
// (or an error to answer), then the response, written as the client takes it. The request's time
// runs from the start of the wait for it: a slow sender or an idle keep-alive connection is closed
// after request_timeout; a response that makes no progress for write_stall_timeout is given up.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, ConnectionSlot slot, DashboardServer::Impl& server)
      : stream_(std::move(socket)), slot_(std::move(slot)), server_(server) {
    beast::error_code error;
    const tcp::endpoint peer = stream_.socket().remote_endpoint(error);
    if (!error) client_ = peer.address().to_string() + ":" + std::to_string(peer.port());
  }

  void run() { next_request(); }

 private:
  void next_request() {
    stream_.expires_after(server_.options().request_timeout);
    head_end_scanned_ = 0;
    if (!pending_.empty() && head_may_be_in(0) && take_head()) return;
    read_some();
  }

  void read_some() {
    stream_.async_read_some(net::buffer(chunk_), [self = shared_from_this()](beast::error_code error, std::size_t n) {
      self->on_read(error, n);
    });
  }

  void on_read(beast::error_code error, std::size_t n) {
    if (error) return;  // closed, reset or timed out: the socket goes with this session
    const std::size_t from = pending_.size();
    pending_.append(chunk_.data(), n);
    if (body_awaited_) {
      if (!take_body()) read_some();
      return;
    }
    if (head_may_be_in(from) && take_head()) return;
    read_some();
  }

  // An operator action's body (small, of a known length): read whole before the request is answered,
  // under the same request timeout as its head.
  bool take_body() {
    if (pending_.size() < body_bytes_) return false;
    body_awaited_ = false;
    request_.body() = pending_.substr(0, body_bytes_);
    pending_.erase(0, body_bytes_);
    answer(false);
    return true;
  }

  // A body the dashboard reads: a POST to /api/ with a Content-Length within kMaxActionBodyBytes.
  // Anything else with a body is answered at once and the connection closed after it (413 / 411 for
  // an action's body that is too large or has no length).
  enum class BodyPlan { none, read, too_large, no_length, unread };
  BodyPlan body_plan(const HttpRequestHead& head) const {
    if (!head.has_body) return BodyPlan::none;
    if (request_.method() != http::verb::post || !view(request_.target()).starts_with("/api/")) return BodyPlan::unread;
    if (!head.body_bytes) return BodyPlan::no_length;
    if (*head.body_bytes > kMaxActionBodyBytes) return BodyPlan::too_large;
    return BodyPlan::read;
  }

  void refuse_body(http::status status, const std::string& reason) {
    StringResponse response{status, request_.version()};
    response.set(http::field::server, "legbench dashboard");
    response.set(http::field::content_type, "text/plain; charset=utf-8");
    response.set("X-Content-Type-Options", "nosniff");
    response.keep_alive(false);
    response.body() = reason + "\n";
    response.prepare_payload();
    write(std::make_shared<StringResponse>(std::move(response)));
  }

  // Whether parsing is worth it: the end of a head has come (a blank line), or the bytes are past
  // a limit. Scanning only what is new keeps a client that sends a byte at a time from costing
  // a parse of everything so far per byte.
  bool head_may_be_in(std::size_t from) {
    const HttpLimits& limits = server_.options().http_limits;
    if (pending_.size() >= limits.head_bytes) return true;
    const std::size_t begin = std::max(from, head_end_scanned_);
    for (std::size_t i = begin; i < pending_.size(); ++i) {
      if (pending_[i] != '\n') continue;
      if (i >= 1 && pending_[i - 1] == '\n') return true;
      if (i >= 2 && pending_[i - 1] == '\r' && pending_[i - 2] == '\n') return true;
      if (first_line_bytes_ == 0) first_line_bytes_ = i + 1;
    }
    head_end_scanned_ = pending_.size();
    return first_line_bytes_ == 0 && pending_.size() > limits.request_line_bytes;
  }

  // Parses what has been read: false to read more, true when the session has taken it from there.
  bool take_head() {
    HttpParse parse = parse_http_request(pending_, server_.options().http_limits);
    if (std::holds_alternative<HttpIncomplete>(parse)) return false;
    if (const auto* refused = std::get_if<HttpRequestError>(&parse)) {
      // The rest of the connection cannot be told apart from this request: answered, then closed.
      StringResponse response{refused->status, 11};
      response.set(http::field::server, "legbench dashboard");
      response.set(http::field::content_type, "text/plain; charset=utf-8");
      response.set("X-Content-Type-Options", "nosniff");
      response.keep_alive(false);
      response.body() = refused->reason + "\n";
      response.prepare_payload();
      write(std::make_shared<StringResponse>(std::move(response)));
      return true;
    }
    HttpRequestHead& head = std::get<HttpRequestHead>(parse);
    pending_.erase(0, head.head_bytes);
    first_line_bytes_ = 0;
    head_end_scanned_ = 0;
    request_ = std::move(head.request);
    if (!head.has_body && websocket::is_upgrade(request_) && server_.authorized(request_)) {
      const RequestTarget target = parse_request_target(view(request_.target()));
      const bool foxglove = offers_subprotocol(view(request_[http::field::sec_websocket_protocol]), foxglove::kSubprotocol);
      if (foxglove || target.path == "/ws") {
        stream_.expires_never();
        auto session = std::make_shared<Session>(stream_.release_socket(), std::move(slot_), server_,
                                                 foxglove ? Session::Kind::foxglove : Session::Kind::feed);
        session->start(std::move(request_));
        return true;
      }
    }
    switch (body_plan(head)) {
      case BodyPlan::none: answer(false); return true;
      case BodyPlan::unread: answer(true); return true;
      case BodyPlan::no_length: refuse_body(http::status::length_required, "an action's body needs a Content-Length"); return true;
      case BodyPlan::too_large:
        refuse_body(http::status::payload_too_large,
                    "an action's body is at most " + std::to_string(kMaxActionBodyBytes) + " bytes");
        return true;
      case BodyPlan::read:
        body_awaited_ = true;
        body_bytes_ = static_cast<std::size_t>(*head.body_bytes);
        if (!take_body()) read_some();
        return true;
    }
    return true;
  }

  // `body_unread`: the request had a body the dashboard does not read, so the connection's next bytes
  // are not a request: answered, then closed.
  void answer(bool body_unread) {
    Response response = respond();
    std::visit(
        [&](auto& r) {
          if (body_unread) r.keep_alive(false);
          write(std::make_shared<std::decay_t<decltype(r)>>(std::move(r)));
        },
        response);
  }

  // The server's answer; a 500 for whatever it throws, which would otherwise end the server's thread.
  Response respond() {
    try {
      return server_.respond(request_, client_);
    } catch (const std::exception& error) {
      spdlog::error("dashboard: {} {}: {}", view(request_.method_string()), view(request_.target()), error.what());
      StringResponse response{http::status::internal_server_error, request_.version()};
      response.set(http::field::content_type, "text/plain; charset=utf-8");
      response.keep_alive(false);
      response.body() = "the dashboard could not answer this request\n";
      response.prepare_payload();
      return response;
    }
  }

  template <class Body>
  void write(std::shared_ptr<http::response<Body>> response) {
    write_some(response, std::make_shared<http::response_serializer<Body>>(*response));
  }

  // A piece at a time, so that the stall timeout is the time without progress, not the whole
  // transfer's (a large samples.csv to a slow client).
  template <class Body>
  void write_some(std::shared_ptr<http::response<Body>> response,
                  std::shared_ptr<http::response_serializer<Body>> serializer) {
    stream_.expires_after(server_.options().write_stall_timeout);
    http::async_write_some(stream_, *serializer,
                           [self = shared_from_this(), response, serializer](beast::error_code error, std::size_t) {
                             if (error) return;
                             if (!serializer->is_done()) {
                               self->write_some(response, serializer);
                             } else if (response->keep_alive()) {
                               self->next_request();
                             } else {
                               self->linger();
                             }
                           });
  }

  // The response is out and the connection ends: no more sending, and what the client still sends
  // is read and dropped (bounded) until it closes its side, so that the close does not reset the
  // connection before the client has read the response.
  void linger() {
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    stream_.expires_after(kLingerTime);
    drain();
  }

  void drain() {
    stream_.async_read_some(net::buffer(chunk_), [self = shared_from_this()](beast::error_code error, std::size_t n) {
      self->lingered_bytes_ += n;
      if (!error && self->lingered_bytes_ < kLingerBytes) self->drain();
    });
  }

  beast::tcp_stream stream_;
  ConnectionSlot slot_;
  DashboardServer::Impl& server_;
  std::array<char, kReadChunkBytes> chunk_{};
  std::string pending_;  // read, not yet parsed: a request head, maybe the start of the next one
  std::size_t head_end_scanned_ = 0;  // pending_ before this has no end of a head in it
  std::size_t first_line_bytes_ = 0;  // the request line with its end of line (0: not ended yet)
  std::size_t lingered_bytes_ = 0;
  bool body_awaited_ = false;  // request_ is an action whose body is still being read
  std::size_t body_bytes_ = 0;
  std::string client_ = "unknown";  // the peer's address:port
  http::request<http::string_body> request_;
};

// ---- the server ---------------------------------------------------------------------------------

DashboardServer::Impl::Impl(DashboardOptions options) : options_(std::move(options)), acceptor_(io_) {
  beast::error_code error;
  const net::ip::address address = net::ip::make_address(options_.bind, error);
  if (error) throw std::runtime_error("dashboard: --bind " + options_.bind + " is not an IP address");
  const tcp::endpoint endpoint(address, options_.port);
  const auto fail = [&](const char* what) {
    throw std::runtime_error("dashboard: cannot " + std::string(what) + " " + options_.bind + ":" +
                             std::to_string(options_.port) + ": " + error.message());
  };
  if (acceptor_.open(endpoint.protocol(), error)) fail("open");
  if (acceptor_.set_option(net::socket_base::reuse_address(true), error)) fail("configure");
  if (acceptor_.bind(endpoint, error)) fail("bind");
  if (acceptor_.listen(net::socket_base::max_listen_connections, error)) fail("listen on");
  port_ = acceptor_.local_endpoint().port();
}

DashboardServer::Impl::~Impl() { stop(); }

void DashboardServer::Impl::start() {
  accept();
  flush_timer();
  report_timer();
  thread_ = std::thread([this] { io_.run(); });
}

void DashboardServer::Impl::stop() {
  io_.stop();
  if (thread_.joinable()) thread_.join();
}

void DashboardServer::Impl::accept() {
  acceptor_.async_accept([this](beast::error_code error, tcp::socket socket) {
    if (!acceptor_.is_open() || error == net::error::operation_aborted) return;
    if (error) {
      if (out_of_descriptors(error)) {
        if (!accept_starved_) {
          spdlog::warn("dashboard: out of file descriptors with {} connections open ({}): new clients wait", connections_,
                       error.message());
        }
        accept_starved_ = true;
        accept_later();
        return;
      }
      accept();  // that client's trouble (e.g. it reset before it was accepted), not the server's
      return;
    }
    if (accept_starved_) spdlog::info("dashboard: accepting again ({} connections open)", connections_);
    accept_starved_ = false;
    if (connections_ >= options_.max_connections) {
      if (refused_++ % 1000 == 0) {
        spdlog::warn("dashboard: {} connections open, the most it takes: refused with 503 ({} so far)", connections_,
                     refused_);
      }
      refuse(socket);
    } else {
      beast::error_code ignored;
      socket.set_option(net::socket_base::send_buffer_size(options_.socket_send_buffer_bytes), ignored);
      socket.set_option(tcp::no_delay(true), ignored);
      std::make_shared<HttpSession>(std::move(socket), ConnectionSlot(connections_), *this)->run();
    }
    accept();
  });
}

void DashboardServer::Impl::accept_later() {
  accept_backoff_.expires_after(kAcceptBackoff);
  accept_backoff_.async_wait([this](beast::error_code error) {
    if (!error) accept();
  });
}

void DashboardServer::Impl::add_session(const std::shared_ptr<Session>& session) {
  sessions_[session->id()] = session;
  spdlog::info("dashboard client {} connected ({})", session->id(),
               session->kind() == Session::Kind::feed ? "page" : "Foxglove");
}

void DashboardServer::Impl::deliver(telemetry::ReceivedBatch batch) {
  net::post(io_, [this, batch = std::make_shared<telemetry::ReceivedBatch>(std::move(batch))] {
    std::vector<FeedMessage> out;
    live_.take(*batch, LiveRuns::Clock::now(), out);
    broadcast(out);
    broadcast_foxglove(*batch);
  });
}

void DashboardServer::Impl::deliver_bench(service::BenchStatusMessage status) {
  net::post(io_, [this, status = std::move(status)] {
    std::string text = dump(bench_message(status));
    broadcast_text(text);
    benches_[status.bench] = std::move(text);
  });
}

void DashboardServer::Impl::deliver_reply(service::RunReplyMessage reply) {
  net::post(io_, [this, reply = std::move(reply)] {
    std::string text = dump(reply_message(reply));
    broadcast_text(text);
    replies_.push_back(std::move(text));
    if (replies_.size() > kKeptReplies) replies_.pop_front();
  });
}

std::vector<std::string> DashboardServer::Impl::bench_snapshot() const {
  std::vector<std::string> out;
  for (const auto& [bench, text] : benches_) out.push_back(text);
  out.insert(out.end(), replies_.begin(), replies_.end());
  return out;
}

// A bench's status and the replies are never dropped for a slow page: they are few, and the panel
// and the operator's answers must be right.
void DashboardServer::Impl::broadcast_text(const std::string& text) {
  const auto data = std::make_shared<const std::string>(text);
  for (const auto& [id, weak] : sessions_) {
    if (auto s = weak.lock(); s && s->kind() == Session::Kind::feed) s->send(data, false, false);
  }
}

void DashboardServer::Impl::broadcast(const std::vector<FeedMessage>& messages) {
  if (messages.empty()) return;
  std::vector<std::shared_ptr<Session>> feeds;
  for (const auto& [id, weak] : sessions_) {
    if (auto s = weak.lock(); s && s->kind() == Session::Kind::feed) feeds.push_back(std::move(s));
  }
  for (const FeedMessage& m : messages) {
    const auto data = std::make_shared<const std::string>(m.text);
    for (const auto& s : feeds) s->send(data, false, m.droppable);
  }
}

void DashboardServer::Impl::broadcast_foxglove(const telemetry::ReceivedBatch& batch) {
  std::vector<std::shared_ptr<Session>> subscribers;
  for (const auto& [id, weak] : sessions_) {
    if (auto s = weak.lock(); s && s->kind() == Session::Kind::foxglove && s->subscriptions().any()) {
      subscribers.push_back(std::move(s));
    }
  }
  if (subscribers.empty()) return;
  const auto send_all = [&](telemetry::Topic topic, const auto& samples) {
    bool wanted = false;
    for (const auto& s : subscribers) wanted = wanted || s->subscriptions().wants(topic);
    if (!wanted) return;
    // The stream topics may be dropped for a slow client; what happens in a run may not.
    const bool droppable = telemetry::is_stream(topic);
    for (const auto& sample : samples) {
      const std::string payload = dump(to_json(sample));
      const auto timestamp = static_cast<std::uint64_t>(sample.source_time_ns);
      for (const auto& s : subscribers) {
        for (const std::uint32_t id : s->subscriptions().of(topic)) {
          s->send(std::make_shared<const std::string>(foxglove::message_data(id, timestamp, payload)), true, droppable);
        }
      }
    }
  };
  using telemetry::Topic;
  send_all(Topic::run_info, batch.run_infos);
  send_all(Topic::joint_state, batch.joint_states);
  send_all(Topic::drive_status, batch.drive_statuses);
  send_all(Topic::contact, batch.contacts);
  send_all(Topic::event, batch.events);
  send_all(Topic::run_status, batch.run_statuses);
  send_all(Topic::acceptance_result, batch.acceptance_results);
}

void DashboardServer::Impl::flush_timer() {
  flush_.expires_after(kFlushPeriod);
  flush_.async_wait([this](beast::error_code error) {
    if (error) return;
    std::vector<FeedMessage> out;
    live_.flush(LiveRuns::Clock::now(), out);
    broadcast(out);
    flush_timer();
  });
}

void DashboardServer::Impl::report_timer() {
  report_.expires_after(kClientReportPeriod);
  report_.async_wait([this](beast::error_code error) {
    if (error) return;
    for (const auto& [id, weak] : sessions_) {
      const auto s = weak.lock();
      if (!s || s->kind() != Session::Kind::feed) continue;
      s->send_text(json{{"type", "client"},
                        {"client", id},
                        {"drops", s->drops()},
                        {"queued", s->queued()},
                        {"daemons", matched_daemons_.load()}}
                       .dump(),
                   true);
    }
    report_timer();
  });
}

json DashboardServer::Impl::clients() const {
  json list = json::array();
  for (const auto& [id, weak] : sessions_) {
    const auto s = weak.lock();
    if (!s) continue;
    list.push_back({{"client", id},
                    {"kind", s->kind() == Session::Kind::feed ? "page" : "foxglove"},
                    {"queued", s->queued()},
                    {"sent", s->sent()},
                    {"drops", s->drops()}});
  }
  return {{"clients", std::move(list)},
          {"daemons", matched_daemons_.load()},
          {"connections", connections_},
          {"max_connections", options_.max_connections},
          {"refused", refused_}};
}

bool DashboardServer::Impl::authorized(const http::request<http::string_body>& request) const {
  if (options_.token.empty()) return true;
  const RequestTarget target = parse_request_target(view(request.target()));
  if (const auto it = target.query.find("token"); it != target.query.end() && equal_in_constant_time(it->second, options_.token)) {
    return true;
  }
  const std::string_view authorization = view(request[http::field::authorization]);
  constexpr std::string_view kBearer = "Bearer ";
  return authorization.starts_with(kBearer) &&
         equal_in_constant_time(authorization.substr(kBearer.size()), options_.token);
}

namespace {

// Every response's headers. nosniff: a run's text files are never taken for HTML or script.
template <class Body>
void common_headers(http::response<Body>& response, const http::request<http::string_body>& request,
                    const std::string& type) {
  response.set(http::field::server, "legbench dashboard");
  response.set(http::field::content_type, type);
  response.set(http::field::cache_control, "no-store");
  response.set("X-Content-Type-Options", "nosniff");
  response.keep_alive(request.keep_alive());
}

// A run's files are whatever is in its folder: an HTML or SVG file there opens sandboxed (no
// script, an origin of its own), so that it cannot act as the dashboard's page. The reports the
// daemon writes need neither script nor anything but their inline style and data: figures.
constexpr const char* kRunFilePolicy = "sandbox; default-src 'none'; img-src data:; style-src 'unsafe-inline'";

}  // namespace

Response DashboardServer::Impl::file(const http::request<http::string_body>& request, const fs::path& root,
                                     const std::vector<std::string>& components, bool from_a_run) {
  OpenRefusal refusal = OpenRefusal::missing;
  std::optional<ConfinedFile> opened = open_below(root, components, refusal);
  if (!opened) {
    StringResponse response{refusal == OpenRefusal::out_of_descriptors ? http::status::service_unavailable
                                                                       : http::status::not_found,
                            request.version()};
    common_headers(response, request, "text/plain; charset=utf-8");
    // 404 for a symlink, a FIFO or a folder as for a missing name: the client learns nothing of
    // what lies outside the folders served.
    response.body() = refusal == OpenRefusal::out_of_descriptors ? "the dashboard is out of file descriptors\n"
                                                                 : "not found: " + components.back() + "\n";
    response.prepare_payload();
    return response;
  }
  FileResponse response{http::status::ok, request.version()};
  common_headers(response, request, content_type(components.back()));
  if (from_a_run) response.set("Content-Security-Policy", kRunFilePolicy);
  beast::file_posix body_file;
  body_file.native_handle(opened->fd.release());
  beast::error_code error;
  response.body().reset(std::move(body_file), error);
  response.prepare_payload();
  return response;
}

Response DashboardServer::Impl::respond(const http::request<http::string_body>& request, const std::string& client) {
  const auto reply = [&](http::status status, std::string body, const std::string& type) {
    StringResponse response{status, request.version()};
    common_headers(response, request, type);
    response.body() = std::move(body);
    response.prepare_payload();
    return response;
  };
  const auto text = [&](http::status status, const std::string& body) {
    return reply(status, body + "\n", "text/plain; charset=utf-8");
  };
  const auto api = [&](const json& value) { return reply(http::status::ok, dump(value), "application/json"); };

  const RequestTarget target = parse_request_target(view(request.target()));
  // The page's scripts and style are the same for everyone and hold no data (they are in the
  // package): a browser loads them without the token, which its <script src> and <link> do not carry.
  // The page itself (/) still needs the token, and sends it with every API call and its feed.
  const bool page_file = request.method() == http::verb::get &&
                         (target.path.starts_with("/static/") || target.path == "/vendor/chart.js");
  if (!page_file && !authorized(request)) {
    auto response = text(http::status::unauthorized, "a token is needed: ?token=... or \"Authorization: Bearer ...\"");
    response.set(http::field::www_authenticate, "Bearer");
    return response;
  }
  if (target.path == "/api/run" || target.path == "/api/cancel" || target.path == "/api/arm" ||
      target.path == "/api/operator") {
    return operator_action(request, target.path, client);
  }
  if (request.method() != http::verb::get) {
    auto response = text(http::status::method_not_allowed, "only the operator's actions are POST (/api/run, /api/cancel, /api/arm)");
    response.set(http::field::allow, "GET");
    return response;
  }
  const std::vector<std::string> parts = path_parts(target.path);
  if (target.path == "/" || target.path == "/index.html") return file(request, options_.web_dir, {"index.html"}, false);
  if (parts.size() == 2 && parts[0] == "static" && is_run_folder_name(parts[1])) {
    return file(request, options_.web_dir, {parts[1]}, false);
  }
  if (target.path == "/vendor/chart.js") {
    // The operator's file (Debian's is reached through symlinks of its own): followed, but still
    // only a regular file.
    std::error_code error;
    if (!fs::is_regular_file(options_.chart_js, error)) {
      return text(http::status::not_found,
                  options_.chart_js.string() + " is missing: apt-get install libjs-chart.js (./legbench does)");
    }
    const fs::path chart = fs::canonical(options_.chart_js, error);
    return file(request, chart.parent_path(), {chart.filename().string()}, false);
  }
  if (target.path == "/api/live") return api({{"runs", live_.summary()}, {"daemons", matched_daemons_.load()}});
  if (target.path == "/api/clients") return api(clients());
  if (target.path == "/api/bench") {
    json benches = json::array();
    for (const auto& [bench, message] : benches_) benches.push_back(json::parse(message));
    json replies = json::array();
    for (const std::string& message : replies_) replies.push_back(json::parse(message));
    return api({{"benches", std::move(benches)}, {"replies", std::move(replies)},
                {"operator_actions", !options_.operator_token.empty()}});
  }
  if (target.path == "/api/runs") return api(list_past_runs(options_.runs_dir));
  if (parts.size() == 3 && parts[0] == "api" && parts[1] == "runs") {
    try {
      const std::optional<json> run = load_past_run(options_.runs_dir, parts[2]);
      if (!run) return text(http::status::not_found, "no run folder " + parts[2]);
      return api(*run);
    } catch (const std::exception& error) {
      return text(http::status::unprocessable_entity, error.what());
    }
  }
  if (parts.size() == 3 && parts[0] == "runs" && is_run_folder_name(parts[1]) && is_run_folder_name(parts[2])) {
    return file(request, options_.runs_dir, {parts[1], parts[2]}, true);
  }
  return text(http::status::not_found, "not found: " + std::string(target.path));
}

std::string DashboardServer::Impl::new_request_id() {
  // Unguessable enough that one dashboard's ids never meet another's (or a restarted one's) on the
  // domain, where the service ignores an id it has seen.
  return fmt::format("dashboard-{:016x}-{}", request_ids_(), ++requests_made_);
}

Response DashboardServer::Impl::operator_action(const http::request<http::string_body>& request, const std::string& path,
                                                const std::string& client) {
  const auto reply = [&](http::status status, const json& value) {
    StringResponse response{status, request.version()};
    common_headers(response, request, "application/json");
    response.body() = dump(value);
    response.prepare_payload();
    return response;
  };
  const auto refuse = [&](http::status status, const std::string& why) { return reply(status, {{"error", why}}); };

  const bool is_query = path == "/api/operator";
  if (request.method() != (is_query ? http::verb::get : http::verb::post)) {
    auto response = refuse(http::status::method_not_allowed, is_query ? "GET only" : "an action is a POST");
    response.set(http::field::allow, is_query ? "GET" : "POST");
    return response;
  }
  if (options_.operator_token.empty()) {
    return refuse(http::status::forbidden, "this dashboard is read-only: it was started without --operator-token");
  }
  if (!equal_in_constant_time(view(request[kOperatorHeader]), options_.operator_token)) {
    return refuse(http::status::forbidden, std::string("an action needs the operator token in the header ") + kOperatorHeader);
  }
  // A browser says where a request comes from: only the dashboard's own page may act.
  if (const auto origin = view(request[http::field::origin]); !origin.empty()) {
    const std::string_view host = view(request[http::field::host]);
    if (origin != "http://" + std::string(host) && origin != "https://" + std::string(host)) {
      return refuse(http::status::forbidden, "an action from another origin (" + std::string(origin) + ") is refused");
    }
  }
  if (is_query) {
    std::vector<std::string> scenarios;
    if (const auto dir = ConfinedDirectory::open_root(options_.scenarios_dir)) {
      for (const std::string& name : dir->regular_files()) {
        if (is_scenario_name(name)) scenarios.push_back(name);
      }
    }
    return reply(http::status::ok, {{"scenarios", scenarios}, {"arm", static_cast<bool>(actions_.arm)}, {"requester", "dashboard:" + client}});
  }
  if (!view(request[http::field::content_type]).starts_with("application/json")) {
    return refuse(http::status::unsupported_media_type, "an action's body is application/json");
  }

  if (path == "/api/run") {
    const auto parsed = parse_run_form(request.body());
    if (const auto* refusal = std::get_if<ActionRefusal>(&parsed)) return refuse(http::status::bad_request, refusal->reason);
    const RunForm& form = std::get<RunForm>(parsed);
    OpenRefusal why = OpenRefusal::missing;
    std::optional<std::string> yaml;
    if (const auto dir = ConfinedDirectory::open_root(options_.scenarios_dir, &why)) {
      yaml = dir->read_file(form.scenario, service::kMaxScenarioBytes, &why);
    }
    if (!yaml) {
      return refuse(http::status::not_found, "no scenario " + form.scenario + " in the bench's scenarios folder (or it is over " +
                                                 std::to_string(service::kMaxScenarioBytes >> 20) + " MiB)");
    }
    service::RunRequestMessage run;
    run.request_id = new_request_id();
    run.requester = "dashboard:" + client;
    run.scenario_name = form.scenario;
    run.scenario_yaml = std::move(*yaml);
    run.cycles = form.cycles;
    run.lockstep = form.lockstep;
    std::string error = "the dashboard has no connection to the benches";
    if (!actions_.submit || !actions_.submit(run, &error)) {
      return refuse(http::status::service_unavailable, "the request was not sent: " + error);
    }
    spdlog::info("dashboard: {} asked for {} (request {})", run.requester, run.scenario_name, run.request_id);
    return reply(http::status::accepted, {{"request", run.request_id}, {"requester", run.requester}, {"scenario", form.scenario}});
  }

  const auto parsed = parse_request_id_form(request.body());
  if (const auto* refusal = std::get_if<ActionRefusal>(&parsed)) return refuse(http::status::bad_request, refusal->reason);
  const std::string& request_id = std::get<RequestIdForm>(parsed).request_id;
  if (path == "/api/arm") {
    // Arming is local to the bench host: only a dashboard started there with the service's arm socket
    // (and allowed to open it) can.
    if (!actions_.arm) return refuse(http::status::not_implemented, "arming is not available on this bench");
    const std::string refused = actions_.arm(request_id);
    if (!refused.empty()) return refuse(http::status::conflict, "not armed: " + refused);
    spdlog::info("dashboard: {} armed request {}", "dashboard:" + client, request_id);
    return reply(http::status::ok, {{"request", request_id}, {"armed", true}});
  }
  const service::RunCancelMessage cancel{request_id, "dashboard:" + client};
  std::string error = "the dashboard has no connection to the benches";
  if (!actions_.cancel || !actions_.cancel(cancel, &error)) {
    return refuse(http::status::service_unavailable, "the cancel was not sent: " + error);
  }
  spdlog::info("dashboard: {} cancelled request {}", cancel.requester, request_id);
  return reply(http::status::accepted, {{"request", request_id}});
}

// ---- the facade ---------------------------------------------------------------------------------

DashboardServer::DashboardServer(DashboardOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->start();
}
DashboardServer::~DashboardServer() = default;
std::uint16_t DashboardServer::port() const { return impl_->port(); }
void DashboardServer::deliver(telemetry::ReceivedBatch batch) { impl_->deliver(std::move(batch)); }
void DashboardServer::set_matched_daemons(std::size_t daemons) { impl_->set_matched_daemons(daemons); }
void DashboardServer::deliver_bench(service::BenchStatusMessage status) { impl_->deliver_bench(std::move(status)); }
void DashboardServer::deliver_reply(service::RunReplyMessage reply) { impl_->deliver_reply(std::move(reply)); }
void DashboardServer::set_actions(BenchActions actions) { impl_->set_actions(std::move(actions)); }
void DashboardServer::stop() { impl_->stop(); }

}  // namespace legbench::dashboard
