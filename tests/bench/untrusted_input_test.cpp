// Input that cannot be trusted (the bench service takes scenario text from the network): names that
// would become shell commands, paths or markup; files that never end; texts that are not UTF-8. Each
// is refused at load with FILE:LINE:COL, or quoted where it lands.

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <legbench/bench/config/bench_config.h>
#include <legbench/bench/config/config_error.h>
#include <legbench/bench/config/drive_data.h>
#include <legbench/bench/config/input_file.h>
#include <legbench/bench/config/scenario.h>
#include <legbench/bench/config/text_checks.h>
#include <legbench/bench/report/gnuplot.h>
#include <legbench/bench/report/run_figures.h>
#include <legbench/bench/run/text_escaping.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::config::ConfigError;

struct Files : legbench::test::TestDirectory {
  Files() : TestDirectory("legbench_untrusted_input_test_") {}
};

const std::string kJoints =
    "cycle_s: 2.5\n"
    "trajectory:\n"
    "  joints:\n"
    "    knee:     [[0, 0], [1.25, 60], [2.5, 0]]\n"
    "    ankle_pf: [[0, 0], [1.25, -20], [2.5, 0]]\n"
    "    ankle_ie: [[0, 0], [1.25, 5], [2.5, 0]]\n";

// The ConfigError's message of parsing `text` as a scenario file "s.yaml" ("" if it parses).
std::string scenario_error(const std::string& text) {
  try {
    (void)legbench::config::parse_scenario(text, "s.yaml", legbench::config::default_drive_data());
  } catch (const ConfigError& error) {
    return error.what();
  }
  return "";
}

// A YAML double-quoted scalar of arbitrary bytes.
std::string yaml_quoted(const std::string& bytes) {
  std::string out = "\"";
  for (const char c : bytes) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte < 0x20) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", byte);
      out += hex;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

TEST(ScenarioName, ALineBreakAndAShellCommandAreRefusedAtTheKey) {
  const std::string error = scenario_error("name: " + yaml_quoted("x\n!touch PWNED\n#") + "\n" + kJoints);
  EXPECT_NE(error.find("s.yaml:1:7: name: the scenario's name has a control character (byte 0x0A) at character 2"),
            std::string::npos)
      << error;
}

TEST(ScenarioName, PathsOutOfTheRunsFolderAreRefused) {
  EXPECT_NE(scenario_error("name: ../../escaped\n" + kJoints).find("s.yaml:1:7: name: the scenario's name has '/'"),
            std::string::npos);
  EXPECT_NE(scenario_error("name: a/b\n" + kJoints).find("has '/' at character 2"), std::string::npos);
  EXPECT_NE(scenario_error("name: a..b\n" + kJoints).find("must not contain '..'"), std::string::npos);
  EXPECT_NE(scenario_error("name: .hidden\n" + kJoints).find("must start with a letter, a digit or '_'"), std::string::npos);
  EXPECT_NE(scenario_error("name: -rf\n" + kJoints).find("must start with a letter, a digit or '_'"), std::string::npos);
  EXPECT_NE(scenario_error("name: \"\"\n" + kJoints).find("must not be empty"), std::string::npos);
}

TEST(ScenarioName, LongNamesAreRefusedWithTheirLocation) {
  EXPECT_EQ(scenario_error("name: " + std::string(100, 'a') + "\n" + kJoints), "");
  const std::string error = scenario_error("name: " + std::string(5000, 'a') + "\n" + kJoints);
  EXPECT_NE(error.find("s.yaml:1:7: name: the scenario's name is 5000 characters long; at most 100"), std::string::npos)
      << error;
}

TEST(ScenarioName, NonUtf8AndMarkupAreRefused) {
  EXPECT_NE(scenario_error("name: " + yaml_quoted("gait\xff") + "\n" + kJoints).find("a non-ASCII byte 0xFF"),
            std::string::npos);
  EXPECT_NE(scenario_error("name: \"<img src=x onerror=alert(1)>\"\n" + kJoints).find("has '<' at character 1"),
            std::string::npos);
}

TEST(ScenarioName, PlainNamesPassAndAFileStemIsMadePlain) {
  EXPECT_EQ(scenario_error("name: level_walk-1.1+load\n" + kJoints), "");
  Files files;
  const std::string path = files.write("my gait (v2).yaml", kJoints);
  EXPECT_EQ(legbench::config::load_scenario(path).name, "my_gait__v2_");
  EXPECT_EQ(legbench::config::to_plain_name("../x"), "_._x");
  EXPECT_EQ(legbench::config::to_plain_name(""), "run");
}

