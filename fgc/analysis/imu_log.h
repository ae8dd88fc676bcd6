#pragma once
// Reading IMU attitude logs: the WitMotion PC software's CSV (Chinese or English
// header, UTF-8 BOM, time of day, trailing empty fields; Euler angles or its quaternion
// columns) and a generic CSV `time_s` + `roll_deg, pitch_deg, yaw_deg` (or `_rad`) or
// `time_s` + quaternion columns, optionally with gyro columns. The layout is detected from
// the header (docs/analysis.md "Input formats" lists the accepted names). Values are
// converted to SI (s, rad, rad/s); quaternions to roll/pitch/yaw of util::RotationFromRpy
// (R = Rz(yaw) Ry(pitch) Rx(roll)), the convention of the WitMotion angles.

#include <array>
#include <string>
#include <vector>

#include "fgc/util/csv.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc::analysis {

enum class ImuLayout {
  kWitMotionChinese,  // 时间, 角速度X(°/s) ..., 角度X(°) ...
  kWitMotionEnglish,  // Time, Angular velocity X(°/s) ..., Angle X(°) ... (also AsX/AngleX)
  kPlainAngles,       // time_s, roll_deg, pitch_deg, yaw_deg (or _rad) [, gyro_x_deg_s, ...]
  kPlainQuaternion,   // time_s, quaternion columns [, gyro_x_deg_s, ...]
};
const char* ToString(ImuLayout layout);

// Where a log's attitude comes from.
enum class ImuAttitude {
  kEulerDeg,    // roll, pitch, yaw in degrees (WitMotion 角度X/Angle X, roll_deg, ...)
  kEulerRad,    // roll_rad, pitch_rad, yaw_rad
  kQuaternion,  // four quaternion columns, converted to roll/pitch/yaw (normalised first)
};
const char* ToString(ImuAttitude attitude);  // "euler_deg", "euler_rad", "quaternion"

// The order of four quaternion columns: the scalar part first (w, x, y, z) or last.
enum class QuatOrder {
  kFromHeader,  // the header says: named components (qw, qx, ...), or the WitMotion export
                // (四元数0()/Quaternions 0() = w, the vendor's Q0 is the scalar part)
  kWxyz,
  kXyzw,
};
const char* ToString(QuatOrder order);                    // "from_header", "wxyz", "xyzw"
bool FromString(const std::string& s, QuatOrder* order);  // "wxyz" | "xyzw"

// How to read a log beyond what its header says.
struct ImuReadOptions {
  // Numbered quaternion columns (q0..q3, quat0..3, quaternion0..3) need it; named ones
  // (qw, qx, ...) must agree with it when given; WitMotion's numbered columns are wxyz
  // unless it says otherwise. Default: from the header.
  QuatOrder quat_order = QuatOrder::kFromHeader;
};

struct ImuLog {
  std::string source;  // file name, for messages
  ImuLayout layout = ImuLayout::kWitMotionChinese;
  ImuAttitude attitude = ImuAttitude::kEulerDeg;
  // Strictly increasing. WitMotion: seconds since the first sample (time of day,
  // midnight wrap handled); plain CSV: the file's time_s.
  std::vector<double> time_s;
  std::array<std::vector<double>, 3> angle_rad;   // roll (x), pitch (y), yaw (z), unwrapped
  std::array<std::vector<double>, 3> gyro_rad_s;  // body rates x, y, z
  // True for a generic CSV without gyro columns: gyro = time derivative of the logged (or
  // converted) angles (central differences), i.e. Euler-angle rates, close to body rates at
  // small angles.
  bool gyro_from_angles = false;
  int dropped_samples = 0;  // rows whose stamp did not increase (repeated PC time stamps)
  int midnight_wraps = 0;
};

// One sample of a log as ImuLog holds it: time (s, the ImuLog time base), unwrapped angles
// (rad) and body rates (rad/s).
struct ImuSample {
  double time_s = 0;
  std::array<double, 3> angle_rad{}, gyro_rad_s{};
};

