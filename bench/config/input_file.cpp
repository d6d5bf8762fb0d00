#include <legbench/bench/config/input_file.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <legbench/bench/config/config_error.h>

namespace legbench::config {

namespace {

std::string describe_type(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

std::string too_large(const std::string& name, unsigned long long bytes, std::size_t max_bytes, bool at_least) {
  return name + ": too large (" + (at_least ? "more than " : "") + std::to_string(bytes) + " bytes; at most " +
         std::to_string(max_bytes) + ")";
}

// An open descriptor of a regular file within the cap; closes itself.
class CheckedFile {
 public:
  CheckedFile(const std::filesystem::path& path, const std::string& name, std::size_t max_bytes) {
    // O_NONBLOCK: opening a FIFO with no writer must not block before it can be refused.
    fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd_ < 0) throw ConfigError(name + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      const int error = errno;
      ::close(fd_);
      throw ConfigError(name + ": cannot open: " + std::strerror(error));
    }
    if (!S_ISREG(st.st_mode)) {
      ::close(fd_);
      throw ConfigError(name + ": cannot open: " + describe_type(st.st_mode) + ", not a regular file");
    }
    if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
      ::close(fd_);
      throw ConfigError(too_large(name, static_cast<unsigned long long>(st.st_size), max_bytes, false));
    }
  }
  ~CheckedFile() { ::close(fd_); }
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;
  int fd() const { return fd_; }

 private:
  int fd_ = -1;
};

}  // namespace

std::string read_input_file(const std::filesystem::path& path, const std::string& display_name, std::size_t max_bytes) {
  const CheckedFile file(path, display_name, max_bytes);
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(file.fd(), buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      throw ConfigError(display_name + ": cannot read: " + std::strerror(errno));
    }
    // The file may grow while it is read (or be a /proc file that says 0 bytes).
    if (text.size() + static_cast<std::size_t>(n) > max_bytes) throw ConfigError(too_large(display_name, max_bytes, max_bytes, true));
    text.append(buffer, static_cast<std::size_t>(n));
  }
  return text;
}

void check_input_file(const std::filesystem::path& path, const std::string& display_name, std::size_t max_bytes) {
  const CheckedFile file(path, display_name, max_bytes);
}

}  // namespace legbench::config
