#pragma once
// The CiA 402 drive units of a joint from its drive data: the drive profile takes plain numbers
// (drivers/cia402/drive_units.h) and knows no plant model; this is where the two meet.

#include <cstdint>

#include <legbench/drivers/cia402/drive_units.h>
#include <legbench/plant/drive_parameters.h>

namespace legbench::config {

// Quadrature counts per motor turn, gearhead x linkage ratio, the motor's nominal torque as the rated
// torque. Throws std::invalid_argument naming the joint and the field when one is not positive.
cia402::DriveUnits drive_units(const plant::DriveParameters& drive, std::int32_t home_offset_increments = 0);

}  // namespace legbench::config
