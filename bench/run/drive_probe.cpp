#include <legbench/bench/run/drive_probe.h>

#include <cstdio>

namespace legbench::bench {

DriveProbe::DriveProbe(master::CanopenMaster& master, const std::array<canopen::NodeId, plant::kJointCount>& nodes,
                       std::array<std::vector<ProbeItem>, plant::kJointCount> items)
    : nodes_(nodes) {
  // Every Read is in place before the first read is queued: the callbacks keep pointers into reads_.
  for (int j = 0; j < plant::kJointCount; ++j) {
    for (ProbeItem& item : items[j]) reads_[j].push_back({std::move(item)});
    expected_ += reads_[j].size();
  }
  for (int j = 0; j < plant::kJointCount; ++j) {
    for (Read& read : reads_[j]) {
      const std::uint32_t ticket = master.sdo_read(nodes_[j], read.item.object, [this, &read](const master::SdoResult& result) {
        read.answered = true;
        // Write-only (a controlword on some drives) is there all the same.
        read.ok = result.ok || result.abort == canopen::AbortCode::read_of_write_only;
        read.abort = result.abort;
        ++answered_;
      });
      if (ticket == 0) {  // the queue is full: the bench's own limit, not the drive's
        read.answered = true;
        read.abort = canopen::AbortCode::out_of_memory;
        ++answered_;
      }
    }
  }
}

std::vector<MissingObject> DriveProbe::missing() const {
  std::vector<MissingObject> out;
  for (int j = 0; j < plant::kJointCount; ++j) {
    for (const Read& read : reads_[j]) {
      if (read.answered && !read.ok) out.push_back({j, nodes_[j].value(), read.item, read.abort});
    }
  }
  return out;
}

std::string object_text(canopen::ObjectAddress object) {
  char text[16];
  std::snprintf(text, sizeof text, "%04Xh:%02X", static_cast<unsigned>(object.index), static_cast<unsigned>(object.sub));
  return text;
}

std::string describe(const MissingObject& missing, std::string_view profile) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%08X", static_cast<unsigned>(missing.abort));
  const std::string_view name =
      canopen::known_abort_code_name(missing.abort).value_or("abort code not defined by CiA 301");
  return std::string(plant::kJointNames[missing.joint]) + " (node " + std::to_string(missing.node) + ", profile " +
         std::string(profile) + "): " + (missing.item.required ? "required" : "optional") + " object " +
         object_text(missing.item.object) + " " + missing.item.name + " is missing: SDO abort " + code + " (" +
         std::string(name) + ")";
}

}  // namespace legbench::bench
