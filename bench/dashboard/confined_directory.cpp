// Folders walked with openat(2), no symlink followed below the root: see confined_directory.h.

#include <legbench/bench/dashboard/confined_directory.h>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>

namespace legbench::dashboard {

namespace {

OpenRefusal refusal_of(int error) {
  switch (error) {
    case ENOENT:
    case ENAMETOOLONG:
      return OpenRefusal::missing;
    case ELOOP:    // O_NOFOLLOW met a symlink
    case ENOTDIR:  // a file where a folder was asked for
    case EISDIR:
      return OpenRefusal::not_plain;
    case EMFILE:
    case ENFILE:
      return OpenRefusal::out_of_descriptors;
    default:
      return OpenRefusal::failed;
  }
}

void tell(OpenRefusal* out, OpenRefusal refusal) {
  if (out) *out = refusal;
}

// One path component that stays in its folder.
bool is_component(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

}  // namespace

std::optional<ConfinedDirectory> ConfinedDirectory::open_root(const std::filesystem::path& root, OpenRefusal* refusal) {
  UniqueFd fd(::open(root.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (!fd.valid()) {
    tell(refusal, refusal_of(errno));
    return std::nullopt;
  }
  return ConfinedDirectory(std::move(fd));
}

std::optional<ConfinedDirectory> ConfinedDirectory::open_directory(const std::string& name, OpenRefusal* refusal) const {
  if (!is_component(name)) {
    tell(refusal, OpenRefusal::missing);
    return std::nullopt;
  }
  UniqueFd fd(::openat(fd_.get(), name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
  if (!fd.valid()) {
    tell(refusal, refusal_of(errno));
    return std::nullopt;
  }
  return ConfinedDirectory(std::move(fd));
}

std::optional<ConfinedFile> ConfinedDirectory::open_file(const std::string& name, OpenRefusal* refusal) const {
  if (!is_component(name)) {
    tell(refusal, OpenRefusal::missing);
    return std::nullopt;
  }
  // Looked at before opening, so that a FIFO or a device is never opened (opening one can block or
  // act on the device); the descriptor is checked again below, for a name swapped in between.
  struct stat before {};
  if (::fstatat(fd_.get(), name.c_str(), &before, AT_SYMLINK_NOFOLLOW) != 0) {
    tell(refusal, refusal_of(errno));
    return std::nullopt;
  }
  if (!S_ISREG(before.st_mode)) {
    tell(refusal, OpenRefusal::not_plain);
    return std::nullopt;
  }
  // O_NONBLOCK: a FIFO swapped in after the check opens without waiting for a writer.
  UniqueFd fd(::openat(fd_.get(), name.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY | O_CLOEXEC));
  if (!fd.valid()) {
    tell(refusal, refusal_of(errno));
    return std::nullopt;
  }
  struct stat opened {};
  if (::fstat(fd.get(), &opened) != 0) {
    tell(refusal, refusal_of(errno));
    return std::nullopt;
  }
  if (!S_ISREG(opened.st_mode)) {
    tell(refusal, OpenRefusal::not_plain);
    return std::nullopt;
  }
  return ConfinedFile{std::move(fd), static_cast<std::uint64_t>(opened.st_size)};
}

std::optional<std::string> ConfinedDirectory::read_file(const std::string& name, std::uint64_t max_bytes,
                                                        OpenRefusal* refusal) const {
  std::optional<ConfinedFile> file = open_file(name, refusal);
  if (!file) return std::nullopt;
  if (file->size_bytes > max_bytes) {
    tell(refusal, OpenRefusal::failed);
    return std::nullopt;
  }
  std::string text;
  text.reserve(static_cast<std::size_t>(file->size_bytes));
  char chunk[64 * 1024];
  for (;;) {
    const ssize_t n = ::read(file->fd.get(), chunk, sizeof chunk);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      tell(refusal, refusal_of(errno));
      return std::nullopt;
    }
    text.append(chunk, static_cast<std::size_t>(n));
    if (text.size() > max_bytes) {  // it grew since it was opened
      tell(refusal, OpenRefusal::failed);
      return std::nullopt;
    }
  }
  return text;
}

std::vector<std::string> ConfinedDirectory::regular_files() const { return entries(Kind::regular); }
std::vector<std::string> ConfinedDirectory::directories() const { return entries(Kind::directory); }

std::vector<std::string> ConfinedDirectory::entries(Kind kind) const {
  std::vector<std::string> names;
  // A descriptor of its own for the listing: readdir moves the offset of the one it reads.
  const int listing = ::openat(fd_.get(), ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (listing < 0) return names;
  DIR* dir = ::fdopendir(listing);
  if (!dir) {
    ::close(listing);
    return names;
  }
  while (const dirent* entry = ::readdir(dir)) {
    const std::string name = entry->d_name;
    if (!is_component(name)) continue;
    struct stat st {};
    if (::fstatat(fd_.get(), name.c_str(), &st, AT_SYMLINK_NOFOLLOW) != 0) continue;
    if (kind == Kind::regular ? S_ISREG(st.st_mode) : S_ISDIR(st.st_mode)) names.push_back(name);
  }
  ::closedir(dir);  // closes `listing`
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace legbench::dashboard
