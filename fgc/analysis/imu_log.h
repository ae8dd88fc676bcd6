#pragma once
// Reading IMU attitude logs: the WitMotion PC software's CSV (Chinese or English
// header, UTF-8 BOM, time of day, trailing empty fields) and a plain CSV
// `time_s, roll_deg, pitch_deg, yaw_deg`. Values are converted to SI (s, rad, rad/s).

#include <array>
#include <string>
#include <vector>

#include "model/util/csv.h"
#include "model/util/status.h"

namespace fgc::analysis {

enum class ImuLayout {
  kWitMotionChinese,  // 时间, 角速度X(°/s) ..., 角度X(°) ...
  kWitMotionEnglish,  // Time, Angular velocity X(°/s) ..., Angle X(°) ... (also AsX/AngleX)
  kPlainAngles,       // time_s, roll_deg, pitch_deg, yaw_deg; gyro from differentiating angles
};
const char* ToString(ImuLayout layout);

struct ImuLog {
  std::string source;  // file name, for messages
  ImuLayout layout = ImuLayout::kWitMotionChinese;
  // Strictly increasing. WitMotion: seconds since the first sample (time of day,
  // midnight wrap handled); plain CSV: the file's time_s.
  std::vector<double> time_s;
  std::array<std::vector<double>, 3> angle_rad;   // roll (x), pitch (y), yaw (z), unwrapped
  std::array<std::vector<double>, 3> gyro_rad_s;  // body rates x, y, z
  // True for the plain layout: gyro = time derivative of the logged angles (central
  // differences), i.e. Euler-angle rates, close to body rates at small angles.
  bool gyro_from_angles = false;
  int dropped_samples = 0;  // rows whose stamp did not increase (repeated PC time stamps)
  int midnight_wraps = 0;
};

// Reads and detects the layout. The file is read as a stream (util::CsvReader: memory is the
// parsed samples, 7 doubles per row; a progress bar for files over 8 MB) after the up-front
// checks (missing, not a regular file, over 2 GiB: util::CheckInputFile). Unknown layout ->
// InvalidArgument listing the columns found; the first malformed or truncated row -> error
// naming file:line and the column, at once. A last line cut without a line end (fewer fields
// than the header) is an error, not a sample.
util::Expected<ImuLog> ReadImuLog(const std::string& path);
// The same from an open reader (its header read), and from text (`source` names it in messages).
util::Expected<ImuLog> ParseImuLog(util::CsvReader& reader);
util::Expected<ImuLog> ParseImuLogText(const std::string& text, const std::string& source);

// "HH:MM:SS.mmm" (optionally preceded by a date and a space) -> seconds since
// midnight; false if malformed.
bool ParseTimeOfDay(const std::string& cell, double* seconds);

namespace detail {
// Header cell -> matching key: lower-case ASCII, spaces/underscores removed, the
// unit in parentheses dropped ("Angular velocity X(°/s)" -> "angularvelocityx").
std::string NormalizeHeader(const std::string& h);
}  // namespace detail

}  // namespace fgc::analysis
