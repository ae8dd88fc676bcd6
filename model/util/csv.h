#pragma once
// Small, strict CSV reading/writing shared by every module. Errors name the
// file, the 1-based line and the column, and say what was expected.

#include <cstddef>
#include <string>
#include <vector>

#include "model/util/status.h"

namespace fgc::util {

struct CsvTable {
  std::string source;                     // file name (for messages)
  std::vector<std::string> header;        // trimmed, BOM removed
  std::vector<std::vector<std::string>> rows;  // trimmed cells
  std::vector<int> line_numbers;          // 1-based source line of each row

  // Index of a header column, or -1.
  int Find(const std::string& name) const;
  // Index of a required column; Error "file: missing column 'x' (found: a, b, c)".
  int Require(const std::string& name) const;
  // Numeric cell; "nan"/"NaN"/"" give NaN when allow_nan, otherwise an Error
  // "file:line: column 'x': expected a number, got 'abc'".
  double Number(std::size_t row, int col, bool allow_nan = false) const;
  std::string HeaderList() const;  // "a, b, c" for messages
};

struct CsvReadOptions {
  char delimiter = ',';
  bool has_header = true;
  bool skip_empty_lines = true;
  // Drop trailing empty cells (WitMotion logs end every row with commas).
  bool drop_trailing_empty = true;
};

// Reads a whole file. Fails (NotFound / InvalidArgument) on a missing file, an
// empty file, a file without the header, or a binary/non-UTF-8 looking file
// (UTF-16 byte-order mark, NUL bytes, invalid UTF-8: the message names the line and byte).
Expected<CsvTable> ReadCsv(const std::string& path, const CsvReadOptions& options = {});
// Same from a string (source is used in messages).
Expected<CsvTable> ParseCsv(const std::string& text, const std::string& source,
                            const CsvReadOptions& options = {});

namespace detail {
// "<line>: invalid byte 0xNN" for the first byte that is not valid UTF-8, or "".
std::string FindInvalidUtf8(const std::string& text);
}  // namespace detail

std::string Trim(const std::string& s);
std::vector<std::string> SplitCsvLine(const std::string& line, char delimiter = ',');
// Parses a double strictly (whole string must be consumed); false if not.
bool ParseDouble(const std::string& s, double* value);
// "1.5,2,3" -> {1.5, 2, 3}; Error naming `what` on a malformed list.
std::vector<double> ParseDoubleList(const std::string& s, const std::string& what,
                                    std::size_t expected_count = 0);
// Comma-separated list of names, trimmed; empty items rejected.
std::vector<std::string> SplitNames(const std::string& s);

// One CSV field as RFC 4180 writes it: in double quotes (a quote doubled) when it holds a comma,
// a quote, a line break or blanks at either end (or always_quote); otherwise unchanged. Every
// writer puts text that does not come from the toolkit itself (file, leg, case, parameter and group
// names) through it, so a hostile name cannot shift the columns.
std::string CsvField(const std::string& s, bool always_quote = false);

// Formats a double for CSV/JSON-like text output with enough digits to round-trip.
std::string FormatDouble(double v, int significant_digits = 12);

}  // namespace fgc::util
