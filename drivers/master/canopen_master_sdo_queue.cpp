// CanopenMaster (canopen_master.h): the SDO queue, one transfer at a time per node, its results and
// batches.

#include <legbench/drivers/master/canopen_master.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include <legbench/drivers/canopen/sdo_abort.h>
#include <legbench/drivers/master/canopen_master_node.h>

namespace legbench::master {

using can::CanFrame;
using canopen::AbortCode;
using canopen::AbortOrigin;

namespace {

// The CiA 301 text of an abort code without allocating (unknown codes get a fixed text).
std::string_view abort_name(AbortCode code) {
  return canopen::known_abort_code_name(code).value_or("abort code not defined by CiA 301");
}

}  // namespace

void CanopenMaster::handle_sdo(Node& node, const CanFrame& frame) {
  const auto now = clock_.now();
  canopen::SdoClientEvent event = node.sdo.on_frame(frame, now);  // not const: the bytes go back to the client
  if (std::holds_alternative<canopen::SdoIgnored>(event)) {
    // No transfer running: a late answer to one that timed out, or the answer to another client's
    // request (foreign_sdo_request names that one).
    ++stats_.ignored_frames;
    report(EventKind::unexpected_sdo_response, node.config.node.value(), frame.id(),
           "SDO response 0x%03X that no transfer of this master asked for (late, or another client's)",
           static_cast<unsigned>(frame.id()));
    return;
  }
  node.sdo_response_owed = false;
  mark_answering(node);
  if (const auto* next = std::get_if<canopen::SdoSend>(&event)) {
    if (send(next->frame)) node.sdo_response_owed = true;
    return;
  }
  SdoResult& result = fresh_scratch(node);
  if (auto* done = std::get_if<canopen::SdoCompleted>(&event)) {
    result.object = done->object;
    result.ok = true;
    result.data.assign(done->data.begin(), done->data.end());  // into reserved storage: no allocation
    node.sdo.recycle(std::move(done->data));
  } else if (const auto* aborted = std::get_if<canopen::SdoAborted>(&event)) {
    if (aborted->frame) send(*aborted->frame);
    result.object = aborted->object;
    result.abort = aborted->code;
    result.origin = aborted->origin;
  }
  finish_sdo(node, result);
}

SdoResult& CanopenMaster::fresh_scratch(const Node& node) {
  scratch_.ticket = 0;
  scratch_.node = node.config.node;
  scratch_.object = {};
  scratch_.ok = false;
  scratch_.abort = AbortCode::general_error;
  scratch_.origin = AbortOrigin::server;
  scratch_.data.clear();
  return scratch_;
}

void CanopenMaster::store_result(const SdoResult& result) {
  // Field by field: the slot keeps its reserved byte storage (a move would take it away).
  SdoResult& slot = results_[results_next_];
  slot.ticket = result.ticket;
  slot.node = result.node;
  slot.object = result.object;
  slot.ok = result.ok;
  slot.abort = result.abort;
  slot.origin = result.origin;
  slot.data.assign(result.data.begin(), result.data.end());
  results_next_ = (results_next_ + 1) % results_.size();
}

void CanopenMaster::pump_sdo(Node& node) {
  while (!node.running && !node.sdo.busy() && !node.queue.empty()) {
    SdoRequest request = node.queue.front();
    node.queue.pop();
    const bool batch_failed = request.batch != 0 && request.batch == node.failed_batch;
    if (request.kind == SdoRequest::Kind::barrier || batch_failed) {
      SdoResult& result = fresh_scratch(node);
      result.ticket = request.ticket;
      result.object = request.object;
      result.ok = !batch_failed;
      result.origin = AbortOrigin::client;
      if (request.callback) request.callback(result);
      store_result(result);
      continue;
    }
    const auto now = clock_.now();
    auto frame = request.kind == SdoRequest::Kind::download
                     ? node.sdo.start_download(request.object, request.data, now)
                     : node.sdo.start_upload(request.object, now);
    if (!frame) continue;  // cannot happen: the client is idle and the data fits
    node.running = std::move(request);
    node.sdo_response_owed = send(*frame);
  }
}

void CanopenMaster::finish_sdo(Node& node, SdoResult& result) {
  if (!node.running) return;
  SdoRequest request = std::move(*node.running);
  node.running.reset();
  result.ticket = request.ticket;
  if (!result.ok) {
    // As canopen::to_string(ObjectAddress) writes it, without allocating (an abort may come while the
    // leg moves: a polled object the drive lacks).
    char object[16];
    std::snprintf(object, sizeof object, "0x%04X:%02X", static_cast<unsigned>(result.object.index),
                  static_cast<unsigned>(result.object.sub));
    const std::string_view name = abort_name(result.abort);
    report(EventKind::sdo_abort, node.config.node.value(), canopen::value_of(result.abort),
           "SDO %s %s aborted by the %s: 0x%08X %.*s", request.kind == SdoRequest::Kind::upload ? "read" : "write",
           object, result.origin == AbortOrigin::server ? "drive" : "master",
           static_cast<unsigned>(canopen::value_of(result.abort)), static_cast<int>(name.size()), name.data());
    if (request.batch != 0) {
      node.failed_batch = request.batch;
      if (node.failure.empty()) {
        node.failure = "SDO " + std::string(object) + ": " + std::string(name);
      }
    }
  }
  if (request.callback) request.callback(result);
  store_result(result);
}

// ---- SDO -------------------------------------------------------------------------------------

std::uint32_t CanopenMaster::enqueue(NodeId node, SdoRequest request) {
  Node* n = find(node);
  if (n == nullptr) return 0;
  if (n->queue.full()) {
    report(EventKind::sdo_abort, node.value(), canopen::value_of(AbortCode::out_of_memory),
           "SDO queue full (%zu requests): request for %s refused", n->queue.capacity(),
           canopen::to_string(request.object).c_str());
    return 0;
  }
  request.ticket = ++last_ticket_;
  const std::uint32_t ticket = request.ticket;
  n->queue.push(std::move(request));
  return ticket;
}

std::uint32_t CanopenMaster::sdo_write(NodeId node, ObjectAddress object, std::span<const std::uint8_t> data,
                                       SdoCallback callback, std::uint32_t batch) {
  return enqueue(node, SdoRequest{.kind = SdoRequest::Kind::download, .object = object,
                                  .data = {data.begin(), data.end()}, .batch = batch, .callback = std::move(callback)});
}

std::uint32_t CanopenMaster::sdo_read(NodeId node, ObjectAddress object, SdoCallback callback, std::uint32_t batch) {
  return enqueue(node, SdoRequest{.kind = SdoRequest::Kind::upload, .object = object, .batch = batch,
                                  .callback = std::move(callback)});
}

std::uint32_t CanopenMaster::sdo_barrier(NodeId node, SdoCallback callback, std::uint32_t batch) {
  return enqueue(node, SdoRequest{.kind = SdoRequest::Kind::barrier, .batch = batch, .callback = std::move(callback)});
}

std::optional<SdoResult> CanopenMaster::sdo_result(std::uint32_t ticket) const {
  const SdoResult* result = find_sdo_result(ticket);
  if (result == nullptr) return std::nullopt;
  return *result;
}

const SdoResult* CanopenMaster::find_sdo_result(std::uint32_t ticket) const {
  if (ticket == 0) return nullptr;
  for (const SdoResult& result : results_) {
    if (result.ticket == ticket) return &result;
  }
  return nullptr;
}

void CanopenMaster::start_sdo() {
  for (auto& node : nodes_) pump_sdo(*node);
}

bool CanopenMaster::sdo_idle(NodeId node) const {
  const Node& n = at(node);
  return !n.running && n.queue.empty() && !n.sdo.busy();
}

bool CanopenMaster::sdo_idle() const {
  return std::all_of(nodes_.begin(), nodes_.end(), [this](const auto& n) { return sdo_idle(n->config.node); });
}

}  // namespace legbench::master
