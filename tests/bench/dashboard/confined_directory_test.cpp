// ConfinedDirectory and the past runs read through it: no symlink followed below the root, nothing
// but regular files opened, and the listings show only what would be opened (confined_directory.h).

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include <legbench/bench/dashboard/confined_directory.h>
#include <legbench/bench/dashboard/past_runs.h>
#include "tests/support/test_directory.h"

namespace legbench::dashboard {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class ConfinedDirectoryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = dir_.dir() / "runs";
    fs::create_directories(root_ / "run-a");
    write(root_ / "run-a" / "summary.json", R"({"run_id": "a", "scenario": {"name": "s"}})");
    write(root_ / "run-a" / "bus.log", "(0.0) vcan0 701#00\n");
    write(dir_.dir() / "secret.txt", "outside the runs folder\n");
    fs::create_directories(dir_.dir() / "elsewhere");
    write(dir_.dir() / "elsewhere" / "summary.json", R"({"run_id": "elsewhere"})");
  }
  static void write(const fs::path& path, const std::string& text) {
    FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr) << path;
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  ConfinedDirectory root() const {
    auto dir = ConfinedDirectory::open_root(root_);
    EXPECT_TRUE(dir.has_value());
    return std::move(*dir);
  }
  test::TestDirectory dir_{"legbench_confined_"};
  fs::path root_;
};

TEST_F(ConfinedDirectoryTest, OpensRegularFilesOfItsFolders) {
  const auto run = root().open_directory("run-a");
  ASSERT_TRUE(run.has_value());
  const auto text = run->read_file("bus.log", 1000);
  ASSERT_TRUE(text.has_value());
  EXPECT_EQ(*text, "(0.0) vcan0 701#00\n");
  const auto file = run->open_file("bus.log");
  ASSERT_TRUE(file.has_value());
  EXPECT_EQ(file->size_bytes, text->size());
  EXPECT_EQ(run->regular_files(), (std::vector<std::string>{"bus.log", "summary.json"}));
  EXPECT_EQ(root().directories(), (std::vector<std::string>{"run-a"}));
  OpenRefusal refusal{};
  EXPECT_FALSE(run->open_file("none.log", &refusal).has_value());
  EXPECT_EQ(refusal, OpenRefusal::missing);
  EXPECT_FALSE(run->read_file("bus.log", 5).has_value()) << "longer than asked for";
  for (const char* name : {"", ".", "..", "../run-a", "a/b"}) {
    EXPECT_FALSE(root().open_directory(name).has_value()) << name;
    EXPECT_FALSE(run->open_file(name).has_value()) << name;
  }
}

TEST_F(ConfinedDirectoryTest, ASymlinkedFileIsNotOpenedWhereverItPoints) {
  fs::create_symlink("/etc/passwd", root_ / "run-a" / "x.log");
  fs::create_symlink(dir_.dir() / "secret.txt", root_ / "run-a" / "secret.log");
  fs::create_symlink("bus.log", root_ / "run-a" / "inside.log");  // even to a file inside
  const auto run = root().open_directory("run-a");
  ASSERT_TRUE(run.has_value());
  for (const char* name : {"x.log", "secret.log", "inside.log"}) {
    OpenRefusal refusal{};
    EXPECT_FALSE(run->open_file(name, &refusal).has_value()) << name;
    EXPECT_EQ(refusal, OpenRefusal::not_plain) << name;
  }
  EXPECT_EQ(run->regular_files(), (std::vector<std::string>{"bus.log", "summary.json"}));
}

TEST_F(ConfinedDirectoryTest, ASymlinkedFolderIsNotEntered) {
  fs::create_directory_symlink(dir_.dir() / "elsewhere", root_ / "run-link");
  fs::create_directory_symlink(dir_.dir(), root_ / "run-a" / "up");  // an intermediate folder
  OpenRefusal refusal{};
  EXPECT_FALSE(root().open_directory("run-link", &refusal).has_value());
  EXPECT_EQ(refusal, OpenRefusal::not_plain);
  const auto run = root().open_directory("run-a");
  ASSERT_TRUE(run.has_value());
  EXPECT_FALSE(run->open_directory("up").has_value());
  EXPECT_EQ(root().directories(), (std::vector<std::string>{"run-a"}));
  EXPECT_TRUE(run->directories().empty());
}

