#include "fgc/util/csv.h"
#include "fgc/util/options_check.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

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

Expected<std::vector<double>> ParseDoubleList(const std::string& s, const std::string& what,
                                              std::size_t expected_count) {
  std::vector<double> out;
  for (const std::string& item : SplitCsvLine(s, ',')) {
    double v = 0;
    if (!ParseDouble(item, &v))
      return InvalidArgument(what + ": expected a comma-separated list of numbers, got '" + s +
                             "'");
    out.push_back(v);
  }
  if (expected_count && out.size() != expected_count)
    return InvalidArgument(what + ": expected " + std::to_string(expected_count) +
                           " numbers, got " + std::to_string(out.size()) + " in '" + s + "'");
  return out;
}

Expected<std::vector<std::string>> SplitNames(const std::string& s) {
  std::vector<std::string> out;
  for (const std::string& item : SplitCsvLine(s, ',')) {
    if (item.empty()) return InvalidArgument("empty name in list '" + s + "'");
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
  // std::to_chars with a precision writes what printf("%.*g") writes (C locale), several times
  // faster: a 10 M-row series CSV is 50 M numbers.
  char buf[64];
  const auto r =
      std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, significant_digits);
  return std::string(buf, r.ptr);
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

namespace {

// Require / RequireColumns of both CsvTable and CsvReader (same header API, same messages).
template <typename Csv>
Expected<int> RequireColumn(const Csv& csv, const std::string& source, const std::string& name) {
  const int i = csv.Find(name);
  if (i < 0)
    return InvalidArgument(source + ": missing column '" + name + "' (found: " + csv.HeaderList() +
                           ")");
  return i;
}

template <typename Csv>
Expected<std::vector<int>> RequireEachColumn(const Csv& csv,
                                             const std::vector<std::string>& names) {
  std::vector<int> cols;
  cols.reserve(names.size());
  for (const std::string& n : names) {
    FGC_ASSIGN_OR_RETURN(const int c, csv.Require(n));
    cols.push_back(c);
  }
  return cols;
}

}  // namespace

Expected<int> CsvTable::Require(const std::string& name) const {
  return RequireColumn(*this, source, name);
}

Expected<std::vector<int>> CsvTable::RequireColumns(const std::vector<std::string>& names) const {
  return RequireEachColumn(*this, names);
}

Expected<double> CsvTable::Number(std::size_t row, int col, bool allow_nan) const {
  FGC_CHECK(row < rows.size(), "row index out of range");
  const std::string colname =
      col >= 0 && static_cast<std::size_t>(col) < header.size() ? header[col] : std::to_string(col);
  const auto& r = rows[row];
  std::string cell = col >= 0 && static_cast<std::size_t>(col) < r.size() ? r[col] : std::string();
  if (allow_nan && (cell.empty() || cell == "nan" || cell == "NaN" || cell == "NAN"))
    return std::numeric_limits<double>::quiet_NaN();
  double v = 0;
  if (!ParseDouble(cell, &v) || (!allow_nan && std::isnan(v)))
    return InvalidArgument(source + ":" + std::to_string(line_numbers[row]) + ": column '" +
                           colname + "': expected a number, got '" + cell + "'");
  return v;
}

namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// Length of the first byte sequence that is not valid UTF-8 in [p, p + n) starts at the
// returned offset, or n when all of it is valid. Same rules as the whole-file check always had
// (lead byte, continuation bytes, no overlong 2-byte form).
std::size_t InvalidUtf8At(const char* p, std::size_t n) {
  std::size_t i = 0;
  while (i < n) {
    const auto c = static_cast<unsigned char>(p[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    const std::size_t len = (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    bool ok = len > 0 && i + len <= n && !(len == 2 && c < 0xC2);
    for (std::size_t k = 1; ok && k < len; ++k)
      ok = (static_cast<unsigned char>(p[i + k]) & 0xC0) == 0x80;
    if (!ok) return i;
    i += len;
  }
  return n;
}

std::string Hex(unsigned char c) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", c);
  return hex;
}

// A cell quoted in a message: at most 60 bytes (cut at a UTF-8 character boundary).
std::string Excerpt(std::string_view s) {
  if (s.size() <= 60) return std::string(s);
  std::size_t n = 57;
  while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  return std::string(s.substr(0, n)) + "...";
}

constexpr std::size_t kBufferBytes = 256 * 1024;
constexpr std::uint64_t kProgressMinBytes = 8'000'000;

}  // namespace

namespace detail {

std::string FindInvalidUtf8(const std::string& text) {
  const std::size_t at = InvalidUtf8At(text.data(), text.size());
  if (at == text.size()) return {};
  const long line =
      1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
  return std::to_string(line) + ": invalid byte " + Hex(static_cast<unsigned char>(text[at]));
}

}  // namespace detail

// ---------------------------------------------------------------- CsvRow

std::vector<std::string> CsvRow::cells() const {
  std::vector<std::string> out;
  out.reserve(size());
  for (std::size_t i = 0; i < size(); ++i) out.emplace_back((*this)[i]);
  return out;
}

std::string CsvRow::where() const {
  return (reader_ ? reader_->source() : std::string("?")) + ":" + std::to_string(line_);
}

Expected<double> CsvRow::Number(int col, bool allow_nan) const {
  const std::vector<std::string>* header = reader_ ? &reader_->header() : nullptr;
  auto name = [&] {
    return header && col >= 0 && static_cast<std::size_t>(col) < header->size()
               ? (*header)[static_cast<std::size_t>(col)]
               : std::to_string(col);
  };
  if (col < 0 || static_cast<std::size_t>(col) >= size()) {
    std::string m = where() + ": column '" + name() + "' missing: the row has only " +
                    std::to_string(fields_on_line_) + " fields (file cut mid-line?)";
    if (header && !header->empty())
      m += "; expected " + std::to_string(header->size()) + " fields as in the header";
    return InvalidArgument(m);
  }
  const std::size_t i = static_cast<std::size_t>(col);
  const std::string_view c = (*this)[i];
  if (allow_nan && (c.empty() || c == "nan" || c == "NaN" || c == "NAN"))
    return std::numeric_limits<double>::quiet_NaN();
  const char* p = text_.data() + begin_[i];  // NUL-terminated in text_
  char* end = nullptr;
  errno = 0;
  const double v = c.empty() ? 0.0 : std::strtod(p, &end);
  if (c.empty() || end != p + c.size() || (errno == ERANGE && std::isinf(v)) ||
      (!allow_nan && std::isnan(v)))
    return InvalidArgument(where() + ": column '" + name() + "': expected a number, got '" +
                           Excerpt(c) + "'");
  return v;
}

// ---------------------------------------------------------------- CsvReader

CsvReader::CsvReader(CsvReader&& o) noexcept { *this = std::move(o); }

CsvReader& CsvReader::operator=(CsvReader&& o) noexcept {
  if (this == &o) return *this;
  Close();
  source_ = std::move(o.source_);
  options_ = std::move(o.options_);
  header_ = std::move(o.header_);
  fd_ = o.fd_;
  o.fd_ = -1;
  buf_ = std::move(o.buf_);
  pos_ = o.pos_;
  end_ = o.end_;
  eof_ = o.eof_;
  pending_cr_ = o.pending_cr_;
  last_unterminated_ = o.last_unterminated_;
  failed_ = o.failed_;
  line_buf_ = std::move(o.line_buf_);
  line_ = o.line_;
  size_ = o.size_;
  consumed_ = o.consumed_;
  read_ = o.read_;
  data_rows_ = o.data_rows_;
  header_end_ = o.header_end_;
  status_ = std::move(o.status_);
  progress_ = std::move(o.progress_);
  return *this;
}

CsvReader::~CsvReader() { Close(); }

void CsvReader::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

Status CsvReadOptions::Validate() const {
  return OptionsCheck()
      .That(delimiter != '"' && delimiter != '\n' && delimiter != '\r' && delimiter != '\0',
            "delimiter", "a separator other than a quote, line end or NUL",
            "character code " + std::to_string(static_cast<int>(delimiter)))
      .IntInRange("max_line_bytes", static_cast<std::int64_t>(max_line_bytes), 1,
                  (std::int64_t{1} << 31) - 1);
}

Expected<CsvReader> CsvReader::Open(const std::string& path, const CsvReadOptions& options) {
  FGC_RETURN_IF_ERROR(options.Validate());
  CsvReader r;
  r.source_ = path;
  r.options_ = options;
  std::uint64_t limit = options.max_file_bytes;
  if (!limit) {
    FGC_ASSIGN_OR_RETURN(limit, MaxInputBytes(kMaxCsvStreamBytes));
  }
  FGC_ASSIGN_OR_RETURN(r.fd_, OpenInputFile(path, limit, options.what, &r.size_));
  r.buf_.resize(kBufferBytes);
  if (!options.progress_label.empty() && r.size_ > kProgressMinBytes)
    r.progress_ = std::make_unique<Progress>(options.progress_label,
                                             static_cast<std::size_t>(r.size_ / 1'000'000), "MB");
  FGC_RETURN_IF_ERROR(r.ReadHeader());
  return Expected<CsvReader>(std::move(r));
}

Expected<CsvReader> CsvReader::FromString(std::string text, std::string source,
                                          const CsvReadOptions& options) {
  FGC_RETURN_IF_ERROR(options.Validate());
  CsvReader r;
  r.source_ = std::move(source);
  r.options_ = options;
  r.size_ = text.size();
  r.read_ = text.size();
  r.buf_.assign(text.begin(), text.end());
  r.end_ = r.buf_.size();
  r.eof_ = true;
  FGC_RETURN_IF_ERROR(r.ReadHeader());
  return Expected<CsvReader>(std::move(r));
}

bool CsvReader::Fail(Status s) {
  failed_ = true;
  status_ = std::move(s);
  return false;
}

bool CsvReader::Fill() {
  if (eof_ || failed_) return false;
  if (pos_ == end_) pos_ = end_ = 0;
  if (end_ == buf_.size()) {  // keep the unread bytes, make room after them
    std::copy(buf_.begin() + static_cast<std::ptrdiff_t>(pos_),
              buf_.begin() + static_cast<std::ptrdiff_t>(end_), buf_.begin());
    end_ -= pos_;
    pos_ = 0;
  }
  for (;;) {
    const ssize_t n = ::read(fd_, buf_.data() + end_, buf_.size() - end_);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      return Fail(IoError(source_ + ": read error after " + std::to_string(read_) +
                          " bytes: " + std::strerror(errno)));
    if (n == 0) {
      eof_ = true;
      if (progress_) progress_->Finish();
      return false;
    }
    end_ += static_cast<std::size_t>(n);
    read_ += static_cast<std::uint64_t>(n);
    if (progress_) progress_->Update(static_cast<std::size_t>(read_ / 1'000'000));
    return true;
  }
}

bool CsvReader::ReadLine() {
  line_buf_.clear();
  bool any = false;
  for (;;) {
    if (pos_ == end_) {
      if (!Fill()) {
        if (failed_ || !any) return false;
        ++line_;  // the last line, ended by the end of the file
        last_unterminated_ = true;
        break;
      }
      if (pending_cr_) {  // a CR ended the last line at the end of the buffer: CRLF?
        pending_cr_ = false;
        if (buf_[pos_] == '\n') {
          ++pos_;
          ++consumed_;
          continue;
        }
      }
    }
    any = true;
    const char* b = buf_.data() + pos_;
    const char* e = buf_.data() + end_;
    const char* q = b;
    while (q < e && *q != '\n' && *q != '\r' && *q != '\0') ++q;
    const std::size_t n = static_cast<std::size_t>(q - b);
    if (line_buf_.size() + n > options_.max_line_bytes)
      return Fail(InvalidArgument(
          source_ + ":" + std::to_string(line_ + 1) + ": line longer than " +
          DescribeBytes(options_.max_line_bytes) + " (" + std::to_string(options_.max_line_bytes) +
          " bytes) without a line end; expected a text CSV file with lines up to " +
          DescribeBytes(options_.max_line_bytes)));
    line_buf_.append(b, n);
    pos_ += n;
    consumed_ += n;
    if (q == e) continue;
    if (*q == '\0')
      return Fail(InvalidArgument(source_ + ":" + std::to_string(line_ + 1) +
                                  ": binary data (NUL byte); expected a text CSV file"));
    ++pos_;
    ++consumed_;
    if (*q == '\r') {
      if (pos_ < end_) {
        if (buf_[pos_] == '\n') {
          ++pos_;
          ++consumed_;
        }
      } else {
        pending_cr_ = true;
      }
    }
    ++line_;
    last_unterminated_ = false;
    break;
  }
  if (line_ == 1 && line_buf_.size() >= 3 && line_buf_.compare(0, 3, "\xEF\xBB\xBF") == 0)
    line_buf_.erase(0, 3);  // UTF-8 byte-order mark
  const std::size_t bad = InvalidUtf8At(line_buf_.data(), line_buf_.size());
  if (bad != line_buf_.size())
    return Fail(InvalidArgument(
        source_ + ":" + std::to_string(line_) + ": invalid byte " +
        Hex(static_cast<unsigned char>(line_buf_[bad])) +
        "; the file is not valid UTF-8 (another encoding?); expected UTF-8 text (re-save the file "
        "as UTF-8)"));
  return true;
}

Status CsvReader::ReadHeader() {
  // A UTF-16 byte-order mark (after a UTF-8 one, as the whole-file check had it): the file's
  // NUL bytes would otherwise be reported as binary data.
  while (end_ - pos_ < 5 && Fill()) {
  }
  if (failed_) return status_;
  std::size_t at = pos_;
  if (end_ - at >= 3 && std::memcmp(buf_.data() + at, "\xEF\xBB\xBF", 3) == 0) at += 3;
  if (end_ - at >= 2) {
    const auto b0 = static_cast<unsigned char>(buf_[at]),
               b1 = static_cast<unsigned char>(buf_[at + 1]);
    if ((b0 == 0xFF && b1 == 0xFE) || (b0 == 0xFE && b1 == 0xFF)) {
      Fail(InvalidArgument(source_ + ": UTF-16 text (byte-order mark " +
                           std::string(b0 == 0xFF ? "FF FE" : "FE FF") +
                           "); expected UTF-8 (re-save the file as UTF-8)"));
      return status_;
    }
  }
  if (options_.has_header) {
    bool got = false;
    while (ReadLine()) {
      if (options_.skip_empty_lines && Trim(line_buf_).empty()) continue;
      CsvRow row;
      Split(&row);
      header_ = row.cells();
      got = true;
      break;
    }
    if (failed_) return status_;
    if (!got) return InvalidArgument(source_ + ": empty file; expected a CSV header line");
  }
  header_end_ = consumed_;
  return Status::Ok();
}

void CsvReader::Split(CsvRow* row) const {
  std::string& t = row->text_;
  t.clear();
  row->begin_.clear();
  row->end_.clear();
  std::size_t start = 0;
  auto finish = [&] {
    std::size_t e = t.size(), b = start;
    while (e > b && IsBlank(t[e - 1])) --e;
    while (b < e && IsBlank(t[b])) ++b;
    t.resize(e);
    row->begin_.push_back(static_cast<std::uint32_t>(b));
    row->end_.push_back(static_cast<std::uint32_t>(e));
    t.push_back('\0');
    start = t.size();
  };
  const std::string& line = line_buf_;
  const char delimiter = options_.delimiter;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          t += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        t += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == delimiter) {
      finish();
    } else {
      t += c;
    }
  }
  finish();
  row->fields_on_line_ = row->begin_.size();
  if (options_.drop_trailing_empty)
    while (row->begin_.size() > 1 && row->begin_.back() == row->end_.back()) {
      row->begin_.pop_back();
      row->end_.pop_back();
    }
}

