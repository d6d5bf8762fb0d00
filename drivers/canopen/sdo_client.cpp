#include <legbench/drivers/canopen/sdo_client.h>

#include <algorithm>
#include <limits>

namespace legbench::canopen {

using std::chrono::nanoseconds;

SdoClient::SdoClient(NodeId server, SdoClientOptions options) : server_(server), options_(options) {
  buffer_.reserve(kSdoExpeditedMaxSize);  // an expedited upload then fits without allocating
}

void SdoClient::recycle(std::vector<std::uint8_t>&& buffer) {
  if (busy() || buffer.capacity() <= buffer_.capacity()) return;  // keep the larger storage
  buffer.clear();
  buffer_.swap(buffer);
}

std::uint32_t SdoClient::request_cob_id() const { return cob_id(CobFunction::sdo_rx, server_); }
std::uint32_t SdoClient::response_cob_id() const { return cob_id(CobFunction::sdo_tx, server_); }

std::optional<nanoseconds> SdoClient::deadline() const {
  if (!busy()) return std::nullopt;
  return deadline_;
}

Result<CanFrame, SdoClientError> SdoClient::start_download(ObjectAddress object, std::span<const std::uint8_t> data,
                                                           nanoseconds now) {
  if (busy()) return fail(SdoClientError::busy);
  if (data.size() > std::numeric_limits<std::uint32_t>::max()) return fail(SdoClientError::data_too_large);
  object_ = object;
  offset_ = 0;
  toggle_ = false;
  last_segment_sent_ = false;
  indicated_size_.reset();
  deadline_ = now + options_.timeout;
  SdoInitiateDownloadRequest request{object, SdoSegmented{static_cast<std::uint32_t>(data.size())}};
  expedited_ = !data.empty() && data.size() <= kSdoExpeditedMaxSize;
  if (expedited_) {
    request.payload = SdoExpedited{SdoExpeditedData(data), true};  // CiA 301 7.2.4.3: expedited
    buffer_.clear();
  } else {
    buffer_.assign(data.begin(), data.end());  // segmented; an empty download is one empty segment
  }
  state_ = State::download_initiate;
  return encode_sdo_request(server_, request);
}

Result<CanFrame, SdoClientError> SdoClient::start_upload(ObjectAddress object, nanoseconds now) {
  if (busy()) return fail(SdoClientError::busy);
  object_ = object;
  buffer_.clear();
  offset_ = 0;
  toggle_ = false;
  indicated_size_.reset();
  deadline_ = now + options_.timeout;
  state_ = State::upload_initiate;
  return encode_sdo_request(server_, SdoInitiateUploadRequest{object});
}

SdoClientEvent SdoClient::on_frame(const CanFrame& frame, nanoseconds now) {
  // Frames of other services and nodes are everyday bus traffic. FD and 29-bit frames are not CiA
  // 301 SDOs even when their identifier matches.
  const bool ours = !frame.is_fd() && !frame.is_error() && !frame.is_extended() && frame.id() == response_cob_id();
  if (!ours || !busy()) return SdoIgnored{};
  if (frame.is_remote()) return abort_transfer(AbortCode::command_specifier_invalid);
  const auto response = decode_sdo_response(frame.payload());
  if (!response) return abort_transfer(AbortCode::command_specifier_invalid);  // length, unknown cs
  return on_response(*response, now);
}

SdoClientEvent SdoClient::on_response(const SdoResponse& response, nanoseconds now) {
  if (const auto* abort = std::get_if<SdoAbort>(&response)) {
    // The server's abort ends the transfer whatever multiplexer it names (some servers send 0:0).
    state_ = State::idle;
    buffer_.clear();
    return SdoAborted{object_, abort->code, AbortOrigin::server, std::nullopt};
  }
  switch (state_) {
    case State::download_initiate:
      if (const auto* r = std::get_if<SdoInitiateDownloadResponse>(&response)) return on_download_initiate(*r, now);
      break;
    case State::download_segment:
      if (const auto* r = std::get_if<SdoDownloadSegmentResponse>(&response)) return on_download_segment(*r, now);
      break;
    case State::upload_initiate:
      if (const auto* r = std::get_if<SdoInitiateUploadResponse>(&response)) return on_upload_initiate(*r, now);
      break;
    case State::upload_segment:
      if (const auto* r = std::get_if<SdoUploadSegmentResponse>(&response)) return on_upload_segment(*r, now);
      break;
    case State::idle: return SdoIgnored{};
  }
  return abort_transfer(AbortCode::command_specifier_invalid);  // a response of another protocol step
}

SdoClientEvent SdoClient::on_download_initiate(const SdoInitiateDownloadResponse& response, nanoseconds now) {
  if (response.object != object_) return abort_transfer(AbortCode::general_parameter_incompatibility);
  if (expedited_) return complete();
  state_ = State::download_segment;
  toggle_ = false;
  deadline_ = now + options_.timeout;
  return SdoSend{next_download_segment()};
}

SdoClientEvent SdoClient::on_download_segment(const SdoDownloadSegmentResponse& response, nanoseconds now) {
  if (response.toggle != toggle_) return abort_transfer(AbortCode::toggle_bit_not_alternated);
  if (last_segment_sent_) {
    buffer_.clear();  // what was written is no result: a download completes without data
    return complete();
  }
  toggle_ = !toggle_;
  deadline_ = now + options_.timeout;
  return SdoSend{next_download_segment()};
}

CanFrame SdoClient::next_download_segment() {
  const std::size_t size = std::min(kSdoSegmentMaxSize, buffer_.size() - offset_);
  const SdoSegmentData data(std::span<const std::uint8_t>(buffer_).subspan(offset_, size));
  offset_ += size;
  last_segment_sent_ = offset_ == buffer_.size();
  return encode_sdo_request(server_, SdoDownloadSegmentRequest{toggle_, data, last_segment_sent_});
}

SdoClientEvent SdoClient::on_upload_initiate(const SdoInitiateUploadResponse& response, nanoseconds now) {
  if (response.object != object_) return abort_transfer(AbortCode::general_parameter_incompatibility);
  if (const auto* expedited = std::get_if<SdoExpedited>(&response.payload)) {
    // The limit holds for every upload, also for the 1..4 bytes of an expedited one.
    if (expedited->data.size() > options_.max_upload_size) return abort_transfer(AbortCode::out_of_memory);
    buffer_.assign(expedited->data.begin(), expedited->data.end());
    return complete();
  }
  indicated_size_ = std::get<SdoSegmented>(response.payload).size;
  if (indicated_size_ && *indicated_size_ > options_.max_upload_size) return abort_transfer(AbortCode::out_of_memory);
  if (indicated_size_) buffer_.reserve(*indicated_size_);
  state_ = State::upload_segment;
  toggle_ = false;
  return send(SdoUploadSegmentRequest{toggle_}, now);
}

SdoClientEvent SdoClient::on_upload_segment(const SdoUploadSegmentResponse& response, nanoseconds now) {
  if (response.toggle != toggle_) return abort_transfer(AbortCode::toggle_bit_not_alternated);
  if (indicated_size_ && buffer_.size() + response.data.size() > *indicated_size_) {
    return abort_transfer(AbortCode::length_too_high);
  }
  if (buffer_.size() + response.data.size() > options_.max_upload_size) return abort_transfer(AbortCode::out_of_memory);
  buffer_.insert(buffer_.end(), response.data.begin(), response.data.end());
  if (response.last) {
    if (indicated_size_ && buffer_.size() < *indicated_size_) return abort_transfer(AbortCode::length_too_low);
    return complete();
  }
  toggle_ = !toggle_;
  return send(SdoUploadSegmentRequest{toggle_}, now);
}

SdoClientEvent SdoClient::send(const SdoRequest& request, nanoseconds now) {
  deadline_ = now + options_.timeout;
  return SdoSend{encode_sdo_request(server_, request)};
}

std::optional<SdoAborted> SdoClient::check_timeout(nanoseconds now) {
  if (!busy() || now <= deadline_) return std::nullopt;
  return abort_transfer(AbortCode::protocol_timed_out);
}

std::optional<CanFrame> SdoClient::cancel(AbortCode code) {
  if (!busy()) return std::nullopt;
  return abort_transfer(code).frame;
}

SdoAborted SdoClient::abort_transfer(AbortCode code) {
  state_ = State::idle;
  buffer_.clear();
  return SdoAborted{object_, code, AbortOrigin::client, encode_sdo_request(server_, SdoAbort{object_, code})};
}

SdoCompleted SdoClient::complete() {
  state_ = State::idle;
  SdoCompleted done{object_, {}};
  done.data.swap(buffer_);
  return done;
}

}  // namespace legbench::canopen
