// A command given a lab's security folder with a file missing, corrupt, or changed after signing:
// exit 2, naming the file (or, for what only Cyclone can tell, the role and its folder), before
// anything starts. The lab is made by the real `legbench security init`.

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/bench/security/security_test_support.h"
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using legbench::test::CliRun;
using legbench::test::read_file;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

class SecurityFiles : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_security_files_"};
  CliRun legbench(const std::string& args) { return run_legbench(args, dir_.dir()); }
  fs::path lab_ = legbench::test::make_lab(dir_.dir());
};

TEST_F(SecurityFiles, AMissingFileIsNamedAndExits2) {
  fs::remove(lab_ / "viewer/cert.pem");
  const CliRun record = legbench("record --out " + shell_quote(dir_.path("rec")) + " --security " + shell_quote(lab_.string()));
  EXPECT_EQ(record.exit_code, 2);
  EXPECT_NE(record.err.find((lab_ / "viewer/cert.pem").string() + ": missing"), std::string::npos) << record.err;

  fs::remove(lab_ / "governance.p7s");
  const CliRun run = legbench("run scenarios/acceptance_gait.yaml --lockstep --cycles 1 --out " + shell_quote(dir_.path("runs")) +
                              " --security " + shell_quote(lab_.string()));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find((lab_ / "governance.p7s").string() + ": missing"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir_.path("runs")));  // refused before anything started

  const CliRun dashboard = legbench("dashboard --port 0 --security " + shell_quote(lab_.string()) + " --role operator");
  EXPECT_EQ(dashboard.exit_code, 2);
  EXPECT_NE(dashboard.err.find((lab_ / "governance.p7s").string() + ": missing"), std::string::npos) << dashboard.err;
}

TEST_F(SecurityFiles, ACorruptFileIsNamedAndExits2) {
  std::ofstream(lab_ / "viewer/key.pem") << "not a key\n";
  const CliRun record = legbench("record --out " + shell_quote(dir_.path("rec")) + " --security " + shell_quote(lab_.string()));
  EXPECT_EQ(record.exit_code, 2);
  EXPECT_NE(record.err.find((lab_ / "viewer/key.pem").string() + ": not a PEM private key"), std::string::npos) << record.err;
}

TEST_F(SecurityFiles, APermissionsDocumentChangedAfterSigningIsRefusedByCyclone) {
  // Well-formed, so the files pass the first look; the signature no longer matches, so Cyclone refuses
  // the participant, and the command says which role's files it was given.
  std::string text = read_file(lab_ / "viewer/permissions.p7s");
  text.replace(text.find("<deny_rule>"), 11, "<allow_rule");
  std::ofstream(lab_ / "viewer/permissions.p7s") << text;
  const CliRun record = legbench("record --out " + shell_quote(dir_.path("rec")) + " --duration 1 --domain " +
                                 std::to_string(legbench::test::security_test_domain()) + " --security " +
                                 shell_quote(lab_.string()));
  EXPECT_EQ(record.exit_code, 2);
  EXPECT_NE(record.err.find("as viewer"), std::string::npos) << record.err;
  EXPECT_NE(record.err.find((lab_ / "viewer/permissions.p7s").string()), std::string::npos) << record.err;
}

}  // namespace
