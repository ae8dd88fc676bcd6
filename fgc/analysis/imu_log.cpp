#include "fgc/analysis/imu_log.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <iterator>

namespace fgc::analysis {

namespace {
constexpr double kDegToRad = M_PI / 180.0;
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

int FindAny(const util::CsvTable& t, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    for (std::size_t i = 0; i < t.header.size(); ++i)
      if (detail::NormalizeHeader(t.header[i]) == k) return static_cast<int>(i);
  return -1;
}

int FindExact(const util::CsvTable& t, const char* name) {
  for (std::size_t i = 0; i < t.header.size(); ++i)
    if (detail::NormalizeHeader(t.header[i]) == detail::NormalizeHeader(name) &&
        util::Trim(t.header[i]).find('(') == std::string::npos)
      return static_cast<int>(i);
  return -1;
}

// A number cell; a row shorter than the header says the file was cut mid-line.
double Cell(const util::CsvTable& t, std::size_t row, int col) {
  if (static_cast<std::size_t>(col) >= t.rows[row].size())
    throw util::Error(t.source + ":" + std::to_string(t.line_numbers[row]) + ": column '" +
                      t.header[col] + "' missing: the row has only " +
                      std::to_string(t.rows[row].size()) +
                      " fields (file cut mid-line?); expected " + std::to_string(t.header.size()) +
                      " fields as in the header");
  return t.Number(row, col);
}

}  // namespace

util::Expected<ImuLog> ParseImuLog(const util::CsvTable& t) {
  ImuLog log;
  log.source = t.source;
  int ct = -1;
  std::array<int, 3> ca{-1, -1, -1}, cg{-1, -1, -1};
  bool time_of_day = true;
  // Plain layout first: its names are exact.
  const int pt = FindExact(t, "time_s"), pr = FindExact(t, "roll_deg"),
            pp = FindExact(t, "pitch_deg"), py = FindExact(t, "yaw_deg");
  if (pt >= 0 && pr >= 0 && pp >= 0 && py >= 0) {
    log.layout = ImuLayout::kPlainAngles;
    log.gyro_from_angles = true;
    ct = pt;
    ca = {pr, pp, py};
    time_of_day = false;
  } else {
    ct = FindAny(t, {"时间", "time"});
    if (ct < 0) ct = FindAny(t, {"片上时间", "chiptime"});
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      const std::string x = axes[a];
      const std::string g1 = "角速度" + x, g2 = "angularvelocity" + x, g3 = "as" + x,
                        g4 = "gyro" + x, g5 = "gyroscope" + x, a1 = "角度" + x, a2 = "angle" + x;
      cg[a] = FindAny(t, {g1.c_str(), g2.c_str(), g3.c_str(), g4.c_str(), g5.c_str()});
      ca[a] = FindAny(t, {a1.c_str(), a2.c_str()});
    }
    const bool complete =
        ct >= 0 && cg[0] >= 0 && cg[1] >= 0 && cg[2] >= 0 && ca[0] >= 0 && ca[1] >= 0 && ca[2] >= 0;
    if (!complete)
      return util::InvalidArgument(
          t.source +
          ": unknown IMU log layout; expected a WitMotion log (时间/Time, 角速度X(°/s)/Angular "
          "velocity X(°/s) for X, Y, Z, 角度X(°)/Angle X(°) for X, Y, Z) or a plain CSV with "
          "columns time_s, roll_deg, pitch_deg, yaw_deg (found: " +
          t.HeaderList() + ")");
    log.layout = detail::NormalizeHeader(t.header[ca[0]]).rfind("angle", 0) == 0
                     ? ImuLayout::kWitMotionEnglish
                     : ImuLayout::kWitMotionChinese;
  }
  if (t.rows.empty()) return util::InvalidArgument(t.source + ": no data rows after the header");

  std::vector<double> time;
  std::array<std::vector<double>, 3> ang, gyr;
  try {
    double prev_raw = std::nan(""), offset = 0;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      double ts = 0;
      if (static_cast<std::size_t>(ct) >= t.rows[r].size())
        throw util::Error(t.source + ":" + std::to_string(t.line_numbers[r]) +
                          ": time column missing (file cut mid-line?)");
      if (time_of_day) {
        const std::string& cell = t.rows[r][ct];
        if (!ParseTimeOfDay(cell, &ts)) {
          if (!util::ParseDouble(cell, &ts))  // a numeric time column (seconds)
            throw util::Error(t.source + ":" + std::to_string(t.line_numbers[r]) + ": column '" +
                              t.header[ct] + "': expected a time of day HH:MM:SS.mmm, got '" +
                              cell + "'");
        }
        // Time of day runs over midnight: a backwards jump of more than half a day.
        if (!std::isnan(prev_raw) && ts < prev_raw - kDay_s / 2) {
          offset += kDay_s;
          ++log.midnight_wraps;
        }
        prev_raw = ts;
        ts += offset;
      } else {
        ts = Cell(t, r, ct);
      }
      std::array<double, 3> a{}, g{};
      for (int k = 0; k < 3; ++k) {
        a[k] = Cell(t, r, ca[k]) * kDegToRad;
        if (!(std::abs(a[k]) <= kMaxAngle_deg * kDegToRad))
          throw util::Error(t.source + ":" + std::to_string(t.line_numbers[r]) + ": column '" +
                            t.header[ca[k]] + "': angle " + t.rows[r][ca[k]] +
                            " out of range (|angle| <= 1e6 deg)");
        if (!log.gyro_from_angles) g[k] = Cell(t, r, cg[k]) * kDegToRad;
      }
      if (!std::isfinite(ts))
        throw util::Error(t.source + ":" + std::to_string(t.line_numbers[r]) +
                          ": time is not finite");
      if (!time.empty() && !(ts > time.back())) {  // repeated PC stamp: keep the first
        ++log.dropped_samples;
        continue;
      }
      time.push_back(ts);
      for (int k = 0; k < 3; ++k) {
        // Unwrap: the logger reports angles in (-180, 180].
        double v = a[k];
        if (!ang[k].empty()) {
          const double prev = ang[k].back();
          if (std::abs(v - prev) > 3 * M_PI) v -= 2 * M_PI * std::round((v - prev) / (2 * M_PI));
          while (v - prev > M_PI) v -= 2 * M_PI;
          while (v - prev < -M_PI) v += 2 * M_PI;
        }
        ang[k].push_back(v);
        gyr[k].push_back(g[k]);
      }
    }
  } catch (const util::Error& e) {
    return util::InvalidArgument(e.what());
  }
  if (time.size() < 2)
    return util::InvalidArgument(t.source + ": fewer than 2 samples with increasing time");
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

util::Expected<ImuLog> ReadImuLog(const std::string& path) {
  auto table = util::ReadCsv(path);
  if (!table.ok()) return table.status();
  // A last line without a line end and with fewer fields than the header was cut while the
  // logger wrote it; its last field may be a truncated number, so do not use it.
  if (!table->rows.empty()) {
    std::ifstream f(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (!text.empty() && text.back() != '\n') {
      const std::size_t nl = text.rfind('\n');
      const std::size_t fields =
          util::SplitCsvLine(text.substr(nl == std::string::npos ? 0 : nl + 1)).size();
      if (fields < table->header.size())
        return util::InvalidArgument(
            path + ":" + std::to_string(table->line_numbers.back()) +
            ": the last line stops after " + std::to_string(fields) + " of " +
            std::to_string(table->header.size()) +
            " fields without a line end (file cut mid-line?); expected complete rows");
    }
  }
  return ParseImuLog(*table);
}

}  // namespace fgc::analysis
