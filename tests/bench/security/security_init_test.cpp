// `legbench security init DIR`, the real command with the real openssl: every file of a lab, private
// keys readable by their owner only, the signed documents accepted by `openssl smime -verify` against
// the lab CA, the certificates by `openssl verify`, each role's permissions for its certificate's
// subject; a folder not empty is refused without --force.

#include <sys/stat.h>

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
using legbench::test::run_command;
using legbench::test::run_legbench;
using legbench::test::shell_quote;

constexpr const char* kRoles[] = {"service", "operator", "ci", "viewer"};

class SecurityInit : public ::testing::Test {
 protected:
  legbench::test::TestDirectory dir_{"legbench_security_"};
  CliRun legbench(const std::string& args) { return run_legbench(args, dir_.dir()); }
  CliRun shell(const std::string& command) { return run_command(command, dir_.dir()); }
  fs::path lab_ = legbench::test::make_lab(dir_.dir());
  std::string lab(const std::string& name) const { return shell_quote((lab_ / name).string()); }
};

unsigned mode_of(const fs::path& file) {
  struct stat info {};
  return ::stat(file.c_str(), &info) == 0 ? (info.st_mode & 07777U) : 0U;
}

TEST_F(SecurityInit, HelpIsTheManual) {
  const CliRun help = legbench("security init --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* text : {"Examples:", "DIR", "--bench", "--days", "--force", "Exit status"}) {
    EXPECT_NE(help.out.find(text), std::string::npos) << text;
  }
}

TEST_F(SecurityInit, MakesEveryFileWithTheKeysReadableByTheirOwnerOnly) {
  for (const char* file : {"ca/cert.pem", "ca/key.pem", "governance.p7s"}) EXPECT_TRUE(fs::is_regular_file(lab_ / file)) << file;
  EXPECT_EQ(mode_of(lab_ / "ca/key.pem"), 0600U);
  for (const std::string role : kRoles) {
    for (const char* file : {"cert.pem", "key.pem", "permissions.p7s"}) {
      EXPECT_TRUE(fs::is_regular_file(lab_ / role / file)) << role << "/" << file;
    }
    EXPECT_EQ(mode_of(lab_ / role / "key.pem"), 0600U) << role;
  }
  // Nothing else: no request or unsigned document left behind.
  std::size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(lab_)) files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 3U + 3U * 4U);
}

TEST_F(SecurityInit, OpensslAcceptsTheSignedDocumentsAndTheCertificates) {
  const std::string verify = "openssl smime -verify -text -CAfile " + lab("ca/cert.pem") + " -out /dev/null -in ";
  const CliRun governance = shell(verify + lab("governance.p7s"));
  EXPECT_EQ(governance.exit_code, 0) << governance.err;
  for (const std::string role : kRoles) {
    const CliRun permissions = shell(verify + lab(role + "/permissions.p7s"));
    EXPECT_EQ(permissions.exit_code, 0) << role << ": " << permissions.err;
    const CliRun certificate = shell("openssl verify -CAfile " + lab("ca/cert.pem") + " " + lab(role + "/cert.pem"));
    EXPECT_EQ(certificate.exit_code, 0) << role << ": " << certificate.out << certificate.err;
    // The grant is for the certificate's own subject, as the access-control plugin compares them.
    const CliRun subject = shell("openssl x509 -noout -subject -nameopt RFC2253 -in " + lab(role + "/cert.pem"));
    EXPECT_EQ(subject.out, "subject=CN=" + role + ",OU=test,O=legbench\n");
    EXPECT_NE(read_file(lab_ / role / "permissions.p7s").find("<subject_name>CN=" + role + ",OU=test,O=legbench</subject_name>"),
              std::string::npos)
        << role;
  }
  // A document changed after signing is refused: the check above can fail.
  std::string text = read_file(lab_ / "governance.p7s");
  text.replace(text.find("<data_protection_kind>ENCRYPT"), 29, "<data_protection_kind>NONE   ");
  std::ofstream(lab_ / "tampered.p7s") << text;
  EXPECT_NE(shell(verify + lab("tampered.p7s")).exit_code, 0);
}

TEST_F(SecurityInit, TheGovernanceProtectsEveryLegbenchTopicAndAdmitsNoUnauthenticatedParticipant) {
  const std::string governance = read_file(lab_ / "governance.p7s");
  for (const char* rule : {"<allow_unauthenticated_participants>false<", "<enable_join_access_control>true<",
                           "<discovery_protection_kind>ENCRYPT<", "<liveliness_protection_kind>ENCRYPT<",
                           "<topic_expression>legbench/*<", "<enable_read_access_control>true<",
                           "<enable_write_access_control>true<", "<metadata_protection_kind>ENCRYPT<",
                           "<data_protection_kind>ENCRYPT<", "<min>0</min><max>230</max>"}) {
    EXPECT_NE(governance.find(rule), std::string::npos) << rule;
  }
}

TEST_F(SecurityInit, AFolderThatIsNotEmptyIsRefusedUnlessForced) {
  const std::string ca_before = read_file(lab_ / "ca/cert.pem");
  const CliRun again = legbench("security init " + shell_quote(lab_.string()));
  EXPECT_EQ(again.exit_code, 2);
  EXPECT_NE(again.err.find(lab_.string() + ": exists and is not empty"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(read_file(lab_ / "ca/cert.pem"), ca_before);

  const CliRun forced = legbench("security init " + shell_quote(lab_.string()) + " --force");
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_NE(read_file(lab_ / "ca/cert.pem"), ca_before);
  EXPECT_EQ(mode_of(lab_ / "viewer/key.pem"), 0600U);
}

TEST_F(SecurityInit, BadArgumentsAreUsageErrors) {
  EXPECT_EQ(legbench("security init " + shell_quote(dir_.path("x")) + " --bench 'a/b'").exit_code, 2);
  EXPECT_EQ(legbench("security init " + shell_quote(dir_.path("y")) + " --days 0").exit_code, 2);
  EXPECT_EQ(legbench("security").exit_code, 2);
  EXPECT_FALSE(fs::exists(dir_.path("x")));
}

}  // namespace
