#pragma once
// The fault rules of the virtual hub (`drop` and `corrupt`, hub_command.h), applied to each frame
// as it arrives from a client. Rules are checked in the order they were given; the first drop rule
// that matches wins, else the first corrupt rule that matches. A rule with a count ends when it has
// been used that many times.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <legbench/drivers/can/can_frame.h>
#include <legbench/drivers/can/hub_command.h>

namespace legbench::can {

enum class FaultVerdict { deliver, drop, corrupted };

class FaultRules {
 public:
  static constexpr std::size_t kMaxRules = 32;

  FaultRules() { rules_.reserve(kMaxRules); }

  // HubCommandError when kMaxRules are active.
  void add(const DropCommand& command);
  void add(const CorruptCommand& command);
  void clear() { rules_.clear(); }
  std::size_t size() const { return rules_.size(); }

  // May change `frame` (corrupt); never allocates.
  FaultVerdict apply(CanFrame& frame);

 private:
  struct Rule {
    bool drop = false;
    FrameMatch match;
    std::optional<std::uint64_t> remaining;
    std::optional<std::size_t> byte;
    std::uint8_t xor_mask = 0;
  };
  void add(const Rule& rule);
  // Counts one use of rules_[index]; removes it when its count is used up.
  void use(std::size_t index);

  std::vector<Rule> rules_;
};

}  // namespace legbench::can
