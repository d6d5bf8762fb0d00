#pragma once
// A TCP client for what an HTTP library will not send: raw bytes (oversized or malformed heads, a
// request trickled a byte at a time, a connection held open without a request), and reading what
// comes back until the server closes. Every wait has a timeout.

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace legbench::test {

class RawConnection {
 public:
  // Connects to 127.0.0.1:port; std::runtime_error when it cannot.
  explicit RawConnection(std::uint16_t port);
  ~RawConnection();
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  // false when the connection is gone (closed or reset by the server).
  bool send(std::string_view bytes);
  // What comes until the server closes (or resets) the connection, or `timeout` passes:
  // closed() tells which.
  std::string read_until_closed(std::chrono::milliseconds timeout);
  // What comes until `bytes` bytes are in or it closes or `timeout` passes.
  std::string read_some(std::size_t bytes, std::chrono::milliseconds timeout);
  bool closed() const { return closed_; }
  void close();

 private:
  int fd_ = -1;
  bool closed_ = false;
};

// The status code of an HTTP response's first line ("HTTP/1.1 431 ..."), 0 when it is not one.
int http_status(std::string_view response);

}  // namespace legbench::test
