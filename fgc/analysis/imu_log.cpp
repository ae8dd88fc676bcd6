#include "fgc/analysis/imu_log.h"
#include "fgc/util/units.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>

namespace fgc::analysis {

namespace {
constexpr double kDay_s = 86400.0;
constexpr double kMaxAngle_deg = 1e6;  // beyond any logged attitude; bounds the unwrap below
}  // namespace

const char* ToString(ImuLayout layout) {
  switch (layout) {
    case ImuLayout::kWitMotionChinese:
      return "witmotion_chinese";
    case ImuLayout::kWitMotionEnglish:
      return "witmotion_english";
    case ImuLayout::kPlainAngles:
      return "plain_angles";
  }
  return "unknown";
}

namespace detail {
std::string NormalizeHeader(const std::string& h) {
  std::string s = util::Trim(h);
  const std::size_t paren = s.find('(');
  if (paren != std::string::npos) s = s.substr(0, paren);
  std::string out;
  for (char c : s) {
    if (c == ' ' || c == '_' || c == '\t') continue;
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    out += c;
  }
  return out;
}
}  // namespace detail

bool ParseTimeOfDay(const std::string& cell, double* seconds) {
  std::string s = util::Trim(cell);
  const std::size_t sp = s.find_last_of(' ');
  if (sp != std::string::npos) s = s.substr(sp + 1);  // "2023-10-19 16:34:35.564"
  const std::size_t c1 = s.find(':');
  if (c1 == std::string::npos) return false;
  const std::size_t c2 = s.find(':', c1 + 1);
  if (c2 == std::string::npos) return false;
  double h = 0, m = 0, sec = 0;
  if (!util::ParseDouble(s.substr(0, c1), &h) ||
      !util::ParseDouble(s.substr(c1 + 1, c2 - c1 - 1), &m) ||
      !util::ParseDouble(s.substr(c2 + 1), &sec))
    return false;
  if (h < 0 || h > 24 || m < 0 || m >= 60 || sec < 0 || sec >= 61 || h != std::floor(h) ||
      m != std::floor(m))
    return false;
  *seconds = h * 3600 + m * 60 + sec;
  return true;
}

namespace {

int FindAny(const std::vector<std::string>& header, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    for (std::size_t i = 0; i < header.size(); ++i)
      if (detail::NormalizeHeader(header[i]) == k) return static_cast<int>(i);
  return -1;
}

int FindExact(const std::vector<std::string>& header, const char* name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (detail::NormalizeHeader(header[i]) == detail::NormalizeHeader(name) &&
        util::Trim(header[i]).find('(') == std::string::npos)
      return static_cast<int>(i);
  return -1;
}

}  // namespace

util::Expected<ImuColumns> FindImuColumns(const util::CsvReader& t) {
  const std::vector<std::string>& header = t.header();
  ImuColumns c;
  // Plain layout first: its names are exact.
  const int pt = FindExact(header, "time_s"), pr = FindExact(header, "roll_deg"),
            pp = FindExact(header, "pitch_deg"), py = FindExact(header, "yaw_deg");
  if (pt >= 0 && pr >= 0 && pp >= 0 && py >= 0) {
    c.layout = ImuLayout::kPlainAngles;
    c.gyro_from_angles = true;
    c.time = pt;
    c.angle = {pr, pp, py};
    c.time_of_day = false;
    return c;
  }
  c.time = FindAny(header, {"时间", "time"});
  if (c.time < 0) c.time = FindAny(header, {"片上时间", "chiptime"});
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const std::string x = axes[a];
    const std::string g1 = "角速度" + x, g2 = "angularvelocity" + x, g3 = "as" + x, g4 = "gyro" + x,
                      g5 = "gyroscope" + x, a1 = "角度" + x, a2 = "angle" + x;
    c.gyro[a] = FindAny(header, {g1.c_str(), g2.c_str(), g3.c_str(), g4.c_str(), g5.c_str()});
    c.angle[a] = FindAny(header, {a1.c_str(), a2.c_str()});
  }
  const bool complete = c.time >= 0 && c.gyro[0] >= 0 && c.gyro[1] >= 0 && c.gyro[2] >= 0 &&
                        c.angle[0] >= 0 && c.angle[1] >= 0 && c.angle[2] >= 0;
  if (!complete)
    return util::InvalidArgument(
        t.source() +
        ": unknown IMU log layout; expected a WitMotion log (时间/Time, 角速度X(°/s)/Angular "
        "velocity X(°/s) for X, Y, Z, 角度X(°)/Angle X(°) for X, Y, Z) or a plain CSV with "
        "columns time_s, roll_deg, pitch_deg, yaw_deg (found: " +
        t.HeaderList() + ")");
  c.layout = detail::NormalizeHeader(header[c.angle[0]]).rfind("angle", 0) == 0
                 ? ImuLayout::kWitMotionEnglish
                 : ImuLayout::kWitMotionChinese;
  return c;
}

