#pragma once
// The dashboard's HTTP/1.1 request head parser: bytes in, a request or an error out. A pure function
// (no socket, no state between calls), so that the server calls it on what it has read so far and a
// fuzzer can call it on anything. Beast's parser does the grammar; this adds the limits a server
// answers with their own status instead of dropping the connection:
//   414 URI Too Long                        a request line longer than request_line_bytes
//   431 Request Header Fields Too Large     a head (request line, fields, blank line) over head_bytes
//   400 Bad Request                         anything malformed; an HTTP/1.1 request without one Host
//   505 HTTP Version Not Supported          a well-formed HTTP/d.d other than 1.0 and 1.1
// The head is bounded before it is complete: bytes that already exceed a limit are an error, so a
// server never holds more than head_bytes of a request it has not parsed.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include <boost/beast/http/message.hpp>
#include <boost/beast/http/status.hpp>
#include <boost/beast/http/string_body.hpp>

#include <legbench/bench/dashboard/http_limits.h>

namespace legbench::dashboard {

// Not a whole head yet, and nothing wrong so far: read more.
struct HttpIncomplete {};

struct HttpRequestHead {
  boost::beast::http::request<boost::beast::http::string_body> request;  // the body is empty
  std::size_t head_bytes = 0;  // the bytes of the head; what follows is the body or the next request
  bool has_body = false;       // Content-Length > 0 or chunked
  // The body's length when Content-Length gives it (not chunked): the operator actions' bodies are
  // read only so, and only when they are small (action_requests.h).
  std::optional<std::uint64_t> body_bytes;
};

struct HttpRequestError {
  boost::beast::http::status status;
  std::string reason;  // for the response's text
};

using HttpParse = std::variant<HttpIncomplete, HttpRequestHead, HttpRequestError>;

HttpParse parse_http_request(std::string_view bytes, const HttpLimits& limits = {});

}  // namespace legbench::dashboard
