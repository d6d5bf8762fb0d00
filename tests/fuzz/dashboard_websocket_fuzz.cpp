// The dashboard's WebSocket side (bench/dashboard/dashboard_server.cpp): after the handshake, any bytes
// from a client through the WebSocket stream the server reads with (Beast's frame decoding: masking,
// fragments, control frames, default limits), and every text message through what the server does with
// it (bench/dashboard/foxglove_protocol.h: parse_client_message, the client's Subscriptions). The socket
// is Beast's in-memory test stream, so no network and nothing left behind between inputs.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include <boost/asio/io_context.hpp>
#include <boost/beast/_experimental/test/stream.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>

#include <legbench/bench/dashboard/foxglove_protocol.h>

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace foxglove = legbench::dashboard::foxglove;

namespace {

// What Foxglove Studio sends to open the connection (the key is RFC 6455's example).
constexpr std::string_view kHandshake =
    "GET / HTTP/1.1\r\n"
    "Host: localhost\r\n"
    "Upgrade: websocket\r\n"
    "Connection: Upgrade\r\n"
    "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
    "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n"
    "Sec-WebSocket-Version: 13\r\n"
    "\r\n";

void handle(foxglove::Subscriptions& subscriptions, const std::string& text) {
  const foxglove::ClientMessage message = foxglove::parse_client_message(text);
  if (const auto* subscribe = std::get_if<foxglove::Subscribe>(&message)) {
    for (const std::string& warning : subscriptions.apply(*subscribe)) (void)foxglove::status(1, warning);
  } else if (const auto* unsubscribe = std::get_if<foxglove::Unsubscribe>(&message)) {
    subscriptions.apply(*unsubscribe);
  } else if (const auto* unsupported = std::get_if<foxglove::Unsupported>(&message)) {
    (void)foxglove::status(1, unsupported->op);
  } else if (const auto* malformed = std::get_if<foxglove::Malformed>(&message)) {
    (void)foxglove::status(2, malformed->reason);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  boost::asio::io_context context;
  beast::test::stream client_end(context);
  websocket::stream<beast::test::stream> server(context);
  server.next_layer().connect(client_end);
  server.next_layer().append(beast::string_view(kHandshake.data(), kHandshake.size()));
  server.next_layer().append(beast::string_view(reinterpret_cast<const char*>(data), size));
  beast::error_code error;
  server.accept(error);
  if (error) return 0;
  client_end.close();  // the server reads what the client sent, then the end of the stream

  foxglove::Subscriptions subscriptions;
  beast::flat_buffer buffer;
  while (true) {
    server.read(buffer, error);
    if (error) break;
    if (server.got_text()) handle(subscriptions, beast::buffers_to_string(buffer.data()));
    buffer.consume(buffer.size());
  }
  return 0;
}