bool CsvReader::Next(CsvRow* row) {
  if (failed_) return false;
  while (ReadLine()) {
    if (options_.skip_empty_lines) {
      bool blank = true;
      for (char c : line_buf_)
        if (!IsBlank(c)) {
          blank = false;
          break;
        }
      if (blank) continue;
    }
    Split(row);
    row->reader_ = this;
    row->line_ = line_;
    row->unterminated_ = last_unterminated_;
    ++data_rows_;
    return true;
  }
  return false;
}

std::size_t CsvReader::EstimatedRowsLeft() const {
  if (data_rows_ == 0 || consumed_ <= header_end_ || size_ <= consumed_) return 0;
  const double per_row = static_cast<double>(consumed_ - header_end_) / data_rows_;
  return static_cast<std::size_t>(static_cast<double>(size_ - consumed_) / per_row);
}

int CsvReader::Find(const std::string& name) const {
  for (std::size_t i = 0; i < header_.size(); ++i)
    if (header_[i] == name) return static_cast<int>(i);
  return -1;
}

std::string CsvReader::HeaderList() const {
  std::string s;
  for (std::size_t i = 0; i < header_.size(); ++i) s += (i ? ", " : "") + header_[i];
  return s;
}

Expected<int> CsvReader::Require(const std::string& name) const {
  return RequireColumn(*this, source_, name);
}

