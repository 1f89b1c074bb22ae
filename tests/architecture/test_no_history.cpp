// The sources and documents describe what is: no commit hashes, no words about issues or
// about the main line of development, no former values.  Why a value was chosen is kept as
// facts about the alternatives measured (docs/tuning.md).  Scanned: include/ src/ sim/
// calib/ apps/ tests/ bench/ docs/ and README.md; every text file but docs/img/ and this
// file.  Each test lists the offending lines as file:line.
//
// Commit-hash-like token: 7 to 40 lowercase hexadecimal digits with at least one digit and
// one letter, standing alone (not part of a longer word, not after '#' as a colour or a
// candump payload, not after "0x", not inside a URL).  In C, C++, CMake, shell and Python
// files only comments are prose: literals and code are not read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = HEXPLORER_SOURCE_DIR;

bool is_word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool is_hex_char(char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); }

/// URLs blanked out: a hash in an address is the address's business.
std::string without_urls(const std::string& line) {
  static const std::regex url(R"((https?|ftp)://[^\s)>\]`'"]*)");
  return std::regex_replace(line, url, " ");
}

/// The commit-hash-like tokens of one line of prose.
std::vector<std::string> hash_tokens(const std::string& prose) {
  const std::string s = without_urls(prose);
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < s.size()) {
    if (!is_hex_char(s[i]) || (i > 0 && is_word_char(s[i - 1]))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < s.size() && is_hex_char(s[j])) ++j;
    const std::string tok = s.substr(i, j - i);
    const bool alone = j == s.size() || !is_word_char(s[j]);
    const bool after_hash_sign = i > 0 && s[i - 1] == '#';
    const bool has_digit = std::any_of(tok.begin(), tok.end(), [](char c) { return c >= '0' && c <= '9'; });
    const bool has_letter = std::any_of(tok.begin(), tok.end(), [](char c) { return c >= 'a' && c <= 'f'; });
    if (alone && !after_hash_sign && tok.size() >= 7 && tok.size() <= 40 && has_digit && has_letter)
      out.push_back(tok);
    i = j;
  }
  return out;
}

/// The history phrases of one line (any text: code lines too), as the rule that matched.
std::vector<std::string> history_phrases(const std::string& line) {
  static const std::vector<std::pair<std::regex, std::string>> rules = {
      {std::regex(R"(\bthe issue\b)", std::regex::icase), "\"the issue\""},
      {std::regex(R"(\bissues? #?[0-9]+)", std::regex::icase), "\"issue N\""},
      {std::regex(R"(\bon main\b(?!\s*\())", std::regex::icase), "\"on main\""},
      {std::regex(R"(\bmain at\b)", std::regex::icase), "\"main at\""},
      {std::regex(R"(\(was )", std::regex::icase), "\"(was \""},
  };
  std::vector<std::string> out;
  std::string lower(line);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); });
  if (lower.find("issue") == std::string::npos && lower.find("main") == std::string::npos &&
      lower.find("(was ") == std::string::npos && lower.find("used to") == std::string::npos)
    return out;  // none of the rules can match (std::regex is slow; most lines are this)
  for (const auto& [re, name] : rules)
    if (std::regex_search(line, re)) out.push_back(name);
  // "used to " as a former habit ("that used to drag"), not the passive "is used to compute".
  static const std::regex used_to(R"(\b(\w+\s+)?used to(\s|$))", std::regex::icase);
  static const std::regex passive(R"(^(is|are|be|been|being|was|were|get|gets|got|gotten|not)\s+$)",
                                   std::regex::icase);
  for (auto it = std::sregex_iterator(line.begin(), line.end(), used_to); it != std::sregex_iterator(); ++it) {
    const std::string before = (*it)[1].str();
    if (!std::regex_match(before, passive)) {
      out.emplace_back("\"used to \"");
      break;
    }
  }
  return out;
}

enum class Syntax { kProse, kC, kHash };

Syntax syntax_of(const fs::path& p) {
  const std::string ext = p.extension().string();
  const std::string name = p.filename().string();
  if (ext == ".cpp" || ext == ".hpp" || ext == ".h" || ext == ".cc" || ext == ".c" || ext == ".hxx" ||
      ext == ".txx")
    return Syntax::kC;
  if (ext == ".cmake" || ext == ".sh" || ext == ".py" || name == "CMakeLists.txt" || ext == ".in")
    return Syntax::kHash;
  return Syntax::kProse;
}

