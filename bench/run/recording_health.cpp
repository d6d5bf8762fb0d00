#include <legbench/bench/run/recording_health.h>

#include <algorithm>

namespace legbench::bench {

void RecordingHealth::report(std::string_view file, std::uint64_t lost, std::string_view unit, std::string_view reason) {
  {
    const std::lock_guard lock(mutex_);
    const auto it = std::find_if(losses_.begin(), losses_.end(), [&](const RecordingLoss& l) { return l.file == file; });
    if (it == losses_.end()) {
      losses_.push_back({std::string(file), lost, std::string(unit), std::string(reason)});
    } else {
      it->lost += lost;
    }
  }
  failed_.store(true, std::memory_order_release);
}

std::vector<RecordingLoss> RecordingHealth::losses() const {
  const std::lock_guard lock(mutex_);
  return losses_;
}

std::uint64_t RecordingHealth::items_lost() const {
  const std::lock_guard lock(mutex_);
  std::uint64_t sum = 0;
  for (const RecordingLoss& l : losses_) sum += l.lost;
  return sum;
}

std::string RecordingHealth::describe() const {
  const std::lock_guard lock(mutex_);
  std::string text;
  for (const RecordingLoss& l : losses_) {
    if (!text.empty()) text += "; ";
    text += l.file + ": ";
    text += l.unit == "file" ? std::string("not written") : std::to_string(l.lost) + " " + l.unit + " not recorded";
    if (!l.reason.empty()) text += " (" + l.reason + ")";
  }
  return text;
}

}  // namespace legbench::bench