Expected<std::vector<int>> CsvReader::RequireColumns(const std::vector<std::string>& names) const {
  return RequireEachColumn(*this, names);
}

// ---------------------------------------------------------------- tables

namespace {
Expected<CsvTable> TableFrom(CsvReader& r) {
  CsvTable table;
  table.source = r.source();
  table.header = r.header();
  CsvRow row;
  while (r.Next(&row)) {
    table.rows.push_back(row.cells());
    table.line_numbers.push_back(static_cast<int>(row.line()));
  }
  FGC_RETURN_IF_ERROR(r.status());
  return table;
}
}  // namespace

Expected<CsvTable> ParseCsv(const std::string& text, const std::string& source,
                            const CsvReadOptions& options) {
  FGC_ASSIGN_OR_RETURN(CsvReader r, CsvReader::FromString(text, source, options));
  return TableFrom(r);
}

Expected<CsvTable> ReadCsv(const std::string& path, const CsvReadOptions& options) {
  CsvReadOptions o = options;
  if (!o.max_file_bytes) {
    FGC_ASSIGN_OR_RETURN(o.max_file_bytes, MaxInputBytes(kMaxCsvTableBytes));
  }
  FGC_ASSIGN_OR_RETURN(CsvReader r, CsvReader::Open(path, o));
  return TableFrom(r);
}

}  // namespace fgc::util
