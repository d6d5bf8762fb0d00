#include <legbench/bench/config/drive_data_units.h>

namespace legbench::config {

cia402::DriveUnits drive_units(const plant::DriveParameters& drive, std::int32_t home_offset_increments) {
  return cia402::make_drive_units({.joint = drive.joint,
                                   .quadrature_counts_per_motor_turn =
                                       static_cast<double>(drive.encoder.quadrature_counts_per_turn),
                                   .total_ratio = plant::total_ratio(drive),
                                   .rated_torque_Nm = drive.motor.nominal_torque_Nm},
                                  home_offset_increments);
}

}  // namespace legbench::config
