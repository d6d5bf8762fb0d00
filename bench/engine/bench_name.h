#pragma once
// The bench's name when its configuration gives none: the host's name.

#include <string>

namespace legbench::engine {

std::string host_bench_name();

}  // namespace legbench::engine
