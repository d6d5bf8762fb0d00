#pragma once
// DriveProbe: before the bench configures anything, every object its drive profile lists
// (drive_profile.h) is read once by SDO on every drive, so that a drive lacking an object is found
// before a single write, with the node, the object and the drive's own abort code — not as the first
// configuration write that fails, halfway through (a slave without 1016h used to fail there, at
// 1016h:01, with nothing saying which objects a drive must have). The reads go through the master's
// queues like any transfer; nothing blocks. An object that does not answer (the SDO timeout) counts as
// missing too: the bench cannot rely on it.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <legbench/bench/run/drive_profile.h>
#include <legbench/drivers/canopen/sdo_abort.h>
#include <legbench/drivers/master/canopen_master.h>
#include <legbench/plant/leg_parameters.h>

namespace legbench::bench {

struct MissingObject {
  int joint = 0;
  std::uint8_t node = 0;
  ProbeItem item;
  canopen::AbortCode abort = canopen::AbortCode::general_error;
};

class DriveProbe {
 public:
  // Queues the reads. The probe must outlive them (their callbacks point at it).
  DriveProbe(master::CanopenMaster& master, const std::array<canopen::NodeId, plant::kJointCount>& nodes,
             std::array<std::vector<ProbeItem>, plant::kJointCount> items);
  DriveProbe(const DriveProbe&) = delete;
  DriveProbe& operator=(const DriveProbe&) = delete;

  bool done() const { return answered_ == expected_; }
  // In the order of the table, joint by joint.
  std::vector<MissingObject> missing() const;

 private:
  struct Read {
    ProbeItem item;
    bool answered = false;
    bool ok = false;
    canopen::AbortCode abort = canopen::AbortCode::general_error;
  };
  std::array<std::vector<Read>, plant::kJointCount> reads_;
  std::array<canopen::NodeId, plant::kJointCount> nodes_;
  std::size_t expected_ = 0;
  std::size_t answered_ = 0;
};

// "6072h:00"
std::string object_text(canopen::ObjectAddress object);
// "knee (node 1): required object 6072h:00 max torque is missing: SDO abort 0x06020000 (object does not
// exist in the object dictionary)"
std::string describe(const MissingObject& missing, std::string_view profile);

}  // namespace legbench::bench