ImuSampleReader::ImuSampleReader(util::CsvReader& reader, const ImuColumns& columns)
    : reader_(reader), columns_(columns) {}

bool ImuSampleReader::Fail(util::Status s) {
  failed_ = true;
  status_ = std::move(s);
  return false;
}

util::Status ImuSampleReader::ParseRow(const util::CsvRow& row, double* time_s,
                                       std::array<double, 3>* angle_rad,
                                       std::array<double, 3>* gyro_rad_s) {
  const std::vector<std::string>& header = reader_.header();
  // A last line without a line end and with fewer fields than the header was cut while the
  // logger wrote it; its last field may be a truncated number, so do not use it.
  if (row.unterminated() && row.fields_on_line() < header.size())
    return util::InvalidArgument(
        row.where() + ": the last line stops after " + std::to_string(row.fields_on_line()) +
        " of " + std::to_string(header.size()) +
        " fields without a line end (file cut mid-line?); expected complete "
        "rows");
  const int ct = columns_.time;
  double ts = 0;
  if (static_cast<std::size_t>(ct) >= row.size())
    return util::InvalidArgument(row.where() + ": time column missing (file cut mid-line?)");
  if (columns_.time_of_day) {
    const std::string cell = row.cell(static_cast<std::size_t>(ct));
    if (!ParseTimeOfDay(cell, &ts)) {
      if (!util::ParseDouble(cell, &ts))  // a numeric time column (seconds)
        return util::InvalidArgument(row.where() + ": column '" + header[ct] +
                                     "': expected a time of day HH:MM:SS.mmm, got '" + cell + "'");
    }
    // Time of day runs over midnight: a backwards jump of more than half a day.
    if (have_raw_ && ts < prev_raw_ - kDay_s / 2) {
      offset_ += kDay_s;
      ++wraps_;
    }
    prev_raw_ = ts;
    have_raw_ = true;
    ts += offset_;
  } else {
    FGC_ASSIGN_OR_RETURN(ts, row.Number(ct));
  }
  for (int k = 0; k < 3; ++k) {
    FGC_ASSIGN_OR_RETURN(const double angle_deg, row.Number(columns_.angle[k]));
    (*angle_rad)[k] = angle_deg * util::kRadPerDeg;
    if (!(std::abs((*angle_rad)[k]) <= kMaxAngle_deg * util::kRadPerDeg))
      return util::InvalidArgument(row.where() + ": column '" + header[columns_.angle[k]] +
                                   "': angle " +
                                   row.cell(static_cast<std::size_t>(columns_.angle[k])) +
                                   " out of range (|angle| <= 1e6 deg)");
    (*gyro_rad_s)[k] = 0;
    if (!columns_.gyro_from_angles) {
      FGC_ASSIGN_OR_RETURN(const double rate_deg_s, row.Number(columns_.gyro[k]));
      (*gyro_rad_s)[k] = rate_deg_s * util::kRadPerDeg;
    }
  }
  if (!std::isfinite(ts)) return util::InvalidArgument(row.where() + ": time is not finite");
  *time_s = ts;
  return util::Status::Ok();
}

