// The README's parameter tables held to the core's: for every key of every options struct's
// table (parameters.h), the row `~key` in its node's section of README.md ("### PreFilter ...")
// gives the same type (int or double), the same default and the same range. A default or a
// range changed in the code without the README fails here, naming the key.
//
// A row: | `~key` | int or double | default | [min, max] | meaning |, the columns found by the
// table's header (name, type, default, range). Numbers are decimals ("0.05", "1e7", "-10") or
// multiples of pi ("π", "-π", "2π", "3π/4"; "pi" works too), compared to 1e-9 relative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "reflection_classifier/parameters.h"

namespace rc = reflection_classifier;

namespace {

#ifdef SOURCE_DIR
const char* const kReadme = SOURCE_DIR "/README.md";
#else
const char* const kReadme = "README.md";  // the unit tests run in the package's source directory
#endif

std::string trim(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return std::string();
  const size_t last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

// Replaces every `from` in `text` by `to`.
std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

std::vector<std::string> readLines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool isTableLine(const std::string& line) { return !line.empty() && line[0] == '|'; }

// "| a | b |" -> {"a", "b"}.
std::vector<std::string> cellsOf(const std::string& line) {
  std::vector<std::string> cells;
  std::string text = trim(line);
  if (!text.empty() && text.front() == '|') text.erase(0, 1);
  if (!text.empty() && text.back() == '|') text.pop_back();
  size_t start = 0;
  while (true) {
    const size_t bar = text.find('|', start);
    cells.push_back(trim(text.substr(start, bar == std::string::npos ? std::string::npos
                                                                      : bar - start)));
    if (bar == std::string::npos) break;
    start = bar + 1;
  }
  return cells;
}

bool isSeparatorLine(const std::string& line) {
  if (!isTableLine(line)) return false;
  for (const std::string& cell : cellsOf(line))
    if (cell.empty() || cell.find_first_not_of("-: ") != std::string::npos) return false;
  return true;
}

// 1 to 3 for "# ", "## ", "### " headings, 0 for other lines.
int headingLevel(const std::string& line) {
  for (int level = 1; level <= 3; ++level)
    if (line.compare(0, level + 1, std::string(level, '#') + " ") == 0) return level;
  return 0;
}

// A decimal number and nothing else.
bool parseDecimal(const std::string& text, double& value) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  char* end = nullptr;
  value = std::strtod(t.c_str(), &end);
  return end != t.c_str() && *end == '\0' && std::isfinite(value);
}

// A number as the README writes it: a decimal, or [c]π[/d] with a decimal coefficient c ("",
// "-", "2", "-3") and denominator d. False for anything else.
bool parseNumber(const std::string& written, double& value) {
  std::string text = trim(replaceAll(written, "`", ""));
  text = replaceAll(text, "\xE2\x88\x92", "-");  // U+2212 minus sign
  text = replaceAll(text, "\xCF\x80", "pi");     // U+03C0 pi
  const size_t pi = text.find("pi");
  if (pi == std::string::npos) return parseDecimal(text, value);
  const std::string coefficient = trim(text.substr(0, pi));
  const std::string rest = trim(text.substr(pi + 2));
  double c = 1.0, d = 1.0;
  if (coefficient == "-")
    c = -1.0;
  else if (!coefficient.empty() && coefficient != "+" && !parseDecimal(coefficient, c))
    return false;
  if (!rest.empty() && (rest[0] != '/' || !parseDecimal(rest.substr(1), d) || d == 0.0))
    return false;
  value = c * M_PI / d;
  return true;
}

// "[min, max]".
bool parseRange(const std::string& written, double& min, double& max) {
  const std::string text = trim(written);
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') return false;
  const std::string inner = text.substr(1, text.size() - 2);
  const size_t comma = inner.find(',');
  if (comma == std::string::npos || inner.find(',', comma + 1) != std::string::npos) return false;
  return parseNumber(inner.substr(0, comma), min) && parseNumber(inner.substr(comma + 1), max);
}

bool same(double written, double actual) {
  return std::abs(written - actual) <= 1e-9 * std::max(1.0, std::abs(actual));
}

// One row of a parameter table: its cells by the header's column names, and its line number.
struct Row {
  std::string name, type, default_value, range;
  size_t line = 0;
};

// The parameter rows (tables with the columns name, type, default and range) of the section
// whose "### " heading starts with `node` (then a space or the end); `headings` counts such
// headings (outside fenced code).
std::vector<Row> parameterRows(const std::vector<std::string>& lines, const std::string& node,
                               int& headings) {
  std::vector<Row> rows;
  headings = 0;
  bool inside = false, fenced = false;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    if (line.compare(0, 3, "```") == 0) fenced = !fenced;
    if (fenced) continue;
    if (const int level = headingLevel(line)) {
      const std::string title = line.substr(level + 1);
      inside = level == 3 && title.compare(0, node.size(), node) == 0 &&
               (title.size() == node.size() || title[node.size()] == ' ');
      if (inside) ++headings;
      continue;
    }
    if (!inside || !isTableLine(line) || i + 1 >= lines.size() || !isSeparatorLine(lines[i + 1]))
      continue;
    // A table's header: find its columns, then read its rows.
    const std::vector<std::string> header = cellsOf(line);
    int name = -1, type = -1, value = -1, range = -1;
    for (size_t c = 0; c < header.size(); ++c) {
      if (header[c] == "name") name = static_cast<int>(c);
      if (header[c] == "type") type = static_cast<int>(c);
      if (header[c] == "default") value = static_cast<int>(c);
      if (header[c] == "range") range = static_cast<int>(c);
    }
    i += 2;
    for (; i < lines.size() && isTableLine(lines[i]); ++i) {
      if (name < 0 || type < 0 || value < 0 || range < 0) continue;
      const std::vector<std::string> cells = cellsOf(lines[i]);
      Row row;
      row.line = i + 1;
      const auto cell = [&](int c) { return c < static_cast<int>(cells.size()) ? cells[c] : ""; };
      row.name = cell(name);
      row.type = cell(type);
      row.default_value = cell(value);
      row.range = cell(range);
      rows.push_back(row);
    }
    --i;  // the line after the table is looked at again
  }
  return rows;
}

