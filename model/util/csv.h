#pragma once
// Small, strict CSV reading/writing shared by every module. Errors name the
// file, the 1-based line and the column, and say what was expected.
// Big files (logs, tracks) are read as a stream (CsvReader: one line in memory, the first
// bad line fails at once); small ones as a whole table (ReadCsv, built on CsvReader).

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "fgc/util/input_file.h"
#include "fgc/util/progress.h"
#include "fgc/util/status.h"

namespace fgc::util {

struct CsvTable {
  std::string source;                          // file name (for messages)
  std::vector<std::string> header;             // trimmed, BOM removed
  std::vector<std::vector<std::string>> rows;  // trimmed cells
  std::vector<int> line_numbers;               // 1-based source line of each row

  // Index of a header column, or -1.
  int Find(const std::string& name) const;
  // Index of a required column; InvalidArgument "file: missing column 'x' (found: a, b, c)".
  Expected<int> Require(const std::string& name) const;
  // Indices of required columns, in the order of `names`; the error is Require's for the first
  // missing one.
  Expected<std::vector<int>> RequireColumns(const std::vector<std::string>& names) const;
  // Numeric cell; "nan"/"NaN"/"" give NaN when allow_nan, otherwise InvalidArgument
  // "file:line: column 'x': expected a number, got 'abc'".
  Expected<double> Number(std::size_t row, int col, bool allow_nan = false) const;
  std::string HeaderList() const;  // "a, b, c" for messages
};

struct CsvReadOptions {
  char delimiter = ',';
  bool has_header = true;
  bool skip_empty_lines = true;
  // Drop trailing empty cells (WitMotion logs end every row with commas).
  bool drop_trailing_empty = true;
  // Longest line (bytes, line end excluded); a longer one is an error naming file:line
  // (a binary file, or a file without line ends such as /dev/zero copied to disk).
  std::size_t max_line_bytes = kMaxCsvLineBytes;
  // Largest file (bytes) a reader opens; 0 = the default of the reader: kMaxCsvStreamBytes
  // (CsvReader::Open) or kMaxCsvTableBytes (ReadCsv); $FGC_MAX_INPUT_BYTES replaces both.
  std::uint64_t max_file_bytes = 0;
  // The input in messages about the file itself ("not a regular file ...; expected a CSV file").
  std::string what = "a CSV file";
  // Label of a progress bar (util::Progress, MB read) drawn for files over 8 MB when stderr is
  // a terminal; "" = none.
  std::string progress_label;
  util::Status Validate() const;  // names the field, the allowed range and the value
};

class CsvReader;

// One data line of a CsvReader, split into trimmed, unquoted cells (reused by every Next(), so
// a whole file costs one line of memory). Cells are views valid until the next Next().
class CsvRow {
 public:
  std::size_t size() const { return begin_.size(); }
  std::string_view operator[](std::size_t i) const {
    return {text_.data() + begin_[i], static_cast<std::size_t>(end_[i] - begin_[i])};
  }
  std::string cell(std::size_t i) const { return std::string((*this)[i]); }
  std::vector<std::string> cells() const;
  long line() const { return line_; }  // 1-based line in the file
  // Fields on the line before trailing empty ones were dropped.
  std::size_t fields_on_line() const { return fields_on_line_; }
  // The file's last line, ended by the end of the file rather than a line end (possibly a
  // line the writer did not finish).
  bool unterminated() const { return unterminated_; }
  // Numeric cell of header column `col`, as CsvTable::Number: "nan"/"NaN"/"" give NaN when
  // allow_nan; otherwise InvalidArgument "file:line: column 'x': expected a number, got 'abc'".
  // A row shorter than the header: InvalidArgument "file:line: column 'x' missing: the row has
  // only 3 fields (file cut mid-line?); expected 5 fields as in the header".
  Expected<double> Number(int col, bool allow_nan = false) const;
  // "file:line" for messages.
  std::string where() const;

 private:
  friend class CsvReader;
  const CsvReader* reader_ = nullptr;
  std::string text_;  // the cells, each followed by a NUL (so strtod can read them in place)
  std::vector<std::uint32_t> begin_, end_;
  long line_ = 0;
  std::size_t fields_on_line_ = 0;
  bool unterminated_ = false;
};

// Reads a CSV file line by line: memory is one line (at most max_line_bytes) plus a 256 KiB
// buffer, whatever the file size, and the first bad line fails at once. Every line is checked
// as it is read: no NUL byte ("file:line: binary data (NUL byte); expected a text CSV file"),
// valid UTF-8 ("file:line: invalid byte 0xNN; the file is not valid UTF-8 ..."), at most
// max_line_bytes. A UTF-8 byte-order mark is skipped, a UTF-16 one is an error. Line ends: LF,
// CRLF or CR alone. Quoted cells ("a,b", "say ""hi""") are unquoted; a quoted cell cannot span
// lines.
//   auto r = util::CsvReader::Open(path);            // checks the file, reads the header
//   FGC_RETURN_IF_ERROR(r);
//   FGC_ASSIGN_OR_RETURN(const int cx, r->Require("x"));  // error names the file
//   util::CsvRow row;
//   while (r->Next(&row)) {
//     FGC_ASSIGN_OR_RETURN(const double x, row.Number(cx));  // error names file:line:column
//     xs.push_back(x);
//   }
//   FGC_RETURN_IF_ERROR(r->status());                // a bad line (NUL, UTF-8, too long)
class CsvReader {
 public:
  // CheckInputFile-style errors (missing, not a regular file, over max_file_bytes, default
  // kMaxCsvStreamBytes) name the file and options.what; then the header line is read: an empty
  // file is InvalidArgument "file: empty file; expected a CSV header line" (has_header).
  static Expected<CsvReader> Open(const std::string& path, const CsvReadOptions& options = {});
  // The same over text in memory (`source` is used in messages); no size limit.
  static Expected<CsvReader> FromString(std::string text, std::string source,
                                        const CsvReadOptions& options = {});
  CsvReader(CsvReader&& other) noexcept;
  CsvReader& operator=(CsvReader&& other) noexcept;
  CsvReader(const CsvReader&) = delete;
  CsvReader& operator=(const CsvReader&) = delete;
  ~CsvReader();

