#include <legbench/bench/run/append_file.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace legbench::bench {

AppendFile::AppendFile(const std::filesystem::path& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path.string() + ": cannot create the file: " + std::strerror(errno));
}

AppendFile::~AppendFile() { finish(); }

bool AppendFile::append(std::string_view records) noexcept {
  if (fd_ < 0 || error_ != 0) return false;
  std::size_t done = 0;
  while (done < records.size()) {
    const ssize_t n = ::write(fd_, records.data() + done, records.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    error_ = n < 0 ? errno : ENOSPC;  // write() of 0 bytes for a non-empty buffer: no room
    // Back to the last whole record: a cut line would be read as data (or break the reader).
    if (done > 0 && ::ftruncate(fd_, static_cast<off_t>(size_)) == 0) (void)::lseek(fd_, static_cast<off_t>(size_), SEEK_SET);
    return false;
  }
  size_ += records.size();
  return true;
}

bool AppendFile::finish() noexcept {
  if (fd_ < 0) return error_ == 0;
  if (::fsync(fd_) != 0 && error_ == 0 && errno != EINVAL) error_ = errno;  // EINVAL: a file that cannot sync (a pipe)
  if (::close(fd_) != 0 && error_ == 0 && errno != EINTR) error_ = errno;
  fd_ = -1;
  return error_ == 0;
}

std::string AppendFile::error_text() const { return error_ == 0 ? std::string() : std::strerror(error_); }

}  // namespace legbench::bench
