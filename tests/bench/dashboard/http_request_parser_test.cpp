// parse_http_request: bytes in, a request head or the status to answer out (http_request_parser.h).

#include <gtest/gtest.h>

#include <string>
#include <variant>

#include <legbench/bench/dashboard/http_request_parser.h>

namespace legbench::dashboard {
namespace {

namespace http = boost::beast::http;
using namespace std::string_literals;

const std::string kGet = "GET /api/runs?token=t HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nAccept: */*\r\n\r\n";

http::status status_of(const HttpParse& parse) {
  const auto* error = std::get_if<HttpRequestError>(&parse);
  return error ? error->status : http::status::unknown;
}

TEST(HttpRequestParser, AWholeHeadIsARequestAndWhatFollowsIsLeft) {
  const HttpParse parse = parse_http_request(kGet + "GET / HTTP/1.1\r\n");  // a pipelined next request begins
  const auto* head = std::get_if<HttpRequestHead>(&parse);
  ASSERT_NE(head, nullptr) << static_cast<int>(status_of(parse));
  EXPECT_EQ(head->request.method(), http::verb::get);
  EXPECT_EQ(head->request.target(), "/api/runs?token=t");
  EXPECT_EQ(head->request.version(), 11u);
  EXPECT_EQ(head->request[http::field::host], "127.0.0.1:8080");
  EXPECT_EQ(head->head_bytes, kGet.size());
  EXPECT_FALSE(head->has_body);
}

TEST(HttpRequestParser, EveryPrefixOfAHeadIsIncomplete) {
  for (std::size_t n = 0; n < kGet.size(); ++n) {
    EXPECT_TRUE(std::holds_alternative<HttpIncomplete>(parse_http_request(kGet.substr(0, n)))) << n << " bytes";
  }
}

TEST(HttpRequestParser, ALongRequestLineIs414EvenBeforeItEnds) {
  const HttpLimits limits{.request_line_bytes = 100, .head_bytes = 1000};
  const std::string long_target = "GET /" + std::string(200, 'a');
  EXPECT_EQ(status_of(parse_http_request(long_target, limits)), http::status::uri_too_long);
  EXPECT_EQ(status_of(parse_http_request(long_target + " HTTP/1.1\r\nHost: h\r\n\r\n", limits)),
            http::status::uri_too_long);
  // At the limit it is a request.
  const std::string at_limit = "GET /" + std::string(100 - 14, 'a') + " HTTP/1.1";
  ASSERT_EQ(at_limit.size(), 100u);
  EXPECT_TRUE(std::holds_alternative<HttpRequestHead>(parse_http_request(at_limit + "\r\nHost: h\r\n\r\n", limits)));
}

TEST(HttpRequestParser, ALongHeadIs431EvenBeforeItEnds) {
  const HttpLimits limits{.request_line_bytes = 100, .head_bytes = 1000};
  const std::string start = "GET / HTTP/1.1\r\nHost: h\r\nCookie: " + std::string(2000, 'c');
  EXPECT_EQ(status_of(parse_http_request(start, limits)), http::status::request_header_fields_too_large);
  EXPECT_EQ(status_of(parse_http_request(start + "\r\n\r\n", limits)), http::status::request_header_fields_too_large);
  // Many short fields count as much as a long one.
  std::string many = "GET / HTTP/1.1\r\nHost: h\r\n";
  for (int i = 0; i < 200; ++i) many += "X-" + std::to_string(i) + ": v\r\n";
  EXPECT_EQ(status_of(parse_http_request(many + "\r\n", limits)), http::status::request_header_fields_too_large);
  EXPECT_TRUE(std::holds_alternative<HttpRequestHead>(parse_http_request(many + "\r\n")));  // the default limits
}

TEST(HttpRequestParser, MalformedRequestsAre400) {
  for (const std::string& bad : {
           std::string("GARBAGE\r\n\r\n"),
           std::string("GET / HTTP/1.1\r\nHost: h\r\nNo colon here\r\n\r\n"),
           std::string("GET / HTTP/1.1\r\nHost: h\r\nBad\x01Name: v\r\n\r\n"),
           std::string("GET /a b HTTP/1.1\r\nHost: h\r\n\r\n"),
           std::string("GET / HTTP/1.1\r\n\r\n"),                    // HTTP/1.1 without Host
           std::string("GET / HTTP/1.1\r\nHost: a\r\nHost: b\r\n\r\n"),  // two
           std::string("GET / HTTP/1.1\r\nHost: h\r\nContent-Length: x\r\n\r\n"),
           "\x16\x03\x01\x02\x00\x01\x00\x01\xfc\x03\x03\r\n\r\n"s,  // a TLS hello
       }) {
    EXPECT_EQ(status_of(parse_http_request(bad)), http::status::bad_request) << bad;
  }
  EXPECT_EQ(status_of(parse_http_request("GET / HTTP/2.0\r\nHost: h\r\n\r\n")), http::status::http_version_not_supported);
  // HTTP/1.0 needs no Host.
  EXPECT_TRUE(std::holds_alternative<HttpRequestHead>(parse_http_request("GET / HTTP/1.0\r\n\r\n")));
}

TEST(HttpRequestParser, ABodyIsNoticedNotRead) {
  const HttpParse with_length = parse_http_request("POST / HTTP/1.1\r\nHost: h\r\nContent-Length: 5\r\n\r\nhello");
  ASSERT_TRUE(std::holds_alternative<HttpRequestHead>(with_length));
  EXPECT_TRUE(std::get<HttpRequestHead>(with_length).has_body);
  EXPECT_TRUE(std::get<HttpRequestHead>(with_length).request.body().empty());
  EXPECT_EQ(std::get<HttpRequestHead>(with_length).body_bytes, 5u);
  const HttpParse chunked = parse_http_request("POST / HTTP/1.1\r\nHost: h\r\nTransfer-Encoding: chunked\r\n\r\n");
  ASSERT_TRUE(std::holds_alternative<HttpRequestHead>(chunked));
  EXPECT_TRUE(std::get<HttpRequestHead>(chunked).has_body);
  EXPECT_FALSE(std::get<HttpRequestHead>(chunked).body_bytes.has_value());  // never read: no length
  const HttpParse empty = parse_http_request("GET / HTTP/1.1\r\nHost: h\r\nContent-Length: 0\r\n\r\n");
  ASSERT_TRUE(std::holds_alternative<HttpRequestHead>(empty));
  EXPECT_FALSE(std::get<HttpRequestHead>(empty).has_body);
}

}  // namespace
}  // namespace legbench::dashboard
