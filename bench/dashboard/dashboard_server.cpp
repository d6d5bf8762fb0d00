// DashboardServer over Boost.Beast: see dashboard_server.h. One io_context, run by one thread, owns
// every session and LiveRuns, so nothing here needs a lock; other threads only post to it.

#include "bench/dashboard/dashboard_server.h"

#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>  // before Boost.Asio: its awaitable.hpp uses std::exchange
#include <vector>

#include <boost/asio.hpp>
#include <boost/beast.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "bench/dashboard/foxglove_protocol.h"
#include "bench/dashboard/live_runs.h"
#include "bench/dashboard/outgoing_queue.h"
#include "bench/dashboard/past_runs.h"
#include "bench/dashboard/request_target.h"
#include "bench/dashboard/sample_json.h"

namespace legbench::dashboard {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using nlohmann::json;
using namespace std::chrono_literals;

namespace fs = std::filesystem;

std::filesystem::path default_web_dir() { return LEGBENCH_DASHBOARD_WEB_DIR; }
std::filesystem::path default_chart_js() { return "/usr/share/javascript/chart.js/chart.min.js"; }

namespace {

constexpr auto kFlushPeriod = 20ms;  // 50 plot updates a second at most
constexpr auto kClientReportPeriod = 1s;
constexpr auto kHttpTimeout = 30s;

std::optional<std::string> read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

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

  const DashboardOptions& options() const { return options_; }
  net::io_context& io() { return io_; }

  // Called on the server's thread by the sessions.
  void add_session(const std::shared_ptr<Session>& session);
  void remove_session(int id) { sessions_.erase(id); }
  std::vector<FeedMessage> snapshot() const { return live_.snapshot(); }
  int next_session_id() { return ++last_session_id_; }
  http::response<http::string_body> respond(const http::request<http::string_body>& request);
  bool authorized(const http::request<http::string_body>& request) const;

 private:
  void accept();
  void flush_timer();
  void report_timer();
  void broadcast(const std::vector<FeedMessage>& messages);
  void broadcast_foxglove(const telemetry::ReceivedBatch& batch);
  json clients() const;

  DashboardOptions options_;
  net::io_context io_;
  tcp::acceptor acceptor_;
  net::steady_timer flush_{io_};
  net::steady_timer report_{io_};
  std::uint16_t port_ = 0;
  LiveRuns live_;
  std::map<int, std::weak_ptr<Session>> sessions_;
  int last_session_id_ = 0;
  std::atomic<std::size_t> matched_daemons_{0};
  std::thread thread_;
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  enum class Kind { feed, foxglove };

  Session(tcp::socket&& socket, DashboardServer::Impl& server, Kind kind)
      : ws_(std::move(socket)), server_(server), kind_(kind), id_(server.next_session_id()),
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

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, DashboardServer::Impl& server) : stream_(std::move(socket)), server_(server) {}

  void run() { read(); }

 private:
  void read() {
    request_ = {};
    stream_.expires_after(kHttpTimeout);
    http::async_read(stream_, buffer_, request_,
                     [self = shared_from_this()](beast::error_code error, std::size_t) { self->on_read(error); });
  }

  void on_read(beast::error_code error) {
    if (error) {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      return;
    }
    if (websocket::is_upgrade(request_) && server_.authorized(request_)) {
      const RequestTarget target = parse_request_target(view(request_.target()));
      const bool foxglove = offers_subprotocol(view(request_[http::field::sec_websocket_protocol]), foxglove::kSubprotocol);
      if (foxglove || target.path == "/ws") {
        stream_.expires_never();
        auto session = std::make_shared<Session>(stream_.release_socket(), server_,
                                                 foxglove ? Session::Kind::foxglove : Session::Kind::feed);
        session->start(std::move(request_));
        return;
      }
    }
    response_ = std::make_shared<http::response<http::string_body>>(server_.respond(request_));
    http::async_write(stream_, *response_, [self = shared_from_this()](beast::error_code write_error, std::size_t) {
      self->on_write(write_error);
    });
  }

