// The run's recording: every row the loop records reaches samples.csv, in order, also when the ring is
// small and the writer must keep up; events land at once; a full ring counts what it dropped.
#include <legbench/bench/run/run_recorder.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/test_directory.h"

namespace {

using legbench::bench::CycleRecord;
using legbench::bench::RunRecorder;

std::vector<std::string> lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(RunRecorder, EveryRecordedRowIsWrittenInOrder) {
  const legbench::test::TestDirectory dir("legbench_recorder_");
  std::uint64_t accepted = 0;
  {
    RunRecorder recorder(dir.dir(), 64, 7);
    for (std::uint64_t k = 0; k < 5000; ++k) {
      CycleRecord row;
      row.cycle = k;
      row.run_time_s = 0.002 * static_cast<double>(k);
      row.phase = legbench::bench::RunPhase::gait;
      row.actual_rad = {0.1, 0.2, 0.3};
      while (!recorder.record(row)) std::this_thread::yield();  // the test waits; the loop would not
      ++accepted;
    }
    recorder.event(1.5, "fault", "supervisor", "knee following error 0.061 rad exceeds 0.05 rad");
    recorder.finish();
    EXPECT_EQ(recorder.rows_written(), accepted);
  }
  const std::vector<std::string> rows = lines(dir.dir() / "samples.csv");
  ASSERT_EQ(rows.size(), 5001u);
  EXPECT_EQ(rows[0], legbench::bench::samples_csv_header());
  EXPECT_EQ(rows[1].rfind("0,0.000000,gait,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[5000].rfind("4999,9.998000,gait,", 0), 0u) << rows[5000];
  const std::vector<std::string> events = lines(dir.dir() / "events.log");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0], "1.500000 fault supervisor: knee following error 0.061 rad exceeds 0.05 rad");
}

TEST(RunRecorder, AFullRingCountsTheRowsItDropped) {
  const legbench::test::TestDirectory dir("legbench_recorder_");
  RunRecorder recorder(dir.dir(), 4, 1000);
  std::uint64_t refused = 0;
  for (int k = 0; k < 100000; ++k) refused += recorder.record(CycleRecord{}) ? 0 : 1;
  recorder.finish();
  EXPECT_EQ(recorder.lost(), refused);
  EXPECT_EQ(recorder.rows_written() + refused, 100000u);
}

TEST(RunRecorder, LoopEventsReachTheLogAndTheCallbackOnTheWriterThread) {
  const legbench::test::TestDirectory dir("legbench_recorder_");
  std::vector<std::string> seen;
  {
    RunRecorder recorder(dir.dir(), 64, 10, [&](const legbench::telemetry::EventSample& e) { seen.emplace_back(e.text.view()); });
    legbench::telemetry::EventSample e;
    e.run_time_ns = 2'500'000'000;
    e.severity = legbench::telemetry::Severity::fault;
    e.source = "drive.knee";
    e.code = 0x8611;
    e.text = "EMCY 8611h following error";
    EXPECT_TRUE(recorder.record_event(e));
    recorder.finish();
  }
  ASSERT_EQ(seen.size(), 1u);
  EXPECT_EQ(seen[0], "EMCY 8611h following error");
  const std::vector<std::string> events = lines(dir.dir() / "events.log");
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0], "2.500000 fault drive.knee: EMCY 8611h following error");
}

TEST(RunRecorder, AFolderThatCannotBeWrittenIsAnError) {
  EXPECT_THROW(RunRecorder("/nonexistent/legbench/run"), std::runtime_error);
}

}  // namespace
