#include <legbench/drivers/master/master_event.h>

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <stdexcept>

namespace legbench::master {

std::string_view to_string(EventKind kind) {
  switch (kind) {
    case EventKind::boot_up: return "boot-up";
    case EventKind::nmt_state: return "nmt-state";
    case EventKind::heartbeat_lost: return "heartbeat-lost";
    case EventKind::heartbeat_resumed: return "heartbeat-resumed";
    case EventKind::emcy: return "emcy";
    case EventKind::drive_fault: return "drive-fault";
    case EventKind::drive_state: return "drive-state";
    case EventKind::sdo_abort: return "sdo-abort";
    case EventKind::identity_mismatch: return "identity-mismatch";
    case EventKind::configured: return "configured";
    case EventKind::configuration_failed: return "configuration-failed";
    case EventKind::drive_configured: return "drive-configured";
    case EventKind::mode_mismatch: return "mode-mismatch";
    case EventKind::homing_done: return "homing-done";
    case EventKind::homing_failed: return "homing-failed";
    case EventKind::missing_tpdo: return "missing-tpdo";
    case EventKind::node_answering: return "node-answering";
    case EventKind::pdo_error: return "pdo-error";
    case EventKind::malformed_frame: return "malformed-frame";
    case EventKind::bus_error_state: return "bus-error-state";
    case EventKind::send_failed: return "send-failed";
    case EventKind::bus_load: return "bus-load";
    case EventKind::foreign_master: return "foreign-master";
    case EventKind::foreign_sdo_request: return "foreign-sdo-request";
    case EventKind::unexpected_sdo_response: return "unexpected-sdo-response";
    case EventKind::unknown_node_emcy: return "unknown-node-emcy";
    case EventKind::duplicate_node: return "duplicate-node";
    case EventKind::unexpected_nmt_state: return "unexpected-nmt-state";
    case EventKind::unexpected_boot_up: return "unexpected-boot-up";
    case EventKind::tpdo_length: return "tpdo-length";
    case EventKind::drive_left_enabled: return "drive-left-enabled";
  }
  return "unknown";
}

void MasterEvent::set_text(const char* format, ...) {
  va_list args;
  va_start(args, format);
  set_text_v(format, args);
  va_end(args);
}

void MasterEvent::set_text_v(const char* format, va_list args) {
  const int written = std::vsnprintf(text_.data(), text_.size(), format, args);
  text_length_ = written < 0 ? 0 : std::min(static_cast<std::size_t>(written), text_.size() - 1);
}

std::ostream& operator<<(std::ostream& out, const MasterEvent& event) {
  char time[32];
  std::snprintf(time, sizeof time, "%.6f s", static_cast<double>(event.time.count()) * 1e-9);
  out << time << ' ';
  if (event.node != 0) out << "node " << unsigned{event.node} << ' ';
  return out << to_string(event.kind) << ": " << event.text();
}

EventQueue::EventQueue(std::size_t capacity) : slots_(std::max<std::size_t>(capacity, 1)) {}

void EventQueue::push(const MasterEvent& event) {
  ++pushed_;
  if (size_ == slots_.size()) {
    head_ = (head_ + 1) % slots_.size();
    --size_;
    ++dropped_;
  }
  slots_[(head_ + size_) % slots_.size()] = event;
  ++size_;
}

bool EventQueue::pop(MasterEvent& event) {
  if (size_ == 0) return false;
  event = slots_[head_];
  head_ = (head_ + 1) % slots_.size();
  --size_;
  return true;
}

}  // namespace legbench::master
