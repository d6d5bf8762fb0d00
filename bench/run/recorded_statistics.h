#pragma once
// The acceptance statistics taken from the run's recording after the run (samples.csv read back as a
// SamplesTable) rather than in the loop, because they need the whole run or the plant's forces:
//   motor duty      per joint, the RMS of the motor current over the run over the motor's nominal
//                   (max. continuous) current: the thermal load of the run, 1 = the motor's rating
//   stance force    the peak vertical ground force on the sole (heel + toe) over the gait, when the
//                   recording has the contact forces (emulated runs, a force plate)
// The model check (model_check.h) is the third of these.

#include "bench/run/acceptance.h"
#include "bench/run/samples_table.h"
#include "plant/drive_parameters.h"

namespace legbench::bench {

// Fills statistics.motor_duty and, when the contact is known, statistics.peak_stance_force_N.
// ground_contact: the scenario has a ground (without one there is no stance to judge).
void add_recorded_statistics(RunStatistics& statistics, const SamplesTable& samples, const plant::DriveSet& drives,
                             bool ground_contact);

}  // namespace legbench::bench
