#include "fgc/compensation_table.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fgc/model/leg_kinematics.h"
#include "fgc/util/csv.h"
#include "fgc/util/json_text.h"
#include "fgc/util/options_check.h"
#include "fgc/util/progress.h"

namespace fgc {

int CompensationTable::SampleAt(double t_s) const {
  double t = std::fmod(t_s, period_s);
  if (t < 0) t += period_s;
  int k = static_cast<int>(samples.size()) - 1;  // before the first sample: wrap to the last
  for (int i = 0; i < static_cast<int>(samples.size()); ++i) {
    if (samples[i].t_s <= t + 1e-12) k = i;
  }
  return k;
}

util::Status CompensationTableOptions::Validate() const {
  return util::OptionsCheck()
      .Nested("compensator", compensator.Validate())
      .AtLeast("samples_per_phase", samples_per_phase, 1)
      .Positive("tick_s", tick_s, "s");
}

util::Expected<CompensationTable> BuildCompensationTable(const model::RobotModel& robot,
                                                         const Gait& gait,
                                                         const CompensationTableOptions& options) {
  FGC_RETURN_IF_ERROR(options.Validate());
  if (gait.num_legs() != robot.num_legs())
    return util::InvalidArgument("gait and robot have different numbers of legs");
  CompensationTable table;
  table.robot_name = robot.name;
  for (const auto& leg : robot.legs) {
    table.leg_names.push_back(leg.name);
    if (table.num_joints == 0) table.num_joints = leg.num_joints();
    if (leg.num_joints() != table.num_joints)
      return util::InvalidArgument("compensation tables need the same joint count on every leg");
  }
  table.gait = gait.options().type;
  table.period_s = gait.period_s();
  table.duty_factor = gait.duty_factor();
  table.body_velocity_mps = gait.body_velocity_mps();
  table.stroke_m = gait.stroke_m();
  table.step_height_m = gait.options().step_height_m;
  table.swing_duration_s = gait.SwingDuration();
  for (int i = 0; i < gait.num_legs(); ++i) table.swing_start_s.push_back(gait.SwingStart(i));
  table.num_phases = static_cast<int>(gait.phases().size());
  table.samples_per_phase = options.online ? 0 : options.samples_per_phase;
  table.tick_s = options.online ? options.tick_s : 0.0;
  table.fgc_enabled = options.compensator.enabled;
  table.online = options.online;

  std::vector<double> times;
  if (options.online) {
    const int ticks = static_cast<int>(std::lround(gait.period_s() / options.tick_s));
    for (int k = 0; k < ticks; ++k) times.push_back(k * options.tick_s);
  } else {
    times = gait.SamplingInstants(options.samples_per_phase);
  }
  OnlineCompensator comp(robot, options.compensator);
  LegVectors feet = ZeroLegVectors();
  util::Progress progress("compensation", times.size(), "samples");
  if (!options.progress) progress.set_enabled(false);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double t = times[k];
    TableSample s;
    s.t_s = t;
    s.phase = gait.PhaseIndex(t);
    s.stance = gait.Stance(t);
    gait.Feet(t, &feet);
    CompensatorSummary sum = comp.Update(s.stance, feet);
    if (!sum.converged) {
      std::ostringstream os;
      os << "sample " << k << " (t = " << t << " s, stance " << s.stance.ToString(table.leg_names)
         << "): " << sum.status.message();
      return util::Status(sum.status.code(), os.str());
    }
    s.balanced = sum.balanced;
    if (!sum.balanced) {
      std::ostringstream os;
      os << "t = " << t << " s: " << sum.forces.status.message();
      table.warnings.push_back(os.str());
    }
    for (int i = 0; i < robot.num_legs(); ++i) {
      const LegCommand& c = comp.command(i);
      TableLegEntry e;
      e.stance = c.stance;
      e.dq_rad = c.dq_rad;
      e.q_rigid_rad = c.q_rigid_rad;
      e.q_cmd_rad = c.q_cmd_rad;
      e.force_N = c.force_N;
      e.foot_rigid_m = c.body_p_target_m;
      e.foot_cmd_m = model::BodyFootPosition<double>(robot.legs[i], robot.bending,
                                                     e.q_cmd_rad.data(), nullptr);
      s.legs.push_back(e);
    }
    table.samples.push_back(std::move(s));
    progress.Update(k + 1);
  }
  progress.Finish();
  return table;
}

