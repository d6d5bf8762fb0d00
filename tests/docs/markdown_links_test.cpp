// The documentation's links: every relative link of README.md and docs/**/*.md names a file or
// folder of the repository, and every #anchor a heading of the page it points into (GitHub's slugs:
// lower case, punctuation dropped, each space a hyphen, "-1", "-2"... for repeated headings).
// Links with a scheme (https:, mailto:) are not followed. The checker itself is tested on pages
// written for the purpose, so that a broken link is known to fail the test.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_directory.h"

namespace legbench::test {
namespace {

namespace fs = std::filesystem;

struct Link {
  int line = 0;
  std::string target;
};

// `text` without its inline code spans (a run of N backticks up to the next run of exactly N).
std::string without_code_spans(const std::string& text) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] != '`') {
      out += text[i++];
      continue;
    }
    std::size_t run = text.find_first_not_of('`', i);
    if (run == std::string::npos) run = text.size();
    const std::size_t n = run - i;
    std::size_t close = run;
    bool found = false;
    while ((close = text.find('`', close)) != std::string::npos) {
      std::size_t end = text.find_first_not_of('`', close);
      if (end == std::string::npos) end = text.size();
      if (end - close == n) {
        found = true;
        break;
      }
      close = end;
    }
    if (!found) {  // an unmatched run is literal text
      out.append(text, i, n);
      i = run;
      continue;
    }
    out += "``";  // keeps the place: [`code`](target) stays a link
    i = close + n;
  }
  return out;
}

bool is_fence(const std::string& line) {
  static const std::regex fence(R"(^ {0,3}(```|~~~).*)");
  return std::regex_match(line, fence);
}

// The lines of a page that are Markdown (not inside a fenced code block), with their numbers.
std::vector<std::pair<int, std::string>> markdown_lines(const std::string& text) {
  std::vector<std::pair<int, std::string>> lines;
  std::istringstream in(text);
  std::string line;
  bool fenced = false;
  for (int n = 1; std::getline(in, line); ++n) {
    if (is_fence(line)) {
      fenced = !fenced;
      continue;
    }
    if (!fenced) lines.emplace_back(n, line);
  }
  return lines;
}

std::vector<Link> links_in(const std::string& text) {
  static const std::regex inline_link(R"(\]\(\s*<?([^)\s>]+)>?(\s+"[^"]*")?\s*\))");
  static const std::regex reference(R"(^ {0,3}\[[^\]]+\]:\s*<?([^\s>]+)>?)");
  static const std::regex html(R"re((?:src|href)\s*=\s*"([^"]+)")re");
  std::vector<Link> links;
  for (const auto& [n, raw] : markdown_lines(text)) {
    const std::string line = without_code_spans(raw);
    for (const std::regex* pattern : {&inline_link, &reference, &html}) {
      for (auto it = std::sregex_iterator(line.begin(), line.end(), *pattern); it != std::sregex_iterator(); ++it) {
        links.push_back({n, (*it)[1].str()});
      }
    }
  }
  return links;
}

// The next code point of UTF-8 text at `i` (advancing i); a stray byte stands for itself.
char32_t next_code_point(const std::string& s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b = byte(i);
  int extra = b >= 0xF0 ? 3 : b >= 0xE0 ? 2 : b >= 0xC0 ? 1 : 0;
  if (i + extra >= s.size()) extra = 0;
  char32_t cp = extra == 0 ? b : extra == 1 ? (b & 0x1F) : extra == 2 ? (b & 0x0F) : (b & 0x07);
  for (int k = 1; k <= extra; ++k) cp = (cp << 6) | (byte(i + k) & 0x3F);
  i += 1 + extra;
  return cp;
}

// What GitHub's slugger removes: ASCII punctuation but '-' and '_', and the punctuation and symbol
// blocks that headings here may hold (Latin-1 signs, dashes and quotes, arrows, maths).
bool dropped_from_slug(char32_t c) {
  if (c < 0x80) return !(std::isalnum(static_cast<int>(c)) || c == ' ' || c == '-' || c == '_');
  if (c <= 0xBF) return c != 0xAA && c != 0xB5 && c != 0xBA;
  if (c == 0xD7 || c == 0xF7) return true;
  return (c >= 0x2000 && c <= 0x2BFF) || (c >= 0x3000 && c <= 0x303F);
}

}  // namespace

