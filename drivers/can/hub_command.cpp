#include <legbench/drivers/can/hub_command.h>

#include <array>
#include <charconv>
#include <string>
#include <vector>

namespace legbench::can {

namespace {

constexpr std::string_view kHelp =
    "commands (numbers decimal or 0x-hex; a rule matches a frame when (frame id & mask) == (id & mask)):\n"
    "  drop [id=N] [mask=N] [count=N]            frames vanish on arrival\n"
    "  corrupt [id=N] [mask=N] [count=N] [byte=I] [xor=N]   data bytes XORed (default all, 0xFF)\n"
    "  error-frame class=NAME[,NAME] [data=HEX] [lostarb-bit=N] [crtl=N] [prot-type=N] [prot-loc=N]\n"
    "              [trx=N] [tx-errors=N] [rx-errors=N]   error frame to every client\n"
    "      classes: tx_timeout lostarb crtl prot trx ack busoff buserror restarted cnt\n"
    "  bus-off [ms=N]                            bus-off for N ms, or until restart\n"
    "  restart                                   end a bus-off\n"
    "  pause | resume                            hold frames in their queues / release them\n"
    "  clear                                     remove all drop and corrupt rules\n"
    "  stats [reset]                             load figures (reset: start afresh)\n"
    "  listen                                    this connection receives the emulator lines\n"
    "  emulator TEXT                             relay TEXT to every listener (e.g. fault knee:silent)\n"
    "  help                                      this list";

struct Argument {
  std::string_view key;
  std::string_view value;  // empty for a bare word
  bool has_value = false;
};

std::vector<std::string_view> split_words(std::string_view text) {
  std::vector<std::string_view> words;
  std::size_t pos = 0;
  while (pos < text.size()) {
    while (pos < text.size() && (text[pos] == ' ' || text[pos] == '\t' || text[pos] == '\n' || text[pos] == '\r')) {
      ++pos;
    }
    const std::size_t start = pos;
    while (pos < text.size() && text[pos] != ' ' && text[pos] != '\t' && text[pos] != '\n' && text[pos] != '\r') {
      ++pos;
    }
    if (pos > start) words.push_back(text.substr(start, pos - start));
  }
  return words;
}

// The arguments after the verb, checked against the keys the verb knows.
class Arguments {
 public:
  Arguments(std::string_view verb, std::span<const std::string_view> words,
            std::initializer_list<std::string_view> known)
      : verb_(verb) {
    for (std::string_view word : words) {
      const std::size_t equals = word.find('=');
      Argument argument{word.substr(0, equals), {}, equals != std::string_view::npos};
      if (argument.has_value) argument.value = word.substr(equals + 1);
      bool is_known = false;
      for (std::string_view key : known) is_known = is_known || key == argument.key;
      if (!is_known) {
        std::string list;
        for (std::string_view key : known) list += (list.empty() ? "" : ", ") + std::string(key);
        throw HubCommandError(std::string(verb_) + ": unknown argument '" + std::string(argument.key) + "'" +
                              (list.empty() ? " (it takes none)" : " (known: " + list + ")"));
      }
      arguments_.push_back(argument);
    }
  }

  const Argument* find(std::string_view key) const {
    for (const Argument& argument : arguments_) {
      if (argument.key == key) return &argument;
    }
    return nullptr;
  }

  std::optional<std::uint64_t> number(std::string_view key, std::uint64_t max) const {
    const Argument* argument = find(key);
    if (argument == nullptr) return std::nullopt;
    std::string_view digits = argument->value;
    int base = 10;
    if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
      digits.remove_prefix(2);
      base = 16;
    }
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value, base);
    if (!argument->has_value || digits.empty() || error != std::errc{} || end != digits.data() + digits.size()) {
      throw HubCommandError(std::string(verb_) + ": " + std::string(key) + "='" + std::string(argument->value) +
                            "' is not a number (decimal or 0x-hex)");
    }
    if (value > max) {
      throw HubCommandError(std::string(verb_) + ": " + std::string(key) + "=" + std::string(argument->value) +
                            " is above the largest value, " + std::to_string(max));
    }
    return value;
  }