namespace {
std::string F(double v) { return util::FormatDouble(v, 12); }

// Names come from the robot file (the loader allows only letters, digits, '_' and '-'), but a
// RobotModel built in code skips the loader: the header must stay one harmless C text whatever
// the names hold.
// A C string literal: printable ASCII except \ " ? as is, everything else as a 3-digit octal
// escape (octal, not \x: a hex escape would swallow the hex digits after it; '?' escaped
// against trigraphs).
std::string CString(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\' || c == '"' || c == '?') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\%03o", c);
      out += buf;
    }
  }
  return out + "\"";
}

// Text for inside a /* */ comment: letters, digits, blanks and -_.,:+=() kept, any other byte
// '_' (so no "*/" can end the comment early and no line break or control byte gets in).
std::string CComment(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    const bool keep = (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') ||
                      std::strchr(" -_.,:+=()", c) != nullptr;
    out += keep && c != 0 ? static_cast<char>(c) : '_';
  }
  return out;
}
}  // namespace

std::string CompensationTableCsv(const CompensationTable& table) {
  std::ostringstream os;
  const int m = table.num_joints;
  os << "sample,t_s,phase,leg,stance";
  for (const char* base : {"dq", "q_rigid", "q_cmd"})
    for (int j = 1; j <= m; ++j) os << "," << base << j << "_rad";
  os << ",fx_N,fy_N,fz_N";
  for (const char* base : {"foot_rigid", "foot_cmd"})
    for (const char* ax : {"x", "y", "z"}) os << "," << base << "_" << ax << "_m";
  os << "\n";
  for (std::size_t k = 0; k < table.samples.size(); ++k) {
    const TableSample& s = table.samples[k];
    for (std::size_t i = 0; i < s.legs.size(); ++i) {
      const TableLegEntry& e = s.legs[i];
      os << k << "," << F(s.t_s) << "," << s.phase << "," << util::CsvField(table.leg_names[i])
         << "," << (e.stance ? 1 : 0);
      for (const Eigen::VectorXd* v : {&e.dq_rad, &e.q_rigid_rad, &e.q_cmd_rad})
        for (int j = 0; j < m; ++j) os << "," << F((*v)(j));
      for (int a = 0; a < 3; ++a) os << "," << F(e.force_N(a));
      for (int a = 0; a < 3; ++a) os << "," << F(e.foot_rigid_m(a));
      for (int a = 0; a < 3; ++a) os << "," << F(e.foot_cmd_m(a));
      os << "\n";
    }
  }
  return os.str();
}

std::string CompensationTableJson(const CompensationTable& table) {
  using nlohmann::json;
  json j;
  j["robot"] = table.robot_name;
  j["gait"] = ToString(table.gait);
  j["period_s"] = table.period_s;
  j["fgc"] = table.fgc_enabled;
  j["online"] = table.online;
  j["legs"] = table.leg_names;
  j["joints_per_leg"] = table.num_joints;
  j["hold"] = "zero-order hold: sample k applies from t_s[k] until the next sample (periodic)";
  json samples = json::array();
  for (const TableSample& s : table.samples) {
    json js;
    js["t_s"] = s.t_s;
    js["phase"] = s.phase;
    json legs = json::object();
    for (std::size_t i = 0; i < s.legs.size(); ++i) {
      const TableLegEntry& e = s.legs[i];
      auto vec = [](const auto& v) {
        std::vector<double> out(v.data(), v.data() + v.size());
        return out;
      };
      legs[table.leg_names[i]] = {{"stance", e.stance},
                                  {"dq_rad", vec(e.dq_rad)},
                                  {"q_rigid_rad", vec(e.q_rigid_rad)},
                                  {"q_cmd_rad", vec(e.q_cmd_rad)},
                                  {"force_N", vec(e.force_N)},
                                  {"foot_rigid_m", vec(e.foot_rigid_m)},
                                  {"foot_cmd_m", vec(e.foot_cmd_m)}};
    }
    js["legs"] = legs;
    samples.push_back(js);
  }
  j["samples"] = samples;
  return util::JsonText(j);
}

