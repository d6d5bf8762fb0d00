// Plant files (`legbench run --plant FILE`, bench/config/leg_parameters_yaml.h): any text is a set of
// leg parameters or a ConfigError. The entry point reads a file, so each input is written to one: a
// memory file (memfd), as a file on disk costs more than the parse on a busy machine.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/leg_parameters_yaml.h>
#include <legbench/plant/leg_model.h>

namespace {

struct MemoryFile {
  int fd = ::memfd_create("legbench-fuzz-plant.yaml", MFD_CLOEXEC);
  std::string path = "/proc/self/fd/" + std::to_string(fd);

  void hold(const std::uint8_t* data, std::size_t size) const {
    if (fd < 0 || ::ftruncate(fd, 0) != 0) std::abort();
    if (size > 0 && ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size)) std::abort();
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const MemoryFile file;
  file.hold(data, size);
  try {
    const legbench::plant::LegParameters leg = legbench::config::load_leg_overrides(
        file.path, legbench::plant::LegParameters{}, legbench::config::default_drive_data());
    // `legbench run` builds the model from what it read.
    (void)legbench::plant::LegModel::build(leg);
  } catch (const legbench::config::ConfigError&) {
    // the documented answer to bad input
  }
  return 0;
}
