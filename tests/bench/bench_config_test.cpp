// The bench configuration: defaults that run the embedded emulator, the example file, and every class
// of bad input with its FILE:LINE:COL.
#include <legbench/bench/config/bench_config.h>

#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include <legbench/bench/config/config_error.h>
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

// nodes: a joint's drive profile, identity and encoder (bench/run/drive_profile.h).
TEST(BenchConfig, ANodeMayGiveItsDriveProfileIdentityAndAbsoluteEncoder) {
  const legbench::test::TestDirectory dir("legbench_bench_config_profile_");
  const std::string good = dir.write(
      "good.yaml",
      "nodes:\n  knee: {id: 5, profile: cia402, vendor_id: 0x1234}\n  ankle_pf: 6\n"
      "  ankle_ie: {id: 7, product_code: 0x65500000, absolute_encoder: true, home_offset_counts: -30000}\n");
  const BenchConfig config = load_bench_config(good);
  using legbench::config::DriveProfileKind;
  EXPECT_EQ(config.nodes[0], 5);
  EXPECT_EQ(config.node_settings[0].profile, DriveProfileKind::cia402);
  EXPECT_EQ(config.node_settings[0].vendor_id, 0x1234u);
  EXPECT_EQ(config.node_settings[1].profile, DriveProfileKind::epos4);
  EXPECT_EQ(config.node_settings[1].vendor_id, legbench::config::kMaxonVendorId);
  EXPECT_FALSE(config.node_settings[1].product_code.has_value());
  EXPECT_EQ(config.node_settings[2].product_code, 0x65500000u);
  EXPECT_TRUE(config.node_settings[2].absolute_encoder);
  EXPECT_EQ(config.node_settings[2].home_offset_counts, -30000);
  // A cia402 drive's vendor is not checked unless the file says so.
  const std::string any = dir.write("any.yaml", "nodes: {knee: {id: 1, profile: cia402}, ankle_pf: 2, ankle_ie: 3}\n");
  EXPECT_FALSE(load_bench_config(any).node_settings[0].vendor_id.has_value());

  const auto error = [&](const std::string& name, const std::string& nodes) {
    return load_error(dir.write(name, "nodes:\n  knee: 1\n  ankle_pf: 2\n  ankle_ie: " + nodes + "\n"));
  };
  const std::string path = (dir.dir() / "p.yaml").string();
  EXPECT_EQ(error("p.yaml", "{id: 3, profile: epos5}"),
            path + ":4:30: nodes.ankle_ie.profile: must be epos4 or cia402 (got 'epos5'; docs/drive-profiles.md)");
  EXPECT_EQ(error("q.yaml", "{id: 3, profil: epos4}"),
            (dir.dir() / "q.yaml").string() + ":4:21: nodes.ankle_ie.profil: unknown key 'profil' (did you mean 'profile'?)");
  EXPECT_EQ(error("r.yaml", "{id: 3, vendor_id: 0xFFFFFFFFF}"),
            (dir.dir() / "r.yaml").string() +
                ":4:32: nodes.ankle_ie.vendor_id: must be a 32-bit unsigned integer, e.g. 0x000000FB (got '0xFFFFFFFFF')");
  EXPECT_EQ(error("s.yaml", "{id: 3, home_offset_counts: 5}"),
            (dir.dir() / "s.yaml").string() +
                ":4:41: nodes.ankle_ie.home_offset_counts: applies to an absolute encoder only: set absolute_encoder: "
                "true, or remove it (an incremental encoder is homed at the start pose of every run)");
  EXPECT_NE(error("t.yaml", "{id: 3, absolute_encoder: true}").find(":4:13: nodes.ankle_ie.home_offset_counts: missing required key"),
            std::string::npos)
      << error("t.yaml", "{id: 3, absolute_encoder: true}");
  EXPECT_EQ(error("u.yaml", "{profile: cia402}").rfind((dir.dir() / "u.yaml").string() + ":4:13: nodes.ankle_ie.id: missing", 0), 0u)
      << error("u.yaml", "{profile: cia402}");
  EXPECT_EQ(error("v.yaml", "{id: 3, absolute_encoder: true, home_offset_counts: 3000000000}"),
            (dir.dir() / "v.yaml").string() +
                ":4:65: nodes.ankle_ie.home_offset_counts: must fit 6064h (a 32-bit signed count; got 3000000000)");
}

}  // namespace
