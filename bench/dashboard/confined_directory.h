#pragma once
// ConfinedDirectory: a folder the dashboard serves from (the runs folder, the page's folder), opened
// once per request and walked with openat(2), so that nothing it hands out lies outside it. Below the
// root no symbolic link is followed (O_NOFOLLOW on every component: a symlinked run folder, file or
// intermediate directory is refused, whatever it points at), and a file is handed out only when the
// descriptor it opened is a regular file (fstat): no FIFO, device, socket or directory. Checking the
// opened descriptor, not the name, means that a name swapped for a symlink between a check and the
// open cannot escape. The root itself may be a symlink: it is the operator's choice (--runs DIR).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <legbench/bench/dashboard/unique_fd.h>

namespace legbench::dashboard {

// Why a name was not opened. `not_plain`: a symlink, FIFO, device, socket, or the wrong kind
// (a file where a folder was asked for and the other way round).
enum class OpenRefusal { missing, not_plain, out_of_descriptors, failed };

// A regular file opened for reading, and its size when it was opened.
struct ConfinedFile {
  UniqueFd fd;
  std::uint64_t size_bytes = 0;
};

class ConfinedDirectory {
 public:
  // The root folder (symlinks in its own path are followed); the refusal when it cannot be opened.
  static std::optional<ConfinedDirectory> open_root(const std::filesystem::path& root, OpenRefusal* refusal = nullptr);

  // A sub-folder `name` (one path component, no '/', not "." or ".."), not a symlink.
  std::optional<ConfinedDirectory> open_directory(const std::string& name, OpenRefusal* refusal = nullptr) const;
  // A regular file `name` in this folder, not a symlink, opened read-only.
  std::optional<ConfinedFile> open_file(const std::string& name, OpenRefusal* refusal = nullptr) const;
  // The whole of a regular file `name`; nullopt when it is not one (or is longer than max_bytes).
  std::optional<std::string> read_file(const std::string& name, std::uint64_t max_bytes,
                                       OpenRefusal* refusal = nullptr) const;

  // The names in this folder that open_file / open_directory would open (no symlinks), sorted.
  std::vector<std::string> regular_files() const;
  std::vector<std::string> directories() const;

 private:
  explicit ConfinedDirectory(UniqueFd fd) : fd_(std::move(fd)) {}
  enum class Kind { regular, directory };
  std::vector<std::string> entries(Kind kind) const;

  UniqueFd fd_;
};

}  // namespace legbench::dashboard
