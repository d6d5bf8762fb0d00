// The dashboard's HTTP requests: any bytes through the server's own request-head parser
// (bench/dashboard/http_request_parser.h: limits answered with 414/431/400/505), and every head that
// parses through what the server takes from it (bench/dashboard/request_target.h): the target's path
// and query, the path's parts, the offered subprotocols, the token comparison; and what follows the head
// through the operator actions' body parsers (bench/dashboard/action_requests.h): whatever they take
// is within their bounds, and a scenario is never a path.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <variant>

#include <boost/beast/http.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include <legbench/bench/dashboard/action_requests.h>
#include <legbench/bench/dashboard/http_request_parser.h>
#include <legbench/bench/dashboard/request_target.h>

namespace http = boost::beast::http;
namespace dash = legbench::dashboard;

namespace {

std::string_view view(boost::beast::string_view s) { return {s.data(), s.size()}; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const dash::HttpLimits limits;
  const dash::HttpParse parsed = dash::parse_http_request(bytes, limits);
  if (const auto* error = std::get_if<dash::HttpRequestError>(&parsed)) {
    const auto status = static_cast<unsigned>(error->status);
    if (status != 400 && status != 414 && status != 431 && status != 505) std::abort();
    return 0;
  }
  const auto* head = std::get_if<dash::HttpRequestHead>(&parsed);
  if (head == nullptr) {
    // Incomplete is only allowed while the bytes are within the head's limit.
    if (size > limits.head_bytes) std::abort();
    return 0;
  }
  if (head->head_bytes > size || head->head_bytes > limits.head_bytes) std::abort();
  const http::request<http::string_body>& request = head->request;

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

  const std::string_view body = bytes.substr(head->head_bytes);
  const auto run_form = dash::parse_run_form(body);
  if (const auto* run = std::get_if<dash::RunForm>(&run_form)) {
    if (!dash::is_scenario_name(run->scenario) || run->scenario.find('/') != std::string::npos ||
        run->cycles > dash::kMaxRunCycles || body.size() > dash::kMaxActionBodyBytes) {
      std::abort();
    }
  }
  if (const auto parsed_id = dash::parse_request_id_form(body); std::holds_alternative<dash::RequestIdForm>(parsed_id)) {
    const std::string& id = std::get<dash::RequestIdForm>(parsed_id).request_id;
    if (id.empty() || id.size() > 200) std::abort();
  }
  return 0;
}
