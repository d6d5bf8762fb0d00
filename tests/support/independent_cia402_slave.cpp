#include "tests/support/independent_cia402_slave.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstring>

namespace legbench::test {

namespace {

using can::CanFrame;
using can::IdFormat;

constexpr std::uint32_t key_of(std::uint16_t index, std::uint8_t sub) { return static_cast<std::uint32_t>(index) << 8 | sub; }
constexpr std::uint16_t index_of(std::uint32_t key) { return static_cast<std::uint16_t>(key >> 8); }
constexpr std::uint8_t sub_of(std::uint32_t key) { return static_cast<std::uint8_t>(key & 0xFF); }

// CiA 301 function codes (COB-ID = code + node-id) and SDO abort codes (CiA 301, 7.2.4.3.17).
constexpr std::uint32_t kNmt = 0x000, kSync = 0x080, kEmcy = 0x080, kSdoTx = 0x580, kSdoRx = 0x600, kHeartbeat = 0x700;
constexpr std::uint32_t kRpdoBase[4] = {0x200, 0x300, 0x400, 0x500};
constexpr std::uint32_t kTpdoBase[4] = {0x180, 0x280, 0x380, 0x480};
constexpr std::uint32_t kCobIdInvalid = 0x80000000u;
constexpr std::uint32_t kAbortCommand = 0x05040001, kAbortToggle = 0x05030000, kAbortWriteReadOnly = 0x06010002,
                        kAbortNoObject = 0x06020000, kAbortNotMappable = 0x06040041, kAbortPdoTooLong = 0x06040042,
                        kAbortLength = 0x06070010, kAbortNoSub = 0x06090011, kAbortRange = 0x06090030;

// CiA 402 (6041h): the state bits, bit 4 voltage enabled, bit 9 remote, bit 12 "drive follows the
// command value" in csp.
constexpr std::uint16_t kRemote = 1u << 9, kVoltageEnabled = 1u << 4, kFollowsCommand = 1u << 12;
constexpr std::int8_t kCsp = 8;

std::int32_t as_signed(std::uint32_t raw, std::uint8_t size) {
  if (size == 1) return static_cast<std::int8_t>(raw);
  if (size == 2) return static_cast<std::int16_t>(raw);
  return static_cast<std::int32_t>(raw);
}

CanFrame frame(std::uint32_t id, const std::uint8_t* data, std::size_t size) {
  return CanFrame::data(id, IdFormat::standard, std::span<const std::uint8_t>(data, size));
}

}  // namespace

std::optional<std::uint32_t> parse_object_key(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos) return std::nullopt;
  unsigned index = 0, sub = 0;
  const auto a = std::from_chars(text.data(), text.data() + colon, index, 16);
  const auto b = std::from_chars(text.data() + colon + 1, text.data() + text.size(), sub, 16);
  if (a.ec != std::errc() || b.ec != std::errc() || index > 0xFFFF || sub > 0xFF) return std::nullopt;
  return key_of(static_cast<std::uint16_t>(index), static_cast<std::uint8_t>(sub));
}

IndependentCia402Slave::IndependentCia402Slave(SlaveOptions options) : options_(std::move(options)) {
  build_dictionary();
}

void IndependentCia402Slave::add(std::uint16_t index, std::uint8_t sub, std::uint8_t size, Access access,
                                 std::uint32_t value, bool mappable) {
  const std::uint32_t key = key_of(index, sub);
  if (std::find(options_.omit.begin(), options_.omit.end(), key) != options_.omit.end()) return;
  dictionary_[key] = Entry{size, access, value, mappable};
}

