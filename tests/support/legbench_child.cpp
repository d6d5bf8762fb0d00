#include "tests/support/legbench_child.h"

#include "tests/support/run_command.h"

namespace legbench::test {

namespace {

std::string command_line(const std::vector<std::string>& args) {
  std::string line = shell_quote(LEGBENCH_CLI);
  for (const std::string& a : args) line.append(1, ' ').append(shell_quote(a));
  return line;
}

}  // namespace

LegbenchChild::LegbenchChild(const std::vector<std::string>& args, const std::filesystem::path& stderr_path)
    : process_(command_line(args), stderr_path.parent_path(), stderr_path.stem().string()) {}

bool LegbenchChild::wait_for_stderr(const std::string& text, std::chrono::seconds patience) {
  return process_.wait_for_output(text, std::chrono::duration_cast<std::chrono::milliseconds>(patience)) &&
         !process_.wait_for_exit(std::chrono::milliseconds(0)).has_value();
}

int LegbenchChild::terminate() {
  if (!process_.started()) return -1;
  process_.terminate();
  return process_.wait_for_exit(std::chrono::minutes(5)).value_or(-1);
}

}  // namespace legbench::test
