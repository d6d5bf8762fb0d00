#pragma once
// ObjectStore: the object dictionary of one emulated drive, typed. Each entry has its address, CiA 301
// data type, access (ro / rw / wo / const), value (an integer, or a byte string for VISIBLE_STRING), its
// default (what a reset restores), an optional range and whether a PDO may map it. It serves SDO access
// (canopen::SdoObjectAccess, used by canopen::SdoServer) with the CiA 301 abort codes:
//   06020000h  no object with that index               06090011h  the index exists, the sub-index not
//   06010002h  write to a ro / const object             06010001h  read of a wo object
//   06070010h  a string of the wrong length (never: strings here are const)
//   06070012h  more bytes than the type holds           06070013h  fewer bytes than the type holds
//   06090031h  above the maximum                        06090032h  below the minimum
//   06090030h  refused by the object's write hook as out of range (a hook may answer any code)
// An expedited download that does not indicate its size brings 4 bytes for any type (sdo_server.h): the
// bytes beyond the object's size are accepted when they are all zero, so a padded value is taken and a
// 32-bit value for a 16-bit object is still 06070012h.
//
// The drive's own code reads and writes with get / set (no access check, no hook: the drive may change
// its read-only actual values), by address or, on the cyclic path, by a Slot found once (no search).
// A write hook per object index (all its sub-indices) sees every SDO or PDO write before it is stored
// and may refuse it with an abort code or act on it (the PDO parameter rules of CiA 301, the controlword
// driving the state machine): write_value is that path for PDO data.
//
// Entries are added while the drive is built; after that nothing allocates: look-ups are a binary search
// over a sorted vector, values are integers in place. (SDO reads return std::vector bytes: that is the
// SdoObjectAccess interface, and SDO is not the cyclic path.)

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <legbench/drivers/canopen/object_dictionary.h>
#include <legbench/drivers/canopen/pdo.h>
#include <legbench/drivers/canopen/result.h>
#include <legbench/drivers/canopen/sdo_abort.h>
#include <legbench/drivers/canopen/sdo_server.h>
#include <legbench/drivers/cia402/objects.h>

namespace legbench::emulator {

using canopen::AbortCode;
using canopen::ObjectAddress;

enum class ObjectType : std::uint8_t { integer8, integer16, integer32, unsigned8, unsigned16, unsigned32, visible_string };

constexpr ObjectType object_type(cia402::DataType type) {
  switch (type) {
    case cia402::DataType::integer8: return ObjectType::integer8;
    case cia402::DataType::integer16: return ObjectType::integer16;
    case cia402::DataType::integer32: return ObjectType::integer32;
    case cia402::DataType::unsigned8: return ObjectType::unsigned8;
    case cia402::DataType::unsigned16: return ObjectType::unsigned16;
    case cia402::DataType::unsigned32: return ObjectType::unsigned32;
  }
  return ObjectType::unsigned8;
}
// Bytes of an integer type; 0 for VISIBLE_STRING.
std::size_t size_in_bytes(ObjectType type);
std::optional<canopen::PdoValueType> pdo_value_type(ObjectType type);

enum class Access : std::uint8_t { ro, rw, wo, constant };

// Which PDOs may map an object (CiA 301 "PDO mapping" attribute).
enum class Mappable : std::uint8_t { no, rpdo, tpdo, both };

struct Range {
  std::int64_t min = 0;
  std::int64_t max = 0;
};

// The write hook of an index: called with the address and the new value before it is stored. An error
// refuses the write (with that abort code); success stores it.
using WriteHook = std::function<canopen::Result<void, AbortCode>(ObjectAddress, std::int64_t)>;

class ObjectStore final : public canopen::SdoObjectAccess {
 public:
  // A handle on an entry for the cyclic path.
  struct Slot {
    std::size_t index = 0;
  };

  // Building. std::logic_error for a duplicate address (a programming error).
  void add(ObjectAddress address, ObjectType type, Access access, std::int64_t value,
           Mappable mappable = Mappable::no, std::optional<Range> range = std::nullopt);
  void add(const cia402::ObjectEntry& entry, Access access, std::int64_t value, Mappable mappable = Mappable::no,
           std::optional<Range> range = std::nullopt) {
    add(entry.address, object_type(entry.type), access, value, mappable, range);
  }
  void add_string(ObjectAddress address, Access access, std::string text);
  void set_hook(std::uint16_t index, WriteHook hook);

  bool contains(ObjectAddress address) const { return find(address) != nullptr; }
  bool contains_index(std::uint16_t index) const;
  // std::logic_error when missing: the drive asks only for objects it made.
  Slot slot(ObjectAddress address) const;
  std::int64_t get(Slot slot) const { return entries_[slot.index].value; }
  std::int64_t get(ObjectAddress address) const { return get(slot(address)); }
  // Stores `value` (wrapped to the type, as a CiA 301 integer of that size) without checks or hook.
  void set(Slot slot, std::int64_t value);
  void set(ObjectAddress address, std::int64_t value) { set(slot(address), value); }
  std::string_view text(ObjectAddress address) const;
  ObjectType type(ObjectAddress address) const;

  // A write from outside (SDO after decoding, PDO): writability, range and hook, then stored.
  canopen::Result<void, AbortCode> write_value(ObjectAddress address, std::int64_t value);

  // The PDO type of an object a PDO of `direction` wants to map with `bit_length`: 06040041h when it does
  // not exist, is not mappable that way, or has another length.
  canopen::Result<canopen::PdoValueType, AbortCode> mapping_type(ObjectAddress address, canopen::PdoDirection direction,
                                                                 std::uint8_t bit_length) const;

  // Restores the defaults of every object with first <= index <= last (a communication reset: 1000h-1FFFh).
  void restore_defaults(std::uint16_t first_index, std::uint16_t last_index);
  // The current value becomes the default (the drive's factory settings, once built).
  void freeze_defaults();

  // canopen::SdoObjectAccess
  canopen::Result<std::vector<std::uint8_t>, AbortCode> read(ObjectAddress object) override;
  canopen::Result<void, AbortCode> write(ObjectAddress object, std::span<const std::uint8_t> data) override;
  canopen::Result<void, AbortCode> check_write(ObjectAddress object, std::optional<std::size_t> size) override;

 private:
  struct Entry {
    ObjectAddress address;
    ObjectType type = ObjectType::unsigned8;
    Access access = Access::ro;
    Mappable mappable = Mappable::no;
    std::int64_t value = 0;
    std::int64_t default_value = 0;
    std::optional<Range> range;
    std::string text;  // VISIBLE_STRING
  };
  struct Hook {
    std::uint16_t index = 0;
    WriteHook hook;
  };

  const Entry* find(ObjectAddress address) const;
  Entry* find(ObjectAddress address);
  // 06020000h or 06090011h for a missing address.
  AbortCode missing(ObjectAddress address) const;
  const WriteHook* hook(std::uint16_t index) const;
  canopen::Result<void, AbortCode> store(Entry& entry, std::int64_t value);

  std::vector<Entry> entries_;  // sorted by address
  std::vector<Hook> hooks_;
};

}  // namespace legbench::emulator
