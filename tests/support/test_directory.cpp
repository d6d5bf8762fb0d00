#include "tests/support/test_directory.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

namespace legbench::test {

namespace {

namespace fs = std::filesystem;

// A test name as one path component (parameterized names hold '/').
std::string sanitized(std::string name) {
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  return name;
}

}  // namespace

TestDirectory::TestDirectory(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = info != nullptr ? sanitized(info->name()) : std::string("outside_a_test");
  dir_ = fs::temp_directory_path() / (prefix + test + "_" + std::to_string(::getpid()));
  fs::remove_all(dir_);
  fs::create_directories(dir_);
}

TestDirectory::~TestDirectory() {
  std::error_code ec;
  fs::remove_all(dir_, ec);
}

std::string TestDirectory::write(const std::string& name, const std::string& text) const {
  const fs::path file = dir_ / name;
  std::ofstream(file) << text;
  return file.string();
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path only_folder(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> folders;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.is_directory()) folders.push_back(entry.path());
  }
  EXPECT_EQ(folders.size(), 1u) << dir;
  return folders.empty() ? std::filesystem::path() : folders.front();
}

}  // namespace legbench::test
