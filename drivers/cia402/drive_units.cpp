#include <legbench/drivers/cia402/drive_units.h>

#include <cmath>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace legbench::cia402 {

namespace {

void require_positive(const DriveTrainNumbers& drive, const char* field, double value) {
  if (std::isfinite(value) && value > 0.0) return;
  std::ostringstream message;
  message << "drive '" << drive.joint << "': " << field << " must be a positive number (got " << value
          << "); check plant/params/drives.yaml";
  throw std::invalid_argument(message.str());
}

}  // namespace

DriveUnits make_drive_units(const DriveTrainNumbers& drive, std::int32_t home_offset_increments) {
  DriveUnits units;
  units.increments_per_motor_turn = drive.quadrature_counts_per_motor_turn;
  units.total_ratio = drive.total_ratio;
  units.rated_torque_Nm = drive.rated_torque_Nm;
  units.home_offset_increments = home_offset_increments;
  require_positive(drive, "encoder.quadrature_counts_per_turn", units.increments_per_motor_turn);
  require_positive(drive, "total ratio (gearhead x linkage)", units.total_ratio);
  require_positive(drive, "motor.nominal_torque (the rated torque of per-mille torques)",
                   units.rated_torque_Nm);
  return units;
}

std::string_view to_string(ConversionStatus status) {
  switch (status) {
    case ConversionStatus::in_range:
      return "in range";
    case ConversionStatus::clamped_high:
      return "clamped high";
    case ConversionStatus::clamped_low:
      return "clamped low";
    case ConversionStatus::not_a_number:
      return "not a number";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& out, ConversionStatus status) { return out << to_string(status); }

}  // namespace legbench::cia402
