// SamplesTable reads a samples.csv back by column: numbers and the phase, a run cut off mid-line keeps
// its whole rows, and a malformed row is an error naming the file, the line and the column.

#include <legbench/bench/report/samples_table.h>

#include <fstream>

#include <gtest/gtest.h>

#include <legbench/bench/config/config_error.h>
#include "tests/support/test_directory.h"

namespace legbench::bench {
namespace {

TEST(SamplesTable, ReadsColumnsAndPhasesAndKeepsTheRowsBeforeACutOffLine) {
  const test::TestDirectory dir("legbench_samples_");
  const auto path = dir.dir() / "samples.csv";
  std::ofstream(path) << "cycle,phase,knee_actual_rad\n0,ramp,0.5\n1,gait,-1.25e-3\n2,ga";
  const SamplesTable t = SamplesTable::read_csv(path);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.phases()[1], "gait");
  EXPECT_DOUBLE_EQ(t.column("knee_actual_rad")[1], -1.25e-3);
  EXPECT_TRUE(t.has("cycle"));
  EXPECT_FALSE(t.has("ankle_pf_actual_rad"));
  EXPECT_THROW((void)t.column("ankle_pf_actual_rad"), std::out_of_range);
}

TEST(SamplesTable, AMalformedRowNamesFileLineAndColumn) {
  const test::TestDirectory dir("legbench_samples_");
  const auto path = dir.dir() / "samples.csv";
  std::ofstream(path) << "cycle,phase,knee_actual_rad\n0,ramp,0.5\n1,gait,zero\n2,gait,0.1\n";
  try {
    (void)SamplesTable::read_csv(path);
    FAIL() << "no error";
  } catch (const config::ConfigError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("samples.csv:3: knee_actual_rad: not a number: 'zero'"), std::string::npos) << what;
  }
  EXPECT_THROW((void)SamplesTable::read_csv(dir.dir() / "none.csv"), config::ConfigError);
}

}  // namespace
}  // namespace legbench::bench
