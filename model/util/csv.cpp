#include "model/util/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace fgc::util {

std::string Trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r' || s[b] == '\n')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r' || s[e - 1] == '\n'))
    --e;
  return s.substr(b, e - b);
}

std::vector<std::string> SplitCsvLine(const std::string& line, char delimiter) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == delimiter) {
      out.push_back(Trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(Trim(cur));
  return out;
}

bool ParseDouble(const std::string& s, double* value) {
  std::string t = Trim(s);
  if (t.empty()) return false;
  const char* begin = t.c_str();
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(begin, &end);
  if (end != begin + t.size()) return false;
  if (errno == ERANGE && std::isinf(v)) return false;
  *value = v;
  return true;
}

std::vector<double> ParseDoubleList(const std::string& s, const std::string& what,
                                    std::size_t expected_count) {
  std::vector<double> out;
  for (const std::string& item : SplitCsvLine(s, ',')) {
    double v = 0;
    if (!ParseDouble(item, &v))
      throw Error(what + ": expected a comma-separated list of numbers, got '" + s + "'");
    out.push_back(v);
  }
  if (expected_count && out.size() != expected_count)
    throw Error(what + ": expected " + std::to_string(expected_count) + " numbers, got " +
                std::to_string(out.size()) + " in '" + s + "'");
  return out;
}

std::vector<std::string> SplitNames(const std::string& s) {
  std::vector<std::string> out;
  for (const std::string& item : SplitCsvLine(s, ',')) {
    if (item.empty()) throw Error("empty name in list '" + s + "'");
    out.push_back(item);
  }
  return out;
}

std::string CsvField(const std::string& s, bool always_quote) {
  const bool blank_end =
      !s.empty() && (s.front() == ' ' || s.front() == '\t' || s.back() == ' ' || s.back() == '\t');
  if (!always_quote && s.find_first_of(",\"\r\n") == std::string::npos && !blank_end) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string FormatDouble(double v, int significant_digits) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant_digits, v);
  return buf;
}

int CsvTable::Find(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

std::string CsvTable::HeaderList() const {
  std::string s;
  for (std::size_t i = 0; i < header.size(); ++i) s += (i ? ", " : "") + header[i];
  return s;
}

int CsvTable::Require(const std::string& name) const {
  int i = Find(name);
  if (i < 0)
    throw Error(source + ": missing column '" + name + "' (found: " + HeaderList() + ")");
  return i;
}

double CsvTable::Number(std::size_t row, int col, bool allow_nan) const {
  FGC_CHECK(row < rows.size(), "row index out of range");
  const std::string colname =
      col >= 0 && static_cast<std::size_t>(col) < header.size() ? header[col] : std::to_string(col);
  const auto& r = rows[row];
  std::string cell = col >= 0 && static_cast<std::size_t>(col) < r.size() ? r[col] : std::string();
  if (allow_nan && (cell.empty() || cell == "nan" || cell == "NaN" || cell == "NAN"))
    return std::numeric_limits<double>::quiet_NaN();
  double v = 0;
  if (!ParseDouble(cell, &v) || (!allow_nan && std::isnan(v)))
    throw Error(source + ":" + std::to_string(line_numbers[row]) + ": column '" + colname +
                "': expected a number, got '" + cell + "'");
  return v;
}

namespace detail {

std::string FindInvalidUtf8(const std::string& text) {
  int line = 1;
  std::size_t i = 0;
  const std::size_t n = text.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') ++line;
    std::size_t len = c < 0x80           ? 1
                      : (c >> 5) == 0x6  ? 2
                      : (c >> 4) == 0xE  ? 3
                      : (c >> 3) == 0x1E ? 4
                                         : 0;
    bool ok = len > 0 && i + len <= n && !(len == 2 && c < 0xC2);
    for (std::size_t k = 1; ok && k < len; ++k)
      ok = (static_cast<unsigned char>(text[i + k]) & 0xC0) == 0x80;
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", c);
      return std::to_string(line) + ": invalid byte " + hex;
    }
    i += len;
  }
  return {};
}

}  // namespace detail

Expected<CsvTable> ParseCsv(const std::string& text_in, const std::string& source,
                            const CsvReadOptions& options) {
  std::string text = text_in;
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF)
    text = text.substr(3);
  if (text.size() >= 2 && ((static_cast<unsigned char>(text[0]) == 0xFF &&
                            static_cast<unsigned char>(text[1]) == 0xFE) ||
                           (static_cast<unsigned char>(text[0]) == 0xFE &&
                            static_cast<unsigned char>(text[1]) == 0xFF)))
    return InvalidArgument(source + ": UTF-16 text (byte-order mark " +
                           (text[0] == '\xFF' ? std::string("FF FE") : std::string("FE FF")) +
                           "); expected UTF-8 (re-save the file as UTF-8)");
  if (text.find('\0') != std::string::npos)
    return InvalidArgument(source + ": binary data (NUL byte); expected a text CSV file");
  if (std::string where = detail::FindInvalidUtf8(text); !where.empty())
    return InvalidArgument(source + ":" + where +
                           "; the file is not valid UTF-8 (another encoding?); expected UTF-8 "
                           "text (re-save the file as UTF-8)");
  CsvTable table;
  table.source = source;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  bool have_header = !options.has_header;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (options.skip_empty_lines && Trim(line).empty()) continue;
    std::vector<std::string> cells = SplitCsvLine(line, options.delimiter);
    if (options.drop_trailing_empty)
      while (cells.size() > 1 && cells.back().empty()) cells.pop_back();
    if (!have_header) {
      table.header = std::move(cells);
      have_header = true;
      continue;
    }
    table.rows.push_back(std::move(cells));
    table.line_numbers.push_back(lineno);
  }
  if (options.has_header && table.header.empty())
    return InvalidArgument(source + ": empty file; expected a CSV header line");
  return table;
}

Expected<CsvTable> ReadCsv(const std::string& path, const CsvReadOptions& options) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return NotFound(path + ": cannot open file");
  std::ostringstream ss;
  ss << f.rdbuf();
  return ParseCsv(ss.str(), path, options);
}

}  // namespace fgc::util