const std::vector<std::string>& readme() {
  static const std::vector<std::string> lines = readLines(kReadme);
  return lines;
}

// Every key of the table of `defaults` has one row in `node`'s section that agrees with it.
template <typename Options>
void expectReadmeAgrees(const std::string& node, const Options& defaults) {
  ASSERT_FALSE(readme().empty()) << "cannot read " << kReadme;
  int headings = 0;
  const std::vector<Row> rows = parameterRows(readme(), node, headings);
  ASSERT_EQ(headings, 1) << "README.md needs exactly one heading \"### " << node << " ...\"";
  const std::vector<rc::ParameterSpec> specs = rc::parameterSpecs(defaults);
  ASSERT_FALSE(specs.empty());
  for (const rc::ParameterSpec& spec : specs) {
    const std::string key = spec.key;
    const std::string cell = "`~" + key + "`";
    SCOPED_TRACE("README.md, section " + node + ", parameter " + cell);
    double value = 0.0;
    ASSERT_TRUE(rc::parameterValue(defaults, key, value));
    std::vector<const Row*> matches;
    for (const Row& row : rows) {
      if (row.name == cell)
        matches.push_back(&row);
      else
        EXPECT_EQ(row.name.find(cell), std::string::npos)
            << "line " << row.line << ": " << cell << " shares a row with other names ("
            << row.name << "); give it a row of its own";
    }
    ASSERT_EQ(matches.size(), 1u) << "expected exactly one row for " << cell << " in the "
                                  << node << " parameter table, found " << matches.size();
    const Row& row = *matches.front();
    EXPECT_EQ(row.type, spec.integer ? "int" : "double") << "line " << row.line << ": type";
    double written = 0.0;
    if (!parseNumber(row.default_value, written))
      ADD_FAILURE() << "line " << row.line << ": default '" << row.default_value
                    << "' is not a number";
    else
      EXPECT_TRUE(same(written, value))
          << "line " << row.line << ": default " << row.default_value << ", the code has "
          << value;
    double min = 0.0, max = 0.0;
    if (!parseRange(row.range, min, max)) {
      ADD_FAILURE() << "line " << row.line << ": range '" << row.range << "' is not [min, max]";
    } else {
      EXPECT_TRUE(same(min, spec.min))
          << "line " << row.line << ": range " << row.range << ", the code's minimum is "
          << spec.min;
      EXPECT_TRUE(same(max, spec.max))
          << "line " << row.line << ": range " << row.range << ", the code's maximum is "
          << spec.max;
    }
  }
}