// The dictionary as it is at power-on and after a reset of communication (the communication area
// 1000h-1FFFh from its defaults; the application area keeps its values, the encoder its count).
void IndependentCia402Slave::build_dictionary() {
  const bool bench = options_.objects != SlaveObjects::mandatory;
  const bool full = options_.objects == SlaveObjects::full;
  const std::uint8_t n = options_.node;
  // ---- CiA 301 ----
  add(0x1000, 0, 4, Access::ro, 0x00020192);  // CiA 402, servo drive
  add(0x1001, 0, 1, Access::ro, 0);
  add(0x1017, 0, 2, Access::rw, 0);
  add(0x1018, 0, 1, Access::ro, full ? 4 : 1);
  add(0x1018, 1, 4, Access::ro, options_.vendor_id);
  if (full) {
    add(0x1016, 0, 1, Access::ro, 1);
    add(0x1016, 1, 4, Access::rw, 0);
    add(0x1018, 2, 4, Access::ro, options_.product_code);
    add(0x1018, 3, 4, Access::ro, 0x00010000);
    add(0x1018, 4, 4, Access::ro, n);
  }
  for (unsigned p = 0; p < 4; ++p) {
    const auto rpdo = static_cast<std::uint16_t>(0x1400 + p);
    const auto tpdo = static_cast<std::uint16_t>(0x1800 + p);
    // Factory state: RPDO1 and TPDO1 on their default COB-IDs, the others off; nothing mapped.
    add(rpdo, 0, 1, Access::ro, bench ? 5 : 2);
    add(rpdo, 1, 4, Access::rw, (p == 0 ? 0u : kCobIdInvalid) | (kRpdoBase[p] + n));
    add(rpdo, 2, 1, Access::rw, 0xFF);
    if (bench) add(rpdo, 5, 2, Access::rw, 0);
    add(tpdo, 0, 1, Access::ro, bench ? 5 : 2);
    add(tpdo, 1, 4, Access::rw, (p == 0 ? 0u : kCobIdInvalid) | (kTpdoBase[p] + n));
    add(tpdo, 2, 1, Access::rw, 0xFF);
    if (bench) {
      add(tpdo, 3, 2, Access::rw, 0);
      add(tpdo, 5, 2, Access::rw, 0);
    }
    for (std::uint8_t sub = 0; sub <= 8; ++sub) {
      add(static_cast<std::uint16_t>(0x1600 + p), sub, sub == 0 ? 1 : 4, Access::rw, 0);
      add(static_cast<std::uint16_t>(0x1A00 + p), sub, sub == 0 ? 1 : 4, Access::rw, 0);
    }
  }
  // ---- CiA 402 ----  (add() keeps application values across a reset: only the first call sets them)
  const auto keep = [this](std::uint16_t index, std::uint8_t sub, std::uint8_t size, Access access, std::uint32_t v,
                           bool mappable) {
    if (!has(key_of(index, sub))) add(index, sub, size, access, v, mappable);
  };
  keep(0x6040, 0, 2, Access::rw, 0, true);
  keep(0x6041, 0, 2, Access::ro, 0, true);
  keep(0x6060, 0, 1, Access::rw, 0, true);
  keep(0x6061, 0, 1, Access::ro, 0, true);
  keep(0x6064, 0, 4, Access::ro, static_cast<std::uint32_t>(options_.initial_position), true);
  keep(0x607A, 0, 4, Access::rw, static_cast<std::uint32_t>(options_.initial_position), true);
  keep(0x6502, 0, 4, Access::ro, 1u << 7, false);  // bit 7: csp
  if (bench) {
    keep(0x6071, 0, 2, Access::rw, 0, true);
    keep(0x6072, 0, 2, Access::rw, 1000, true);
    keep(0x6077, 0, 2, Access::ro, 0, true);
    keep(0x606C, 0, 4, Access::ro, 0, true);
    keep(0x60B2, 0, 2, Access::rw, 0, true);
  }
  if (full) {
    keep(0x60C2, 0, 1, Access::ro, 2, false);
    keep(0x60C2, 1, 1, Access::rw, 1, false);
    keep(0x60C2, 2, 1, Access::rw, static_cast<std::uint32_t>(static_cast<std::uint8_t>(-3)), false);
    keep(0x6065, 0, 4, Access::rw, 2000, false);
    keep(0x6080, 0, 4, Access::rw, 10000, false);
    keep(0x605A, 0, 2, Access::rw, 2, false);
  }
}

std::uint32_t IndependentCia402Slave::value(std::uint32_t key) const {
  const auto it = dictionary_.find(key);
  return it == dictionary_.end() ? 0 : it->second.value;
}
void IndependentCia402Slave::set(std::uint32_t key, std::uint32_t v) {
  const auto it = dictionary_.find(key);
  if (it != dictionary_.end()) it->second.value = v;
}

double IndependentCia402Slave::time_s(Clock::time_point now) const {
  if (options_.lockstep_period.count() > 0 && first_sync_) {
    return std::chrono::duration<double>(*first_sync_ - started_).count() +
           static_cast<double>(syncs_) * std::chrono::duration<double>(options_.lockstep_period).count();
  }
  return std::chrono::duration<double>(now - started_).count();
}