  std::optional<std::uint8_t> byte(std::string_view key) const {
    const auto value = number(key, 0xFF);
    if (!value) return std::nullopt;
    return static_cast<std::uint8_t>(*value);
  }

  bool flag(std::string_view key) const {
    const Argument* argument = find(key);
    if (argument != nullptr && argument->has_value) {
      throw HubCommandError(std::string(verb_) + ": '" + std::string(key) + "' takes no value");
    }
    return argument != nullptr;
  }

 private:
  std::string_view verb_;
  std::vector<Argument> arguments_;
};

FrameMatch parse_match(const Arguments& arguments) {
  FrameMatch match;
  const auto id = arguments.number("id", kExtendedIdMask);
  const auto mask = arguments.number("mask", kExtendedIdMask);
  match.id = static_cast<std::uint32_t>(id.value_or(0));
  match.mask = static_cast<std::uint32_t>(mask.value_or(id ? kExtendedIdMask : 0));
  return match;
}

ErrorClasses parse_classes(std::string_view verb, const Arguments& arguments) {
  const Argument* argument = arguments.find("class");
  if (argument == nullptr || argument->value.empty()) {
    throw HubCommandError(std::string(verb) + ": class= is required, e.g. class=busoff or class=crtl,prot");
  }
  ErrorClasses classes;
  std::string_view rest = argument->value;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view name = rest.substr(0, comma);
    rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
    if (auto error_class = error_class_from_name(name)) {
      classes = classes | *error_class;
      continue;
    }
    std::uint32_t bits = 0;
    std::string_view digits = name;
    int base = 10;
    if (digits.size() > 2 && digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) {
      digits.remove_prefix(2);
      base = 16;
    }
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), bits, base);
    if (digits.empty() || error != std::errc{} || end != digits.data() + digits.size() ||
        (bits & ~kAllErrorClassBits) != 0) {
      throw HubCommandError(std::string(verb) + ": unknown error class '" + std::string(name) +
                            "' (known: tx_timeout lostarb crtl prot trx ack busoff buserror restarted cnt, or a "
                            "number)");
    }
    classes = classes | ErrorClasses::from_bits(bits);
  }
  if (classes.empty()) throw HubCommandError(std::string(verb) + ": class= names no error class");
  return classes;
}

std::array<std::uint8_t, CAN_ERR_DLC> parse_error_data(std::string_view verb, std::string_view hex) {
  std::array<std::uint8_t, CAN_ERR_DLC> data{};
  std::string digits;
  for (char c : hex) {
    if (c != '.') digits += c;
  }
  if (digits.size() % 2 != 0 || digits.size() > 2 * CAN_ERR_DLC) {
    throw HubCommandError(std::string(verb) + ": data= takes up to 8 bytes as pairs of hex digits, got '" +
                          std::string(hex) + "'");
  }
  for (std::size_t i = 0; i < digits.size() / 2; ++i) {
    const auto [end, error] = std::from_chars(digits.data() + 2 * i, digits.data() + 2 * i + 2, data[i], 16);
    if (error != std::errc{} || end != digits.data() + 2 * i + 2) {
      throw HubCommandError(std::string(verb) + ": data='" + std::string(hex) + "' is not hex");
    }
  }
  return data;
}

