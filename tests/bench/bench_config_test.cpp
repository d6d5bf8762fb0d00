// The bench configuration: defaults that run the embedded emulator, the example file, and every class
// of bad input with its FILE:LINE:COL.
#include "bench/config/bench_config.h"

#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "bench/config/config_error.h"
#include "tests/support/test_directory.h"

namespace {

using legbench::config::BenchConfig;
using legbench::config::ConfigError;
using legbench::config::load_bench_config;

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kSource = LEGBENCH_SOURCE_DIR;

std::string load_error(const std::string& path) {
  try {
    (void)load_bench_config(path);
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

TEST(BenchConfig, DefaultsRunTheEmbeddedEmulator) {
  const BenchConfig config = legbench::config::default_bench_config();
  EXPECT_TRUE(config.embedded());
  EXPECT_EQ(config.sync_period_ms, 2);
  EXPECT_EQ(config.nodes[0], 1);
  EXPECT_EQ(config.nodes[2], 3);
  EXPECT_EQ(config.hip_node, 4);
  EXPECT_NEAR(config.limits.following_error_stop_rad, 3 * kDeg, 1e-15);
  EXPECT_GT(config.drives[0].encoder.counts_per_turn, 0);
}

TEST(BenchConfig, TheExampleFileLoads) {
  const BenchConfig config = load_bench_config(kSource + "/bench/config/bench.example.yaml");
  EXPECT_EQ(config.bench, "lab-bench-1");
  EXPECT_EQ(config.bus, "socketcan:can0");
  EXPECT_FALSE(config.embedded());
  EXPECT_EQ(config.realtime.cpu, 1);
  EXPECT_NEAR(config.limits.ramp_speed_radps, 30 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(config.lead_in_s, 0.5);
}

TEST(BenchConfig, ErrorsNameFileLineAndKey) {
  const legbench::test::TestDirectory dir("legbench_bench_config_");
  const auto write = [&](const std::string& name, const std::string& text) { return dir.write(name, text); };
  const std::string a = write("a.yaml", "bus: can0\n");
  EXPECT_EQ(load_error(a), a + ":1:6: bus: must be 'embedded', socketcan:IFACE or virtual:PATH (got 'can0')");
  const std::string b = write("b.yaml", "nodes: {knee: 1, ankle_pf: 1, ankle_ie: 3}\n");
  EXPECT_EQ(load_error(b), b + ":1:8: nodes: node-ids must be distinct (knee 1, ankle_pf 1, ankle_ie 3, hip 4)");
  const std::string c = write("c.yaml", "nodes: {knee: 1, ankle_pf: 2, ankle_ie: 128}\n");
  EXPECT_EQ(load_error(c), c + ":1:41: nodes.ankle_ie: must be an integer from 1 to 127 (got 128)");
  const std::string d = write("d.yaml", "limits:\n  ramp_speed_deg_per_sec: 30\n");
  EXPECT_EQ(load_error(d),
            d + ":2:3: limits.ramp_speed_deg_per_sec: unknown key 'ramp_speed_deg_per_sec' (did you mean "
                "'ramp_speed_deg_per_s'?)");
  const std::string e = write("e.yaml", "sync_period_ms: 0\n");
  EXPECT_EQ(load_error(e), e + ":1:17: sync_period_ms: must be an integer from 1 to 10 (got 0)");
  const std::string f = write("f.yaml", "drives: missing.yaml\n");
  EXPECT_NE(load_error(f).find("missing.yaml: cannot open"), std::string::npos) << load_error(f);
  EXPECT_NE(load_error(dir.path("nope.yaml")).find("cannot open"), std::string::npos);
}

}  // namespace
