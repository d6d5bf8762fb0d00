// The request head parser: see http_request_parser.h.

#include <legbench/bench/dashboard/http_request_parser.h>

#include <algorithm>

#include <boost/asio/buffer.hpp>
#include <boost/beast/http/error.hpp>
#include <boost/beast/http/parser.hpp>

namespace legbench::dashboard {

namespace http = boost::beast::http;

namespace {

HttpRequestError error(http::status status, std::string reason) { return {status, std::move(reason)}; }

HttpRequestError head_too_large(const HttpLimits& limits) {
  return error(http::status::request_header_fields_too_large,
               "the request head is longer than " + std::to_string(limits.head_bytes) + " bytes");
}

// A request line of three parts that ends in a well-formed "HTTP/d.d" that Beast does not take (HTTP/2.0, ...).
bool names_a_version(std::string_view line) {
  const std::size_t space = line.rfind(' ');
  if (space == std::string_view::npos || std::count(line.begin(), line.end(), ' ') != 2) return false;
  const std::string_view version = line.substr(space + 1);
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  return version.size() == 8 && version.starts_with("HTTP/") && digit(version[5]) && version[6] == '.' &&
         digit(version[7]);
}

}  // namespace

HttpParse parse_http_request(std::string_view bytes, const HttpLimits& limits) {
  // The request line first, so that a long target is told apart from long fields.
  const std::size_t eol = bytes.find('\n');
  const std::size_t line_bytes = eol == std::string_view::npos ? bytes.size()
                                                               : eol - (eol > 0 && bytes[eol - 1] == '\r' ? 1 : 0);
  if (line_bytes > limits.request_line_bytes) {
    return error(http::status::uri_too_long,
                 "the request line is longer than " + std::to_string(limits.request_line_bytes) + " bytes");
  }

  http::request_parser<http::string_body> parser;
  parser.header_limit(static_cast<std::uint32_t>(limits.head_bytes));
  parser.eager(false);  // the head only: put() stops where the body (or the next request) begins
  boost::beast::error_code ec;
  const std::size_t used = parser.put(boost::asio::buffer(bytes.data(), bytes.size()), ec);
  if (ec == http::error::need_more) {
    if (bytes.size() >= limits.head_bytes) {  // Beast's own check, for any size it was given
      return head_too_large(limits);
    }
    return HttpIncomplete{};
  }
  if (ec == http::error::header_limit) {
    return head_too_large(limits);
  }
  if (ec == http::error::bad_version && names_a_version(bytes.substr(0, line_bytes))) {
    return error(http::status::http_version_not_supported, "not HTTP/1.0 or 1.1");
  }
  if (ec) return error(http::status::bad_request, "malformed request: " + ec.message());
  if (!parser.is_header_done()) return HttpIncomplete{};
  if (used > limits.head_bytes) {
    return head_too_large(limits);
  }

  HttpRequestHead head;
  head.head_bytes = used;
  head.has_body = !parser.is_done();
  // Beast has checked Content-Length (one value, a number): a body of known length, or chunked.
  if (head.has_body && !parser.chunked() && parser.content_length()) head.body_bytes = *parser.content_length();
  head.request = parser.release();
  const unsigned version = head.request.version();
  if (version != 10 && version != 11) return error(http::status::http_version_not_supported, "not HTTP/1.0 or 1.1");
  const auto hosts = head.request.equal_range(http::field::host);
  const auto host_count = std::distance(hosts.first, hosts.second);
  if (version == 11 && host_count != 1) return error(http::status::bad_request, "an HTTP/1.1 request needs one Host");
  if (host_count > 1) return error(http::status::bad_request, "more than one Host");
  return head;
}

}  // namespace legbench::dashboard