void IndependentCia402Slave::reset_communication() {
  for (auto it = dictionary_.begin(); it != dictionary_.end();) {
    it = index_of(it->first) < 0x2000 ? dictionary_.erase(it) : std::next(it);
  }
  build_dictionary();
  nmt_ = Nmt::pre_operational;
  transfer_.reset();
  tpdo_sync_count_ = {};
  last_rpdo_s_.reset();
}

void IndependentCia402Slave::boot_up(Clock::time_point now, std::vector<CanFrame>& out) {
  const std::uint8_t zero = 0;
  out.push_back(frame(kHeartbeat + options_.node, &zero, 1));
  next_heartbeat_s_ = time_s(now);
  if (options_.boot_up_twice) second_boot_up_ = now + std::chrono::milliseconds(5);
}

void IndependentCia402Slave::power_on(Clock::time_point now, std::vector<CanFrame>& out) {
  started_ = now;
  boot_up(now, out);
}

void IndependentCia402Slave::on_frame(const CanFrame& f, Clock::time_point now, std::vector<CanFrame>& out) {
  if (f.is_error() || f.is_remote() || f.is_fd() || f.is_extended()) return;
  const std::uint32_t id = f.id();
  if (id == kNmt) {
    handle_nmt(f, now, out);
  } else if (id == kSync) {
    handle_sync(now, out);
  } else if (id == kSdoRx + options_.node) {
    if (nmt_ != Nmt::stopped) handle_sdo(f, now);
  } else {
    for (unsigned p = 0; p < 4; ++p) {
      const std::uint32_t cob = value(key_of(static_cast<std::uint16_t>(0x1400 + p), 1));
      if ((cob & kCobIdInvalid) == 0 && (cob & 0x7FF) == id) handle_rpdo(p, f, now);
    }
  }
}

void IndependentCia402Slave::handle_nmt(const CanFrame& f, Clock::time_point now, std::vector<CanFrame>& out) {
  if (f.length() != 2) return;
  const std::uint8_t command = f.payload()[0];
  const std::uint8_t target = f.payload()[1];
  if (target != 0 && target != options_.node) return;
  switch (command) {
    case 0x01: nmt_ = Nmt::operational; break;
    case 0x02: nmt_ = Nmt::stopped; break;
    case 0x80: nmt_ = Nmt::pre_operational; break;
    case 0x81:  // reset node: the application too, the encoder count survives (it is the motor's)
    case 0x82:
      if (command == 0x81) {
        state_ = State::switch_on_disabled;
        set(key_of(0x6060, 0), 0);
      }
      reset_communication();
      boot_up(now, out);
      break;
    default: break;
  }
}

// The motor: in Operation enabled in csp the position reaches the target latched at the SYNC before
// (the drive interpolates over one period); a drive not enabled stands where it is.
void IndependentCia402Slave::handle_sync(Clock::time_point now, std::vector<CanFrame>& out) {
  if (!first_sync_) first_sync_ = now;
  ++syncs_;
  const auto mode = static_cast<std::int8_t>(value(key_of(0x6060, 0)));
  if (state_ == State::operation_enabled && mode == kCsp) {
    set(key_of(0x6064, 0), static_cast<std::uint32_t>(latched_target_));
    latched_target_ = as_signed(value(key_of(0x607A, 0)), 4);
  } else {
    latched_target_ = as_signed(value(key_of(0x6064, 0)), 4);
    if (state_ == State::quick_stop_active) state_ = State::switch_on_disabled;  // 605Ah = 2: stopped at once
  }
  set(key_of(0x6041, 0), statusword());
  if (nmt_ != Nmt::operational) return;
  for (unsigned p = 0; p < 4; ++p) {
    const auto comm = static_cast<std::uint16_t>(0x1800 + p);
    const std::uint32_t cob = value(key_of(comm, 1));
    const std::uint32_t type = value(key_of(comm, 2));
    if ((cob & kCobIdInvalid) != 0 || type == 0 || type > 240) continue;
    if (++tpdo_sync_count_[p] < type) continue;
    tpdo_sync_count_[p] = 0;
    std::array<std::uint8_t, 8> data{};
    std::size_t used = 0;
    const auto map = static_cast<std::uint16_t>(0x1A00 + p);
    for (std::uint8_t i = 1; i <= value(key_of(map, 0)); ++i) {
      const std::uint32_t entry = value(key_of(map, i));
      const std::uint8_t bytes = static_cast<std::uint8_t>((entry & 0xFF) / 8);
      const std::uint32_t v = value(entry >> 8);
      for (std::uint8_t b = 0; b < bytes && used < 8; ++b) data[used++] = static_cast<std::uint8_t>(v >> (8 * b));
    }
    out.push_back(frame(cob & 0x7FF, data.data(), used));
  }
}