TEST(ReadmeParameters, ReadsNumbersAsWritten) {
  double v = 0.0;
  ASSERT_TRUE(parseNumber("0.05", v));
  EXPECT_DOUBLE_EQ(v, 0.05);
  ASSERT_TRUE(parseNumber("`1e7`", v));
  EXPECT_DOUBLE_EQ(v, 1e7);
  ASSERT_TRUE(parseNumber("-10", v));
  EXPECT_DOUBLE_EQ(v, -10.0);
  ASSERT_TRUE(parseNumber("\xCF\x80", v));
  EXPECT_DOUBLE_EQ(v, M_PI);
  ASSERT_TRUE(parseNumber("-\xCF\x80", v));
  EXPECT_DOUBLE_EQ(v, -M_PI);
  ASSERT_TRUE(parseNumber("2\xCF\x80", v));
  EXPECT_DOUBLE_EQ(v, 2.0 * M_PI);
  ASSERT_TRUE(parseNumber("-3\xCF\x80/4", v));
  EXPECT_DOUBLE_EQ(v, -0.75 * M_PI);
  ASSERT_TRUE(parseNumber("2 pi", v));
  EXPECT_DOUBLE_EQ(v, 2.0 * M_PI);
  EXPECT_FALSE(parseNumber("", v));
  EXPECT_FALSE(parseNumber("about 5", v));
  EXPECT_FALSE(parseNumber("5 m", v));
  EXPECT_FALSE(parseNumber("x\xCF\x80", v));
  double min = 0.0, max = 0.0;
  ASSERT_TRUE(parseRange("[-\xCF\x80, \xCF\x80]", min, max));
  EXPECT_DOUBLE_EQ(min, -M_PI);
  EXPECT_DOUBLE_EQ(max, M_PI);
  ASSERT_TRUE(parseRange("[0.005, 5]", min, max));
  EXPECT_DOUBLE_EQ(min, 0.005);
  EXPECT_DOUBLE_EQ(max, 5.0);
  EXPECT_FALSE(parseRange("0..5", min, max));
  EXPECT_FALSE(parseRange("[0, 1, 2]", min, max));
  EXPECT_FALSE(parseRange(">= 0", min, max));
}

TEST(ReadmeParameters, FindsRowsOfTheRightSection) {
  const std::vector<std::string> lines = {
      "## Nodes",
      "### A (`x`)",
      "| name | type | default | range | meaning |",
      "|---|---|---|---|---|",
      "| `~k` | int | 1 | [0, 2] | in A |",
      "### AB",
      "| name | type | default | range |",
      "|---|---|---|---|",
      "| `~k` | int | 5 | [0, 9] |",
      "```",
      "### A",
      "```",
  };
  int headings = 0;
  const std::vector<Row> rows = parameterRows(lines, "A", headings);
  EXPECT_EQ(headings, 1);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].name, "`~k`");
  EXPECT_EQ(rows[0].type, "int");
  EXPECT_EQ(rows[0].default_value, "1");
  EXPECT_EQ(rows[0].range, "[0, 2]");
  EXPECT_EQ(rows[0].line, 5u);
}

TEST(ReadmeParameters, UrgDriver) { expectReadmeAgrees("UrgDriver", rc::UrgDriverOptions()); }

TEST(ReadmeParameters, PreFilter) { expectReadmeAgrees("PreFilter", rc::PreFilterOptions()); }

TEST(ReadmeParameters, PostFilter) {
  expectReadmeAgrees("PostFilter", rc::PostFilterOptions());
  expectReadmeAgrees("PostFilter", rc::HistoryOptions());
  expectReadmeAgrees("PostFilter", rc::PassByOptions());
}

TEST(ReadmeParameters, TsdMapper) { expectReadmeAgrees("TsdMapper", rc::TsdMapperOptions()); }

}  // namespace
