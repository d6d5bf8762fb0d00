// host_bench_name: see bench_name.h.

#include <legbench/bench/engine/bench_name.h>

#include <unistd.h>

namespace legbench::engine {

std::string host_bench_name() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "bench";
  return name;
}

}  // namespace legbench::engine