void IndependentCia402Slave::handle_rpdo(unsigned number, const CanFrame& f, Clock::time_point now) {
  if (nmt_ != Nmt::operational) return;
  const auto map = static_cast<std::uint16_t>(0x1600 + number);
  std::size_t used = 0;
  for (std::uint8_t i = 1; i <= value(key_of(map, 0)); ++i) {
    const std::uint32_t entry = value(key_of(map, i));
    const std::size_t bytes = (entry & 0xFF) / 8;
    if (used + bytes > f.length()) return;  // shorter than mapped: CiA 301 says do not take it
    std::uint32_t v = 0;
    for (std::size_t b = 0; b < bytes; ++b) v |= static_cast<std::uint32_t>(f.payload()[used + b]) << (8 * b);
    used += bytes;
    const std::uint32_t key = entry >> 8;
    if (key == key_of(0x6040, 0)) {
      apply_controlword(static_cast<std::uint16_t>(v));
    } else {
      set(key, v);
    }
  }
  if (number == 0) last_rpdo_s_ = time_s(now);
}

// The CiA 402 device control state machine (transitions 2-12, 15; 1 is at power-on, 13/14 in fault()).
void IndependentCia402Slave::apply_controlword(std::uint16_t cw) {
  set(key_of(0x6040, 0), cw);
  const bool reset_edge = (cw & 0x80) != 0 && (last_controlword_ & 0x80) == 0;
  last_controlword_ = cw;
  if (state_ == State::fault) {
    if (reset_edge) state_ = State::switch_on_disabled;  // 15
    return;
  }
  const bool disable_voltage = (cw & 0x02) == 0;
  const bool quick_stop = (cw & 0x02) != 0 && (cw & 0x04) == 0;
  const bool shutdown = (cw & 0x87) == 0x06;
  const bool switch_on = (cw & 0x8F) == 0x07;
  const bool enable_operation = (cw & 0x8F) == 0x0F;
  switch (state_) {
    case State::switch_on_disabled:
      if (shutdown) state_ = State::ready_to_switch_on;  // 2
      break;
    case State::ready_to_switch_on:
      if (disable_voltage || quick_stop) state_ = State::switch_on_disabled;  // 7
      else if (switch_on || enable_operation) state_ = State::switched_on;    // 3
      break;
    case State::switched_on:
      if (disable_voltage || quick_stop) state_ = State::switch_on_disabled;  // 10
      else if (shutdown) state_ = State::ready_to_switch_on;                  // 6
      else if (enable_operation) {                                            // 4: from where it stands
        state_ = State::operation_enabled;
        set(key_of(0x607A, 0), value(key_of(0x6064, 0)));
        latched_target_ = as_signed(value(key_of(0x6064, 0)), 4);
      }
      break;
    case State::operation_enabled:
      if (disable_voltage) state_ = State::switch_on_disabled;  // 9
      else if (quick_stop) state_ = State::quick_stop_active;   // 11
      else if (shutdown) state_ = State::ready_to_switch_on;    // 8
      else if (switch_on) state_ = State::switched_on;          // 5
      break;
    case State::quick_stop_active:
      if (disable_voltage) state_ = State::switch_on_disabled;  // 12
      break;
    case State::fault: break;
  }
  set(key_of(0x6041, 0), statusword());
}

std::uint16_t IndependentCia402Slave::statusword() const {
  const bool csp = static_cast<std::int8_t>(value(key_of(0x6060, 0))) == kCsp;
  switch (state_) {
    case State::switch_on_disabled: return kRemote | 0x0040;
    case State::ready_to_switch_on: return kRemote | kVoltageEnabled | 0x0021;
    case State::switched_on: return kRemote | kVoltageEnabled | 0x0023;
    case State::operation_enabled: return kRemote | kVoltageEnabled | 0x0027 | (csp ? kFollowsCommand : 0);
    case State::quick_stop_active: return kRemote | kVoltageEnabled | 0x0007;
    case State::fault: return kRemote | 0x0008;
  }
  return 0;
}

void IndependentCia402Slave::fault(std::uint16_t emcy_code, std::vector<CanFrame>& out) {
  state_ = State::fault;
  set(key_of(0x6041, 0), statusword());
  set(key_of(0x1001, 0), 0x01);
  const std::uint8_t data[8] = {static_cast<std::uint8_t>(emcy_code), static_cast<std::uint8_t>(emcy_code >> 8), 0x01, 0, 0, 0, 0, 0};
  out.push_back(frame(kEmcy + options_.node, data, 8));
}

