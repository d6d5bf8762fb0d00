#pragma once
// A plain-text table for the terminal, as `legbench bench` prints its results: a header row, then
// rows of cells, columns separated by two spaces; the first column (the row's name) left-aligned,
// the figures right-aligned so that their decimal points line up. Nothing but spaces: the output is
// as easy to read in a log or a README as it is to pick apart with awk or a regex.

#include <string>
#include <vector>

namespace legbench::commands {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> headers);

  // A row with as many cells as there are headers (std::invalid_argument otherwise).
  void add_row(std::vector<std::string> cells);
  // Every line ends with '\n'; trailing spaces are trimmed.
  std::string render() const;

 private:
  std::vector<std::string> headers_;
  std::vector<std::vector<std::string>> rows_;
};

// `value` with `decimals` digits after the point, e.g. fixed(41.25, 1) == "41.2".
std::string fixed(double value, int decimals);

}  // namespace legbench::commands
