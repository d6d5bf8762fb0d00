#include <legbench/drivers/emulator/object_store.h>

#include <algorithm>
#include <stdexcept>

namespace legbench::emulator {

using canopen::fail;
using canopen::Result;

std::size_t size_in_bytes(ObjectType type) {
  switch (type) {
    case ObjectType::integer8:
    case ObjectType::unsigned8: return 1;
    case ObjectType::integer16:
    case ObjectType::unsigned16: return 2;
    case ObjectType::integer32:
    case ObjectType::unsigned32: return 4;
    case ObjectType::visible_string: return 0;
  }
  return 0;
}

std::optional<canopen::PdoValueType> pdo_value_type(ObjectType type) {
  switch (type) {
    case ObjectType::integer8: return canopen::PdoValueType::i8;
    case ObjectType::integer16: return canopen::PdoValueType::i16;
    case ObjectType::integer32: return canopen::PdoValueType::i32;
    case ObjectType::unsigned8: return canopen::PdoValueType::u8;
    case ObjectType::unsigned16: return canopen::PdoValueType::u16;
    case ObjectType::unsigned32: return canopen::PdoValueType::u32;
    case ObjectType::visible_string: return std::nullopt;
  }
  return std::nullopt;
}

namespace {

bool is_signed(ObjectType type) {
  return type == ObjectType::integer8 || type == ObjectType::integer16 || type == ObjectType::integer32;
}

// The value as a CiA 301 integer of the type: two's complement wrap to its size.
std::int64_t wrap(ObjectType type, std::int64_t value) {
  const std::size_t bytes = size_in_bytes(type);
  if (bytes == 0) return 0;
  const unsigned bits = static_cast<unsigned>(bytes * 8);
  const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
  const std::uint64_t raw = static_cast<std::uint64_t>(value) & mask;
  if (is_signed(type) && (raw >> (bits - 1)) != 0) return static_cast<std::int64_t>(raw) - (std::int64_t{1} << bits);
  return static_cast<std::int64_t>(raw);
}

bool maps(Mappable mappable, canopen::PdoDirection direction) {
  switch (mappable) {
    case Mappable::no: return false;
    case Mappable::rpdo: return direction == canopen::PdoDirection::receive;
    case Mappable::tpdo: return direction == canopen::PdoDirection::transmit;
    case Mappable::both: return true;
  }
  return false;
}

}  // namespace

void ObjectStore::add(ObjectAddress address, ObjectType type, Access access, std::int64_t value, Mappable mappable,
                      std::optional<Range> range) {
  if (contains(address)) throw std::logic_error("ObjectStore: " + canopen::to_string(address) + " added twice");
  Entry entry{address, type, access, mappable, wrap(type, value), wrap(type, value), range, {}};
  const auto at = std::ranges::lower_bound(entries_, address, {}, &Entry::address);
  entries_.insert(at, std::move(entry));
}

void ObjectStore::add_string(ObjectAddress address, Access access, std::string text) {
  if (contains(address)) throw std::logic_error("ObjectStore: " + canopen::to_string(address) + " added twice");
  Entry entry{address, ObjectType::visible_string, access, Mappable::no, 0, 0, std::nullopt, std::move(text)};
  const auto at = std::ranges::lower_bound(entries_, address, {}, &Entry::address);
  entries_.insert(at, std::move(entry));
}

void ObjectStore::set_hook(std::uint16_t index, WriteHook hook) {
  for (Hook& existing : hooks_) {
    if (existing.index == index) {
      existing.hook = std::move(hook);
      return;
    }
  }
  hooks_.push_back({index, std::move(hook)});
}

const ObjectStore::Entry* ObjectStore::find(ObjectAddress address) const {
  const auto at = std::ranges::lower_bound(entries_, address, {}, &Entry::address);
  return at != entries_.end() && at->address == address ? &*at : nullptr;
}

ObjectStore::Entry* ObjectStore::find(ObjectAddress address) {
  return const_cast<Entry*>(static_cast<const ObjectStore*>(this)->find(address));
}

bool ObjectStore::contains_index(std::uint16_t index) const {
  const auto at = std::ranges::lower_bound(entries_, ObjectAddress{index, 0}, {}, &Entry::address);
  return at != entries_.end() && at->address.index == index;
}

AbortCode ObjectStore::missing(ObjectAddress address) const {
  return contains_index(address.index) ? AbortCode::sub_index_does_not_exist : AbortCode::object_does_not_exist;
}

const WriteHook* ObjectStore::hook(std::uint16_t index) const {
  for (const Hook& h : hooks_) {
    if (h.index == index) return &h.hook;
  }
  return nullptr;
}

ObjectStore::Slot ObjectStore::slot(ObjectAddress address) const {
  const Entry* entry = find(address);
  if (entry == nullptr) throw std::logic_error("ObjectStore: no object " + canopen::to_string(address));
  return Slot{static_cast<std::size_t>(entry - entries_.data())};
}

void ObjectStore::set(Slot slot, std::int64_t value) {
  Entry& entry = entries_[slot.index];
  entry.value = wrap(entry.type, value);
}

std::string_view ObjectStore::text(ObjectAddress address) const {
  const Entry* entry = find(address);
  return entry != nullptr ? std::string_view(entry->text) : std::string_view();
}

ObjectType ObjectStore::type(ObjectAddress address) const { return entries_[slot(address).index].type; }

Result<void, AbortCode> ObjectStore::store(Entry& entry, std::int64_t value) {
  if (entry.access == Access::ro || entry.access == Access::constant) return fail(AbortCode::write_of_read_only);
  if (entry.range) {
    if (value > entry.range->max) return fail(AbortCode::value_too_high);
    if (value < entry.range->min) return fail(AbortCode::value_too_low);
  }
  if (const WriteHook* h = hook(entry.address.index)) {
    // The hook may look the entry up again; take the address, not the reference, across the call.
    const ObjectAddress address = entry.address;
    const auto result = (*h)(address, value);
    if (!result) return result;
    Entry* again = find(address);
    again->value = wrap(again->type, value);
    return {};
  }
  entry.value = wrap(entry.type, value);
  return {};
}

Result<void, AbortCode> ObjectStore::write_value(ObjectAddress address, std::int64_t value) {
  Entry* entry = find(address);
  if (entry == nullptr) return fail(missing(address));
  if (entry->type == ObjectType::visible_string) return fail(AbortCode::write_of_read_only);
  return store(*entry, wrap(entry->type, value));
}

Result<canopen::PdoValueType, AbortCode> ObjectStore::mapping_type(ObjectAddress address,
                                                                   canopen::PdoDirection direction,
                                                                   std::uint8_t bit_length) const {
  const Entry* entry = find(address);
  if (entry == nullptr || !maps(entry->mappable, direction)) return fail(AbortCode::object_cannot_be_mapped);
  const auto type = pdo_value_type(entry->type);
  if (!type || canopen::bit_length(*type) != bit_length) return fail(AbortCode::object_cannot_be_mapped);
  return *type;
}

void ObjectStore::restore_defaults(std::uint16_t first_index, std::uint16_t last_index) {
  for (Entry& entry : entries_) {
    if (entry.address.index >= first_index && entry.address.index <= last_index) entry.value = entry.default_value;
  }
}

void ObjectStore::freeze_defaults() {
  for (Entry& entry : entries_) entry.default_value = entry.value;
}

Result<std::vector<std::uint8_t>, AbortCode> ObjectStore::read(ObjectAddress object) {
  const Entry* entry = find(object);
  if (entry == nullptr) return fail(missing(object));
  if (entry->access == Access::wo) return fail(AbortCode::read_of_write_only);
  if (entry->type == ObjectType::visible_string) return std::vector<std::uint8_t>(entry->text.begin(), entry->text.end());
  const std::size_t size = size_in_bytes(entry->type);
  std::vector<std::uint8_t> bytes(size);
  auto raw = static_cast<std::uint64_t>(entry->value);
  for (std::uint8_t& byte : bytes) {
    byte = static_cast<std::uint8_t>(raw & 0xFFu);
    raw >>= 8;
  }
  return bytes;
}

Result<void, AbortCode> ObjectStore::check_write(ObjectAddress object, std::optional<std::size_t> size) {
  const Entry* entry = find(object);
  if (entry == nullptr) return fail(missing(object));
  if (entry->access == Access::ro || entry->access == Access::constant) return fail(AbortCode::write_of_read_only);
  if (size && entry->type != ObjectType::visible_string) {
    if (*size > size_in_bytes(entry->type)) return fail(AbortCode::length_too_high);
    if (*size < size_in_bytes(entry->type)) return fail(AbortCode::length_too_low);
  }
  return {};
}

Result<void, AbortCode> ObjectStore::write(ObjectAddress object, std::span<const std::uint8_t> data) {
  Entry* entry = find(object);
  if (entry == nullptr) return fail(missing(object));
  if (entry->access == Access::ro || entry->access == Access::constant) return fail(AbortCode::write_of_read_only);
  if (entry->type == ObjectType::visible_string) {
    // Every string of this drive is const (above); a writable one would take any length.
    entry->text.assign(data.begin(), data.end());
    return {};
  }
  const std::size_t size = size_in_bytes(entry->type);
  if (data.size() < size) return fail(AbortCode::length_too_low);
  if (data.size() > size) {
    const bool padded = std::all_of(data.begin() + static_cast<std::ptrdiff_t>(size), data.end(),
                                    [](std::uint8_t byte) { return byte == 0; });
    if (!padded) return fail(AbortCode::length_too_high);
  }
  std::uint64_t raw = 0;
  for (std::size_t i = size; i-- > 0;) raw = (raw << 8) | data[i];
  return store(*entry, wrap(entry->type, static_cast<std::int64_t>(raw)));
}

}  // namespace legbench::emulator
