#pragma once
// RunControl: what the front end of a run (the command line, the service) has to say to it while it
// runs: stop it (Ctrl-C, a RunCancel, the service stopping), and hear when it has started.

#include <atomic>
#include <filesystem>
#include <functional>
#include <string>

namespace legbench::engine {

class RunControl {
 public:
  // Thread-safe; before the loop runs it waits, and stops the loop as soon as it starts (a safe stop).
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  bool stop_requested() const noexcept { return stop_.load(std::memory_order_relaxed); }

  // Called once, from the run's thread, when the run folder exists and the drives are about to be
  // brought up.
  std::function<void(const std::string& run_id, const std::filesystem::path& run_dir)> on_started;

 private:
  std::atomic<bool> stop_{false};
};

}  // namespace legbench::engine
