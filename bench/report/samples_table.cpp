#include <legbench/bench/report/samples_table.h>

#include <charconv>
#include <fstream>
#include <stdexcept>

#include <legbench/bench/config/config_error.h>

namespace legbench::bench {

namespace {

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

}  // namespace

SamplesTable SamplesTable::read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw config::ConfigError(path.string() + ": cannot read the samples");
  return read_csv(in, path.string());
}

SamplesTable SamplesTable::read_csv(std::istream& in, const std::string& source) {
  std::string line;
  if (!std::getline(in, line)) throw config::ConfigError(source + ":1: no header line");
  SamplesTable table;
  std::vector<std::vector<double>*> targets;
  int phase_index = -1;
  const std::vector<std::string_view> header = split(line);
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == "phase") {
      phase_index = static_cast<int>(i);
      targets.push_back(nullptr);
    } else {
      targets.push_back(&table.columns_[std::string(header[i])]);
    }
  }
  if (phase_index < 0) throw config::ConfigError(source + ":1: no `phase` column: not a legbench samples.csv");
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = split(line);
    if (fields.size() != header.size()) {
      // A run cut off mid-write ends in a partial line: the rows before it stand.
      if (in.peek() == std::char_traits<char>::eof()) break;
      throw config::ConfigError(source + ":" + std::to_string(line_number) + ": " + std::to_string(fields.size()) +
                                " fields, the header has " + std::to_string(header.size()));
    }
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (static_cast<int>(i) == phase_index) {
        table.phases_.emplace_back(fields[i]);
        continue;
      }
      double value = 0.0;
      const auto [end, error] = std::from_chars(fields[i].data(), fields[i].data() + fields[i].size(), value);
      if (error != std::errc() || end != fields[i].data() + fields[i].size()) {
        throw config::ConfigError(source + ":" + std::to_string(line_number) + ": " + std::string(header[i]) +
                                  ": not a number: '" + std::string(fields[i]) + "'");
      }
      targets[i]->push_back(value);
    }
  }
  return table;
}

const std::vector<double>& SamplesTable::column(std::string_view name) const {
  const auto it = columns_.find(name);
  if (it == columns_.end()) throw std::out_of_range("samples: no column " + std::string(name));
  return it->second;
}

}  // namespace legbench::bench
