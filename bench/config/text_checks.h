#pragma once
// Checks on text that comes from input files and reaches file names, reports, JSON and DDS strings.
// A scenario's name names the run folder, so it is held to plain file-name characters; other texts
// (a bench's name) only have to be valid UTF-8 without control characters and of a bounded length.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace legbench::config {

inline constexpr std::size_t kMaxNameLength = 100;

// True when `text` is well-formed UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF).
bool is_valid_utf8(std::string_view text);
// The offset of the first byte that starts no well-formed UTF-8 sequence, or npos.
std::size_t first_invalid_utf8(std::string_view text);

// Why `name` is not a plain name (ASCII letters, digits, '_', '-', '.', '+'; starting with a letter, a
// digit or '_'; no ".."; 1 to kMaxNameLength characters), or nothing when it is one.
std::optional<std::string> plain_name_problem(std::string_view name);

// Why `text` is not a printable text (valid UTF-8, no control characters, at most max_length bytes).
std::optional<std::string> printable_text_problem(std::string_view text, std::size_t max_length);

// "byte 0xE9": a byte for a message.
std::string byte_text(unsigned char byte);

// `text` made a plain name: every other character becomes '_', cut to kMaxNameLength, "run" if empty.
std::string to_plain_name(std::string_view text);

}  // namespace legbench::config
