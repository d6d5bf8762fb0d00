#pragma once
// A gnuplot started on a script and not yet waited for: several figures drawn at once (each its own
// process, so that the cores share them) while the caller goes on. run_gnuplot (gnuplot.h) is one of
// these waited for at once.

#include <sys/types.h>

#include <filesystem>
#include <string>

namespace legbench::bench {

class GnuplotProcess {
 public:
  // Starts gnuplot without a shell in working_dir (empty: ours) and pipes it `script` (whole: a
  // figure's script is far below the pipe's buffer, so this does not wait for gnuplot); its output goes
  // to stderr. std::runtime_error when gnuplot cannot be started.
  GnuplotProcess(const std::filesystem::path& gnuplot, const std::string& script,
                 const std::filesystem::path& working_dir = {});
  GnuplotProcess(GnuplotProcess&& other) noexcept;
  GnuplotProcess& operator=(GnuplotProcess&&) = delete;
  GnuplotProcess(const GnuplotProcess&) = delete;
  GnuplotProcess& operator=(const GnuplotProcess&) = delete;
  ~GnuplotProcess();  // waits, if wait() was not called: no zombie is left

  // Waits for gnuplot to end; std::runtime_error when it failed or was killed. Once only.
  void wait();

 private:
  int reap();  // the wait status

  pid_t pid_ = -1;
};

}  // namespace legbench::bench
