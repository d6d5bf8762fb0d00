#include <legbench/bench/commands/temporary_directory.h>

#include <stdlib.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <legbench/drivers/can/bus_error.h>

namespace legbench::commands {

namespace fs = std::filesystem;

TemporaryDirectory::TemporaryDirectory(const std::string& prefix) {
  std::error_code error;
  fs::path base = fs::temp_directory_path(error);
  if (error) base = "/tmp";
  const std::string pattern = (base / (prefix + "XXXXXX")).string();
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  if (::mkdtemp(name.data()) == nullptr) {
    throw std::runtime_error(can::system_error_text("mkdtemp " + pattern, errno));
  }
  path_ = name.data();
}

TemporaryDirectory::~TemporaryDirectory() {
  std::error_code ignored;  // nothing useful to do about a directory that cannot be removed at exit
  fs::remove_all(path_, ignored);
}

}  // namespace legbench::commands