TEST_F(ConfinedDirectoryTest, FifosDevicesAndFoldersAreNotFiles) {
  ASSERT_EQ(::mkfifo((root_ / "run-a" / "pipe.log").c_str(), 0600), 0);
  fs::create_directories(root_ / "run-a" / "figures");
  const auto run = root().open_directory("run-a");
  ASSERT_TRUE(run.has_value());
  OpenRefusal refusal{};
  // A FIFO with no writer: opening it for reading would block; it is refused without waiting.
  EXPECT_FALSE(run->open_file("pipe.log", &refusal).has_value());
  EXPECT_EQ(refusal, OpenRefusal::not_plain);
  EXPECT_FALSE(run->open_file("figures", &refusal).has_value());
  EXPECT_EQ(refusal, OpenRefusal::not_plain);
  EXPECT_FALSE(run->open_directory("bus.log", &refusal).has_value());
  EXPECT_EQ(refusal, OpenRefusal::not_plain);
  const auto dev = ConfinedDirectory::open_root("/dev");
  ASSERT_TRUE(dev.has_value());
  EXPECT_FALSE(dev->open_file("null").has_value());
  EXPECT_FALSE(dev->open_file("zero").has_value());
  EXPECT_EQ(run->regular_files(), (std::vector<std::string>{"bus.log", "summary.json"}));
}

TEST_F(ConfinedDirectoryTest, TheRootItselfMayBeASymlink) {
  fs::create_directory_symlink(root_, dir_.dir() / "runs-link");
  const auto linked = ConfinedDirectory::open_root(dir_.dir() / "runs-link");
  ASSERT_TRUE(linked.has_value());
  EXPECT_EQ(linked->directories(), (std::vector<std::string>{"run-a"}));
  OpenRefusal refusal{};
  EXPECT_FALSE(ConfinedDirectory::open_root(dir_.dir() / "nothing", &refusal).has_value());
  EXPECT_EQ(refusal, OpenRefusal::missing);
}

TEST_F(ConfinedDirectoryTest, ANameSwappedForASymlinkMeanwhileNeverEscapes) {
  // Another thread swaps x.log, atomically (rename), between a regular file and a symlink to a file
  // outside, while this one reads it: every read is the regular file's text or a refusal.
  write(root_ / "run-a" / "plain.tmp", "inside\n");
  fs::create_symlink(dir_.dir() / "secret.txt", root_ / "run-a" / "link.tmp");
  const fs::path target = root_ / "run-a" / "x.log";
  fs::copy_file(root_ / "run-a" / "plain.tmp", target);
  // A jthread: stopped and joined when the test returns, also from a failed ASSERT.
  std::jthread swapper([&](std::stop_token stop) {
    for (int i = 0; !stop.stop_requested(); ++i) {
      const fs::path from = root_ / "run-a" / (i % 2 ? "plain.tmp" : "link.tmp");
      const fs::path copy = root_ / "run-a" / "next.tmp";
      std::error_code ignored;
      fs::remove(copy, ignored);
      if (i % 2) fs::copy_file(from, copy, ignored);
      else fs::create_symlink(dir_.dir() / "secret.txt", copy, ignored);
      fs::rename(copy, target, ignored);
    }
  });
  const auto run = root().open_directory("run-a");
  ASSERT_TRUE(run.has_value());
  int served = 0, refused = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::optional<std::string> text = run->read_file("x.log", 1000);
    if (!text) {
      ++refused;
      continue;
    }
    ++served;
    ASSERT_NE(*text, "outside the runs folder\n") << "read through the symlink at read " << i;
  }
  swapper.request_stop();
  swapper.join();
  std::printf("[ swapped  ] 20000 reads while the name was swapped: %d served, %d refused\n", served, refused);
}

TEST_F(ConfinedDirectoryTest, PastRunsListAndDescribeOnlyWhatIsServed) {
  // A symlinked run folder, a folder whose summary is a symlink, and a run with symlinked and odd files
  fs::create_directory_symlink(dir_.dir() / "elsewhere", root_ / "run-link");
  fs::create_directories(root_ / "run-b");
  fs::create_symlink(dir_.dir() / "elsewhere" / "summary.json", root_ / "run-b" / "summary.json");
  fs::create_symlink("/etc/passwd", root_ / "run-a" / "x.log");
  fs::create_symlink(dir_.dir() / "secret.txt", root_ / "run-a" / "events.log");
  ASSERT_EQ(::mkfifo((root_ / "run-a" / "pipe.log").c_str(), 0600), 0);

  const json list = list_past_runs(root_);
  ASSERT_EQ(list.size(), 1u) << list.dump();
  EXPECT_EQ(list[0]["folder"], "run-a");
  EXPECT_FALSE(load_past_run(root_, "run-link").has_value());
  const auto run = load_past_run(root_, "run-a");
  ASSERT_TRUE(run.has_value());
  EXPECT_EQ((*run)["files"], json({"bus.log", "summary.json"}));
  EXPECT_TRUE((*run)["events"].empty()) << "a symlinked events.log was read: " << (*run)["events"].dump();
  EXPECT_EQ((*run)["summary"]["run_id"], "a");
}

}  // namespace
}  // namespace legbench::dashboard
