#pragma once
// The acceptance statistics taken from the run's recording after the run (samples.csv read back as a
// SamplesTable) rather than in the loop, because they need the whole run or the plant's forces:
//   motor duty      per joint, the RMS of the motor torque over the run (the reported 6077h, k_M times
//                   each period's mean current: the <joint>_torque_Nm column / N) over the motor's max.
//                   continuous torque (its data sheet's rating, k_M (I_N - I_0)): 1 = the rating. The
//                   current ripple within a period heats the winding too and is not in it; the drive
//                   temperature check (the emulator's winding model, 3201h:02) is the one that sees it
//   stance force    the peak vertical ground force on the sole (heel + toe) over the gait, when the
//                   recording has the contact forces (emulated runs, a force plate)
//   drive temperature  per joint, the highest of the drive's winding temperature 3201h:02 as the loop
//                   read it (temperature_poll.h; samples.csv's <joint>_temperature_C, NaN before the
//                   first reading), over the whole run; none when no reading came
//   late measurements  rows whose TPDO1 of some drive had not come by the next SYNC (measurement_age_cycles
//                   > 0): on a real bus the drives' or the bus's lateness, with drives emulated on this
//                   host its timing (host_timed_drives.h); none in a recording without the column
// The model check (model_check.h) is the third of these.

#include <legbench/bench/run/acceptance.h>
#include <legbench/bench/report/samples_table.h>
#include <legbench/plant/drive_parameters.h>

namespace legbench::bench {

// Fills statistics.motor_duty, the drive temperatures and, when the contact is known,
// statistics.peak_stance_force_N.
// ground_contact: the scenario has a ground (without one there is no stance to judge).
void add_recorded_statistics(RunStatistics& statistics, const SamplesTable& samples, const plant::DriveSet& drives,
                             bool ground_contact);
// The drive temperatures alone: statistics.drive_temperature_recorded when the table has the three
// <joint>_temperature_C columns (recordings made before them have not), and the peak of each.
void add_drive_temperatures(RunStatistics& statistics, const SamplesTable& samples);
// statistics.late_measurement_rows, when the table has measurement_age_cycles.
void add_late_measurements(RunStatistics& statistics, const SamplesTable& samples);

}  // namespace legbench::bench
