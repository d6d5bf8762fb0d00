#include <legbench/drivers/can/hub_faults.h>

#include <string>

namespace legbench::can {

void FaultRules::add(const Rule& rule) {
  if (rules_.size() >= kMaxRules) {
    throw HubCommandError("too many fault rules (" + std::to_string(kMaxRules) + " at most); 'clear' them first");
  }
  if (rule.remaining && *rule.remaining == 0) return;  // count=0: a rule that never fires
  rules_.push_back(rule);
}

void FaultRules::add(const DropCommand& command) {
  add(Rule{.drop = true, .match = command.match, .remaining = command.count, .byte = std::nullopt, .xor_mask = 0});
}

void FaultRules::add(const CorruptCommand& command) {
  add(Rule{.drop = false,
           .match = command.match,
           .remaining = command.count,
           .byte = command.byte,
           .xor_mask = command.xor_mask});
}

void FaultRules::use(std::size_t index) {
  Rule& rule = rules_[index];
  if (!rule.remaining) return;
  if (--*rule.remaining == 0) rules_.erase(rules_.begin() + static_cast<std::ptrdiff_t>(index));
}

FaultVerdict FaultRules::apply(CanFrame& frame) {
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    if (rules_[i].drop && rules_[i].match.matches(frame)) {
      use(i);
      return FaultVerdict::drop;
    }
  }
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    const Rule& rule = rules_[i];
    if (rule.drop || !rule.match.matches(frame)) continue;
    std::span<std::uint8_t> payload = frame.mutable_payload();
    if (rule.byte) {
      if (*rule.byte < payload.size()) payload[*rule.byte] ^= rule.xor_mask;
    } else {
      for (std::uint8_t& byte : payload) byte ^= rule.xor_mask;
    }
    use(i);
    return FaultVerdict::corrupted;
  }
  return FaultVerdict::deliver;
}

}  // namespace legbench::can
