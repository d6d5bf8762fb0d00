#pragma once
// SamplesTable: a run's samples.csv (run_recorder.h) read back by column name, for what is computed
// from the recording after the run rather than in the loop: the model check (model_check.h), the
// plots of the report, and `legbench check` on a recording. Every column is numeric except `phase`.

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace legbench::bench {

class SamplesTable {
 public:
  // config::ConfigError naming the file and line for a file that cannot be read or a malformed row.
  static SamplesTable read_csv(const std::filesystem::path& path);
  // The same from a stream already open (the dashboard opens a run's files itself); `source` names
  // it in the errors.
  static SamplesTable read_csv(std::istream& in, const std::string& source);

  std::size_t rows() const { return phases_.size(); }
  bool has(std::string_view column) const { return columns_.find(std::string(column)) != columns_.end(); }
  // std::out_of_range naming the column when there is none.
  const std::vector<double>& column(std::string_view name) const;
  const std::vector<std::string>& phases() const { return phases_; }

  // Building one in memory (tests, other recordings): every column must end with as many rows.
  std::vector<double>& add_column(const std::string& name) { return columns_[name]; }
  std::vector<std::string>& phases() { return phases_; }

 private:
  std::map<std::string, std::vector<double>, std::less<>> columns_;
  std::vector<std::string> phases_;
};

}  // namespace legbench::bench
