#pragma once
// Files for tests: a fresh directory per test, removed with everything in it when the test ends,
// and reading a whole file back.

#include <filesystem>
#include <string>

namespace legbench::test {

// <temp>/<prefix><test name>_<pid>, empty when constructed (from inside a test: the name is the
// current test's, '/' of parameterized names replaced by '_'), removed on destruction.
class TestDirectory {
 public:
  explicit TestDirectory(const std::string& prefix);
  ~TestDirectory();
  TestDirectory(const TestDirectory&) = delete;
  TestDirectory& operator=(const TestDirectory&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  // The path of `name` in the directory (not created).
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Writes `text` to a file `name` in the directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const;

 private:
  std::filesystem::path dir_;
};

// The one folder in `dir` (a run's folder under --out, a recording's): a test failure (and an empty
// path) when there is none or more than one.
std::filesystem::path only_folder(const std::filesystem::path& dir);

// The whole content of a file, byte for byte ("" if it cannot be read).
std::string read_file(const std::filesystem::path& path);

}  // namespace legbench::test