TEST(ScenarioFile, AFileThatIsNotUtf8IsRefusedAtTheByte) {
  Files files;
  const std::string path = files.write("s.yaml", kJoints + "# a comment \xe9t\xe9\n");
  try {
    (void)legbench::config::load_scenario(path);
    FAIL() << "a file with Latin-1 bytes was read";
  } catch (const ConfigError& error) {
    EXPECT_EQ(std::string(error.what()), path + ":7:13: (encoding): not UTF-8 (byte 0xE9)");
  }
}

TEST(ScenarioFile, ASecondYamlDocumentIsRefused) {
  const std::string error = scenario_error(kJoints + "---\nname: other\n");
  EXPECT_NE(error.find("s.yaml:7:1: (document): a second YAML document"), std::string::npos) << error;
  // Text on which yaml-cpp's document loop never ends (found by the scenario fuzzer): a syntax error.
  EXPECT_EQ(scenario_error("!,"), "s.yaml:1:2: (syntax): invalid YAML: the parser cannot get past this point");
}

TEST(ScenarioFile, ViaPointsCloserThanAMillisecondAreRefused) {
  const std::string error = scenario_error(
      "cycle_s: 2.5\ntrajectory:\n  joints:\n"
      "    knee:     [[0, 0], [1e-300, 10], [2.5, 0]]\n"
      "    ankle_pf: [[0, 0], [2.5, 0]]\n    ankle_ie: [[0, 0], [2.5, 0]]\n");
  EXPECT_NE(error.find("s.yaml:4:25: trajectory.joints.knee: via-points must be at least 1 ms apart (1e-300 s is 1e-300 s after"), std::string::npos)
      << error;
}

TEST(ScenarioFile, DurationsAreBounded) {
  EXPECT_NE(scenario_error("cycle_s: 1e300\ntrajectory: {joints: {knee: [[0, 0], [1e300, 0]], ankle_pf: [[0, 0], [1e300, 0]], "
                           "ankle_ie: [[0, 0], [1e300, 0]]}}\n")
                .find("s.yaml:1:10: cycle_s: must be at most 60 s"),
            std::string::npos);
  const std::string error = scenario_error("cycles: 40000\n" + kJoints);
  EXPECT_NE(error.find("s.yaml:1:9: cycles: 40000 cycles of 2.5 s last longer than a run may (24 h)"), std::string::npos)
      << error;
}

TEST(ScenarioFile, TheLoadedHipsAxisIsBounded) {
  const std::string hip = "hip: {mode: loaded, load_mass_kg: 45, ";
  EXPECT_EQ(scenario_error(kJoints + hip + "axis_stiffness_N_per_m: 1e6}\n"), "");
  EXPECT_NE(scenario_error(kJoints + hip + "axis_stiffness_N_per_m: 1e12}\n")
                .find("hip.axis_stiffness_N_per_m: must be > 0 and at most 1e+06 N/m"),
            std::string::npos);
  EXPECT_NE(scenario_error(kJoints + hip + "axis_damping_Ns_per_m: 1e9}\n").find("hip.axis_damping_Ns_per_m: must be >= 0 and at most"),
            std::string::npos);
  EXPECT_NE(scenario_error(kJoints + "hip: {mode: loaded, load_mass_kg: 1e10}\n").find("hip.load_mass_kg: must be > 0 and at most 200 kg"),
            std::string::npos);
}

TEST(BenchFile, TheBenchsNameMustBePrintableUtf8) {
  const auto error_of = [](const std::string& text) {
    try {
      (void)legbench::config::parse_bench_config(text, "b.yaml", ".");
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("bench: " + yaml_quoted("lab\xc3") + "\n").find("b.yaml:1:8: bench: the bench's name is not valid UTF-8"),
            std::string::npos);
  EXPECT_NE(error_of("bench: " + yaml_quoted("lab\n1") + "\n").find("has a control character (byte 0x0A)"), std::string::npos);
  EXPECT_EQ(error_of("bench: \"Gehlabor Zürich\"\n"), "");
}

TEST(InputFile, AFifoIsRefusedWithoutBlocking) {
  Files files;
  const std::string fifo = files.path("scenario.yaml");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    (void)legbench::config::load_scenario(fifo);
    FAIL() << "a FIFO was read";
  } catch (const ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find(fifo + ": cannot open: a FIFO, not a regular file"), std::string::npos)
        << error.what();
  }
}

