#include <legbench/drivers/canopen/sdo_server.h>

#include <algorithm>
#include <limits>

namespace legbench::canopen {

using std::chrono::nanoseconds;

SdoServer::SdoServer(NodeId node, SdoObjectAccess& objects, SdoServerOptions options)
    : node_(node), objects_(objects), options_(options) {}

std::uint32_t SdoServer::request_cob_id() const { return cob_id(CobFunction::sdo_rx, node_); }
std::uint32_t SdoServer::response_cob_id() const { return cob_id(CobFunction::sdo_tx, node_); }

std::optional<nanoseconds> SdoServer::deadline() const {
  if (!busy()) return std::nullopt;
  return deadline_;
}

std::optional<CanFrame> SdoServer::on_frame(const CanFrame& frame, nanoseconds now) {
  const bool ours = !frame.is_fd() && !frame.is_error() && !frame.is_extended() && frame.id() == request_cob_id();
  if (!ours) return std::nullopt;
  // The multiplexer of the abort: the running transfer's, else whatever the frame says.
  const ObjectAddress addressed = busy() ? object_ : sdo_multiplexer(frame.payload()).value_or(ObjectAddress{});
  if (frame.is_remote()) return abort_transfer(addressed, AbortCode::command_specifier_invalid);
  const auto request = decode_sdo_request(frame.payload());
  if (!request) return abort_transfer(addressed, AbortCode::command_specifier_invalid);  // length, unknown cs
  if (std::holds_alternative<SdoAbort>(*request)) {
    state_ = State::idle;  // the client gave up; an abort is never answered (CiA 301 7.2.4.3.17)
    buffer_.clear();
    return std::nullopt;
  }
  return on_request(*request, now);
}

CanFrame SdoServer::on_request(const SdoRequest& request, nanoseconds now) {
  if (const auto* r = std::get_if<SdoInitiateDownloadRequest>(&request)) return on_initiate_download(*r, now);
  if (const auto* r = std::get_if<SdoInitiateUploadRequest>(&request)) return on_initiate_upload(*r, now);
  if (const auto* r = std::get_if<SdoDownloadSegmentRequest>(&request)) {
    if (state_ == State::downloading) return on_download_segment(*r, now);
  } else if (const auto* r = std::get_if<SdoUploadSegmentRequest>(&request)) {
    if (state_ == State::uploading) return on_upload_segment(*r, now);
  }
  // A segment request without its transfer, or of the other direction. A segment names no object;
  // the abort names the running transfer's, or 0000h:00 when there is none.
  return abort_transfer(busy() ? object_ : ObjectAddress{}, AbortCode::command_specifier_invalid);
}

CanFrame SdoServer::on_initiate_download(const SdoInitiateDownloadRequest& request, nanoseconds now) {
  state_ = State::idle;  // a new transfer replaces any running one
  buffer_.clear();
  object_ = request.object;
  if (const auto* expedited = std::get_if<SdoExpedited>(&request.payload)) {
    const Result<void, AbortCode> written = objects_.write(request.object, expedited->data.span());
    if (!written) return abort_transfer(request.object, written.error());
    return respond(SdoInitiateDownloadResponse{request.object});
  }
  indicated_size_ = std::get<SdoSegmented>(request.payload).size;
  if (indicated_size_ && *indicated_size_ > options_.max_download_size) {
    return abort_transfer(request.object, AbortCode::out_of_memory);
  }
  const Result<void, AbortCode> writable = objects_.check_write(
      request.object, indicated_size_ ? std::optional<std::size_t>(*indicated_size_) : std::nullopt);
  if (!writable) return abort_transfer(request.object, writable.error());
  if (indicated_size_) buffer_.reserve(*indicated_size_);
  state_ = State::downloading;
  toggle_ = false;
  deadline_ = now + options_.timeout;
  return respond(SdoInitiateDownloadResponse{request.object});
}

CanFrame SdoServer::on_download_segment(const SdoDownloadSegmentRequest& request, nanoseconds now) {
  if (request.toggle != toggle_) return abort_transfer(object_, AbortCode::toggle_bit_not_alternated);
  const std::size_t total = buffer_.size() + request.data.size();
  if (indicated_size_ && total > *indicated_size_) return abort_transfer(object_, AbortCode::length_too_high);
  if (total > options_.max_download_size) return abort_transfer(object_, AbortCode::out_of_memory);
  buffer_.insert(buffer_.end(), request.data.begin(), request.data.end());
  const SdoDownloadSegmentResponse response{toggle_};
  if (!request.last) {
    toggle_ = !toggle_;
    deadline_ = now + options_.timeout;
    return respond(response);
  }
  if (indicated_size_ && total < *indicated_size_) return abort_transfer(object_, AbortCode::length_too_low);
  const Result<void, AbortCode> written = objects_.write(object_, buffer_);
  if (!written) return abort_transfer(object_, written.error());
  state_ = State::idle;
  buffer_.clear();
  return respond(response);
}

CanFrame SdoServer::on_initiate_upload(const SdoInitiateUploadRequest& request, nanoseconds now) {
  state_ = State::idle;  // a new transfer replaces any running one
  object_ = request.object;
  Result<std::vector<std::uint8_t>, AbortCode> value = objects_.read(request.object);
  if (!value) return abort_transfer(request.object, value.error());
  if (!value->empty() && value->size() <= kSdoExpeditedMaxSize) {
    return respond(SdoInitiateUploadResponse{request.object, SdoExpedited{SdoExpeditedData(*value), true}});
  }
  if (value->size() > std::numeric_limits<std::uint32_t>::max()) {
    return abort_transfer(request.object, AbortCode::out_of_memory);
  }
  buffer_ = std::move(*value);
  offset_ = 0;
  toggle_ = false;
  state_ = State::uploading;
  deadline_ = now + options_.timeout;
  return respond(SdoInitiateUploadResponse{request.object, SdoSegmented{static_cast<std::uint32_t>(buffer_.size())}});
}

CanFrame SdoServer::on_upload_segment(const SdoUploadSegmentRequest& request, nanoseconds now) {
  if (request.toggle != toggle_) return abort_transfer(object_, AbortCode::toggle_bit_not_alternated);
  const std::size_t size = std::min(kSdoSegmentMaxSize, buffer_.size() - offset_);
  const SdoSegmentData data(std::span<const std::uint8_t>(buffer_).subspan(offset_, size));
  offset_ += size;
  const bool last = offset_ == buffer_.size();
  const SdoUploadSegmentResponse response{toggle_, data, last};
  if (last) {
    state_ = State::idle;
    buffer_.clear();
  } else {
    toggle_ = !toggle_;
    deadline_ = now + options_.timeout;
  }
  return respond(response);
}

std::optional<CanFrame> SdoServer::check_timeout(nanoseconds now) {
  if (!busy() || now <= deadline_) return std::nullopt;
  return abort_transfer(object_, AbortCode::protocol_timed_out);
}

CanFrame SdoServer::respond(const SdoResponse& response) { return encode_sdo_response(node_, response); }

CanFrame SdoServer::abort_transfer(ObjectAddress object, AbortCode code) {
  state_ = State::idle;
  buffer_.clear();
  last_abort_ = code;
  return respond(SdoAbort{object, code});
}

}  // namespace legbench::canopen