  void on_write(beast::error_code error) {
    const bool again = !error && response_->keep_alive();
    response_.reset();
    if (again) {
      read();
    } else {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    }
  }

  beast::tcp_stream stream_;
  DashboardServer::Impl& server_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> request_;
  std::shared_ptr<http::response<http::string_body>> response_;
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
    if (!error) {
      beast::error_code ignored;
      socket.set_option(net::socket_base::send_buffer_size(options_.socket_send_buffer_bytes), ignored);
      socket.set_option(tcp::no_delay(true), ignored);
      std::make_shared<HttpSession>(std::move(socket), *this)->run();
    }
    if (acceptor_.is_open()) accept();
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
      const std::string payload = to_json(sample).dump();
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
  return {{"clients", std::move(list)}, {"daemons", matched_daemons_.load()}};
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

http::response<http::string_body> DashboardServer::Impl::respond(const http::request<http::string_body>& request) {
  const auto reply = [&](http::status status, std::string body, const std::string& type) {
    http::response<http::string_body> response{status, request.version()};
    response.set(http::field::server, "legbench dashboard");
    response.set(http::field::content_type, type);
    response.set(http::field::cache_control, "no-store");
    response.keep_alive(request.keep_alive());
    response.body() = std::move(body);
    response.prepare_payload();
    return response;
  };
  const auto text = [&](http::status status, const std::string& body) {
    return reply(status, body + "\n", "text/plain; charset=utf-8");
  };
  const auto file = [&](const fs::path& path) {
    const std::optional<std::string> body = read_file(path);
    if (!body) return text(http::status::not_found, "not found: " + path.filename().string());
    return reply(http::status::ok, *body, content_type(path));
  };
  const auto api = [&](const json& value) { return reply(http::status::ok, value.dump(), "application/json"); };

  if (!authorized(request)) {
    auto response = text(http::status::unauthorized, "a token is needed: ?token=... or \"Authorization: Bearer ...\"");
    response.set(http::field::www_authenticate, "Bearer");
    return response;
  }
  if (request.method() != http::verb::get) {
    auto response = text(http::status::method_not_allowed, "the dashboard is read-only");
    response.set(http::field::allow, "GET");
    return response;
  }
  const RequestTarget target = parse_request_target(view(request.target()));
  const std::vector<std::string> parts = path_parts(target.path);
  if (target.path == "/" || target.path == "/index.html") return file(options_.web_dir / "index.html");
  if (parts.size() == 2 && parts[0] == "static" && is_run_folder_name(parts[1])) return file(options_.web_dir / parts[1]);
  if (target.path == "/vendor/chart.js") {
    if (!fs::exists(options_.chart_js)) {
      return text(http::status::not_found,
                  options_.chart_js.string() + " is missing: apt-get install libjs-chart.js (./legbench does)");
    }
    return file(options_.chart_js);
  }
  if (target.path == "/api/live") return api({{"runs", live_.summary()}, {"daemons", matched_daemons_.load()}});
  if (target.path == "/api/clients") return api(clients());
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
    return file(options_.runs_dir / parts[1] / parts[2]);
  }
  return text(http::status::not_found, "not found: " + std::string(target.path));
}

// ---- the facade ---------------------------------------------------------------------------------

DashboardServer::DashboardServer(DashboardOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {
  impl_->start();
}
DashboardServer::~DashboardServer() = default;
std::uint16_t DashboardServer::port() const { return impl_->port(); }
void DashboardServer::deliver(telemetry::ReceivedBatch batch) { impl_->deliver(std::move(batch)); }
void DashboardServer::set_matched_daemons(std::size_t daemons) { impl_->set_matched_daemons(daemons); }
void DashboardServer::stop() { impl_->stop(); }

}  // namespace legbench::dashboard