TEST(InputFile, DevicesDirectoriesAndOversizedFilesAreRefused) {
  const auto error_of = [](const std::string& path) {
    try {
      (void)legbench::config::read_input_file(path, path, legbench::config::kMaxConfigFileBytes);
    } catch (const ConfigError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("/dev/zero"), "/dev/zero: cannot open: a character device, not a regular file");
  Files files;
  EXPECT_EQ(error_of(files.dir().string()), files.dir().string() + ": cannot open: a directory, not a regular file");
  const std::string big = files.write("big.yaml", std::string(legbench::config::kMaxConfigFileBytes + 1, '#'));
  EXPECT_EQ(error_of(big), big + ": too large (4194305 bytes; at most 4194304)");
  const std::string fits = files.write("fits.yaml", std::string(legbench::config::kMaxConfigFileBytes, '#'));
  EXPECT_EQ(error_of(fits), "");
  EXPECT_NE(error_of(files.path("missing.yaml")).find("cannot open: No such file or directory"), std::string::npos);
}

TEST(InputFile, ThePlantCommandRefusesAnEndlessFileWithExit2) {
  Files files;
  const legbench::test::CliRun run = legbench::test::run_legbench("plant /dev/zero", files.dir());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("/dev/zero: cannot open: a character device, not a regular file"), std::string::npos) << run.err;
}

TEST(RunFolder, ANameThatWouldLeaveTheRunsFolderRefusesTheRunAndMakesNoFolder) {
  Files files;
  const std::string scenario = files.write("s.yaml", "name: ../../escaped\n" + kJoints);
  const fs::path out = files.dir() / "a" / "b" / "runs";
  const legbench::test::CliRun run = legbench::test::run_legbench(
      "run " + legbench::test::shell_quote(scenario) + " --lockstep --no-dds --quiet --out " +
          legbench::test::shell_quote(out.string()),
      files.dir());
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(scenario + ":1:7: name: the scenario's name has '/'"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(files.dir() / "a")) << "a folder was made for a refused run";
}

TEST(Gnuplot, AQuotedTitleCannotEndItsLine) {
  const std::string quoted = legbench::bench::gnuplot_quote("x\n!touch PWNED\n#'");
  EXPECT_EQ(quoted, "'x !touch PWNED #'''");
  EXPECT_THROW((void)legbench::bench::gnuplot_quote_path("/tmp/a\nb.png"), std::runtime_error);
}

TEST(Gnuplot, ATitleWithAShellCommandRunsNothing) {
  const auto gnuplot = legbench::bench::find_gnuplot();
  if (!gnuplot) GTEST_SKIP() << "gnuplot is not installed";
  Files files;
  files.write("samples.csv", "run_time_s,knee_target_rad\n0,0\n0.002,0.001\n");
  const fs::path marker = files.dir() / "PWNED";
  legbench::bench::FigureOptions options;
  options.title = "x\n!touch " + marker.string() + "\n#";
  try {
    (void)legbench::bench::draw_run_figures(*gnuplot, files.dir(), options);
  } catch (const std::runtime_error&) {
    // This samples.csv lacks most columns: gnuplot may fail; what matters is what it ran.
  }
  EXPECT_FALSE(fs::exists(marker)) << "gnuplot ran a shell command from the title";
}

TEST(TextEscaping, EveryFormatGetsItsQuoting) {
  using namespace legbench::bench;
  EXPECT_EQ(html_escaped("<img src=x onerror='a&b'>\"\x1b"), "&lt;img src=x onerror=&#39;a&amp;b&#39;&gt;&quot; ");
  EXPECT_EQ(markdown_escaped("**a** | [x](y)\n<b>_c_ d_e"), "\\*\\*a\\*\\* \\| \\[x\\](y) \\<b\\>\\_c\\_ d_e");
  EXPECT_EQ(plain_line("a\x1b[2Jb\nc"), "a [2Jb c");
  EXPECT_EQ(json_text(nlohmann::json("a\xff")), "\"a\xef\xbf\xbd\"");
}

TEST(TextChecks, Utf8Validation) {
  using legbench::config::is_valid_utf8;
  EXPECT_TRUE(is_valid_utf8("Zürich, 東京, 🦿"));
  EXPECT_FALSE(is_valid_utf8("\xc3"));          // cut off
  EXPECT_FALSE(is_valid_utf8("\xc0\xaf"));      // overlong '/'
  EXPECT_FALSE(is_valid_utf8("\xed\xa0\x80"));  // a surrogate
  EXPECT_FALSE(is_valid_utf8("\xf4\x90\x80\x80"));  // above U+10FFFF
  EXPECT_FALSE(is_valid_utf8("\x80"));
}

}  // namespace
