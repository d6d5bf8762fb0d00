// The CMake package (cmake/cmake_package.cmake): the `dev` component alone, staged with `cmake --install
// --component dev`, and a consumer project written here (a CMakeLists.txt with find_package(legbench
// CONFIG) and a main.cpp) configured, built and run against it. What it prints must be what the
// project computes here: the leg model's Newton-Euler gravity torques at a pose, a CANopen heartbeat
// encoded and decoded, a torque in CiA 402 drive units.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/plant/leg_model.h>
#include <legbench/plant/newton_euler.h>
#include "tests/support/run_command.h"
#include "tests/support/test_directory.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;

constexpr const char* kConsumerCmake = R"(cmake_minimum_required(VERSION 3.25)
project(leg_consumer LANGUAGES CXX)
find_package(legbench 0.1 CONFIG REQUIRED)
add_executable(leg_consumer main.cpp)
target_link_libraries(leg_consumer PRIVATE legbench::plant legbench::drivers)
)";

// The pose and the drive train are the test's (Pose, kKnee below); the output one value a line.
constexpr const char* kConsumerMain = R"(#include <cstdio>
#include <string>

#include <legbench/drivers/canopen/nmt.h>
#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/plant/newton_euler.h>

int main() {
  using namespace legbench;
  const plant::LegModel model = plant::LegModel::build(plant::LegParameters{});
  const plant::JointVector q(0.4, -0.3, 0.1);
  const plant::JointVector gravity = plant::newton_euler_torques(model, q, plant::JointVector::Zero(),
                                                                 plant::JointVector::Zero());
  std::printf("%.17g\n%.17g\n%.17g\n", gravity[0], gravity[1], gravity[2]);

  const can::CanFrame frame = canopen::encode_heartbeat(canopen::NodeId{5}, canopen::NmtState::operational);
  std::printf("%03X", static_cast<unsigned>(frame.id()));
  for (const auto byte : frame.payload()) std::printf(" %02X", static_cast<unsigned>(byte));
  const auto heartbeat = canopen::decode_heartbeat(frame);
  std::printf("\n%s\n", heartbeat ? std::string(canopen::to_string(heartbeat->state)).c_str() : "undecodable");

  const cia402::DriveUnits knee = cia402::make_drive_units(
      {.joint = "knee", .quadrature_counts_per_motor_turn = 4096, .total_ratio = 120.0, .rated_torque_Nm = 0.12});
  std::printf("%d\n", static_cast<int>(cia402::torque_to_drive(knee, 10.0).value));
}
)";

std::string expected_output() {
  const plant::LegModel model = plant::LegModel::build(plant::LegParameters{});
  const plant::JointVector gravity = plant::newton_euler_torques(model, plant::JointVector(0.4, -0.3, 0.1),
                                                                 plant::JointVector::Zero(), plant::JointVector::Zero());
  std::ostringstream out;
  char line[64];
  for (int j = 0; j < 3; ++j) {
    std::snprintf(line, sizeof line, "%.17g\n", gravity[j]);
    out << line;
  }
  const can::CanFrame frame = canopen::encode_heartbeat(canopen::NodeId{5}, canopen::NmtState::operational);
  std::snprintf(line, sizeof line, "%03X", static_cast<unsigned>(frame.id()));
  out << line;
  for (const auto byte : frame.payload()) {
    std::snprintf(line, sizeof line, " %02X", static_cast<unsigned>(byte));
    out << line;
  }
  out << "\n" << canopen::to_string(canopen::NmtState::operational) << "\n";
  const cia402::DriveUnits knee = cia402::make_drive_units(
      {.joint = "knee", .quadrature_counts_per_motor_turn = 4096, .total_ratio = 120.0, .rated_torque_Nm = 0.12});
  out << cia402::torque_to_drive(knee, 10.0).value << "\n";
  return out.str();
}

void write_file(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// One stage for the suite: the install and the consumer's build are most of its time.
class CmakePackage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::string pattern = (fs::temp_directory_path() / "legbench-dev-stage-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    root_ = new fs::path(pattern);
    const CliRun install = run_command(std::string(LEGBENCH_CMAKE) + " --install " + shell_quote(LEGBENCH_BUILD_DIR) +
                                           " --component dev --prefix " + shell_quote(prefix().string()),
                                       *root_);
    ASSERT_EQ(install.exit_code, 0) << install.err;
  }
  static void TearDownTestSuite() {
    if (root_ != nullptr) fs::remove_all(*root_);
    delete root_;
    root_ = nullptr;
  }
  static fs::path prefix() { return *root_ / "usr"; }
  static fs::path* root_;
};
fs::path* CmakePackage::root_ = nullptr;

