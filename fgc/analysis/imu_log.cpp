#include "fgc/analysis/imu_log.h"
#include "model/util/units.h"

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

util::Expected<ImuLog> ParseImuLog(util::CsvReader& t) {
  const std::vector<std::string>& header = t.header();
  ImuLog log;
  log.source = t.source();
  int ct = -1;
  std::array<int, 3> ca{-1, -1, -1}, cg{-1, -1, -1};
  bool time_of_day = true;
  // Plain layout first: its names are exact.
  const int pt = FindExact(header, "time_s"), pr = FindExact(header, "roll_deg"),
            pp = FindExact(header, "pitch_deg"), py = FindExact(header, "yaw_deg");
  if (pt >= 0 && pr >= 0 && pp >= 0 && py >= 0) {
    log.layout = ImuLayout::kPlainAngles;
    log.gyro_from_angles = true;
    ct = pt;
    ca = {pr, pp, py};
    time_of_day = false;
  } else {
    ct = FindAny(header, {"时间", "time"});
    if (ct < 0) ct = FindAny(header, {"片上时间", "chiptime"});
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const std::string x = axes[a];
      const std::string g1 = "角速度" + x, g2 = "angularvelocity" + x, g3 = "as" + x,
                        g4 = "gyro" + x, g5 = "gyroscope" + x, a1 = "角度" + x, a2 = "angle" + x;
      cg[a] = FindAny(header, {g1.c_str(), g2.c_str(), g3.c_str(), g4.c_str(), g5.c_str()});
      ca[a] = FindAny(header, {a1.c_str(), a2.c_str()});
    }
    const bool complete =
        ct >= 0 && cg[0] >= 0 && cg[1] >= 0 && cg[2] >= 0 && ca[0] >= 0 && ca[1] >= 0 && ca[2] >= 0;
    if (!complete)
      return util::InvalidArgument(
          t.source() +
          ": unknown IMU log layout; expected a WitMotion log (时间/Time, 角速度X(°/s)/Angular "
          "velocity X(°/s) for X, Y, Z, 角度X(°)/Angle X(°) for X, Y, Z) or a plain CSV with "
          "columns time_s, roll_deg, pitch_deg, yaw_deg (found: " +
          t.HeaderList() + ")");
    log.layout = detail::NormalizeHeader(header[ca[0]]).rfind("angle", 0) == 0
                     ? ImuLayout::kWitMotionEnglish
                     : ImuLayout::kWitMotionChinese;
  }

  std::vector<double> time;
  std::array<std::vector<double>, 3> ang, gyr;
  std::size_t rows = 0;
  double prev_raw = std::nan(""), offset = 0;
  util::CsvRow row;
  while (t.Next(&row)) {
    ++rows;
    // A last line without a line end and with fewer fields than the header was cut while the
    // logger wrote it; its last field may be a truncated number, so do not use it.
    if (row.unterminated() && row.fields_on_line() < header.size())
      return util::InvalidArgument(
          row.where() + ": the last line stops after " + std::to_string(row.fields_on_line()) +
          " of " + std::to_string(header.size()) +
          " fields without a line end (file cut mid-line?); expected complete "
          "rows");
    double ts = 0;
    if (static_cast<std::size_t>(ct) >= row.size())
      return util::InvalidArgument(row.where() + ": time column missing (file cut mid-line?)");
    if (time_of_day) {
      const std::string cell = row.cell(static_cast<std::size_t>(ct));
      if (!ParseTimeOfDay(cell, &ts)) {
        if (!util::ParseDouble(cell, &ts))  // a numeric time column (seconds)
          return util::InvalidArgument(row.where() + ": column '" + header[ct] +
                                       "': expected a time of day HH:MM:SS.mmm, got '" + cell +
                                       "'");
      }
      // Time of day runs over midnight: a backwards jump of more than half a day.
      if (!std::isnan(prev_raw) && ts < prev_raw - kDay_s / 2) {
        offset += kDay_s;
        ++log.midnight_wraps;
      }
      prev_raw = ts;
      ts += offset;
    } else {
      FGC_ASSIGN_OR_RETURN(ts, row.Number(ct));
    }
    std::array<double, 3> a{}, g{};
    for (int k = 0; k < 3; ++k) {
      FGC_ASSIGN_OR_RETURN(const double angle_deg, row.Number(ca[k]));
      a[k] = angle_deg * util::kRadPerDeg;
      if (!(std::abs(a[k]) <= kMaxAngle_deg * util::kRadPerDeg))
        return util::InvalidArgument(row.where() + ": column '" + header[ca[k]] + "': angle " +
                                     row.cell(static_cast<std::size_t>(ca[k])) +
                                     " out of range (|angle| <= 1e6 deg)");
      if (!log.gyro_from_angles) {
        FGC_ASSIGN_OR_RETURN(const double rate_deg_s, row.Number(cg[k]));
        g[k] = rate_deg_s * util::kRadPerDeg;
      }
    }
    if (!std::isfinite(ts)) return util::InvalidArgument(row.where() + ": time is not finite");
    if (!time.empty() && !(ts > time.back())) {  // repeated PC stamp: keep the first
      ++log.dropped_samples;
      continue;
    }
    util::ReserveForRows(time, t);
    time.push_back(ts);
    for (int k = 0; k < 3; ++k) {
      // Unwrap: the logger reports angles in (-180, 180].
      double v = a[k];
      if (!ang[k].empty()) {
        const double prev = ang[k].back();
        if (std::abs(v - prev) > 3 * util::kPi)
          v -= 2 * util::kPi * std::round((v - prev) / (2 * util::kPi));
        while (v - prev > util::kPi) v -= 2 * util::kPi;
        while (v - prev < -util::kPi) v += 2 * util::kPi;
      }
      util::ReserveForRows(ang[k], t);
      util::ReserveForRows(gyr[k], t);
      ang[k].push_back(v);
      gyr[k].push_back(g[k]);
    }
  }
  FGC_RETURN_IF_ERROR(t.status());
  if (rows == 0) return util::InvalidArgument(t.source() + ": no data rows after the header");
  if (time.size() < 2)
    return util::InvalidArgument(t.source() + ": fewer than 2 samples with increasing time");
  if (time_of_day) {
    const double t0 = time.front();
    for (double& x : time) x -= t0;
  }
  if (log.gyro_from_angles) {
    const std::size_t n = time.size();
    for (int k = 0; k < 3; ++k)
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
        gyr[k][i] = (ang[k][b] - ang[k][a]) / (time[b] - time[a]);
      }
  }
  log.time_s = std::move(time);
  log.angle_rad = std::move(ang);
  log.gyro_rad_s = std::move(gyr);
  return log;
}

util::Expected<ImuLog> ParseImuLogText(const std::string& text, const std::string& source) {
  auto reader = util::CsvReader::FromString(text, source);
  FGC_RETURN_IF_ERROR(reader);
  return ParseImuLog(*reader);
}

util::Expected<ImuLog> ReadImuLog(const std::string& path) {
  util::CsvReadOptions ro;
  ro.what = "an IMU log (CSV)";
  ro.progress_label = "read " + std::filesystem::path(path).filename().string();
  auto reader = util::CsvReader::Open(path, ro);
  FGC_RETURN_IF_ERROR(reader);
  return ParseImuLog(*reader);
}

}  // namespace fgc::analysis
