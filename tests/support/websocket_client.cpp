// WebSocketClient, http_get and http_post over Boost.Beast: see websocket_client.h.

#include "tests/support/websocket_client.h"

#include <stdexcept>
#include <utility>  // before Boost.Asio: its awaitable.hpp uses std::exchange

#include <boost/asio.hpp>
#include <boost/beast.hpp>

namespace legbench::test {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;

namespace {

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

}  // namespace

namespace {

template <class Request>
HttpReply exchange(const std::string& host, std::uint16_t port, Request& request,
                   const std::vector<std::pair<std::string, std::string>>& headers) {
  net::io_context io;
  beast::tcp_stream stream(io);
  stream.expires_after(std::chrono::seconds(30));
  stream.connect(tcp::endpoint(net::ip::make_address(host), port));
  request.set(http::field::host, host + ":" + std::to_string(port));
  for (const auto& [name, value] : headers) request.set(name, value);
  request.prepare_payload();
  http::write(stream, request);
  beast::flat_buffer buffer;
  http::response<http::string_body> response;
  http::read(stream, buffer, response);
  HttpReply reply;
  reply.status = static_cast<int>(response.result_int());
  reply.body = response.body();
  for (const auto& field : response) {
    reply.headers[lower(std::string(field.name_string()))] = std::string(field.value());
  }
  beast::error_code ignored;
  stream.socket().shutdown(tcp::socket::shutdown_both, ignored);
  return reply;
}

}  // namespace

HttpReply http_get(const std::string& host, std::uint16_t port, const std::string& target,
                   const std::vector<std::pair<std::string, std::string>>& headers) {
  http::request<http::empty_body> request{http::verb::get, target, 11};
  return exchange(host, port, request, headers);
}

HttpReply http_post(const std::string& host, std::uint16_t port, const std::string& target, const std::string& body,
                    const std::vector<std::pair<std::string, std::string>>& headers) {
  http::request<http::string_body> request{http::verb::post, target, 11};
  request.body() = body;
  return exchange(host, port, request, headers);
}

struct WebSocketClient::Impl {
  net::io_context io;
  websocket::stream<beast::tcp_stream> ws{io};
  beast::flat_buffer buffer;
  std::deque<WebSocketMessage> inbox;
  bool closed = false;

  void read_next() {
    ws.async_read(buffer, [this](beast::error_code error, std::size_t) {
      if (error) {
        closed = true;
        return;
      }
      inbox.push_back({beast::buffers_to_string(buffer.data()), ws.got_binary()});
      buffer.consume(buffer.size());
      read_next();
    });
  }
};

WebSocketClient::WebSocketClient(const WebSocketOptions& options) : impl_(std::make_unique<Impl>()) {
  tcp::socket& socket = beast::get_lowest_layer(impl_->ws).socket();
  socket.open(tcp::v4());
  if (options.receive_buffer_bytes > 0) socket.set_option(net::socket_base::receive_buffer_size(options.receive_buffer_bytes));
  beast::get_lowest_layer(impl_->ws).expires_after(std::chrono::seconds(30));
  beast::get_lowest_layer(impl_->ws).connect(tcp::endpoint(net::ip::make_address(options.host), options.port));
  impl_->ws.set_option(websocket::stream_base::decorator([options](websocket::request_type& request) {
    if (!options.subprotocol.empty()) request.set(http::field::sec_websocket_protocol, options.subprotocol);
    for (const auto& [name, value] : options.headers) request.set(name, value);
  }));
  websocket::response_type response;
  beast::error_code error;
  impl_->ws.handshake(response, options.host + ":" + std::to_string(options.port), options.target, error);
  if (error) {
    throw std::runtime_error("WebSocket handshake with " + options.target + " refused: HTTP " +
                             std::to_string(response.result_int()) + " (" + error.message() + ")");
  }
  beast::get_lowest_layer(impl_->ws).expires_never();
  subprotocol_ = std::string(response[http::field::sec_websocket_protocol]);
  impl_->read_next();
}

WebSocketClient::~WebSocketClient() {
  beast::error_code ignored;
  beast::get_lowest_layer(impl_->ws).socket().shutdown(tcp::socket::shutdown_both, ignored);
  beast::get_lowest_layer(impl_->ws).socket().close(ignored);
}

std::optional<WebSocketMessage> WebSocketClient::read(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  impl_->io.restart();
  impl_->io.poll();  // what has arrived already, even with a zero timeout
  while (impl_->inbox.empty() && !impl_->closed) {
    const auto left = deadline - std::chrono::steady_clock::now();
    if (left <= std::chrono::steady_clock::duration::zero()) break;
    impl_->io.restart();
    impl_->io.run_one_for(left);
  }
  if (impl_->inbox.empty()) return std::nullopt;
  WebSocketMessage message = std::move(impl_->inbox.front());
  impl_->inbox.pop_front();
  return message;
}

void WebSocketClient::send_text(const std::string& text) {
  bool done = false;
  beast::error_code result;
  impl_->ws.text(true);
  impl_->ws.async_write(net::buffer(text), [&](beast::error_code error, std::size_t) {
    result = error;
    done = true;
  });
  // Runs the io_context until the write completes; a read that completes meanwhile is kept.
  while (!done) {
    impl_->io.restart();
    impl_->io.run_one_for(std::chrono::seconds(10));
  }
  if (result) throw std::runtime_error("WebSocket write: " + result.message());
}

bool WebSocketClient::closed() const { return impl_->closed && impl_->inbox.empty(); }

int WebSocketClient::close_code() const { return static_cast<int>(impl_->ws.reason().code); }

}  // namespace legbench::test
