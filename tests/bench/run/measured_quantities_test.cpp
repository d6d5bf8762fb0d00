// What `legbench check` reads back of a run's drives (measured_quantities.h): the lines the daemon
// writes, as it writes them (describe() of a missing object, the profile's own lines), each turning off
// what it names for its joint only; and an event's text cut to 159 characters still says it.
#include <legbench/bench/run/measured_quantities.h>

#include <string>

#include <gtest/gtest.h>

#include <legbench/bench/run/drive_probe.h>
#include <legbench/drivers/cia402/objects.h>

namespace legbench::bench {
namespace {

using config::DriveProfileKind;

MissingObject missing(int joint, canopen::ObjectAddress object, const char* name) {
  MissingObject m;
  m.joint = joint;
  m.node = static_cast<std::uint8_t>(joint + 1);
  m.item = ProbeItem{.object = object, .name = name, .required = false, .feature = DriveFeature::none, .when_missing = ""};
  m.abort = canopen::AbortCode::object_does_not_exist;
  return m;
}

TEST(MeasuredQuantities, TheProfilesLinesTurnOffTheCurrentAndTheTemperatureOfTheirJoint) {
  MeasuredQuantities measured;
  EXPECT_TRUE(measured.take_feature_off_line(current_not_measured_line(1, 2, DriveProfileKind::cia402)));
  EXPECT_TRUE(measured.take_feature_off_line(temperature_not_read_line(1, 2, DriveProfileKind::cia402)));
  EXPECT_EQ(measured.current, (std::array<bool, 3>{true, false, true}));
  EXPECT_EQ(measured.temperature, (std::array<bool, 3>{true, false, true}));
  EXPECT_EQ(current_not_measured_line(0, 1, DriveProfileKind::cia402),
            "knee (node 1, profile cia402): the motor current is not measured (no standard object): current checks "
            "not measured, the current column 0");
}

TEST(MeasuredQuantities, AMissingTemperatureObjectTurnsOffTheTemperatureOnly) {
  const std::string line = describe(missing(2, cia402::epos4::kMotorTemperature.address, "motor temperature (maxon)"),
                                    "epos4") +
                           ": temperature checks not measured";
  MeasuredQuantities measured;
  EXPECT_TRUE(measured.take_feature_off_line(line)) << line;
  EXPECT_EQ(measured.temperature, (std::array<bool, 3>{true, true, false}));
  EXPECT_EQ(measured.current, (std::array<bool, 3>{true, true, true}));
  // As the Event topic carries it (159 characters): the start says it.
  MeasuredQuantities from_event;
  EXPECT_TRUE(from_event.take_feature_off_line(line.substr(0, 159)));
  EXPECT_EQ(from_event.temperature, measured.temperature);
}

TEST(MeasuredQuantities, OtherFeaturesAndOtherLinesChangeNothing) {
  MeasuredQuantities measured;
  EXPECT_FALSE(measured.take_feature_off_line(
      describe(missing(0, {0x1016, 0x01}, "consumer heartbeat time"), "cia402") + ": the drive does not watch the master"));
  // The power stage's temperature (3201h:01) is not the motor's.
  EXPECT_FALSE(measured.take_feature_off_line(describe(missing(0, {0x3201, 0x01}, "power stage"), "epos4")));
  EXPECT_FALSE(measured.take_feature_off_line("phase gait"));
  EXPECT_FALSE(measured.take_feature_off_line("hip (node 4, profile cia402): the motor current is not measured"));
  EXPECT_EQ(measured.current, (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(measured.temperature, (std::array<bool, 3>{true, true, true}));
}

TEST(MeasuredQuantities, ACia402ProfileMeasuresNeitherAnEpos4Both) {
  MeasuredQuantities measured;
  measured.take_profile(0, DriveProfileKind::epos4);
  measured.take_profile(2, DriveProfileKind::cia402);
  EXPECT_EQ(measured.current, (std::array<bool, 3>{true, true, false}));
  EXPECT_EQ(measured.temperature, (std::array<bool, 3>{true, true, false}));
}

}  // namespace
}  // namespace legbench::bench