/// A quote between two hexadecimal digits, as in 1'000'000, separates digits: it opens no
/// character literal.
bool is_digit_separator(const std::string& l, std::size_t i) {
  const auto hex = [&](std::size_t k) { return std::isxdigit(static_cast<unsigned char>(l[k])) != 0; };
  return i > 0 && i + 1 < l.size() && hex(i - 1) && hex(i + 1);
}

/// The comment text of each line of a C or C++ source, everything else blanked: code,
/// string and character literals (raw strings too, across lines).
std::vector<std::string> comments_of_c(const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  bool in_block = false;
  std::string raw_end;  // while inside a raw string literal: its closing sequence
  for (const std::string& l : lines) {
    std::string c;
    std::size_t i = 0;
    while (i < l.size()) {
      if (!raw_end.empty()) {
        const auto e = l.find(raw_end, i);
        if (e == std::string::npos) { i = l.size(); break; }
        i = e + raw_end.size();
        raw_end.clear();
        continue;
      }
      if (in_block) {
        const auto e = l.find("*/", i);
        if (e == std::string::npos) { c += l.substr(i); i = l.size(); break; }
        c += l.substr(i, e - i) + ' ';
        i = e + 2;
        in_block = false;
        continue;
      }
      if (l.compare(i, 2, "//") == 0) { c += l.substr(i + 2); break; }
      if (l.compare(i, 2, "/*") == 0) { in_block = true; i += 2; continue; }
      if (l[i] == '"' && i > 0 && l[i - 1] == 'R') {
        const auto open = l.find('(', i);
        if (open == std::string::npos) { i = l.size(); break; }
        raw_end = ")" + l.substr(i + 1, open - i - 1) + "\"";
        i = open + 1;
        continue;
      }
      if (l[i] == '"' || (l[i] == '\'' && !is_digit_separator(l, i))) {  // a literal: skip it
        const char q = l[i];
        ++i;
        while (i < l.size() && l[i] != q) i += (l[i] == '\\') ? 2 : 1;
        ++i;
        c += ' ';
        continue;
      }
      ++i;
    }
    out.push_back(c);
  }
  return out;
}

/// The comment text of each line of a CMake, shell or Python file: from a '#' at the start
/// of the line or after a blank.
std::vector<std::string> comments_of_hash(const std::vector<std::string>& lines) {
  std::vector<std::string> out;
  for (const std::string& l : lines) {
    std::string c;
    for (std::size_t i = 0; i < l.size(); ++i)
      if (l[i] == '#' && (i == 0 || l[i - 1] == ' ' || l[i - 1] == '\t')) {
        c = l.substr(i + 1);
        break;
      }
    out.push_back(c);
  }
  return out;
}

/// The lines of a text file, or none for a binary one (a NUL byte).
bool read_text(const fs::path& p, std::vector<std::string>& lines) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.find('\0') != std::string::npos) return false;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) lines.push_back(l);
  return true;
}

/// Every scanned file, relative to the root, sorted.
std::vector<fs::path> scanned_files() {
  const fs::path self = fs::path("tests") / "architecture" / "test_no_history.cpp";
  std::vector<fs::path> files;
  for (const char* dir : {"include", "src", "sim", "calib", "apps", "tests", "bench", "docs"}) {
    if (!fs::is_directory(kRoot / dir)) continue;
    for (auto it = fs::recursive_directory_iterator(kRoot / dir); it != fs::recursive_directory_iterator(); ++it) {
      const fs::path rel = it->path().lexically_relative(kRoot);
      if (it->is_directory() && (rel == fs::path("docs") / "img" || rel.filename().string().front() == '.')) {
        it.disable_recursion_pending();
        continue;
      }
      if (it->is_regular_file() && rel != self && rel.filename().string().front() != '.') files.push_back(rel);
    }
  }
  if (fs::is_regular_file(kRoot / "README.md")) files.emplace_back("README.md");
  std::sort(files.begin(), files.end());
  return files;
}

struct Finding {
  std::string where;  ///< file:line
  std::string what;
};

std::string list(const std::vector<Finding>& f) {
  std::string s;
  for (const auto& x : f) s += "  " + x.where + ": " + x.what + "\n";
  return s;
}

