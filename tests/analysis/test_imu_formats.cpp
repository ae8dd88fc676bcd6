// The IMU formats beside the WitMotion Euler-angle log (issue 14): the generic CSV (time_s +
// roll/pitch/yaw in deg or rad, or + a quaternion in either order) and the WitMotion export's
// quaternion columns. Each is written here from the bundled real logs, the quaternion by an
// independent formula (Eigen AngleAxis products Rz(yaw) Ry(pitch) Rx(roll), the documented
// order), and must give the WitMotion path's results: the library's summaries to 1e-9 deg,
// and `fgc analyse attitude`'s attitude.json and series CSV. Then the bad rows and headers.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../cli_runner.h"
#include "fgc/analysis/attitude.h"
#include "fgc/analysis/imu_log.h"
#include "fgc/util/units.h"

namespace fgc::analysis {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kTolDeg = 1e-9;
const char* const kLogs[2] = {"XYZ_forwardNew_2.csv", "XYZ_no_1.csv"};

std::string SamplePath(const std::string& name) {
  return std::string(FGC_TEST_DATA_DIR) + "/samples/imu/" + name;
}

std::string Num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// The quaternion (w, x, y, z) of Rz(yaw) Ry(pitch) Rx(roll), built from three rotations about
// the axes (not through the reader's conversion).
Eigen::Quaterniond QuatOf(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

// The variants of one log, each a CSV text made from its samples.
enum class Variant { kGenericDeg, kGenericRad, kQuatWxyzNamed, kQuatXyzwNumbered, kWitMotionQuat };
const Variant kVariants[] = {Variant::kGenericDeg, Variant::kGenericRad, Variant::kQuatWxyzNamed,
                             Variant::kQuatXyzwNumbered, Variant::kWitMotionQuat};
const char* Name(Variant v) {
  switch (v) {
    case Variant::kGenericDeg:
      return "generic_deg";
    case Variant::kGenericRad:
      return "generic_rad";
    case Variant::kQuatWxyzNamed:
      return "quat_wxyz";
    case Variant::kQuatXyzwNumbered:
      return "quat_xyzw";
    case Variant::kWitMotionQuat:
      return "witmotion_quat";
  }
  return "?";
}

// kGenericDeg: time_s, roll_deg, pitch_deg, yaw_deg, gyro_*_deg_s; kGenericRad: the same in
// rad, columns shuffled; kQuatWxyzNamed: time_s, gyro, qw, qx, qy, qz; kQuatXyzwNumbered:
// q0..q3 = x, y, z, w (needs --quat-order xyzw), gyro in rad/s; kWitMotionQuat: the Chinese
// export with 四元数0()..3() (w first) instead of 角度X/Y/Z, time of day, scaled by 2.
std::string Write(const ImuLog& log, Variant v) {
  std::ostringstream o;
  switch (v) {
    case Variant::kGenericDeg:
      o << "time_s,roll_deg,pitch_deg,yaw_deg,gyro_x_deg_s,gyro_y_deg_s,gyro_z_deg_s\n";
      break;
    case Variant::kGenericRad:
      o << "yaw_rad,gyro_z_rad_s,time_s,pitch_rad,roll_rad,gyro_x_rad_s,gyro_y_rad_s\n";
      break;
    case Variant::kQuatWxyzNamed:
      o << "time_s,Gyro_X_deg_s,gyro_y_deg_s,gyro_z_deg_s,q_w,Q_X,qy,qz\n";
      break;
    case Variant::kQuatXyzwNumbered:
      o << "time_s,q0,q1,q2,q3,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s\n";
      break;
    case Variant::kWitMotionQuat:
      o << "\xEF\xBB\xBF时间,设备名称,角速度X(°/s),角速度Y(°/s),角速度Z(°/s),四元数0(),四元数1(),"
           "四元数2(),四元数3(),温度(℃)\n";
      break;
  }
  const double deg = 1.0 / util::kRadPerDeg;
  for (std::size_t i = 0; i < log.time_s.size(); ++i) {
    const double t = log.time_s[i], r = log.angle_rad[0][i], p = log.angle_rad[1][i],
                 y = log.angle_rad[2][i];
    const auto& g = log.gyro_rad_s;
    const Eigen::Quaterniond q = QuatOf(r, p, y);
    // Half the rows with the opposite sign: q and -q are the same rotation.
    const double s = i % 2 ? -1.0 : 1.0;
    switch (v) {
      case Variant::kGenericDeg:
        o << Num(t) << "," << Num(r * deg) << "," << Num(p * deg) << "," << Num(y * deg) << ","
          << Num(g[0][i] * deg) << "," << Num(g[1][i] * deg) << "," << Num(g[2][i] * deg) << "\n";
        break;
      case Variant::kGenericRad:
        o << Num(y) << "," << Num(g[2][i]) << "," << Num(t) << "," << Num(p) << "," << Num(r) << ","
          << Num(g[0][i]) << "," << Num(g[1][i]) << "\n";
        break;
      case Variant::kQuatWxyzNamed:
        o << Num(t) << "," << Num(g[0][i] * deg) << "," << Num(g[1][i] * deg) << ","
          << Num(g[2][i] * deg) << "," << Num(s * q.w()) << "," << Num(s * q.x()) << ","
          << Num(s * q.y()) << "," << Num(s * q.z()) << "\n";
        break;
      case Variant::kQuatXyzwNumbered:
        o << Num(t) << "," << Num(s * q.x()) << "," << Num(s * q.y()) << "," << Num(s * q.z())
          << "," << Num(s * q.w()) << "," << Num(g[0][i]) << "," << Num(g[1][i]) << ","
          << Num(g[2][i]) << "\n";
        break;
      case Variant::kWitMotionQuat: {
        // Time of day from midnight: minutes and seconds are exact (Sterbenz), so the
        // reader's seconds since the first row are t to the last bit.
        const int m = static_cast<int>(t / 60);
        const std::string stamp =
            " 00:" + std::string(m < 10 ? "0" : "") + std::to_string(m) + ":" + Num(t - 60.0 * m);
        // Scaled by 2: the reader normalises.
        o << stamp << ",COM9," << Num(g[0][i] * deg) << "," << Num(g[1][i] * deg) << ","
          << Num(g[2][i] * deg) << "," << Num(2 * q.w()) << "," << Num(2 * q.x()) << ","
          << Num(2 * q.y()) << "," << Num(2 * q.z()) << ",31.3,,,\n";
        break;
      }
    }
  }
  return o.str();
}

ImuReadOptions ReadOptionsFor(Variant v) {
  ImuReadOptions o;
  if (v == Variant::kQuatXyzwNumbered) o.quat_order = QuatOrder::kXyzw;
  return o;
}

const ImuLog& RealLog(int k) {
  static const std::vector<ImuLog> logs = [] {
    std::vector<ImuLog> out;
    for (const char* name : kLogs) out.push_back(ReadImuLog(SamplePath(name)).value());
    return out;
  }();
  return logs[static_cast<std::size_t>(k)];
}

void WriteFile(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

void ExpectSameSummary(const AttitudeSummary& a, const AttitudeSummary& b, const std::string& w) {
  const double tol = kTolDeg * util::kRadPerDeg;
  EXPECT_NEAR(a.onset_s, b.onset_s, 1e-9) << w;
  EXPECT_NEAR(a.end_s, b.end_s, 1e-9) << w;
  EXPECT_EQ(a.end_reason, b.end_reason) << w;
  EXPECT_NEAR(a.period_s, b.period_s, 1e-9) << w;
  EXPECT_NEAR(a.acf_peak, b.acf_peak, 1e-9) << w;
  ASSERT_EQ(a.cycles, b.cycles) << w;
  ASSERT_EQ(a.cycle.size(), b.cycle.size()) << w;
  for (int ax = 0; ax < 3; ++ax) {
    EXPECT_NEAR(a.rest_rad[ax], b.rest_rad[ax], tol) << w << " axis " << ax;
    EXPECT_NEAR(a.axes[ax].mean_max_rad, b.axes[ax].mean_max_rad, tol) << w << " axis " << ax;
    EXPECT_NEAR(a.axes[ax].mean_min_rad, b.axes[ax].mean_min_rad, tol) << w << " axis " << ax;
    for (std::size_t c = 0; c < a.cycle.size(); ++c) {
      EXPECT_NEAR(a.cycle[c].max_rad[ax], b.cycle[c].max_rad[ax], tol) << w << " cycle " << c;
      EXPECT_NEAR(a.cycle[c].min_rad[ax], b.cycle[c].min_rad[ax], tol) << w << " cycle " << c;
    }
  }
  EXPECT_NEAR(a.yaw_line.slope, b.yaw_line.slope, tol) << w;
  ASSERT_EQ(a.grid.n, b.grid.n) << w;
  double worst = 0, worst_gyro = 0;
  for (std::size_t i = 0; i < a.grid.n; ++i) {
    for (int ax = 0; ax < 3; ++ax)
      worst = std::max(worst, std::abs(a.zeroed_rad[ax][i] - b.zeroed_rad[ax][i]));
    worst_gyro = std::max(worst_gyro, std::abs(a.gyro_norm_rad_s[i] - b.gyro_norm_rad_s[i]));
  }
  EXPECT_LT(worst, tol) << w;
  EXPECT_LT(worst_gyro, tol) << w;
}

TEST(ImuFormats, QuaternionConversionIsTheInverseOfTheDocumentedRpy) {
  // RpyFromQuaternion(q of Rz Ry Rx) = (roll, pitch, yaw), also for -q and a scaled q, and q's
  // matrix is util::RotationFromRpy.
  for (double r : {-170.0, -30.0, 0.0, 12.5, 179.0})
    for (double p : {-80.0, -5.0, 0.0, 33.0, 89.0})
      for (double y : {-179.5, -90.0, 0.0, 45.0, 120.0}) {
        const Eigen::Vector3d rpy = Eigen::Vector3d(r, p, y) * util::kRadPerDeg;
        const Eigen::Quaterniond q = QuatOf(rpy(0), rpy(1), rpy(2));
        EXPECT_LT((q.toRotationMatrix() - util::RotationFromRpy<double>(rpy)).norm(), 1e-14);
        for (double s : {1.0, -1.0, 3.0}) {
          const std::array<double, 3> got =
              RpyFromQuaternion(s * q.w(), s * q.x(), s * q.y(), s * q.z());
          for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(got[k], rpy(k), 1e-12) << r << " " << p << " " << y << " s=" << s;
        }
      }
  // A pure 30 deg turn about x is roll 30 whichever way the quaternion is written.
  const double h = 15 * util::kRadPerDeg;
  EXPECT_NEAR(RpyFromQuaternion(std::cos(h), std::sin(h), 0, 0)[0] / util::kRadPerDeg, 30, 1e-12);
  EXPECT_NEAR(RpyFromQuaternion(std::cos(h), 0, std::sin(h), 0)[1] / util::kRadPerDeg, 30, 1e-12);
  EXPECT_NEAR(RpyFromQuaternion(std::cos(h), 0, 0, std::sin(h))[2] / util::kRadPerDeg, 30, 1e-12);
}

TEST(ImuFormats, EveryFormatOfTheRealLogsGivesTheWitMotionResults) {
  cli_test::ScratchDir dir("imu_formats_lib");
  for (int k = 0; k < 2; ++k) {
    ImuLogInfo wit_info;
    const AttitudeSummary wit =
        AnalyseAttitudeFile(SamplePath(kLogs[k]), AttitudeOptions{}, &wit_info).value();
    for (Variant v : kVariants) {
      const fs::path p = dir.path() / Name(v) / kLogs[k];
      WriteFile(p, Write(RealLog(k), v));
      const std::string what = std::string(Name(v)) + "/" + kLogs[k];
      ImuLogInfo info;
      auto got = AnalyseAttitudeFile(p.string(), AttitudeOptions{}, &info, ReadOptionsFor(v));
      ASSERT_TRUE(got.ok()) << what << ": " << got.status().message();
      ExpectSameSummary(*got, wit, what);
      EXPECT_EQ(info.samples, RealLog(k).time_s.size()) << what;
      EXPECT_FALSE(info.gyro_from_angles) << what;
      const bool quat = v == Variant::kQuatWxyzNamed || v == Variant::kQuatXyzwNumbered ||
                        v == Variant::kWitMotionQuat;
      EXPECT_EQ(info.attitude, quat                        ? ImuAttitude::kQuaternion
                               : v == Variant::kGenericRad ? ImuAttitude::kEulerRad
                                                           : ImuAttitude::kEulerDeg)
          << what;
      if (quat) {
        EXPECT_EQ(info.quat_order,
                  v == Variant::kQuatXyzwNumbered ? QuatOrder::kXyzw : QuatOrder::kWxyz);
      }
      EXPECT_EQ(info.layout, v == Variant::kWitMotionQuat ? ImuLayout::kWitMotionChinese
                             : quat                       ? ImuLayout::kPlainQuaternion
                                                          : ImuLayout::kPlainAngles)
          << what;
      // ReadImuLog (calibrate-walk's reader) reads the same samples.
      const ImuLog log = ReadImuLog(p.string(), ReadOptionsFor(v)).value();
      ASSERT_EQ(log.time_s.size(), RealLog(k).time_s.size()) << what;
      double worst = 0;
      for (std::size_t i = 0; i < log.time_s.size(); ++i)
        for (int ax = 0; ax < 3; ++ax)
          worst = std::max(worst, std::abs(log.angle_rad[ax][i] - RealLog(k).angle_rad[ax][i]));
      EXPECT_LT(worst / util::kRadPerDeg, kTolDeg) << what;
    }
  }
}

TEST(ImuFormats, GenericCsvWithoutGyroDifferentiatesTheConvertedAngles) {
  // The same angles as Euler degrees or as a quaternion: the same differentiated rates.
  std::string euler = "time_s,roll_deg,pitch_deg,yaw_deg\n", quat = "time_s,qx,qy,qz,qw\n";
  for (int i = 0; i < 5; ++i) {
    const double t = 0.1 * i, r = 2.0 * i, p = -1.0 * i, y = 170.0 + 5.0 * i;  // yaw wraps
    euler += Num(t) + "," + Num(r) + "," + Num(p) + "," + Num(y) + "\n";
    const Eigen::Quaterniond q =
        QuatOf(r * util::kRadPerDeg, p * util::kRadPerDeg, y * util::kRadPerDeg);
    quat +=
        Num(t) + "," + Num(q.x()) + "," + Num(q.y()) + "," + Num(q.z()) + "," + Num(q.w()) + "\n";
  }
  auto a = ParseImuLogText(euler, "euler.csv");
  auto b = ParseImuLogText(quat, "quat.csv");
  ASSERT_TRUE(a.ok()) << a.status().message();
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->layout, ImuLayout::kPlainQuaternion);
  EXPECT_TRUE(b->gyro_from_angles);
  for (std::size_t i = 0; i < 5; ++i)
    for (int ax = 0; ax < 3; ++ax) {
      EXPECT_NEAR(b->angle_rad[ax][i], a->angle_rad[ax][i], 1e-12) << i << " " << ax;
      EXPECT_NEAR(b->gyro_rad_s[ax][i], a->gyro_rad_s[ax][i], 1e-10) << i << " " << ax;
    }
  EXPECT_NEAR(b->angle_rad[2][4] / util::kRadPerDeg, 190.0, 1e-9);  // unwrapped past 180
}

// The status message of reading `text` (with `o`), "" when it reads.
std::string ErrorOf(const std::string& text, const ImuReadOptions& o = {}) {
  auto log = ParseImuLogText(text, "log.csv", o);
  return log.ok() ? std::string() : log.status().message();
}

#define EXPECT_HAS(haystack, needle) \
  EXPECT_NE((haystack).find(needle), std::string::npos) << (haystack)

TEST(ImuFormats, BadQuaternionRowsNameTheFileAndLine) {
  const std::string head = "time_s,qw,qx,qy,qz\n0,1,0,0,0\n";
  const std::string zero = ErrorOf(head + "0.1,0,0,0,0\n0.2,1,0,0,0\n");
  EXPECT_HAS(zero,
             "log.csv:3: quaternion (w, x, y, z) = (0, 0, 0, 0) is zero; expected a "
             "rotation (a finite quaternion of norm > 1e-9)");
  EXPECT_HAS(ErrorOf(head + "0.1,1e-10,0,0,0\n"), "log.csv:3: quaternion");
  EXPECT_HAS(ErrorOf(head + "0.1,inf,0,0,0\n"),
             "log.csv:3: quaternion (w, x, y, z) = (inf, 0, 0, 0) is not finite");
  EXPECT_HAS(ErrorOf(head + "0.1,NaN,0,0,0\n"),
             "log.csv:3: column 'qw': expected a number, got "
             "'NaN'");
  EXPECT_HAS(ErrorOf(head + "0.1,1,0,0\n"), "log.csv:3: column 'qz' missing");
  // The same in a WitMotion export.
  EXPECT_HAS(ErrorOf("时间,角速度X(°/s),角速度Y(°/s),角速度Z(°/s),四元数0(),四元数1(),四元数2(),"
                     "四元数3()\n 10:00:00.000,0,0,0,1,0,0,0\n 10:00:00.010,0,0,0,0,0,0,0\n"),
             "log.csv:3: quaternion (w, x, y, z) = (0, 0, 0, 0) is zero");
}

TEST(ImuFormats, BadHeadersSayWhatIsMissingAndListTheLayouts) {
  const std::string missing = ErrorOf("time_s,qw,qx,qy\n0,1,0,0\n");
  EXPECT_HAS(missing,
             "log.csv: unknown IMU log layout; quaternion columns incomplete (no qz); "
             "expected one of:");
  EXPECT_HAS(missing, "time_s, roll_deg, pitch_deg, yaw_deg");
  EXPECT_HAS(missing, "qw, qx, qy, qz");
  EXPECT_HAS(missing, "(found: time_s, qw, qx, qy)");
  EXPECT_HAS(ErrorOf("time_s,roll_rad,pitch_rad\n0,0,0\n"),
             "angle columns incomplete (no yaw_rad)");
  EXPECT_HAS(ErrorOf("t,a,b\n0,1,2\n"), "(found: t, a, b)");
  // Numbered columns need the order, unless they are WitMotion's.
  EXPECT_HAS(ErrorOf("time_s,q0,q1,q2,q3\n0,1,0,0,0\n0.1,1,0,0,0\n"),
             "log.csv: the quaternion columns q0, q1, q2, q3 do not say which is the scalar "
             "part; give the order wxyz or xyzw (--quat-order)");
  ImuReadOptions wxyz;
  wxyz.quat_order = QuatOrder::kWxyz;
  EXPECT_EQ(ErrorOf("time_s,q0,q1,q2,q3\n0,1,0,0,0\n0.1,1,0,0,0\n", wxyz), "");
  // A given order must agree with named columns.
  EXPECT_HAS(ErrorOf("time_s,qx,qy,qz,qw\n0,0,0,0,1\n0.1,0,0,0,1\n", wxyz),
             "log.csv: the quaternion order wxyz was given (--quat-order) but the header names "
             "the columns qx, qy, qz, qw (xyzw)");
  EXPECT_HAS(ErrorOf("time_s,roll_deg,pitch_deg,yaw_deg,gyro_x_deg_s\n0,0,0,0,0\n"),
             "log.csv: gyro columns incomplete: missing gyro_y_deg_s, gyro_z_deg_s");
}

// ------------------------------------------------------------ the CLI on every format

std::string ReadText(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Every number of `ref` equals `got`'s within kTolDeg (the JSON holds full doubles); strings
// and booleans equal; keys in `skip` (the input path, the log's own description, the run's
// provenance) not compared.
void ExpectSameJson(const json& got, const json& ref, const std::string& where) {
  static const std::vector<std::string> skip = {"path", "log", "out", "provenance"};
  if (ref.is_object()) {
    ASSERT_TRUE(got.is_object()) << where;
    for (auto it = ref.begin(); it != ref.end(); ++it) {
      if (std::find(skip.begin(), skip.end(), it.key()) != skip.end()) continue;
      ASSERT_TRUE(got.contains(it.key())) << where << "." << it.key();
      ExpectSameJson(got[it.key()], it.value(), where + "." + it.key());
    }
  } else if (ref.is_array()) {
    ASSERT_TRUE(got.is_array()) << where;
    ASSERT_EQ(got.size(), ref.size()) << where;
    for (std::size_t i = 0; i < ref.size(); ++i)
      ExpectSameJson(got[i], ref[i], where + "[" + std::to_string(i) + "]");
  } else if (ref.is_number()) {
    ASSERT_TRUE(got.is_number()) << where;
    EXPECT_NEAR(got.get<double>(), ref.get<double>(), kTolDeg) << where;
  } else {
    EXPECT_EQ(got, ref) << where;
  }
}

// attitude_series.csv row by row: same text, or (a number rounded the other way at its 7th
// significant digit) within one unit of that digit.
void ExpectSameSeries(const std::string& got, const std::string& ref, const std::string& what) {
  std::istringstream g(got), r(ref);
  std::string lg, lr;
  std::size_t line = 0, differing = 0;
  while (std::getline(r, lr)) {
    ++line;
    ASSERT_TRUE(std::getline(g, lg)) << what << ": ends at line " << line;
    if (lg == lr) continue;
    ++differing;
    std::istringstream cg(lg), cr(lr);
    std::string a, b;
    while (std::getline(cr, b, ',')) {
      ASSERT_TRUE(std::getline(cg, a, ',')) << what << ":" << line;
      if (a == b) continue;
      const double x = std::stod(a), y = std::stod(b);
      EXPECT_LE(std::abs(x - y), 1.01e-6 * std::max(1.0, std::abs(y)))
          << what << ":" << line << ": " << lg << " vs " << lr;
    }
  }
  EXPECT_FALSE(std::getline(g, lg)) << what << ": more lines than the WitMotion run's";
  EXPECT_LT(differing, line / 1000 + 1) << what;  // rounding ties are rare
}

TEST(ImuFormats, AnalyseAttitudeGivesTheSameOutputsForEveryFormat) {
  cli_test::ScratchDir dir("imu_formats_cli");
  const auto run = [&](const std::string& fgc, const std::string& no, const std::string& out,
                       const std::string& extra) {
    const cli_test::CliResult c = cli_test::Run("analyse attitude --fgc '" + fgc + "' --no-fgc '" +
                                                no + "' --out '" + out + "' --no-plot" + extra);
    EXPECT_EQ(c.code, 0) << c.all();
  };
  const fs::path ref = dir.path() / "out_witmotion";
  run(SamplePath(kLogs[0]), SamplePath(kLogs[1]), ref.string(), "");
  std::ifstream rf(ref / "attitude.json");
  const json ref_json = json::parse(rf);
  const std::string ref_series = ReadText(ref / "attitude_series.csv");
  const std::string ref_cycles = ReadText(ref / "attitude_cycles.csv");
  ASSERT_FALSE(ref_series.empty());
  for (Variant v : kVariants) {
    const fs::path in = dir.path() / Name(v), out = dir.path() / ("out_" + std::string(Name(v)));
    for (int k = 0; k < 2; ++k) WriteFile(in / kLogs[k], Write(RealLog(k), v));
    run((in / kLogs[0]).string(), (in / kLogs[1]).string(), out.string(),
        v == Variant::kQuatXyzwNumbered ? " --quat-order xyzw" : "");
    std::ifstream f(out / "attitude.json");
    ASSERT_TRUE(f) << Name(v);
    const json got = json::parse(f);
    ExpectSameJson(got, ref_json, Name(v));
    const json& log = got["files"][kLogs[0]]["log"];
    const bool quat = v == Variant::kQuatWxyzNamed || v == Variant::kQuatXyzwNumbered ||
                      v == Variant::kWitMotionQuat;
    EXPECT_EQ(log["attitude"], quat                        ? "quaternion"
                               : v == Variant::kGenericRad ? "euler_rad"
                                                           : "euler_deg")
        << Name(v);
    if (quat) {
      EXPECT_EQ(log["quat_order"], v == Variant::kQuatXyzwNumbered ? "xyzw" : "wxyz");
    }
    ExpectSameSeries(ReadText(out / "attitude_series.csv"), ref_series, Name(v));
    ExpectSameSeries(ReadText(out / "attitude_cycles.csv"), ref_cycles, Name(v));
  }
  EXPECT_EQ(ref_json["files"][kLogs[0]]["log"]["attitude"], "euler_deg");
}

TEST(ImuFormats, CliErrorsForBadQuaternionInput) {
  cli_test::ScratchDir dir("imu_formats_err");
  const fs::path zero = dir.path() / "zero.csv", numbered = dir.path() / "numbered.csv";
  WriteFile(zero, "time_s,qw,qx,qy,qz\n0,1,0,0,0\n0.1,0,0,0,0\n");
  WriteFile(numbered, "time_s,q0,q1,q2,q3\n0,1,0,0,0\n0.1,1,0,0,0\n");
  const std::string out = (dir.path() / "out").string();
  cli_test::CliResult c =
      cli_test::Run("analyse attitude --fgc '" + zero.string() + "' --out '" + out + "'");
  EXPECT_EQ(c.code, 1) << c.all();
  EXPECT_HAS(c.err, "zero.csv:3: quaternion (w, x, y, z) = (0, 0, 0, 0) is zero");
  EXPECT_FALSE(fs::exists(dir.path() / "out" / "attitude.json"));
  c = cli_test::Run("analyse attitude --fgc '" + numbered.string() + "' --out '" + out + "'");
  EXPECT_EQ(c.code, 1) << c.all();
  EXPECT_HAS(c.err, "give the order wxyz or xyzw (--quat-order)");
  c = cli_test::Run("analyse attitude --fgc '" + numbered.string() + "' --out '" + out +
                    "' --quat-order wzyx");
  EXPECT_EQ(c.code, 2) << c.all();
  EXPECT_HAS(c.err, "--quat-order: expected wxyz or xyzw, got 'wzyx'");
}

}  // namespace
}  // namespace fgc::analysis
