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

std::string CompensationTableCHeader(const CompensationTable& table) {
  std::ostringstream os;
  const int n = static_cast<int>(table.leg_names.size());
  const int m = table.num_joints;
  const int k = static_cast<int>(table.samples.size());
  auto f = [](double v) {
    std::ostringstream s;
    s << std::setprecision(9) << static_cast<float>(v) << "f";
    std::string str = s.str();
    if (str.find_first_of(".e") == std::string::npos) str.insert(str.size() - 1, ".0");
    return str;
  };
  os << "/* FGC compensation table (generated by `fgc compensate`). Robot "
     << CComment(table.robot_name) << ", gait " << ToString(table.gait) << ", period "
     << table.period_s << " s, " << (table.fgc_enabled ? "FGC on" : "No FGC (all offsets zero)")
     << ".\n"
     << " * Units: seconds, radians. Joint order per leg: q1..q" << m
     << " as in the robot file; leg order: see fgc_leg_names.\n"
     << " * Zero-order-hold lookup: with tau = fmod(t, FGC_PERIOD_S), take the largest k with\n"
     << " * fgc_t_s[k] <= tau (k = FGC_NUM_SAMPLES - 1 when tau < fgc_t_s[0]) and add\n"
     << " * fgc_dq_rad[k][leg][joint] to the rigid-IK joint command of the gait generator.\n"
     << " * Swing legs have dq = 0. fgc_stance[k][leg] = 1 if the leg is in stance. */\n"
     << "#ifndef FGC_COMPENSATION_TABLE_H_\n#define FGC_COMPENSATION_TABLE_H_\n\n"
     << "#define FGC_NUM_SAMPLES " << k << "\n#define FGC_NUM_LEGS " << n
     << "\n#define FGC_NUM_JOINTS " << m << "\n#define FGC_PERIOD_S " << f(table.period_s)
     << "\n\n";
  os << "static const char* const fgc_leg_names[FGC_NUM_LEGS] = {";
  for (int i = 0; i < n; ++i) os << (i ? ", " : "") << CString(table.leg_names[i]);
  os << "};\n\nstatic const float fgc_t_s[FGC_NUM_SAMPLES] = {";
  for (int s = 0; s < k; ++s) os << (s ? ", " : "") << f(table.samples[s].t_s);
  os << "};\n\nstatic const unsigned char fgc_stance[FGC_NUM_SAMPLES][FGC_NUM_LEGS] = {\n";
  for (int s = 0; s < k; ++s) {
    os << "  {";
    for (int i = 0; i < n; ++i) os << (i ? ", " : "") << (table.samples[s].legs[i].stance ? 1 : 0);
    os << "}" << (s + 1 < k ? "," : "") << "\n";
  }
  os << "};\n\nstatic const float fgc_dq_rad[FGC_NUM_SAMPLES][FGC_NUM_LEGS][FGC_NUM_JOINTS] = {\n";
  for (int s = 0; s < k; ++s) {
    os << "  { /* t = " << table.samples[s].t_s << " s */\n";
    for (int i = 0; i < n; ++i) {
      os << "    {";
      for (int j = 0; j < m; ++j) os << (j ? ", " : "") << f(table.samples[s].legs[i].dq_rad(j));
      os << "}" << (i + 1 < n ? "," : "") << " /* " << CComment(table.leg_names[i]) << " */\n";
    }
    os << "  }" << (s + 1 < k ? "," : "") << "\n";
  }
  os << "};\n\n#endif /* FGC_COMPENSATION_TABLE_H_ */\n";
  return os.str();
}

}  // namespace fgc
