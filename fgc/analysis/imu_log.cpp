#include "fgc/analysis/imu_log.h"
#include "fgc/util/units.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>

namespace fgc::analysis {

namespace {
constexpr double kDay_s = 86400.0;
constexpr double kMaxAngle_deg = 1e6;        // beyond any logged attitude; bounds the unwrap below
constexpr double kMinQuaternionNorm = 1e-9;  // below: a zero row, no rotation to normalise
}  // namespace

const char* ToString(ImuLayout layout) {
  switch (layout) {
    case ImuLayout::kWitMotionChinese:
      return "witmotion_chinese";
    case ImuLayout::kWitMotionEnglish:
      return "witmotion_english";
    case ImuLayout::kPlainAngles:
      return "plain_angles";
    case ImuLayout::kPlainQuaternion:
      return "plain_quaternion";
  }
  return "unknown";
}

const char* ToString(ImuAttitude attitude) {
  switch (attitude) {
    case ImuAttitude::kEulerDeg:
      return "euler_deg";
    case ImuAttitude::kEulerRad:
      return "euler_rad";
    case ImuAttitude::kQuaternion:
      return "quaternion";
  }
  return "unknown";
}

const char* ToString(QuatOrder order) {
  switch (order) {
    case QuatOrder::kFromHeader:
      return "from_header";
    case QuatOrder::kWxyz:
      return "wxyz";
    case QuatOrder::kXyzw:
      return "xyzw";
  }
  return "unknown";
}

bool FromString(const std::string& s, QuatOrder* order) {
  if (s == "wxyz") {
    *order = QuatOrder::kWxyz;
    return true;
  }
  if (s == "xyzw") {
    *order = QuatOrder::kXyzw;
    return true;
  }
  return false;
}

std::array<double, 3> RpyFromQuaternion(double w, double x, double y, double z) {
  const Eigen::Vector3d rpy =
      util::RpyFromRotation(Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix());
  return {rpy(0), rpy(1), rpy(2)};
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

namespace {

// What the unknown-layout message lists (docs/analysis.md "Input formats").
constexpr const char* kAcceptedLayouts =
    "expected one of: (1) a WitMotion log: 时间/Time, 角速度X(°/s)/Angular velocity X(°/s) for X, "
    "Y, Z, and 角度X(°)/Angle X(°) for X, Y, Z or the quaternion 四元数0()..四元数3()/Quaternions "
    "0()..3(); (2) time_s, roll_deg, pitch_deg, yaw_deg; (3) time_s, roll_rad, pitch_rad, "
    "yaw_rad; (4) time_s and a quaternion: qw, qx, qy, qz (also q_w, quat_w, quaternion_w, ...; "
    "any column order) or q0..q3 (quat0..3, quaternion0..3) with the order wxyz|xyzw given "
    "(--quat-order); (2)-(4) optionally with gyro_x_deg_s, gyro_y_deg_s, gyro_z_deg_s (or "
    "gyro_x_rad_s, ...)";

// The quaternion columns of a header, in the first family of names that has any.
struct QuatSearch {
  std::array<int, 4> col{{-1, -1, -1, -1}};  // named: w, x, y, z; numbered: 0, 1, 2, 3
  std::array<std::string, 4> name;           // the names looked for, for messages
  int found = 0;
  bool named = false;      // qw, qx, ...: the names say which column is which
  bool witmotion = false;  // 四元数0()/Quaternions 0(): the vendor's order, w first
};

QuatSearch SearchQuaternion(const std::vector<std::string>& header) {
  struct Family {
    const char* prefix;
    bool named, witmotion;
  };
  static const Family kFamilies[] = {{"q", true, false},           {"quat", true, false},
                                     {"quaternion", true, false},  {"q", false, false},
                                     {"quat", false, false},       {"quaternion", false, false},
                                     {"quaternions", false, true}, {"四元数", false, true}};
  static const char* kNamed[4] = {"w", "x", "y", "z"};
  static const char* kNumbered[4] = {"0", "1", "2", "3"};
  QuatSearch best;
  for (const Family& f : kFamilies) {
    QuatSearch s;
    s.named = f.named;
    s.witmotion = f.witmotion;
    for (int k = 0; k < 4; ++k) {
      s.name[k] = std::string(f.prefix) + (f.named ? kNamed[k] : kNumbered[k]);
      s.col[k] = FindAny(header, {s.name[k].c_str()});
      s.found += s.col[k] >= 0;
    }
    if (s.found == 4) return s;
    if (s.found > best.found) best = s;
  }
  return best;
}

// The order in which columns w, x, y, z stand in the file, if it is one of the two.
QuatOrder ColumnOrder(const std::array<int, 4>& wxyz) {
  if (wxyz[0] < wxyz[1] && wxyz[1] < wxyz[2] && wxyz[2] < wxyz[3]) return QuatOrder::kWxyz;
  if (wxyz[1] < wxyz[2] && wxyz[2] < wxyz[3] && wxyz[3] < wxyz[0]) return QuatOrder::kXyzw;
  return QuatOrder::kFromHeader;
}

// A complete quaternion search -> columns w, x, y, z and the order, or why the order is unknown
// or contradicts `given`.
util::Status ResolveQuaternion(const util::CsvReader& t, const QuatSearch& q, QuatOrder given,
                               ImuColumns* c) {
  std::array<int, 4> in_file = q.col;  // the columns as they stand in the file, for messages
  std::sort(in_file.begin(), in_file.end());
  std::string names;
  for (int k = 0; k < 4; ++k) names += (k ? ", " : "") + util::Trim(t.header()[in_file[k]]);
  c->attitude = ImuAttitude::kQuaternion;
  if (q.named) {
    c->quat = q.col;
    c->quat_order = ColumnOrder(q.col);
    if (given != QuatOrder::kFromHeader && given != c->quat_order)
      return util::InvalidArgument(t.source() + ": the quaternion order " + ToString(given) +
                                   " was given (--quat-order) but the header names the columns " +
                                   names +
                                   (c->quat_order == QuatOrder::kFromHeader
                                        ? std::string()
                                        : " (" + std::string(ToString(c->quat_order)) + ")") +
                                   "; drop the flag or fix the header");
    return util::Status::Ok();
  }
  QuatOrder order = given;
  if (order == QuatOrder::kFromHeader && q.witmotion) order = QuatOrder::kWxyz;
  if (order == QuatOrder::kFromHeader)
    return util::InvalidArgument(t.source() + ": the quaternion columns " + names +
                                 " do not say which is the scalar part; give the order wxyz or "
                                 "xyzw (--quat-order)");
  c->quat_order = order;
  c->quat = order == QuatOrder::kWxyz
                ? q.col
                : std::array<int, 4>{{q.col[3], q.col[0], q.col[1], q.col[2]}};
  return util::Status::Ok();
}

// The three exact (unit-free) generic column names `<axis><suffix>` found, or -1.
std::array<int, 3> FindTriple(const std::vector<std::string>& header, const char* const names[3],
                              const std::string& suffix) {
  std::array<int, 3> col{};
  for (int k = 0; k < 3; ++k) col[k] = FindExact(header, (names[k] + suffix).c_str());
  return col;
}
bool Complete(const std::array<int, 3>& c) { return c[0] >= 0 && c[1] >= 0 && c[2] >= 0; }
bool Partial(const std::array<int, 3>& c) {
  return (c[0] >= 0 || c[1] >= 0 || c[2] >= 0) && !Complete(c);
}
std::string Missing(const char* const names[3], const std::string& suffix,
                    const std::array<int, 3>& c) {
  std::string out;
  for (int k = 0; k < 3; ++k)
    if (c[k] < 0) out += (out.empty() ? "" : ", ") + std::string(names[k]) + suffix;
  return out;
}

// The generic CSV's optional gyro columns (deg/s or rad/s); none -> rates from the angles.
util::Status FindGenericGyro(const util::CsvReader& t, ImuColumns* c) {
  static const char* const kGyro[3] = {"gyro_x", "gyro_y", "gyro_z"};
  const std::vector<std::string>& header = t.header();
  const std::array<int, 3> deg = FindTriple(header, kGyro, "_deg_s"),
                           rad = FindTriple(header, kGyro, "_rad_s");
  if (Complete(deg) || Complete(rad)) {
    c->gyro = Complete(deg) ? deg : rad;
    c->gyro_rad_per_unit = Complete(deg) ? util::kRadPerDeg : 1.0;
    c->gyro_from_angles = false;
    return util::Status::Ok();
  }
  if (Partial(deg) || Partial(rad))
    return util::InvalidArgument(
        t.source() + ": gyro columns incomplete: missing " +
        (Partial(deg) ? Missing(kGyro, "_deg_s", deg) : Missing(kGyro, "_rad_s", rad)) +
        " (give all three gyro_x/y/z_deg_s or _rad_s, or none: then the rates are the angles' "
        "time derivative)");
  c->gyro_from_angles = true;
  return util::Status::Ok();
}

}  // namespace

util::Expected<ImuColumns> FindImuColumns(const util::CsvReader& t, const ImuReadOptions& options) {
  const std::vector<std::string>& header = t.header();
  static const char* const kRpy[3] = {"roll", "pitch", "yaw"};
  const QuatSearch quat = SearchQuaternion(header);
  // Generic CSV first: its names are exact.
  const int pt = FindExact(header, "time_s");
  const std::array<int, 3> deg = FindTriple(header, kRpy, "_deg"),
                           rad = FindTriple(header, kRpy, "_rad");
  if (pt >= 0 && (Complete(deg) || Complete(rad) || quat.found == 4)) {
    ImuColumns c;
    c.time = pt;
    c.time_of_day = false;
    if (Complete(deg) || Complete(rad)) {
      c.layout = ImuLayout::kPlainAngles;
      c.attitude = Complete(deg) ? ImuAttitude::kEulerDeg : ImuAttitude::kEulerRad;
      c.angle = Complete(deg) ? deg : rad;
    } else {
      c.layout = ImuLayout::kPlainQuaternion;
      FGC_RETURN_IF_ERROR(ResolveQuaternion(t, quat, options.quat_order, &c));
    }
    FGC_RETURN_IF_ERROR(FindGenericGyro(t, &c));
    return c;
  }
  ImuColumns c;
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
  const bool base = c.time >= 0 && Complete(c.gyro);
  if (base && (Complete(c.angle) || quat.found == 4)) {
    // The Euler angles when the log has both: what it showed before quaternions were read.
    const int named_by = Complete(c.angle) ? c.angle[0] : c.gyro[0];
    c.layout = detail::NormalizeHeader(header[named_by]).rfind("角", 0) == 0
                   ? ImuLayout::kWitMotionChinese
                   : ImuLayout::kWitMotionEnglish;
    if (!Complete(c.angle)) {
      c.angle = {-1, -1, -1};
      FGC_RETURN_IF_ERROR(ResolveQuaternion(t, quat, options.quat_order, &c));
    }
    return c;
  }
  // Say what is missing of the layout the header comes closest to.
  std::string why;
  if (quat.found > 0 && quat.found < 4) {
    std::string missing;
    for (int k = 0; k < 4; ++k)
      if (quat.col[k] < 0) missing += (missing.empty() ? "" : ", ") + quat.name[k];
    why = "quaternion columns incomplete (no " + missing + "); ";
  } else if (pt >= 0 && (Partial(deg) || Partial(rad))) {
    why = "angle columns incomplete (no " +
          (Partial(deg) ? Missing(kRpy, "_deg", deg) : Missing(kRpy, "_rad", rad)) + "); ";
  }
  return util::InvalidArgument(t.source() + ": unknown IMU log layout; " + why + kAcceptedLayouts +
                               " (found: " + t.HeaderList() + ")");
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
  if (columns_.attitude == ImuAttitude::kQuaternion) {
    std::array<double, 4> q{};  // w, x, y, z
    double norm2 = 0;
    for (int k = 0; k < 4; ++k) {
      FGC_ASSIGN_OR_RETURN(q[k], row.Number(columns_.quat[k]));
      norm2 += q[k] * q[k];
    }
    // A zero quaternion is no rotation (a logger's placeholder); inf has no direction.
    if (!(norm2 > kMinQuaternionNorm * kMinQuaternionNorm) || !std::isfinite(norm2)) {
      std::string cells;
      for (int k = 0; k < 4; ++k)
        cells += (k ? ", " : "") + row.cell(static_cast<std::size_t>(columns_.quat[k]));
      return util::InvalidArgument(row.where() + ": quaternion (w, x, y, z) = (" + cells + ") " +
                                   (std::isfinite(norm2) ? "is zero" : "is not finite") +
                                   "; expected a rotation (a finite quaternion of norm > 1e-9)");
    }
    *angle_rad = RpyFromQuaternion(q[0], q[1], q[2], q[3]);
  } else {
    const double rad_per_unit =
        columns_.attitude == ImuAttitude::kEulerRad ? 1.0 : util::kRadPerDeg;
    for (int k = 0; k < 3; ++k) {
      FGC_ASSIGN_OR_RETURN(const double angle, row.Number(columns_.angle[k]));
      (*angle_rad)[k] = angle * rad_per_unit;
      if (!(std::abs((*angle_rad)[k]) <= kMaxAngle_deg * util::kRadPerDeg))
        return util::InvalidArgument(row.where() + ": column '" + header[columns_.angle[k]] +
                                     "': angle " +
                                     row.cell(static_cast<std::size_t>(columns_.angle[k])) +
                                     " out of range (|angle| <= 1e6 deg)");
    }
  }
  for (int k = 0; k < 3; ++k) {
    (*gyro_rad_s)[k] = 0;
    if (!columns_.gyro_from_angles) {
      FGC_ASSIGN_OR_RETURN(const double rate, row.Number(columns_.gyro[k]));
      (*gyro_rad_s)[k] = rate * columns_.gyro_rad_per_unit;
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

util::Expected<ImuLog> ParseImuLog(util::CsvReader& t, const ImuReadOptions& options) {
  FGC_ASSIGN_OR_RETURN(const ImuColumns columns, FindImuColumns(t, options));
  ImuLog log;
  log.source = t.source();
  log.layout = columns.layout;
  log.attitude = columns.attitude;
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

util::Expected<ImuLog> ParseImuLogText(const std::string& text, const std::string& source,
                                       const ImuReadOptions& options) {
  auto reader = util::CsvReader::FromString(text, source);
  FGC_RETURN_IF_ERROR(reader);
  return ParseImuLog(*reader, options);
}

util::Expected<util::CsvReader> OpenImuLog(const std::string& path) {
  util::CsvReadOptions ro;
  ro.what = "an IMU log (CSV)";
  ro.progress_label = "read " + std::filesystem::path(path).filename().string();
  return util::CsvReader::Open(path, ro);
}

util::Expected<ImuLog> ReadImuLog(const std::string& path, const ImuReadOptions& options) {
  auto reader = OpenImuLog(path);
  FGC_RETURN_IF_ERROR(reader);
  return ParseImuLog(*reader, options);
}

}  // namespace fgc::analysis