HubCommand parse_error_frame(std::string_view verb, const Arguments& arguments) {
  const ErrorClasses classes = parse_classes(verb, arguments);
  std::array<std::uint8_t, CAN_ERR_DLC> data{};
  if (const Argument* argument = arguments.find("data")) data = parse_error_data(verb, argument->value);
  const std::array<std::pair<std::string_view, std::size_t>, 7> named_bytes{{
      {"lostarb-bit", error_byte::kLostArbitrationBit},
      {"crtl", error_byte::kControllerStatus},
      {"prot-type", error_byte::kProtocolType},
      {"prot-loc", error_byte::kProtocolLocation},
      {"trx", error_byte::kTransceiverStatus},
      {"tx-errors", error_byte::kTxErrorCount},
      {"rx-errors", error_byte::kRxErrorCount},
  }};
  for (const auto& [key, index] : named_bytes) {
    if (auto value = arguments.byte(key)) data[index] = *value;
  }
  return ErrorFrameCommand{CanFrame::error_from_bytes(classes, data)};
}

}  // namespace

HubCommand parse_hub_command(std::string_view text) {
  const std::vector<std::string_view> words = split_words(text);
  if (words.empty()) throw HubCommandError("empty command; try 'help'");
  const std::string_view verb = words.front();
  const std::span<const std::string_view> rest(words.data() + 1, words.size() - 1);

  if (verb == "emulator") {
    // Everything after the verb, as typed (inner spaces kept), for the listeners to parse.
    const std::size_t start = static_cast<std::size_t>(verb.data() - text.data()) + verb.size();
    std::string_view relayed = text.substr(start);
    const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    while (!relayed.empty() && is_space(relayed.front())) relayed.remove_prefix(1);
    while (!relayed.empty() && is_space(relayed.back())) relayed.remove_suffix(1);
    if (relayed.empty()) throw HubCommandError("emulator: nothing to relay (e.g. 'emulator fault knee:silent')");
    return EmulatorCommand{std::string(relayed)};
  }

  if (verb == "drop") {
    const Arguments arguments(verb, rest, {"id", "mask", "count"});
    return DropCommand{parse_match(arguments), arguments.number("count", UINT64_MAX)};
  }
  if (verb == "corrupt") {
    const Arguments arguments(verb, rest, {"id", "mask", "count", "byte", "xor"});
    CorruptCommand command{parse_match(arguments), arguments.number("count", UINT64_MAX), std::nullopt, 0xFF};
    if (auto byte = arguments.number("byte", kFdMaxLength - 1)) command.byte = static_cast<std::size_t>(*byte);
    if (auto xor_mask = arguments.byte("xor")) command.xor_mask = *xor_mask;
    return command;
  }
  if (verb == "error-frame") {
    const Arguments arguments(verb, rest,
                              {"class", "data", "lostarb-bit", "crtl", "prot-type", "prot-loc", "trx", "tx-errors",
                               "rx-errors"});
    return parse_error_frame(verb, arguments);
  }
  if (verb == "bus-off") {
    const Arguments arguments(verb, rest, {"ms"});
    BusOffCommand command;
    constexpr std::uint64_t kMaxMilliseconds = 24ULL * 3600 * 1000;  // a day: surely a typo beyond
    if (auto ms = arguments.number("ms", kMaxMilliseconds)) command.duration = std::chrono::milliseconds(*ms);
    return command;
  }
  if (verb == "stats") {
    const Arguments arguments(verb, rest, {"reset"});
    return StatsCommand{arguments.flag("reset")};
  }
  const auto no_arguments = [&](auto command) -> HubCommand {
    const Arguments arguments(verb, rest, {});
    return command;
  };
  if (verb == "restart") return no_arguments(RestartCommand{});
  if (verb == "pause") return no_arguments(PauseCommand{});
  if (verb == "resume") return no_arguments(ResumeCommand{});
  if (verb == "clear") return no_arguments(ClearCommand{});
  if (verb == "help") return no_arguments(HelpCommand{});
  if (verb == "listen") return no_arguments(ListenCommand{});
  throw HubCommandError("unknown command '" + std::string(verb) +
                        "' (known: drop, corrupt, error-frame, bus-off, restart, pause, resume, clear, stats, listen, "
                        "emulator, help)");
}

std::string_view hub_command_help() { return kHelp; }

}  // namespace legbench::can
