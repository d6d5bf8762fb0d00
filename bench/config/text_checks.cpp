#include <legbench/bench/config/text_checks.h>

#include <cstdint>

namespace legbench::config {

namespace {

bool plain_character(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.' || c == '+';
}

bool leading_character(char c) { return plain_character(c) && c != '-' && c != '.' && c != '+'; }

}  // namespace

std::string byte_text(unsigned char byte) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out = "byte 0x";
  out += kHex[byte >> 4];
  out += kHex[byte & 0xF];
  return out;
}

bool is_valid_utf8(std::string_view text) { return first_invalid_utf8(text) == std::string_view::npos; }

std::size_t first_invalid_utf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t extra = 0;
    std::uint32_t code = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      extra = 1;
      code = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
      extra = 2;
      code = c & 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      extra = 3;
      code = c & 0x07;
    } else {
      return i;  // a continuation byte first, 0xC0/0xC1 (overlong) or above 0xF4
    }
    if (i + extra >= text.size()) return i;  // cut off
    for (std::size_t k = 1; k <= extra; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      if ((next & 0xC0) != 0x80) return i;
      code = (code << 6) | (next & 0x3F);
    }
    const std::uint32_t smallest = extra == 1 ? 0x80 : extra == 2 ? 0x800 : 0x10000;
    if (code < smallest || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += extra + 1;
  }
  return std::string_view::npos;
}

std::optional<std::string> plain_name_problem(std::string_view name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > kMaxNameLength) {
    return "is " + std::to_string(name.size()) + " characters long; at most " + std::to_string(kMaxNameLength);
  }
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (!plain_character(c)) {
      const auto byte = static_cast<unsigned char>(c);
      std::string problem = "has ";
      if (byte < 0x20 || byte == 0x7F) {
        problem.append("a control character (").append(byte_text(byte)).append(")");
      } else if (byte >= 0x80) {
        problem.append("a non-ASCII ").append(byte_text(byte));
      } else {
        problem.append(1, '\'').append(1, c).append(1, '\'');
      }
      problem.append(" at character ").append(std::to_string(i + 1));
      problem.append("; a name is a plain file name: ASCII letters, digits, '_', '-', '.' and '+'");
      return problem;
    }
  }
  if (!leading_character(name.front())) return "must start with a letter, a digit or '_'";
  if (name.find("..") != std::string_view::npos) return "must not contain '..'";
  return std::nullopt;
}

std::optional<std::string> printable_text_problem(std::string_view text, std::size_t max_length) {
  if (text.size() > max_length) {
    return "is " + std::to_string(text.size()) + " bytes long; at most " + std::to_string(max_length);
  }
  if (!is_valid_utf8(text)) return "is not valid UTF-8";
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte < 0x20 || byte == 0x7F) {
      return "has a control character (" + byte_text(byte) + ") at byte " + std::to_string(i + 1);
    }
  }
  return std::nullopt;
}

std::string to_plain_name(std::string_view text) {
  std::string out;
  for (const char c : text.substr(0, kMaxNameLength)) out += plain_character(c) ? c : '_';
  if (out.empty()) return "run";
  if (!leading_character(out.front())) out.front() = '_';
  for (std::size_t at = out.find(".."); at != std::string::npos; at = out.find("..")) out[at] = '_';
  return out;
}

}  // namespace legbench::config
