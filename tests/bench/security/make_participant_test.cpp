// make_participant (bench/telemetry/dds_security.h) in this process, with a lab made by the real
// `legbench security init`: the plugins are found in Debian's libddsc, a secured participant is made,
// a second identity on a domain the process already uses is refused (Cyclone would silently keep the
// first one's permissions), and so is a domain the governance cannot cover.

#include <filesystem>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include <legbench/bench/telemetry/cyclone_config.h>
#include <legbench/bench/telemetry/dds_entities.h>
#include <legbench/bench/telemetry/dds_security.h>
#include "tests/bench/security/security_test_support.h"
#include "tests/support/test_directory.h"

namespace {

namespace fs = std::filesystem;
using namespace legbench::telemetry;

class MakeParticipant : public ::testing::Test {
 protected:
  void SetUp() override { ensure_cyclone_config(); }
  legbench::test::TestDirectory dir_{"legbench_make_participant_"};
  fs::path lab_ = legbench::test::make_lab(dir_.dir());
  std::uint32_t domain_ = legbench::test::security_test_domain();
};

TEST_F(MakeParticipant, FindsTheSecurityPluginsOfDebiansLibddsc) {
  const fs::path plugins = security_plugin_directory();
  ASSERT_FALSE(plugins.empty());
  for (const char* library : {"libdds_security_auth.so", "libdds_security_ac.so", "libdds_security_crypto.so"}) {
    EXPECT_TRUE(fs::is_regular_file(plugins / library)) << plugins / library;
  }
}

TEST_F(MakeParticipant, ASecondIdentityOnADomainOfThisProcessIsRefusedUntilTheFirstIsGone) {
  {
    const DdsEntity first(make_participant(domain_, load_security_identity(lab_, "operator")));
    EXPECT_GT(first.get(), 0);
    // The same identity again is fine (one role, several participants).
    const DdsEntity same(make_participant(domain_, load_security_identity(lab_, "operator")));
    EXPECT_GT(same.get(), 0);
    try {
      make_participant(domain_, load_security_identity(lab_, "viewer"));
      ADD_FAILURE() << "a viewer beside an operator on one domain of one process was made";
    } catch (const TelemetryError& error) {
      EXPECT_NE(std::string(error.what()).find("as viewer: this process is already"), std::string::npos) << error.what();
    }
    // Another domain has plugins of its own: the viewer is made there.
    const DdsEntity elsewhere(make_participant(domain_ == 230 ? 229 : domain_ + 1, load_security_identity(lab_, "viewer")));
    EXPECT_GT(elsewhere.get(), 0);
  }
  // Once the domain has no participant left in this process, it takes another identity.
  const DdsEntity viewer(make_participant(domain_, load_security_identity(lab_, "viewer")));
  EXPECT_GT(viewer.get(), 0);
}

TEST_F(MakeParticipant, ADomainTheGovernanceCannotCoverIsRefused) {
  try {
    make_participant(231, load_security_identity(lab_, "viewer"));
    ADD_FAILURE() << "a secured participant on domain 231 was made";
  } catch (const TelemetryError& error) {
    EXPECT_NE(std::string(error.what()).find("domains 0..230 only"), std::string::npos) << error.what();
  }
}

TEST_F(MakeParticipant, WithoutAnIdentityItIsAPlainParticipant) {
  const DdsEntity plain(make_participant(domain_, std::nullopt));
  EXPECT_GT(plain.get(), 0);
}

}  // namespace
