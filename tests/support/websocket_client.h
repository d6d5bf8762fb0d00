#pragma once
// A WebSocket and HTTP client for tests (Boost.Beast), on its own io_context: the dashboard's feed,
// its Foxglove endpoint, and Chromium's DevTools protocol are all spoken through it. One read is
// always pending; read() runs the io_context until a message is in or the timeout passes, so a test
// that does not call read() is a client that has stopped reading (the stalled client of the load test).

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace legbench::test {

struct HttpReply {
  int status = 0;
  std::string body;
  std::map<std::string, std::string> headers;  // lower-case names
};

// GET http://host:port/target with the extra headers; std::runtime_error when it cannot connect.
HttpReply http_get(const std::string& host, std::uint16_t port, const std::string& target,
                   const std::vector<std::pair<std::string, std::string>>& headers = {});

// POST http://host:port/target with `body` and the extra headers (Content-Length set from the body).
HttpReply http_post(const std::string& host, std::uint16_t port, const std::string& target, const std::string& body,
                    const std::vector<std::pair<std::string, std::string>>& headers = {});

struct WebSocketMessage {
  std::string data;
  bool binary = false;
};

struct WebSocketOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  std::string target = "/";
  std::string subprotocol;  // offered in Sec-WebSocket-Protocol when not empty
  std::vector<std::pair<std::string, std::string>> headers;
  int receive_buffer_bytes = 0;  // SO_RCVBUF before connecting (0: the kernel's default)
};

class WebSocketClient {
 public:
  // Connects and shakes hands; std::runtime_error with the reason (the HTTP status of a refusal).
  explicit WebSocketClient(const WebSocketOptions& options);
  ~WebSocketClient();
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  // The subprotocol the server chose ("" for none).
  const std::string& subprotocol() const { return subprotocol_; }
  // The next message, or nullopt after `timeout` (or when the connection has closed: closed()).
  std::optional<WebSocketMessage> read(std::chrono::milliseconds timeout);
  void send_text(const std::string& text);
  bool closed() const;
  // The code of the close frame the server sent (1000 normal, 1009 too big, ...), 0 for none yet.
  int close_code() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string subprotocol_;
};

}  // namespace legbench::test