namespace {
// A float literal that reads back as the same float: 9 significant digits and a decimal point.
std::string FloatLiteral(double v) {
  std::ostringstream s;
  s << std::setprecision(9) << static_cast<float>(v);
  std::string str = s.str();
  if (str.find_first_of(".en") == std::string::npos) str += ".0";
  return str + "f";
}

// An initialiser-list macro body: {a, b, c}.
template <typename T, typename Fn>
std::string ListLiteral(const std::vector<T>& values, Fn format) {
  std::string out = "{";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + format(values[i]);
  return out + "}";
}

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// The header's opening comment: what the numbers are and how to read them, flash included.
void WriteHeaderComment(const CompensationTable& table, const CHeaderOptions& o,
                        const std::string& array, std::ostream& os) {
  const int m = table.num_joints;
  const char* unit = o.degrees ? "degrees" : "radians";
  os << "/* FGC compensation table (generated by `fgc compensate`). Robot "
     << CComment(table.robot_name) << ", gait " << ToString(table.gait) << ", period "
     << table.period_s << " s, " << (table.fgc_enabled ? "FGC on" : "No FGC (all offsets zero)")
     << ".\n"
     << " * Units: seconds, " << unit << (o.int16 ? " (int16 fixed point, see below)" : "")
     << ". Joint order per leg: q1..q" << m
     << " as in the robot file; leg order: see fgc_leg_names.\n"
     << " * Zero-order-hold lookup: with tau = fmod(t, FGC_PERIOD_S), take the largest k with\n"
     << " * fgc_t_s[k] <= tau (k = FGC_NUM_SAMPLES - 1 when tau < fgc_t_s[0]) and add\n"
     << " * " << array << "[k][leg][joint] to the rigid-IK joint command of the gait generator;\n"
     << " * fgc_offsets_at(t_s, out) below does exactly this (out[leg * FGC_NUM_JOINTS + joint],\n"
     << " * returns k; any t, also t < 0; C99 or C++, uses fmod: link with -lm in C).\n"
     << " * Swing legs have dq = 0. fgc_stance[k][leg] = 1 if the leg is in stance.\n";
  if (o.int16)
    os << " * Fixed point: offset_" << (o.degrees ? "deg" : "rad")
       << " = value * FGC_OFFSET_SCALE (" << (o.degrees ? kInt16ScaleDeg : kInt16ScaleRad) << " "
       << (o.degrees ? "deg" : "rad")
       << " per count, rounded to nearest: error <= FGC_OFFSET_SCALE / 2).\n";
  os << " * Flash instead of RAM (AVR), before including this header:\n"
     << " *   #include <avr/pgmspace.h>\n"
     << " *   #define FGC_TABLE_ATTR PROGMEM\n"
     << " *   #define FGC_READ_TIME(p) pgm_read_float(p)\n"
     << " *   #define FGC_READ_STANCE(p) pgm_read_byte(p)\n"
     << " *   #define FGC_READ_OFFSET(p) "
     << (o.int16 ? "((int16_t)pgm_read_word(p))" : "pgm_read_float(p)") << "\n"
     << " * and read the arrays yourself only through these (e.g. FGC_READ_TIME(&fgc_t_s[k])). "
        "*/\n";
}
}  // namespace

