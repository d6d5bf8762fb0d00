// Drive units: joint SI <-> EPOS4 units, with values worked out by hand from plant/params/drives.yaml.
//
// knee (and ankle_pf): DCX 35 L (nominal torque 120 mNm), GP 42 C 16:1, ball screw lead 10 mm on a
// 12 mm lever, ENX 16 EASY 1024 cpt = 4096 quadrature counts per motor turn.
//   N = 16 x 2 pi x 12 / 10 = 120.637...;  increments per joint rad = 4096 N / (2 pi) = 4096 x 16 x 1.2
//   = 78643.2;  rpm per joint rad/s = N 60 / (2 pi) = 16 x 1.2 x 60 = 1152;  1000 per mille = 0.12 N
//   = 14.476 N m at the joint.
// ankle_ie: the same motor and encoder, GP40 15:1, spur stage 4:1: N = 60;  increments per joint rad =
//   4096 x 60 / (2 pi) = 39113.92;  rpm per joint rad/s = 3600 / (2 pi) = 572.96;  1000 per mille =
//   0.12 x 60 = 7.2 N m.

#include <legbench/drivers/cia402/drive_units.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>

namespace legbench::cia402 {

template <class T>
void PrintTo(const Converted<T>& converted, std::ostream* out) {
  *out << +converted.value << " (" << converted.status << ")";
}

namespace {

// The drive trains as drives.yaml describes them, in the numbers the conversion reads.
// knee: 4096 quadrature counts, N = 16 x 2 pi x 12 / 10, DCX 35 L nominal torque 120 mNm.
DriveTrainNumbers knee_drive() {
  return {.joint = "knee",
          .quadrature_counts_per_motor_turn = 4096,
          .total_ratio = 16 * 2 * std::numbers::pi * 0.012 / 0.010,
          .rated_torque_Nm = 0.120};
}

// ankle_ie: GP40 15:1 and a 4:1 spur stage.
DriveTrainNumbers ankle_ie_drive() {
  DriveTrainNumbers drive = knee_drive();
  drive.joint = "ankle_ie";
  drive.total_ratio = 15 * 4;
  return drive;
}

const DriveUnits kKnee = make_drive_units(knee_drive());
const DriveUnits kAnkleIe = make_drive_units(ankle_ie_drive());

constexpr ConversionStatus kInRange = ConversionStatus::in_range;
constexpr ConversionStatus kHigh = ConversionStatus::clamped_high;
constexpr ConversionStatus kLow = ConversionStatus::clamped_low;

// ------------------------------------------------------------------------------------------------

TEST(DriveUnits, FactorsFromDrivesYaml) {
  EXPECT_NEAR(kKnee.total_ratio, 16 * 2 * std::numbers::pi * 1.2, 1e-12);
  EXPECT_NEAR(kKnee.increments_per_joint_rad(), 78643.2, 1e-6);
  EXPECT_NEAR(kKnee.velocity_units_per_joint_radps(), 1152.0, 1e-9);
  EXPECT_NEAR(1000.0 / kKnee.permille_per_joint_Nm(), 14.476458947741767, 1e-9);

  EXPECT_DOUBLE_EQ(kAnkleIe.total_ratio, 60.0);
  EXPECT_NEAR(kAnkleIe.increments_per_joint_rad(), 245760.0 / (2 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(kAnkleIe.increments_per_joint_rad(), 39113.9188, 1e-4);
  EXPECT_NEAR(1000.0 / kAnkleIe.permille_per_joint_Nm(), 7.2, 1e-12);
}

TEST(DriveUnits, MakeDriveUnitsNamesTheBadField) {
  DriveTrainNumbers drive = knee_drive();
  drive.quadrature_counts_per_motor_turn = 0;
  try {
    make_drive_units(drive);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("drive 'knee'"), std::string::npos) << message;
    EXPECT_NE(message.find("encoder.quadrature_counts_per_turn"), std::string::npos) << message;
    EXPECT_NE(message.find("got 0"), std::string::npos) << message;
  }
  drive = knee_drive();
  drive.rated_torque_Nm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(make_drive_units(drive), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------------
// Rounding and saturation

TEST(RoundToDrive, NearestWithHalvesAwayFromZero) {
  EXPECT_EQ(round_to_drive<std::int32_t>(2.5), (Converted<std::int32_t>{3, kInRange}));
  EXPECT_EQ(round_to_drive<std::int32_t>(-2.5), (Converted<std::int32_t>{-3, kInRange}));
  EXPECT_EQ(round_to_drive<std::int32_t>(2.4999999999999996), (Converted<std::int32_t>{2, kInRange}));
  // The classic trap of floor(x + 0.5): the largest double below 0.5 rounds to 0, not 1.
  EXPECT_EQ(round_to_drive<std::int32_t>(0.49999999999999994), (Converted<std::int32_t>{0, kInRange}));
  EXPECT_EQ(round_to_drive<std::int32_t>(-0.49999999999999994), (Converted<std::int32_t>{0, kInRange}));
  EXPECT_EQ(round_to_drive<std::int32_t>(-7.6), (Converted<std::int32_t>{-8, kInRange}));
}

TEST(RoundToDrive, ClampsToTheTypeAndSaysSo) {
  using I16 = Converted<std::int16_t>;
  EXPECT_EQ(round_to_drive<std::int16_t>(32767.4), (I16{32767, kInRange}));
  EXPECT_EQ(round_to_drive<std::int16_t>(32767.5), (I16{32767, kHigh}));
  EXPECT_EQ(round_to_drive<std::int16_t>(-32768.4), (I16{-32768, kInRange}));
  EXPECT_EQ(round_to_drive<std::int16_t>(-32768.5), (I16{-32768, kLow}));
  EXPECT_EQ(round_to_drive<std::int16_t>(std::numeric_limits<double>::infinity()), (I16{32767, kHigh}));
  EXPECT_EQ(round_to_drive<std::int16_t>(-std::numeric_limits<double>::infinity()), (I16{-32768, kLow}));
  EXPECT_EQ(round_to_drive<std::int16_t>(std::numeric_limits<double>::quiet_NaN()),
            (I16{0, ConversionStatus::not_a_number}));

  using I32 = Converted<std::int32_t>;
  EXPECT_EQ(round_to_drive<std::int32_t>(2147483647.4), (I32{2147483647, kInRange}));
  EXPECT_EQ(round_to_drive<std::int32_t>(2147483647.5), (I32{2147483647, kHigh}));
  EXPECT_EQ(round_to_drive<std::int32_t>(-2147483648.5), (I32{-2147483647 - 1, kLow}));

  using U16 = Converted<std::uint16_t>;
  EXPECT_EQ(round_to_drive<std::uint16_t>(-0.4), (U16{0, kInRange}));
  EXPECT_EQ(round_to_drive<std::uint16_t>(-0.5), (U16{0, kLow}));
  EXPECT_EQ(round_to_drive<std::uint16_t>(65535.5), (U16{65535, kHigh}));

  EXPECT_TRUE((Converted<std::int16_t>{1, kHigh}.saturated()));
  EXPECT_FALSE((Converted<std::int16_t>{0, ConversionStatus::not_a_number}.saturated()));
  EXPECT_FALSE((Converted<std::int16_t>{0, ConversionStatus::not_a_number}.ok()));
}

// ------------------------------------------------------------------------------------------------
// Position

TEST(Position, KnownValues) {
  EXPECT_EQ(position_to_drive(kKnee, 1.0), (Converted<std::int32_t>{78643, kInRange}));    // 78643.2
  EXPECT_EQ(position_to_drive(kKnee, 0.5), (Converted<std::int32_t>{39322, kInRange}));    // 39321.6
  EXPECT_EQ(position_to_drive(kKnee, -0.5), (Converted<std::int32_t>{-39322, kInRange}));
  EXPECT_EQ(position_to_drive(kAnkleIe, 1.0), (Converted<std::int32_t>{39114, kInRange}));  // 39113.92
  // One motor turn is 4096 increments: a joint angle of 2 pi / N.
  EXPECT_EQ(position_to_drive(kKnee, 2 * std::numbers::pi / kKnee.total_ratio).value, 4096);
  EXPECT_NEAR(position_from_drive(kKnee, 78643), 78643 / 78643.2, 1e-12);
}

TEST(Position, HomeOffsetIsTheCountAtJointZero) {
  DriveUnits homed = kKnee;
  homed.home_offset_increments = 100000;
  EXPECT_EQ(position_to_drive(homed, 0.0).value, 100000);
  EXPECT_EQ(position_to_drive(homed, 1.0).value, 178643);
  EXPECT_EQ(position_to_drive(homed, -1.0).value, 21357);  // 100000 - 78643.2 = 21356.8
  EXPECT_DOUBLE_EQ(position_from_drive(homed, 100000), 0.0);
}

TEST(Position, RoundTripIsWithinHalfAnIncrement) {
  for (const DriveUnits& base : {kKnee, kAnkleIe}) {
    DriveUnits units = base;
    units.home_offset_increments = -1234567;
    const double increment_rad = 1.0 / units.increments_per_joint_rad();
    for (int i = -3000; i <= 3000; ++i) {
      const double angle = i * 1e-3 + 1.234e-7;  // -3 .. 3 rad, off the increment grid
      const Converted<std::int32_t> increments = position_to_drive(units, angle);
      ASSERT_TRUE(increments.ok());
      const double back = position_from_drive(units, increments.value);
      ASSERT_LE(std::abs(back - angle), 0.5 * increment_rad * (1 + 1e-9)) << angle;
    }
  }
}

TEST(Position, SaturatesAtTheEndsOfInteger32) {
  // 2^31 increments are 27306 rad of knee: only a broken set-point gets there.
  EXPECT_EQ(position_to_drive(kKnee, 1e5), (Converted<std::int32_t>{2147483647, kHigh}));
  EXPECT_EQ(position_to_drive(kKnee, -1e5), (Converted<std::int32_t>{-2147483647 - 1, kLow}));
  DriveUnits homed = kKnee;
  homed.home_offset_increments = 1000;
  // The difference is taken in 64 bits: no overflow at the end of the range.
  EXPECT_DOUBLE_EQ(position_from_drive(homed, std::numeric_limits<std::int32_t>::min()),
                   (-2147483648.0 - 1000.0) / kKnee.increments_per_joint_rad());
  // Spans (following error window 6065h) are unsigned and carry no offset.
  EXPECT_EQ(position_span_to_drive(homed, 0.01), (Converted<std::uint32_t>{786, kInRange}));  // 786.4
  EXPECT_EQ(position_span_to_drive(homed, -0.01), (Converted<std::uint32_t>{0, kLow}));
}

// ------------------------------------------------------------------------------------------------
// Velocity

TEST(Velocity, KnownValues) {
  EXPECT_EQ(velocity_to_drive(kKnee, 1.0), (Converted<std::int32_t>{1152, kInRange}));
  EXPECT_EQ(velocity_to_drive(kKnee, -7.0), (Converted<std::int32_t>{-8064, kInRange}));
  EXPECT_EQ(velocity_to_drive(kAnkleIe, 1.0), (Converted<std::int32_t>{573, kInRange}));  // 572.96
  // The gearhead's 8000 rpm input limit is the knee's top speed: 8000 / 1152 = 6.944 rad/s
  // (drives.yaml: "top joint speed 6.95 rad/s").
  EXPECT_NEAR(velocity_from_drive(kKnee, 8000), 6.9444444444, 1e-9);
  EXPECT_EQ(velocity_limit_to_drive(kKnee, 8000.0 / 1152.0), (Converted<std::uint32_t>{8000, kInRange}));
}

TEST(Velocity, FinerVelocityUnit) {
  DriveUnits deci_rpm = kKnee;
  deci_rpm.velocity_unit_rpm = 0.1;
  EXPECT_EQ(velocity_to_drive(deci_rpm, 1.0).value, 11520);
  EXPECT_NEAR(velocity_from_drive(deci_rpm, 11520), 1.0, 1e-12);
}

TEST(Velocity, RoundTripIsWithinHalfAUnit) {
  for (const DriveUnits& units : {kKnee, kAnkleIe}) {
    const double unit_radps = 1.0 / units.velocity_units_per_joint_radps();
    for (int i = -1000; i <= 1000; ++i) {
      const double velocity = i * 0.01 + 3.1e-6;  // -10 .. 10 rad/s
      const Converted<std::int32_t> drive = velocity_to_drive(units, velocity);
      ASSERT_TRUE(drive.ok());
      ASSERT_LE(std::abs(velocity_from_drive(units, drive.value) - velocity), 0.5 * unit_radps * (1 + 1e-9));
    }
  }
}

// ------------------------------------------------------------------------------------------------
// Torque

TEST(Torque, KnownValues) {
  EXPECT_EQ(torque_to_drive(kKnee, 14.476458947741767), (Converted<std::int16_t>{1000, kInRange}));
  EXPECT_EQ(torque_to_drive(kKnee, 10.0), (Converted<std::int16_t>{691, kInRange}));  // 690.78
  EXPECT_EQ(torque_to_drive(kKnee, -10.0), (Converted<std::int16_t>{-691, kInRange}));
  EXPECT_NEAR(torque_from_drive(kKnee, 500), 7.2382294738708835, 1e-9);
  EXPECT_EQ(torque_to_drive(kAnkleIe, 3.6), (Converted<std::int16_t>{500, kInRange}));
  EXPECT_EQ(torque_to_drive(kAnkleIe, 1.0), (Converted<std::int16_t>{139, kInRange}));  // 138.89
  EXPECT_EQ(motor_torque_to_drive(kKnee, 0.06), (Converted<std::int16_t>{500, kInRange}));
  EXPECT_NEAR(motor_torque_from_drive(kKnee, 250), 0.03, 1e-15);
  EXPECT_EQ(torque_limit_to_drive(kKnee, 14.476458947741767), (Converted<std::uint16_t>{1000, kInRange}));
}

TEST(Torque, SaturatesAtTheEndsOfInteger16) {
  // 32767 per mille = 474.4 N m at the knee.
  EXPECT_EQ(torque_to_drive(kKnee, 500.0), (Converted<std::int16_t>{32767, kHigh}));
  EXPECT_EQ(torque_to_drive(kKnee, -500.0), (Converted<std::int16_t>{-32768, kLow}));
  EXPECT_EQ(torque_to_drive(kKnee, std::numeric_limits<double>::quiet_NaN()),
            (Converted<std::int16_t>{0, ConversionStatus::not_a_number}));
  EXPECT_EQ(torque_limit_to_drive(kKnee, -1.0), (Converted<std::uint16_t>{0, kLow}));
  EXPECT_EQ(torque_limit_to_drive(kKnee, 1000.0), (Converted<std::uint16_t>{65535, kHigh}));
}

TEST(Torque, RoundTripIsWithinHalfAPerMille) {
  for (const DriveUnits& units : {kKnee, kAnkleIe}) {
    const double permille_Nm = 1.0 / units.permille_per_joint_Nm();
    for (int i = -1500; i <= 1500; ++i) {
      const double torque = i * 0.1 + 1.7e-5;  // -150 .. 150 N m
      const Converted<std::int16_t> drive = torque_to_drive(units, torque);
      ASSERT_TRUE(drive.ok()) << torque;
      ASSERT_LE(std::abs(torque_from_drive(units, drive.value) - torque), 0.5 * permille_Nm * (1 + 1e-9));
    }
  }
}

// ------------------------------------------------------------------------------------------------
// Current

TEST(Current, MilliamperesAsTheEpos4ReportsThem) {
  EXPECT_EQ(current_to_drive(1.5), (Converted<std::int32_t>{1500, kInRange}));
  EXPECT_EQ(current_to_drive(4.26), (Converted<std::int32_t>{4260, kInRange}));  // DCX 35 L nominal
  EXPECT_EQ(current_to_drive(-0.0004), (Converted<std::int32_t>{0, kInRange}));
  EXPECT_EQ(current_to_drive(-70.2), (Converted<std::int32_t>{-70200, kInRange}));  // ~ stall current
  EXPECT_DOUBLE_EQ(current_from_drive(4260), 4.26);
}

// ------------------------------------------------------------------------------------------------

// Everything above is usable at compile time: no allocation, no I/O.
constexpr DriveUnits kAnkleIeAtCompileTime{
    .increments_per_motor_turn = 4096, .total_ratio = 60, .rated_torque_Nm = 0.12};
static_assert(position_to_drive(kAnkleIeAtCompileTime, 1.0).value == 39114);
static_assert(velocity_to_drive(kAnkleIeAtCompileTime, 1.0).value == 573);
static_assert(torque_to_drive(kAnkleIeAtCompileTime, 3.6).value == 500);
static_assert(torque_to_drive(kAnkleIeAtCompileTime, 1e6).status == ConversionStatus::clamped_high);

}  // namespace
}  // namespace legbench::cia402