bool ImuSampleReader::ReadKept(ImuSample* s) {
  std::array<double, 3> a{}, g{};
  double ts = 0;
  while (reader_.Next(&row_)) {
    ++rows_;
    if (util::Status st = ParseRow(row_, &ts, &a, &g); !st.ok()) return Fail(std::move(st));
    if (kept_ > 0 && !(ts > last_.time_s)) {  // repeated PC stamp: keep the first
      ++dropped_;
      continue;
    }
    for (int k = 0; k < 3 && kept_ > 0; ++k) {
      // Unwrap: the logger reports angles in (-180, 180].
      double& v = a[k];
      const double prev = last_.angle_rad[k];
      if (std::abs(v - prev) > 3 * util::kPi)
        v -= 2 * util::kPi * std::round((v - prev) / (2 * util::kPi));
      while (v - prev > util::kPi) v -= 2 * util::kPi;
      while (v - prev < -util::kPi) v += 2 * util::kPi;
    }
    s->time_s = ts;
    s->angle_rad = a;
    s->gyro_rad_s = g;
    if (kept_ == 0) t0_ = ts;
    ++kept_;
    last_ = *s;
    return true;
  }
  if (!reader_.status().ok()) return Fail(reader_.status());
  return false;
}

util::Status ImuSampleReader::EndChecks() const {
  if (rows_ == 0)
    return util::InvalidArgument(reader_.source() + ": no data rows after the header");
  if (kept_ < 2)
    return util::InvalidArgument(reader_.source() + ": fewer than 2 samples with increasing time");
  return util::Status::Ok();
}

namespace {
// The plain layout's gyro of sample `at`: central difference between `before` and `after`
// (the sample itself at either end of the log), as Euler-angle rates.
void DifferentiateAngles(const ImuSample& before, const ImuSample& after, ImuSample* at) {
  for (int k = 0; k < 3; ++k)
    at->gyro_rad_s[k] = (after.angle_rad[k] - before.angle_rad[k]) / (after.time_s - before.time_s);
}
}  // namespace

bool ImuSampleReader::Next(ImuSample* out) {
  if (failed_ || done_) return false;
  for (;;) {
    ImuSample s;
    if (!ReadKept(&s)) {
      if (failed_) return false;
      done_ = true;
      if (util::Status e = EndChecks(); !e.ok()) return Fail(std::move(e));
      if (!columns_.gyro_from_angles) return false;
      *out = held_;  // the last sample: backward difference
      DifferentiateAngles(before_, held_, out);
      return true;
    }
    // WitMotion: seconds since the first sample.
    if (columns_.time_of_day) s.time_s -= t0_;
    if (!columns_.gyro_from_angles) {
      *out = s;
      return true;
    }
    if (held_count_++ == 0) {
      held_ = s;
      continue;
    }
    *out = held_;
    DifferentiateAngles(held_count_ == 2 ? held_ : before_, s, out);
    before_ = held_;
    held_ = s;
    return true;
  }
}

util::Expected<ImuLog> ParseImuLog(util::CsvReader& t) {
  FGC_ASSIGN_OR_RETURN(const ImuColumns columns, FindImuColumns(t));
  ImuLog log;
  log.source = t.source();
  log.layout = columns.layout;
  log.gyro_from_angles = columns.gyro_from_angles;
  ImuSampleReader samples(t, columns);
  ImuSample s;
  while (samples.Next(&s)) {
    util::ReserveForRows(log.time_s, t);
    log.time_s.push_back(s.time_s);
    for (int k = 0; k < 3; ++k) {
      util::ReserveForRows(log.angle_rad[k], t);
      util::ReserveForRows(log.gyro_rad_s[k], t);
      log.angle_rad[k].push_back(s.angle_rad[k]);
      log.gyro_rad_s[k].push_back(s.gyro_rad_s[k]);
    }
  }
  FGC_RETURN_IF_ERROR(samples.status());
  log.dropped_samples = samples.dropped_samples();
  log.midnight_wraps = samples.midnight_wraps();
  return log;
}

util::Expected<ImuLog> ParseImuLogText(const std::string& text, const std::string& source) {
  auto reader = util::CsvReader::FromString(text, source);
  FGC_RETURN_IF_ERROR(reader);
  return ParseImuLog(*reader);
}

util::Expected<util::CsvReader> OpenImuLog(const std::string& path) {
  util::CsvReadOptions ro;
  ro.what = "an IMU log (CSV)";
  ro.progress_label = "read " + std::filesystem::path(path).filename().string();
  return util::CsvReader::Open(path, ro);
}

util::Expected<ImuLog> ReadImuLog(const std::string& path) {
  auto reader = OpenImuLog(path);
  FGC_RETURN_IF_ERROR(reader);
  return ParseImuLog(*reader);
}

}  // namespace fgc::analysis
