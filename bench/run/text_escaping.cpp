#include <legbench/bench/run/text_escaping.h>

#include <nlohmann/json.hpp>

namespace legbench::bench {

namespace {

bool control(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return byte < 0x20 || byte == 0x7F;
}

}  // namespace

std::string html_escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += control(c) && c != '\n' ? ' ' : c;
    }
  }
  return out;
}

std::string markdown_escaped(std::string_view text) {
  // What starts markup inline: code, emphasis, links and images, HTML, tables, strike-through,
  // entities. An underscore inside a word (acceptance_gait) emphasises nothing and stays as it is.
  static constexpr std::string_view kSpecial = "\\`*[]<>|~&";
  const auto word = [&](std::size_t i) {
    if (i >= text.size()) return false;
    const char c = text[i];
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
  };
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (control(c)) {
      out += ' ';
      continue;
    }
    const bool inner_underscore = c == '_' && i > 0 && word(i - 1) && word(i + 1);
    if (kSpecial.find(c) != std::string_view::npos || (c == '_' && !inner_underscore)) out += '\\';
    out += c;
  }
  return out;
}

std::string plain_line(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (control(c)) c = ' ';
  }
  return out;
}

std::string json_text(const nlohmann::json& value, int indent) {
  return value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace legbench::bench