util::Expected<std::string> CompensationTableCHeader(const CompensationTable& table,
                                                     const CHeaderOptions& o) {
  std::ostringstream os;
  const int n = static_cast<int>(table.leg_names.size());
  const int m = table.num_joints;
  const int k = static_cast<int>(table.samples.size());
  const std::string array = o.degrees ? "fgc_dq_deg" : "fgc_dq_rad";
  const double to_unit = o.degrees ? kRadToDeg : 1.0;
  const double scale = o.degrees ? kInt16ScaleDeg : kInt16ScaleRad;
  // The offsets as C literals, checked before anything is written.
  std::vector<std::string> dq(static_cast<std::size_t>(k) * n * m);
  for (int s = 0; s < k; ++s)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) {
        const double v = table.samples[s].legs[i].dq_rad(j) * to_unit;
        std::string& lit = dq[(static_cast<std::size_t>(s) * n + i) * m + j];
        if (!o.int16) {
          lit = FloatLiteral(v);
          continue;
        }
        const double counts = std::round(v / scale);
        if (!(std::abs(counts) <= 32767))
          return util::InvalidArgument("int16 header: sample " + std::to_string(s) + ", leg " +
                                       table.leg_names[i] + ", joint " + std::to_string(j + 1) +
                                       ": offset " + F(v) + (o.degrees ? " deg" : " rad") +
                                       " does not fit in int16 at " + F(scale) + " per count");
        lit = std::to_string(static_cast<int>(counts));
      }

  WriteHeaderComment(table, o, array, os);
  os << "#ifndef FGC_COMPENSATION_TABLE_H_\n#define FGC_COMPENSATION_TABLE_H_\n\n"
     << "#include <math.h> /* fmod */\n"
     << (o.int16 ? "#include <stdint.h> /* int16_t */\n" : "") << "\n"
     << "/* Storage and access hooks (see above); by default plain const arrays in RAM. */\n"
     << "#ifndef FGC_TABLE_ATTR\n#define FGC_TABLE_ATTR /* nothing */\n#endif\n"
     << "#ifndef FGC_READ_TIME\n#define FGC_READ_TIME(p) (*(p))\n#endif\n"
     << "#ifndef FGC_READ_STANCE\n#define FGC_READ_STANCE(p) (*(p))\n#endif\n"
     << "#ifndef FGC_READ_OFFSET\n#define FGC_READ_OFFSET(p) (*(p))\n#endif\n\n";
  os << "#define FGC_NUM_SAMPLES " << k << "\n#define FGC_NUM_LEGS " << n
     << "\n#define FGC_NUM_JOINTS " << m << "\n#define FGC_PERIOD_S "
     << FloatLiteral(table.period_s) << "\n\n";
  os << "/* Provenance */\n";
  if (!o.tool_version.empty()) os << "#define FGC_TOOL_VERSION " << CString(o.tool_version) << "\n";
  os << "#define FGC_ROBOT_NAME " << CString(table.robot_name) << "\n";
  if (!o.robot_file_sha256.empty())
    os << "#define FGC_ROBOT_FILE_SHA256 " << CString(o.robot_file_sha256)
       << " /* sha256sum of the robot file's bytes */\n";
  os << "#define FGC_ENABLED " << (table.fgc_enabled ? 1 : 0)
     << " /* 0: No FGC, all offsets zero */\n";
  os << "\n/* Gait (SI units; legs by index as in fgc_leg_names) */\n"
     << "#define FGC_GAIT_NAME " << CString(ToString(table.gait)) << "\n"
     << "#define FGC_GAIT_TROT " << (table.gait == GaitType::kTrot ? 1 : 0) << " /* 0: ambling */\n"
     << "#define FGC_DUTY_FACTOR " << FloatLiteral(table.duty_factor) << "\n"
     << "#define FGC_BODY_VELOCITY_MPS " << FloatLiteral(table.body_velocity_mps) << "\n"
     << "#define FGC_STROKE_M " << FloatLiteral(table.stroke_m) << "\n"
     << "#define FGC_STEP_HEIGHT_M " << FloatLiteral(table.step_height_m) << "\n"
     << "#define FGC_SWING_DURATION_S " << FloatLiteral(table.swing_duration_s) << "\n"
     << "#define FGC_SWING_START_S " << ListLiteral(table.swing_start_s, FloatLiteral)
     << " /* per leg: static const float s[] = FGC_SWING_START_S; */\n"
     << "#define FGC_NUM_PHASES " << table.num_phases << "\n"
     << "#define FGC_ONLINE " << (table.online ? 1 : 0)
     << " /* 1: one sample per control tick of an online replay */\n"
     << "#define FGC_SAMPLES_PER_PHASE " << table.samples_per_phase << " /* 0 when online */\n"
     << "#define FGC_TICK_S " << FloatLiteral(table.tick_s) << " /* 0 unless online */\n\n";
  os << "/* Offsets */\n"
     << "#define FGC_OFFSETS_IN_DEGREES " << (o.degrees ? 1 : 0) << "\n"
     << "#define FGC_OFFSETS_INT16 " << (o.int16 ? 1 : 0) << "\n";
  if (o.int16)
    os << "#define FGC_OFFSET_SCALE " << FloatLiteral(scale) << " /* "
       << (o.degrees ? "deg" : "rad") << " per count */\n";
  os << "typedef " << (o.int16 ? "int16_t" : "float") << " fgc_offset_t;\n\n";

  os << "static const char* const fgc_leg_names[FGC_NUM_LEGS] = {";
  for (int i = 0; i < n; ++i) os << (i ? ", " : "") << CString(table.leg_names[i]);
  os << "};\n\nstatic const float fgc_t_s[FGC_NUM_SAMPLES] FGC_TABLE_ATTR = {";
  for (int s = 0; s < k; ++s) os << (s ? ", " : "") << FloatLiteral(table.samples[s].t_s);
  os << "};\n\nstatic const unsigned char fgc_stance[FGC_NUM_SAMPLES][FGC_NUM_LEGS] FGC_TABLE_ATTR "
        "= "
        "{\n";
  for (int s = 0; s < k; ++s) {
    os << "  {";
    for (int i = 0; i < n; ++i) os << (i ? ", " : "") << (table.samples[s].legs[i].stance ? 1 : 0);
    os << "}" << (s + 1 < k ? "," : "") << "\n";
  }
  os << "};\n\nstatic const " << (o.int16 ? "int16_t " : "float ") << array
     << "[FGC_NUM_SAMPLES][FGC_NUM_LEGS][FGC_NUM_JOINTS] FGC_TABLE_ATTR = {\n";
  for (int s = 0; s < k; ++s) {
    os << "  { /* t = " << table.samples[s].t_s << " s */\n";
    for (int i = 0; i < n; ++i) {
      os << "    {";
      for (int j = 0; j < m; ++j)
        os << (j ? ", " : "") << dq[(static_cast<std::size_t>(s) * n + i) * m + j];
      os << "}" << (i + 1 < n ? "," : "") << " /* " << CComment(table.leg_names[i]) << " */\n";
    }
    os << "  }" << (s + 1 < k ? "," : "") << "\n";
  }
  os << "};\n\n"
     << "/* Zero-order hold over the gait period: wraps t_s into [0, FGC_PERIOD_S), finds the\n"
     << " * sample whose interval [fgc_t_s[k], fgc_t_s[k + 1]) holds it (the last sample also "
        "holds\n"
     << " * the time before fgc_t_s[0]), copies its offsets to out[leg * FGC_NUM_JOINTS + joint]\n"
     << " * (FGC_NUM_LEGS * FGC_NUM_JOINTS values) and returns k. */\n"
     << "static inline int fgc_offsets_at(double t_s, fgc_offset_t* out) {\n"
     << "  double tau = fmod(t_s, (double)FGC_PERIOD_S);\n"
     << "  int lo = 0, hi = FGC_NUM_SAMPLES, k, leg, joint;\n"
     << "  if (tau < 0.0) tau += (double)FGC_PERIOD_S;\n"
     << "  while (lo < hi) { /* first sample after tau */\n"
     << "    const int mid = lo + (hi - lo) / 2;\n"
     << "    if ((double)FGC_READ_TIME(&fgc_t_s[mid]) <= tau)\n"
     << "      lo = mid + 1;\n"
     << "    else\n"
     << "      hi = mid;\n"
     << "  }\n"
     << "  k = lo > 0 ? lo - 1 : FGC_NUM_SAMPLES - 1;\n"
     << "  for (leg = 0; leg < FGC_NUM_LEGS; ++leg)\n"
     << "    for (joint = 0; joint < FGC_NUM_JOINTS; ++joint)\n"
     << "      out[leg * FGC_NUM_JOINTS + joint] = FGC_READ_OFFSET(&" << array
     << "[k][leg][joint]);\n"
     << "  return k;\n"
     << "}\n\n"
     << "#endif /* FGC_COMPENSATION_TABLE_H_ */\n";
  return os.str();
}

std::string CompensationTableCHeader(const CompensationTable& table) {
  // Float offsets always fit (only the int16 range can fail): value() is a programmer check.
  return CompensationTableCHeader(table, CHeaderOptions{}).value();
}

}  // namespace fgc
