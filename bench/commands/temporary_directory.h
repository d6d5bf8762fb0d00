#pragma once
// A fresh directory under the system's temporary directory (TMPDIR, else /tmp), removed with
// everything in it when the owner goes out of scope: where `legbench bench` lets its children
// write (cyclictest's output, the daemon's run folder) and reads them back.

#include <filesystem>
#include <string>

namespace legbench::commands {

class TemporaryDirectory {
 public:
  // <temp>/<prefix>XXXXXX, made by mkdtemp (mode 0700); std::runtime_error when it cannot be made.
  explicit TemporaryDirectory(const std::string& prefix);
  ~TemporaryDirectory();
  TemporaryDirectory(const TemporaryDirectory&) = delete;
  TemporaryDirectory& operator=(const TemporaryDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace legbench::commands
