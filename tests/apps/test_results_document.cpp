// docs/results.md is what hexplorer-tables writes today: the test runs the app (the thesis's
// Tables 4.3–4.7 on our robot, ≈ 0.5 s) and compares its document with the committed one,
// byte for byte (regenerate with `hexplorer-tables --out docs/results.md`).  And each shape
// claim of the document (apps/hexplorer-tables/claims.hpp) has the verdict stated here, by
// name: a claim that changes its verdict, or a claim the test does not name, fails it.
#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "app_runner.hpp"

namespace hexplorer::test {
namespace {

const std::string kTables = HEXPLORER_TABLES_APP;
const std::string kCommitted = std::string(HEXPLORER_SOURCE_DIR) + "/docs/results.md";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

std::string generate(const TempDir& d) {
  std::string out, err;
  const int rc = run_app(kTables, {"--out", (d / "results.md").string()}, d.dir, out, err, 120.0);
  EXPECT_EQ(rc, 0) << err;
  return read_text(d / "results.md");
}

TEST(ResultsDocument, TheCommittedResultsAreWhatHexplorerTablesWritesToday) {
  TempDir d("results");
  const std::string now = generate(d);
  ASSERT_FALSE(now.empty());
  const std::string committed = read_text(kCommitted);
  if (now == committed) return;
  const std::vector<std::string> a = lines_of(committed), b = lines_of(now);
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
  ADD_FAILURE() << "docs/results.md differs from what hexplorer-tables writes now, first at line " << k + 1
                << ":\n  committed: " << (k < a.size() ? a[k] : "(end of file)")
                << "\n  now:       " << (k < b.size() ? b[k] : "(end of file)")
                << "\n(if the change is meant: hexplorer-tables --out docs/results.md)";
}

/// The claims of the document's "The shape claims" section: "**(x) statement** … → **verdict**."
std::map<std::string, std::string> verdicts(const std::string& doc) {
  std::map<std::string, std::string> v;
  const std::size_t from = doc.find("## The shape claims");
  const std::size_t to = doc.find("\n## ", from + 1);
  std::istringstream in(doc.substr(from, to == std::string::npos ? std::string::npos : to - from));
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("**(", 0) != 0) continue;
    const std::string label = l.substr(2, l.find(')') - 1);  // "(a)"
    const std::size_t arrow = l.rfind("→ **");
    if (arrow == std::string::npos) continue;
    const std::size_t start = arrow + std::string("→ **").size();
    v[label] = l.substr(start, l.find("**", start) - start);
  }
  return v;
}

TEST(ResultsDocument, EachShapeClaimHasItsVerdict) {
  TempDir d("claims");
  const std::map<std::string, std::string> found = verdicts(generate(d));
  struct Claim {
    std::string label, name, verdict;
  };
  const std::vector<Claim> claims = {
      // On this robot the higher-order margins rotate only ≈ +7.5 % further (thesis +45 %):
      // docs/results.md, "Why (a) does not hold here".
      {"(a)", "pure rotation: the higher-order margins rotate clearly further than first-order", "does not hold"},
      {"(b)", "rotation plus translation: the margin-based foothold travels clearly further than the circle",
       "holds"},
  };
  for (const Claim& c : claims) {
    const auto it = found.find(c.label);
    ASSERT_NE(it, found.end()) << c.label << " " << c.name << ": not in the document";
    EXPECT_EQ(it->second, c.verdict) << c.label << " " << c.name;
  }
  for (const auto& [label, verdict] : found) {
    bool named = false;
    for (const Claim& c : claims) named = named || c.label == label;
    EXPECT_TRUE(named) << "claim " << label << " (" << verdict << ") is not named by this test";
  }
}

}  // namespace
}  // namespace hexplorer::test
