// The dashboard's HTTP requests (bench/dashboard/dashboard_server.cpp): any bytes through the request
// parser the server reads with (Beast's, default limits), and every request that parses through what
// the server takes from it (bench/dashboard/request_target.h): the target's path and query, the path's
// parts, the offered subprotocols, the token comparison. Small on purpose, so that it can follow the
// server's own request handling once that is a function of its own.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "bench/dashboard/request_target.h"

namespace http = boost::beast::http;
namespace dash = legbench::dashboard;

namespace {

std::string_view view(boost::beast::string_view s) { return {s.data(), s.size()}; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  http::request_parser<http::string_body> parser;
  parser.eager(true);
  boost::beast::error_code error;
  std::size_t offset = 0;
  while (offset < size && !parser.is_done()) {
    const std::size_t used = parser.put(boost::asio::buffer(data + offset, size - offset), error);
    if (error == http::error::need_more) break;
    if (error) return 0;
    if (used == 0) break;
    offset += used;
  }
  if (!parser.is_header_done()) return 0;
  const http::request<http::string_body>& request = parser.get();

  const dash::RequestTarget target = dash::parse_request_target(view(request.target()));
  if (target.path.size() > request.target().size()) std::abort();
  for (const std::string& part : dash::path_parts(target.path)) {
    if (part.empty() || part.find('/') != std::string::npos) std::abort();
  }
  (void)boost::beast::websocket::is_upgrade(request);
  const std::string_view protocols = view(request[http::field::sec_websocket_protocol]);
  (void)dash::offers_subprotocol(protocols, "foxglove.websocket.v1");
  const std::string_view token = target.query.contains("token") ? std::string_view(target.query.at("token")) : "";
  if (dash::equal_in_constant_time(token, view(request[http::field::authorization])) !=
      (token == view(request[http::field::authorization]))) {
    std::abort();
  }
  return 0;
}