  const std::string& source() const { return source_; }
  const std::vector<std::string>& header() const { return header_; }  // trimmed, BOM removed
  int Find(const std::string& name) const;  // index of a header column, or -1
  // InvalidArgument "file: missing column 'x' (found: ...)".
  Expected<int> Require(const std::string& name) const;
  // Indices of required columns, in the order of `names`; Require's error for the first missing.
  Expected<std::vector<int>> RequireColumns(const std::vector<std::string>& names) const;
  std::string HeaderList() const;  // "a, b, c" for messages

  // The next data row (empty lines skipped unless options say otherwise). False at the end of
  // the file and on a bad line; status() is then ok or the error (file:line and what).
  bool Next(CsvRow* row);
  const Status& status() const { return status_; }
  long line() const { return line_; }  // lines read so far (1-based number of the last one)

  std::uint64_t size_bytes() const { return size_; }      // file size (text size for FromString)
  std::uint64_t bytes_read() const { return consumed_; }  // up to the end of the last line
  // Data rows still to come, estimated from the mean length of the rows read so far (0 before
  // the first row): lets a reader reserve its vectors once instead of doubling them.
  std::size_t EstimatedRowsLeft() const;

 private:
  CsvReader() = default;
  Status ReadHeader();
  // The next line into line_buf_; false at the end of the input or on an error (status_).
  bool ReadLine();
  bool Fill();
  bool Fail(Status s);
  void Split(CsvRow* row) const;
  void Close();

  std::string source_;
  CsvReadOptions options_;
  std::vector<std::string> header_;
  int fd_ = -1;
  std::vector<char> buf_;
  std::size_t pos_ = 0, end_ = 0;
  bool eof_ = false, pending_cr_ = false, last_unterminated_ = false, failed_ = false;
  std::string line_buf_;
  long line_ = 0;
  std::uint64_t size_ = 0, consumed_ = 0, read_ = 0;
  std::uint64_t header_end_ = 0;  // bytes up to the end of the header line (for the estimate)
  std::size_t data_rows_ = 0;
  Status status_;
  std::unique_ptr<Progress> progress_;
};

// Grows `v` (before a push_back) to hold the rows `reader` has left, so a vector read from a
// 10 M-row file is not doubled to 16 M: capacity follows EstimatedRowsLeft() + 2 %, and grows by
// at least 1/8 when the estimate was short.
template <typename T>
void ReserveForRows(std::vector<T>& v, const CsvReader& reader) {
  if (v.size() < v.capacity()) return;
  const std::size_t left = reader.EstimatedRowsLeft();
  const std::size_t want = v.size() + left + left / 50 + 64;
  v.reserve(std::max(want, v.size() + v.size() / 8 + 64));
}

// Reads a whole file into a table (for small files: feet, q-cmd, anchors). Built on CsvReader,
// with its checks; the default size limit is kMaxCsvTableBytes. Fails (NotFound /
// InvalidArgument) on a missing file, a non-regular file, an empty file, a file without the
// header, or a binary/non-UTF-8 looking file (UTF-16 byte-order mark, NUL bytes, invalid UTF-8:
// the message names the line and byte).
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
// "1.5,2,3" -> {1.5, 2, 3}; InvalidArgument naming `what` on a malformed list.
Expected<std::vector<double>> ParseDoubleList(const std::string& s, const std::string& what,
                                              std::size_t expected_count = 0);
// Comma-separated list of names, trimmed; an empty item is InvalidArgument.
Expected<std::vector<std::string>> SplitNames(const std::string& s);

// One CSV field as RFC 4180 writes it: in double quotes (a quote doubled) when it holds a comma,
// a quote, a line break or blanks at either end (or always_quote); otherwise unchanged. Every
// writer puts text that does not come from the toolkit itself (file, leg, case, parameter and group
// names) through it, so a hostile name cannot shift the columns.
std::string CsvField(const std::string& s, bool always_quote = false);

// Formats a double for CSV/JSON-like text output with enough digits to round-trip.
std::string FormatDouble(double v, int significant_digits = 12);

}  // namespace fgc::util