template <typename Check>
std::vector<Finding> scan(Check check) {
  std::vector<Finding> found;
  for (const fs::path& rel : scanned_files()) {
    std::vector<std::string> lines;
    if (!read_text(kRoot / rel, lines)) continue;
    const Syntax syn = syntax_of(rel);
    const std::vector<std::string> prose =
        syn == Syntax::kC ? comments_of_c(lines) : syn == Syntax::kHash ? comments_of_hash(lines) : lines;
    for (std::size_t n = 0; n < lines.size(); ++n)
      for (const std::string& what : check(rel, lines[n], prose[n]))
        found.push_back({rel.string() + ":" + std::to_string(n + 1), what});
  }
  return found;
}

TEST(NoHistory, TheRulesTellHistoryFromItsLookalikes) {
  EXPECT_EQ(hash_tokens("measured at 9806e13, then c5a4779."), (std::vector<std::string>{"9806e13", "c5a4779"}));
  EXPECT_EQ(hash_tokens("sha 0123456789abcdef0123456789abcdef01234567 of the tree").size(), 1u);
  EXPECT_TRUE(hash_tokens("0x1a2b3c4d, colour #1f77b4, candump 123#00aabb11cc").empty());
  EXPECT_TRUE(hash_tokens("see https://github.com/x/y/commit/0a1b2c3d4e5f for it").empty());
  EXPECT_TRUE(hash_tokens("deadbeef, 1234567, decade, 1e-9, 2.5e10, x1a2b3c4d, a1b2c3d_e").empty());
  EXPECT_TRUE(hash_tokens("a1b2c3").empty());  // too short
  EXPECT_TRUE(hash_tokens(std::string(41, 'a') + "1").empty());  // longer than a SHA-1

  EXPECT_EQ(history_phrases("against the issue's 20x").size(), 1u);
  EXPECT_EQ(history_phrases("fixed in issue #12").size(), 1u);
  EXPECT_EQ(history_phrases("as on main, halts").size(), 1u);
  EXPECT_EQ(history_phrases("main at that commit").size(), 1u);
  EXPECT_EQ(history_phrases("slip 1.6 mm (was 1.5)").size(), 1u);
  EXPECT_EQ(history_phrases("the wrap-back that used to drag a foot").size(), 1u);
  EXPECT_EQ(history_phrases("a line that ends where the foot used to").size(), 1u);
  EXPECT_TRUE(history_phrases("the Jacobian is used to map the forces").empty());
  EXPECT_TRUE(history_phrases("int main(int argc, char** argv) // runs on main()").empty());
  EXPECT_TRUE(history_phrases("the tissue, the issuer, an issue of timing").empty());

  const auto c = comments_of_c({"int x = 0x1a2b3c4d;  // see 1a2b3c4", "auto s = \"9806e13\"; /* a 9f8e7d6",
                                "still 9f8e7d6 */ int y = 1'000'000;", "auto r = R\"(1a2b3c4", "5a6b7c8)\";"});
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(hash_tokens(c[0]), std::vector<std::string>{"1a2b3c4"});
  EXPECT_EQ(hash_tokens(c[1]), std::vector<std::string>{"9f8e7d6"});
  EXPECT_EQ(hash_tokens(c[2]), std::vector<std::string>{"9f8e7d6"});
  EXPECT_TRUE(hash_tokens(c[3]).empty());
  EXPECT_TRUE(hash_tokens(c[4]).empty());
  EXPECT_EQ(comments_of_hash({"set(A 1a2b3c4) # since 5a6b7c8", "x#1"}),
            (std::vector<std::string>{" since 5a6b7c8", ""}));
}

TEST(NoHistory, ProseNamesNoCommit) {
  const auto found = scan([](const fs::path&, const std::string&, const std::string& prose) {
    std::vector<std::string> w;
    for (const auto& t : hash_tokens(prose)) w.push_back("commit-hash-like token " + t);
    return w;
  });
  EXPECT_TRUE(found.empty()) << found.size() << " line(s) name a commit:\n" << list(found);
}

TEST(NoHistory, NoWordsAboutIssuesTheMainLineOrFormerValues) {
  const auto found = scan([](const fs::path&, const std::string& line, const std::string&) {
    std::vector<std::string> w;
    for (const auto& p : history_phrases(line)) w.push_back(p + ": " + line.substr(0, 160));
    return w;
  });
  EXPECT_TRUE(found.empty()) << found.size() << " line(s) tell history:\n" << list(found);
}

}  // namespace
