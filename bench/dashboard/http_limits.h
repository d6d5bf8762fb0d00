#pragma once
// The sizes of a request head the dashboard reads before it answers 414 or 431
// (http_request_parser.h); a header of its own so that the server's options need no Beast.

#include <cstddef>

namespace legbench::dashboard {

struct HttpLimits {
  std::size_t request_line_bytes = 4 * 1024;  // the dashboard's targets are short; a token fits
  std::size_t head_bytes = 16 * 1024;         // room for a browser's cookies for localhost
};

}  // namespace legbench::dashboard