void IndependentCia402Slave::on_time(Clock::time_point now, std::vector<CanFrame>& out) {
  while (!delayed_.empty() && delayed_.front().due <= now) {
    out.push_back(delayed_.front().frame);
    delayed_.pop_front();
  }
  if (second_boot_up_ && *second_boot_up_ <= now) {
    second_boot_up_.reset();
    const std::uint8_t zero = 0;
    out.push_back(frame(kHeartbeat + options_.node, &zero, 1));
  }
  const double t = time_s(now);
  const std::uint32_t period_ms = value(key_of(0x1017, 0));
  if (period_ms > 0 && t >= next_heartbeat_s_ + period_ms * 1e-3) {
    next_heartbeat_s_ = t;
    const std::uint8_t state = nmt_ == Nmt::operational ? 0x05 : nmt_ == Nmt::stopped ? 0x04 : 0x7F;
    out.push_back(frame(kHeartbeat + options_.node, &state, 1));
  }
  // RPDO1's event timer as its deadline (CiA 301 7.2.2.5): no set-point within it while enabled is a
  // fault (EMCY 8250h, RPDO timeout), so a master that dies cannot leave the motor on.
  const std::uint32_t deadline_ms = has(key_of(0x1400, 5)) ? value(key_of(0x1400, 5)) : 0;
  if (deadline_ms > 0 && last_rpdo_s_ && state_ == State::operation_enabled && t > *last_rpdo_s_ + deadline_ms * 1e-3) {
    fault(0x8250, out);
  }
}

// ---- SDO server (CiA 301 7.2.4) ------------------------------------------------------------------

void IndependentCia402Slave::answer(std::array<std::uint8_t, 8> bytes, Clock::time_point now) {
  delayed_.push_back({now + options_.sdo_delay, frame(kSdoTx + options_.node, bytes.data(), 8)});
}

void IndependentCia402Slave::abort(std::uint32_t key, std::uint32_t code, Clock::time_point now) {
  transfer_.reset();
  answer({0x80, static_cast<std::uint8_t>(index_of(key)), static_cast<std::uint8_t>(index_of(key) >> 8), sub_of(key),
          static_cast<std::uint8_t>(code), static_cast<std::uint8_t>(code >> 8), static_cast<std::uint8_t>(code >> 16),
          static_cast<std::uint8_t>(code >> 24)},
         now);
}