TEST_F(CmakePackage, AConsumerBuiltAgainstTheInstallComputesWhatTheProjectComputes) {
  ASSERT_NE(root_, nullptr);
  const fs::path source = *root_ / "consumer";
  const fs::path build = *root_ / "consumer-build";
  write_file(source / "CMakeLists.txt", kConsumerCmake);
  write_file(source / "main.cpp", kConsumerMain);
  // Only the stage: no package registry, no system legbench.
  const CliRun configure = run_command(std::string(LEGBENCH_CMAKE) + " -S " + shell_quote(source.string()) + " -B " +
                                           shell_quote(build.string()) + " -G Ninja -DCMAKE_PREFIX_PATH=" +
                                           shell_quote(prefix().string()) +
                                           " -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF",
                                       *root_);
  ASSERT_EQ(configure.exit_code, 0) << configure.out << configure.err;
  const std::string cache = read_file(build / "CMakeCache.txt");
  EXPECT_NE(cache.find("legbench_DIR:PATH=" + (prefix() / "lib/cmake/legbench").string()), std::string::npos);
  const CliRun compile = run_command(std::string(LEGBENCH_CMAKE) + " --build " + shell_quote(build.string()), *root_);
  ASSERT_EQ(compile.exit_code, 0) << compile.out << compile.err;

  const CliRun run = run_command(shell_quote((build / "leg_consumer").string()), *root_);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, expected_output());
  // 10 N m at a 120:1 joint is 83.3 mN m at the motor, 694 per mille of 120 mN m; the heartbeat 705h [05].
  EXPECT_NE(run.out.find("\n705 05\noperational\n694\n"), std::string::npos) << run.out;
}

// Only the two libraries' headers, each of them with everything it includes from the project.
TEST_F(CmakePackage, InstallsTheHeadersOfPlantAndDriversAndWhatTheyInclude) {
  ASSERT_NE(root_, nullptr);
  const fs::path include = prefix() / "include/legbench";
  for (const char* header : {"plant/newton_euler.h", "plant/simbody_leg.h", "drivers/can/bus.h",
                             "drivers/canopen/sdo.h", "drivers/cia402/drive_units.h", "drivers/master/canopen_master.h"}) {
    EXPECT_TRUE(fs::is_regular_file(include / header)) << header;
  }
  std::set<std::string> folders;
  for (const auto& entry : fs::directory_iterator(include)) folders.insert(entry.path().filename().string());
  EXPECT_EQ(folders, (std::set<std::string>{"drivers", "plant"}));
  std::set<std::string> driver_folders;
  for (const auto& entry : fs::directory_iterator(include / "drivers")) driver_folders.insert(entry.path().filename().string());
  EXPECT_EQ(driver_folders, (std::set<std::string>{"can", "canopen", "cia402", "master"}));

  const std::regex project_include(R"(#include\s*<legbench/([^>]+)>)");
  int headers = 0;
  for (const auto& entry : fs::recursive_directory_iterator(include)) {
    if (!entry.is_regular_file()) continue;
    EXPECT_EQ(entry.path().extension(), ".h") << entry.path();
    ++headers;
    const std::string text = read_file(entry.path());
    for (std::sregex_iterator match(text.begin(), text.end(), project_include), end; match != end; ++match) {
      EXPECT_TRUE(fs::is_regular_file(include / (*match)[1].str()))
          << entry.path() << " includes <legbench/" << (*match)[1] << ">, which is not installed";
    }
  }
  EXPECT_GT(headers, 50);
  for (const char* file : {"lib/cmake/legbench/legbench-config.cmake", "lib/cmake/legbench/legbench-config-version.cmake",
                           "lib/cmake/legbench/legbench-targets.cmake", "lib/liblegbench_plant.a", "lib/liblegbench_master.a"}) {
    EXPECT_TRUE(fs::is_regular_file(prefix() / file)) << file;
  }
  // The dev component is the CMake package only: the binary and its data are `runtime`.
  EXPECT_FALSE(fs::exists(prefix() / "bin"));
  EXPECT_FALSE(fs::exists(prefix() / "share/legbench"));
}

}  // namespace
}  // namespace legbench::test
