#pragma once
// Text from input files and from the bus (scenario names, paths, event texts) made safe for where it
// lands: HTML, Markdown, a terminal line, JSON. Control characters never pass: a line break would start
// a new Markdown block, an escape sequence would drive the terminal.

#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

namespace legbench::bench {

// & < > " ' as entities; control characters as spaces.
std::string html_escaped(std::string_view text);
// What starts inline Markdown (\ ` * [ ] < > | ~ &, and _ but inside a word) backslash-escaped; control
// characters as spaces.
std::string markdown_escaped(std::string_view text);
// Control characters (a tab too) as spaces: one plain line for a terminal or a code block.
std::string plain_line(std::string_view text);
// JSON text; invalid UTF-8 in a string becomes U+FFFD instead of an exception after the run.
std::string json_text(const nlohmann::json& value, int indent = -1);

}  // namespace legbench::bench