// GitHub's anchor of a heading's text (Markdown source of the heading, without the #s).
std::string github_slug(const std::string& heading) {
  // The rendered text: links become their text, emphasis and code marks go.
  static const std::regex link(R"(\[([^\]]*)\]\([^)]*\))");
  std::string text = std::regex_replace(heading, link, "$1");
  text.erase(std::remove_if(text.begin(), text.end(), [](char c) { return c == '`' || c == '*'; }), text.end());
  const auto first = text.find_first_not_of(" \t");
  const auto last = text.find_last_not_of(" \t");
  text = first == std::string::npos ? "" : text.substr(first, last - first + 1);
  std::string slug;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t start = i;
    const char32_t c = next_code_point(text, i);
    if (dropped_from_slug(c)) continue;
    if (c == ' ') {
      slug += '-';
    } else if (c < 0x80) {
      slug += static_cast<char>(std::tolower(static_cast<int>(c)));
    } else {
      slug.append(text, start, i - start);
    }
  }
  return slug;
}

// Every anchor a page offers: its headings' slugs (repeats numbered) and explicit <a id|name="...">.
std::set<std::string> anchors_of(const std::string& text) {
  static const std::regex heading(R"(^ {0,3}#{1,6}\s+(.*?)(\s+#+)?\s*$)");
  static const std::regex explicit_anchor(R"re(<a\s+(?:id|name)\s*=\s*"([^"]+)")re");
  std::set<std::string> anchors;
  std::map<std::string, int> seen;
  for (const auto& [n, line] : markdown_lines(text)) {
    std::smatch m;
    if (std::regex_match(line, m, heading)) {
      const std::string slug = github_slug(m[1].str());
      const int count = seen[slug]++;
      anchors.insert(count == 0 ? slug : slug + "-" + std::to_string(count));
    }
    for (auto it = std::sregex_iterator(line.begin(), line.end(), explicit_anchor); it != std::sregex_iterator(); ++it) {
      anchors.insert((*it)[1].str());
    }
  }
  return anchors;
}

// "FILE:LINE: target: what is wrong" for each link of `pages` (paths relative to `root`) that does
// not resolve.
std::vector<std::string> broken_links(const fs::path& root, const std::vector<std::string>& pages) {
  static const std::regex scheme(R"(^[A-Za-z][A-Za-z0-9+.-]*:.*)");
  std::vector<std::string> broken;
  std::map<std::string, std::set<std::string>> anchor_cache;
  const auto anchors = [&](const fs::path& page) -> const std::set<std::string>& {
    const std::string key = page.lexically_normal().string();
    auto it = anchor_cache.find(key);
    if (it == anchor_cache.end()) it = anchor_cache.emplace(key, anchors_of(read_file(page))).first;
    return it->second;
  };
  for (const std::string& page : pages) {
    const std::string text = read_file(root / page);
    for (const Link& link : links_in(text)) {
      const std::string where = page + ":" + std::to_string(link.line) + ": " + link.target + ": ";
      if (std::regex_match(link.target, scheme)) continue;
      const auto hash = link.target.find('#');
      const std::string path_part = link.target.substr(0, hash);
      const std::string anchor = hash == std::string::npos ? "" : link.target.substr(hash + 1);
      if (!path_part.empty() && path_part.front() == '/') {
        broken.push_back(where + "an absolute path (links are relative to the page)");
        continue;
      }
      const fs::path target = path_part.empty() ? root / page : (root / page).parent_path() / path_part;
      const std::string in_repo = fs::relative(target.lexically_normal(), root).lexically_normal().string();
      if (!fs::exists(target)) {
        broken.push_back(where + "no such file or folder (" + in_repo + ")");
        continue;
      }
      if (in_repo.rfind("..", 0) == 0) {
        broken.push_back(where + "outside the repository (" + in_repo + ")");
        continue;
      }
      if (anchor.empty() || target.extension() != ".md" || fs::is_directory(target)) continue;
      if (!anchors(target).count(anchor)) broken.push_back(where + "no heading with the anchor #" + anchor + " in " + in_repo);
    }
  }
  return broken;
}

std::vector<std::string> documentation_pages(const fs::path& root) {
  std::vector<std::string> pages = {"README.md"};
  if (fs::is_directory(root / "docs")) {
    for (const auto& entry : fs::recursive_directory_iterator(root / "docs")) {
      if (entry.is_regular_file() && entry.path().extension() == ".md") {
        pages.push_back(fs::relative(entry.path(), root).string());
      }
    }
  }
  std::sort(pages.begin(), pages.end());
  return pages;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& line : lines) text += "  " + line + "\n";
  return text;
}

TEST(DocumentationLinks, EveryRelativeLinkAndAnchorResolves) {
  const fs::path root = LEGBENCH_SOURCE_DIR;
  const auto pages = documentation_pages(root);
  ASSERT_GE(pages.size(), 2u) << "README.md and docs/*.md";
  std::size_t links = 0;
  for (const auto& page : pages) links += links_in(read_file(root / page)).size();
  EXPECT_GT(links, 0u);
  const auto broken = broken_links(root, pages);
  EXPECT_TRUE(broken.empty()) << broken.size() << " broken link(s) in README.md and docs/:\n" << joined(broken);
}

TEST(DocumentationLinks, SlugsAreGitHubs) {
  EXPECT_EQ(github_slug("Set-up: two commands"), "set-up-two-commands");
  EXPECT_EQ(github_slug("`legbench bench latency|lockstep`"), "legbench-bench-latencylockstep");
  EXPECT_EQ(github_slug("`legbench run SCENARIO.yaml [--config BENCH.yaml]`"), "legbench-run-scenarioyaml---config-benchyaml");
  EXPECT_EQ(github_slug("Tracking error and following error — one number"), "tracking-error-and-following-error--one-number");
  EXPECT_EQ(github_slug("The [dashboard](dashboard.md) and Foxglove"), "the-dashboard-and-foxglove");
  EXPECT_EQ(github_slug("snake_case stays"), "snake_case-stays");
}

TEST(DocumentationLinks, TheCheckerFindsEveryKindOfBrokenLink) {
  TestDirectory dir("docs_links_");
  fs::create_directories(dir.dir() / "docs");
  dir.write("README.md",
            "# Title\n\n## Two words\n\n## Two words\n\n"
            "[ok](docs/page.md) [ok anchor](docs/page.md#a-heading) [ok here](#two-words) [ok repeat](#two-words-1)\n"
            "![ok image](docs/) [web](https://example.org/x.md) `[not a link](missing.md)`\n"
            "[missing](docs/missing.md)\n"
            "[bad anchor](docs/page.md#no-such-heading)\n"
            "```\n[in a code block](missing.md)\n```\n"
            "[bad here](#title-2)\n"
            "[ref]: docs/gone.md\n"
            "<img src=\"images/none.png\">\n"
            "[up and out](../../../etc/passwd) [absolute](/etc/passwd)\n");
  dir.write("docs/page.md", "# A heading\n\n[back](../README.md#title) [broken back](../README.md#nothing)\n");
  const auto broken = broken_links(dir.dir(), {"README.md", "docs/page.md"});
  const std::vector<std::string> expected = {
      "README.md:9: docs/missing.md: no such file or folder (docs/missing.md)",
      "README.md:10: docs/page.md#no-such-heading: no heading with the anchor #no-such-heading in docs/page.md",
      "README.md:14: #title-2: no heading with the anchor #title-2 in README.md",
      "README.md:15: docs/gone.md: no such file or folder (docs/gone.md)",
      "README.md:16: images/none.png: no such file or folder (images/none.png)",
      "README.md:17: ../../../etc/passwd: outside the repository",
      "README.md:17: /etc/passwd: an absolute path (links are relative to the page)",
      "docs/page.md:3: ../README.md#nothing: no heading with the anchor #nothing in README.md",
  };
  ASSERT_EQ(broken.size(), expected.size()) << joined(broken);
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(broken[i].rfind(expected[i], 0), 0u) << broken[i];
}

}  // namespace legbench::test