// Which columns of a log's header hold the time, attitude and rates.
struct ImuColumns {
  ImuLayout layout = ImuLayout::kWitMotionChinese;
  ImuAttitude attitude = ImuAttitude::kEulerDeg;
  int time = -1;
  std::array<int, 3> angle{{-1, -1, -1}}, gyro{{-1, -1, -1}};
  std::array<int, 4> quat{{-1, -1, -1, -1}};    // the columns of w, x, y, z (kQuaternion)
  QuatOrder quat_order = QuatOrder::kWxyz;      // the column order found (kQuaternion)
  double gyro_rad_per_unit = util::kRadPerDeg;  // deg/s columns; 1 for gyro_x_rad_s
  bool time_of_day = true;        // WitMotion: HH:MM:SS.mmm (or seconds); generic: time_s
  bool gyro_from_angles = false;  // generic CSV without gyro columns
};
// The layout of an open reader's header; InvalidArgument listing the accepted layouts and
// the columns found if unknown, naming what is missing if a layout is incomplete.
util::Expected<ImuColumns> FindImuColumns(const util::CsvReader& reader,
                                          const ImuReadOptions& options = {});

// The samples of a log one at a time, as ReadImuLog would store them (same checks, same
// messages, same values), in constant memory: a whole log need not be held to be analysed
// (AttitudeResampler). The plain layout's differentiated gyro needs the next sample, so each
// sample is handed out when the next one has been read.
//   ImuSampleReader r(reader, columns);
//   ImuSample s;
//   while (r.Next(&s)) ...;
//   FGC_RETURN_IF_ERROR(r.status());  // a bad row, or fewer than 2 samples at the end
class ImuSampleReader {
 public:
  ImuSampleReader(util::CsvReader& reader, const ImuColumns& columns);
  bool Next(ImuSample* sample);
  const util::Status& status() const { return status_; }
  const ImuColumns& columns() const { return columns_; }
  std::size_t samples() const { return kept_; }  // kept so far
  int dropped_samples() const { return dropped_; }
  int midnight_wraps() const { return wraps_; }
  const util::CsvReader& reader() const { return reader_; }

 private:
  // The next kept sample (gyro as logged, time not yet shifted); false at the end or on error.
  bool ReadKept(ImuSample* sample);
  util::Status ParseRow(const util::CsvRow& row, double* time_s, std::array<double, 3>* angle_rad,
                        std::array<double, 3>* gyro_rad_s);
  bool Fail(util::Status s);
  util::Status EndChecks() const;

  util::CsvReader& reader_;
  ImuColumns columns_;
  util::CsvRow row_;
  util::Status status_;
  std::size_t rows_ = 0, kept_ = 0;
  int dropped_ = 0, wraps_ = 0;
  double prev_raw_ = 0, offset_ = 0, t0_ = 0;
  bool have_raw_ = false, failed_ = false, done_ = false;
  ImuSample last_;  // the last kept sample (time unshifted): the drop test and the unwrap
  // Plain layout: the samples before and at the one to hand out next.
  ImuSample before_, held_;
  std::size_t held_count_ = 0;
};

// Reads and detects the layout. The file is read as a stream (util::CsvReader: memory is the
// parsed samples, 7 doubles per row; a progress bar for files over 8 MB) after the up-front
// checks (missing, not a regular file, over 2 GiB: util::CheckInputFile). Unknown layout ->
// InvalidArgument listing the columns found; the first malformed or truncated row -> error
// naming file:line and the column, at once. A last line cut without a line end (fewer fields
// than the header) is an error, not a sample.
util::Expected<ImuLog> ReadImuLog(const std::string& path, const ImuReadOptions& options = {});
// The reader ReadImuLog reads with (its checks, header read), for ImuSampleReader.
util::Expected<util::CsvReader> OpenImuLog(const std::string& path);
// The same from an open reader (its header read), and from text (`source` names it in messages).
util::Expected<ImuLog> ParseImuLog(util::CsvReader& reader, const ImuReadOptions& options = {});
util::Expected<ImuLog> ParseImuLogText(const std::string& text, const std::string& source,
                                       const ImuReadOptions& options = {});

// "HH:MM:SS.mmm" (optionally preceded by a date and a space) -> seconds since
// midnight; false if malformed.
bool ParseTimeOfDay(const std::string& cell, double* seconds);

// Roll, pitch, yaw (rad) of the rotation of quaternion (w, x, y, z), which need not be
// normalised: util::RpyFromRotation of its matrix, i.e. R = Rz(yaw) Ry(pitch) Rx(roll), roll and
// yaw in (-pi, pi], pitch in [-pi/2, pi/2]. q and -q give the same angles.
std::array<double, 3> RpyFromQuaternion(double w, double x, double y, double z);

namespace detail {
// Header cell -> matching key: lower-case ASCII, spaces/underscores removed, the
// unit in parentheses dropped ("Angular velocity X(°/s)" -> "angularvelocityx").
std::string NormalizeHeader(const std::string& h);
}  // namespace detail

}  // namespace fgc::analysis
