#pragma once
// AppendFile: a recording file written with write(2), so that every failure is seen where it happens
// (a full disk, a file-size limit, a device error) instead of sitting unnoticed in a stream's state.
// Records are appended whole or not at all: a write that fails part-way is cut back (ftruncate) to the
// end of the last whole record, so the file on disk always ends with a complete line. After the first
// failure the file takes nothing more (a later record after a gap would pass a hole off as data);
// finish() then syncs (fsync) and closes, where a delayed write error would show.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace legbench::bench {

class AppendFile {
 public:
  // Creates (truncates) `path`; std::runtime_error naming it and the reason when it cannot.
  explicit AppendFile(const std::filesystem::path& path);
  ~AppendFile();  // finish()
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // Appends `records` (one or more whole records). False when it or an earlier write failed; the
  // file then holds what it held before this call.
  bool append(std::string_view records) noexcept;
  // fsync and close; false when either failed (or an earlier append did). Idempotent.
  bool finish() noexcept;

  bool failed() const { return error_ != 0; }
  int error_number() const { return error_; }  // errno of the first failure, 0: none
  std::string error_text() const;              // "No space left on device"; empty: none
  std::uint64_t size() const { return size_; }  // bytes of whole records on disk
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  int error_ = 0;
  std::uint64_t size_ = 0;
};

}  // namespace legbench::bench
