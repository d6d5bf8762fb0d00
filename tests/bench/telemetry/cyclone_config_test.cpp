// ensure_cyclone_config: the loopback config when CYCLONEDDS_URI is unset, the user's when set.

#include <legbench/bench/telemetry/cyclone_config.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace {

using namespace legbench::telemetry;

// Restores CYCLONEDDS_URI as it was before the test.
class CycloneUriTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* value = std::getenv(kCycloneUriVariable)) saved_ = value;
  }
  void TearDown() override {
    if (saved_) {
      ::setenv(kCycloneUriVariable, saved_->c_str(), 1);
    } else {
      ::unsetenv(kCycloneUriVariable);
    }
  }
  std::optional<std::string> saved_;
};

TEST_F(CycloneUriTest, UnsetVariablePointsAtTheLoopbackConfig) {
  ::unsetenv(kCycloneUriVariable);
  const CycloneConfig config = ensure_cyclone_config();
  EXPECT_EQ(config.source, CycloneConfigSource::loopback);
  const std::filesystem::path file = find_loopback_config();
  ASSERT_FALSE(file.empty());
  EXPECT_EQ(file.filename(), kLoopbackConfigFileName);
  EXPECT_EQ(config.uri, "file://" + file.string());
  const char* value = std::getenv(kCycloneUriVariable);
  ASSERT_NE(value, nullptr);
  EXPECT_EQ(std::string(value), config.uri);
  // And it is the loopback config: unicast on lo, no multicast.
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(text.str().find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(text.str().find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
}

TEST_F(CycloneUriTest, UsersSettingWins) {
  const std::string user = "file:///etc/lab-cyclonedds.xml";
  ::setenv(kCycloneUriVariable, user.c_str(), 1);
  const CycloneConfig config = ensure_cyclone_config();
  EXPECT_EQ(config.source, CycloneConfigSource::user);
  EXPECT_EQ(config.uri, user);
  EXPECT_EQ(std::string(std::getenv(kCycloneUriVariable)), user);
}

TEST_F(CycloneUriTest, AnEmptyUserSettingAlsoWins) {
  // An empty CYCLONEDDS_URI is how a user asks for Cyclone's built-in defaults.
  ::setenv(kCycloneUriVariable, "", 1);
  EXPECT_EQ(ensure_cyclone_config().source, CycloneConfigSource::user);
  EXPECT_EQ(std::string(std::getenv(kCycloneUriVariable)), "");
}

}  // namespace

namespace {

TEST(LoopbackConfigFile, FromABuildItIsTheSourceTreesFile) {
  // A test executable of a build finds the source tree above it (bench/config/data_paths.h).
  const std::filesystem::path source = std::filesystem::path(LEGBENCH_SOURCE_DIR) / "bench/telemetry" / kLoopbackConfigFileName;
  EXPECT_EQ(find_loopback_config(), std::filesystem::weakly_canonical(source));
}

}  // namespace
