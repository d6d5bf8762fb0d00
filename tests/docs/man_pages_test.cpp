// The manual pages the build writes from the CLI's --help (cmake/man_pages.cmake, the `man` target):
// one for legbench and one for each command and subcommand the help lists, each rendered by groff
// (as `man -l` renders it) without a warning, and each naming every option of its command's --help.

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;

struct Command {
  std::vector<std::string> words;  // e.g. {"bus", "serve"}
  std::string page() const {
    std::string name = "legbench";
    for (const auto& word : words) name += "-" + word;
    return name;
  }
  std::string args() const {
    std::string text;
    for (const auto& word : words) text += word + " ";
    return text;
  }
};

// The names in the "Subcommands:" section of a --help text.
std::vector<std::string> subcommands_in(const std::string& help) {
  static const std::regex entry(R"(^  ([a-z][a-z0-9-]*)  +.*$)");
  std::vector<std::string> names;
  std::istringstream in(help);
  std::string line;
  bool in_list = false;
  while (std::getline(in, line)) {
    std::smatch m;
    if (line == "Subcommands:") {
      in_list = true;
    } else if (in_list && std::regex_match(line, m, entry)) {
      names.push_back(m[1].str());
    } else if (in_list) {
      break;
    }
  }
  return names;
}

// The long options a --help text lists (--lockstep, --out, ...).
std::set<std::string> options_in(const std::string& help) {
  static const std::regex option(R"((?:^|[ ,])(--[a-z][a-z0-9-]*))");
  std::set<std::string> options;
  std::istringstream in(help);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    // Only the option column: a line that starts with two spaces and a dash.
    if (line.rfind("  -", 0) != 0) continue;
    const std::string column = line.substr(0, line.find("  ", 2));
    for (auto it = std::sregex_iterator(column.begin(), column.end(), option); it != std::sregex_iterator(); ++it) {
      options.insert((*it)[1].str());
    }
  }
  return options;
}

// roff source as plain text: font escapes and \- undone.
std::string roff_text(std::string text) {
  text = std::regex_replace(text, std::regex(R"(\\f[BIRP])"), "");
  text = std::regex_replace(text, std::regex(R"(\\[/,])"), "");
  return std::regex_replace(text, std::regex(R"(\\-)"), "-");
}

class ManPages : public ::testing::Test {
 protected:
  ManPages() : dir_("man_pages_") {}

  std::string help_of(const Command& command) {
    const CliRun run = run_legbench(command.args() + "--help", dir_.dir());
    EXPECT_EQ(run.exit_code, 0) << "legbench " << command.args() << "--help: " << run.err;
    return run.out;
  }

  // legbench and every command and subcommand under it, from the CLI's own help.
  std::vector<Command> commands() {
    std::vector<Command> all = {Command{}};
    for (std::size_t i = 0; i < all.size(); ++i) {
      for (const auto& name : subcommands_in(help_of(all[i]))) {
        Command sub = all[i];
        sub.words.push_back(name);
        all.push_back(sub);
      }
    }
    return all;
  }

  TestDirectory dir_;
};

TEST_F(ManPages, EveryCommandHasAPageThatRendersWithoutWarnings) {
#ifdef LEGBENCH_NO_HELP2MAN
  FAIL() << "help2man was not found when the build was configured, so no manual pages were built: "
            "install it (./legbench does) and configure again";
#endif
  const fs::path man_dir = LEGBENCH_MAN_DIR;
  const CliRun groff = run_command("command -v groff", dir_.dir());
  ASSERT_EQ(groff.exit_code, 0) << "groff is needed to render the pages (Debian: groff-base; ./legbench test installs it)";

  const auto all = commands();
  ASSERT_GE(all.size(), 10u) << "legbench and its commands";
  std::set<std::string> expected;
  for (const Command& command : all) {
    const std::string page = command.page();
    expected.insert(page + ".1");
    SCOPED_TRACE(page);
    const fs::path file = man_dir / (page + ".1");
    ASSERT_TRUE(fs::is_regular_file(file)) << file << " was not built";
    const std::string source = roff_text(read_file(file));
    EXPECT_NE(source.find(".SH NAME\n" + page + " - "), std::string::npos) << "the NAME section names " << page;
    for (const std::string& option : options_in(help_of(command))) {
      EXPECT_NE(source.find(option), std::string::npos) << page << " does not name " << option << " of its --help";
    }

    // As `man -l` renders it (groff -man), with every warning on; plain text (-P-cbou: no bold, no
    // underline, no escape sequences).
    const CliRun rendered =
        run_command("groff -man -Tutf8 -ww -P-cbou " + shell_quote(file.string()), dir_.dir());
    EXPECT_EQ(rendered.exit_code, 0);
    EXPECT_EQ(rendered.err, "") << "groff's warnings on " << file;
    EXPECT_NE(rendered.out.find("SYNOPSIS"), std::string::npos);
    EXPECT_NE(rendered.out.find("OPTIONS"), std::string::npos);
  }

  // No page of a command that is gone.
  for (const auto& entry : fs::directory_iterator(man_dir)) {
    EXPECT_TRUE(expected.count(entry.path().filename().string())) << entry.path() << " is no command's page";
  }
}

}  // namespace
}  // namespace legbench::test