void IndependentCia402Slave::handle_sdo(const CanFrame& f, Clock::time_point now) {
  if (f.length() != 8) return;  // CiA 301: SDO frames are always 8 bytes
  const std::uint8_t* d = f.payload().data();
  const std::uint8_t ccs = d[0] >> 5;
  const std::uint32_t key = key_of(static_cast<std::uint16_t>(d[1] | d[2] << 8), d[3]);
  const auto exists = [&](std::uint32_t k) -> std::uint32_t {
    if (has(k)) return 0;
    const bool index_known = std::any_of(dictionary_.begin(), dictionary_.end(),
                                         [&](const auto& e) { return index_of(e.first) == index_of(k); });
    return index_known ? kAbortNoSub : kAbortNoObject;
  };
  switch (ccs) {
    case 1: {  // initiate download
      if (const std::uint32_t missing = exists(key)) return abort(key, missing, now);
      const bool expedited = (d[0] & 0x02) != 0;
      if (expedited) {
        const std::size_t size = (d[0] & 0x01) != 0 ? 4 - ((d[0] >> 2) & 0x03) : 4;
        const std::vector<std::uint8_t> bytes(d + 4, d + 4 + size);
        if (const std::uint32_t code = write(key, bytes)) return abort(key, code, now);
        return answer({0x60, d[1], d[2], d[3], 0, 0, 0, 0}, now);
      }
      transfer_ = Segmented{false, key, {}, 0, false};
      return answer({0x60, d[1], d[2], d[3], 0, 0, 0, 0}, now);
    }
    case 0: {  // download segment
      if (!transfer_ || transfer_->upload) return abort(0, kAbortCommand, now);
      const bool toggle = (d[0] & 0x10) != 0;
      if (toggle != transfer_->toggle) return abort(transfer_->key, kAbortToggle, now);
      const std::size_t size = 7 - ((d[0] >> 1) & 0x07);
      transfer_->data.insert(transfer_->data.end(), d + 1, d + 1 + size);
      const std::uint8_t reply = static_cast<std::uint8_t>(0x20 | (toggle ? 0x10 : 0));
      transfer_->toggle = !toggle;
      if ((d[0] & 0x01) != 0) {
        const Segmented done = *transfer_;
        transfer_.reset();
        if (const std::uint32_t code = write(done.key, done.data)) return abort(done.key, code, now);
      }
      return answer({reply, 0, 0, 0, 0, 0, 0, 0}, now);
    }
    case 2: {  // initiate upload
      if (const std::uint32_t missing = exists(key)) return abort(key, missing, now);
      const Entry& e = dictionary_.at(key);
      std::array<std::uint8_t, 4> bytes{};
      for (std::size_t b = 0; b < e.size; ++b) bytes[b] = static_cast<std::uint8_t>(e.value >> (8 * b));
      if (!options_.segmented_uploads) {
        const auto n = static_cast<std::uint8_t>(4 - e.size);
        return answer({static_cast<std::uint8_t>(0x43 | n << 2), d[1], d[2], d[3], bytes[0], bytes[1], bytes[2], bytes[3]}, now);
      }
      // The slower way a server may always choose: size indicated, the data in segments.
      transfer_ = Segmented{true, key, std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + e.size), 0, false};
      return answer({0x41, d[1], d[2], d[3], e.size, 0, 0, 0}, now);
    }
    case 3: {  // upload segment
      if (!transfer_ || !transfer_->upload) return abort(0, kAbortCommand, now);
      const bool toggle = (d[0] & 0x10) != 0;
      if (toggle != transfer_->toggle) return abort(transfer_->key, kAbortToggle, now);
      const std::size_t left = transfer_->data.size() - transfer_->offset;
      const std::size_t size = std::min<std::size_t>(7, left);
      std::array<std::uint8_t, 8> reply{};
      const bool last = size == left;
      reply[0] = static_cast<std::uint8_t>((toggle ? 0x10 : 0) | (7 - size) << 1 | (last ? 1 : 0));
      std::memcpy(reply.data() + 1, transfer_->data.data() + transfer_->offset, size);
      transfer_->offset += size;
      transfer_->toggle = !toggle;
      if (last) transfer_.reset();
      return answer(reply, now);
    }
    case 4:  // abort from the client
      transfer_.reset();
      return;
    default:  // block transfers (5, 6) are not offered
      return abort(key, kAbortCommand, now);
  }
}

std::uint32_t IndependentCia402Slave::check_mapping_entry(std::uint32_t entry) const {
  if (entry == 0) return 0;
  const auto it = dictionary_.find(entry >> 8);
  if (it == dictionary_.end() || !it->second.mappable) return kAbortNotMappable;
  if ((entry & 0xFF) != it->second.size * 8u) return kAbortNotMappable;
  return 0;
}

std::uint32_t IndependentCia402Slave::write(std::uint32_t key, const std::vector<std::uint8_t>& bytes) {
  Entry& e = dictionary_.at(key);
  if (e.access == Access::ro) return kAbortWriteReadOnly;
  if (bytes.size() != e.size) return kAbortLength;
  std::uint32_t v = 0;
  for (std::size_t b = 0; b < bytes.size(); ++b) v |= static_cast<std::uint32_t>(bytes[b]) << (8 * b);
  const std::uint16_t index = index_of(key);
  const std::uint8_t sub = sub_of(key);
  if ((index >= 0x1600 && index <= 0x1603) || (index >= 0x1A00 && index <= 0x1A03)) {
    if (sub == 0) {
      if (v > 8) return kAbortRange;
      unsigned bits = 0;
      for (std::uint8_t i = 1; i <= v; ++i) {
        const std::uint32_t entry = value(key_of(index, i));
        if (const std::uint32_t code = check_mapping_entry(entry)) return code;
        bits += entry & 0xFF;
      }
      if (bits > 64) return kAbortPdoTooLong;
    } else if (const std::uint32_t code = check_mapping_entry(v)) {
      return code;
    }
  }
  if (key == key_of(0x6060, 0)) {
    if (static_cast<std::int8_t>(v) != kCsp) return kAbortRange;  // csp only: no plant for the others
    set(key_of(0x6061, 0), v);
  }
  if (key == key_of(0x6040, 0)) {
    apply_controlword(static_cast<std::uint16_t>(v));
    return 0;
  }
  e.value = v;
  if (key == key_of(0x1017, 0)) next_heartbeat_s_ = -1e9;  // the first heartbeat at once
  return 0;
}

}  // namespace legbench::test
