// Robot description: YAML loading with validation, saving, gravity helper.
// Format: docs/robot-format.md.
#include "fgc/model/robot_model.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "fgc/model/leg_ik.h"
#include "fgc/model/leg_kinematics.h"
#include "fgc/model/robot_yaml_fields.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/input_file.h"
#include "fgc/util/units.h"
#include "fgc/util/yaml_reader.h"

namespace fgc::model {

void AppendTransform(LegModel* leg, const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_rad) {
  GeneralElement g;
  g.xyz_m = xyz_m;
  g.rpy_rad = rpy_rad;
  g.R = util::RotationFromRpy<double>(rpy_rad);
  ChainElement e;
  e.type = ChainElement::Type::kTransform;
  e.general = static_cast<int>(leg->general.size());
  leg->general.push_back(g);
  leg->chain.push_back(e);
}

void AppendAxisJoint(LegModel* leg, int joint, const Eigen::Vector3d& axis) {
  GeneralElement g;
  g.axis = axis;
  ChainElement e;
  e.type = ChainElement::Type::kJoint;
  e.joint = joint;
  e.general = static_cast<int>(leg->general.size());
  leg->general.push_back(g);
  leg->chain.push_back(e);
}

void OrientLinkSlopes(LegModel* leg) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), root = Eigen::Vector3d::Zero();
  auto rot_x = [](double a) {
    return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix();
  };
  auto rot_z = [](double a) {
    return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  };
  for (const ChainElement& e : leg->chain) {
    if (e.type == ChainElement::Type::kLinkDeflection) {
      // Rigid pose: the deflection frame is the current frame.
      const Eigen::Vector3d b = R.transpose() * (p - root);
      Link& link = leg->links[e.link];
      link.slope_sign_x = link.slope_sign_z = 1.0;
      if (std::abs(b.y()) > 0.7 * b.norm() && b.norm() > 0) {
        const double s = b.y() > 0 ? 1.0 : -1.0;
        link.slope_sign_x = -s;
        link.slope_sign_z = s;
      }
      root = p;
      continue;
    }
    if (e.general >= 0) {
      const GeneralElement& g = leg->general[e.general];
      if (e.type == ChainElement::Type::kTransform) {
        p += R * g.xyz_m;
        R = R * g.R;
      } else {  // joint about an axis: identity at q = 0
        root = p;
      }
      continue;
    }
    R = R * rot_x(e.alpha_rad);
    p += R.col(0) * e.a_m;
    R = R * rot_z(e.theta_rad);  // joint angle 0: the beam is fixed in the joint's frame
    p += R.col(2) * e.d_m;
    if (e.type == ChainElement::Type::kJoint) root = p;
  }
}

namespace {

constexpr int kFormatVersion = 1;

using util::NumberSpec;
using util::YamlReader;

// Robot, leg, link and joint names end up in generated C headers, CSV columns and file
// names: 1-32 letters, digits, '_' or '-' (docs/robot-format.md), nothing else.
util::Expected<std::string> Name(const YamlReader& map) {
  FGC_ASSIGN_OR_RETURN(std::string s, map.String("name"));
  if (!IsValidName(s))
    return map["name"].ErrorExpected("a name of 1-" + std::to_string(kMaxNameLength) +
                                     " letters, digits, '_' or '-'");
  return s;
}

util::Expected<Eigen::Vector3d> Vec3(const YamlReader& n) {
  FGC_ASSIGN_OR_RETURN(const std::vector<double> v, n.AsDoubles(3));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

util::Expected<Link> ParseLink(const YamlReader& n) {
  FGC_RETURN_IF_ERROR(n.RequireKeys({"name", "length_m", "k_x_N_per_m", "k_z_N_per_m"}));
  Link l;
  FGC_ASSIGN_OR_RETURN(l.name, Name(n));
  FGC_ASSIGN_OR_RETURN(l.length_m, n.Double("length_m", NumberSpec::Positive()));
  FGC_ASSIGN_OR_RETURN(l.k_x_N_per_m, ReadStiffness(n, "k_x_N_per_m"));
  FGC_ASSIGN_OR_RETURN(l.k_z_N_per_m, ReadStiffness(n, "k_z_N_per_m"));
  return l;
}

util::Expected<Joint> ParseJoint(const YamlReader& n) {
  FGC_RETURN_IF_ERROR(n.RequireKeys({"name", "stiffness_Nm_per_rad", "lower_rad", "upper_rad"}));
  Joint j;
  FGC_ASSIGN_OR_RETURN(j.name, Name(n));
  FGC_ASSIGN_OR_RETURN(j.stiffness_Nm_per_rad, ReadStiffness(n, "stiffness_Nm_per_rad"));
  FGC_ASSIGN_OR_RETURN(j.lower_rad, n.DoubleOr("lower_rad", j.lower_rad));
  FGC_ASSIGN_OR_RETURN(j.upper_rad, n.DoubleOr("upper_rad", j.upper_rad));
  if (!(j.lower_rad < j.upper_rad)) return n.Error("lower_rad must be below upper_rad");
  return j;
}

// A transform or a joint about an axis also fills *general and returns general = 0 (the caller
// appends *general to LegModel::general and sets the index).
util::Expected<ChainElement> ParseElement(const YamlReader& n, int num_joints, int num_links,
                                          GeneralElement* general) {
  FGC_RETURN_IF_ERROR(n.RequireMap());
  ChainElement e;
  FGC_ASSIGN_OR_RETURN(const std::string type, n.String("type"));
  if (type == "deflection") {
    e.type = ChainElement::Type::kLinkDeflection;
    FGC_RETURN_IF_ERROR(n.CheckKeys({"type", "link"}));
    FGC_ASSIGN_OR_RETURN(e.link, n.Int("link", NumberSpec::Index(num_links, "links")));
    return e;
  }
  if (type == "transform") {
    e.type = ChainElement::Type::kTransform;
    FGC_RETURN_IF_ERROR(n.CheckKeys({"type", "xyz_m", "rpy_rad"}));
    if (n.Has("xyz_m")) {
      FGC_ASSIGN_OR_RETURN(general->xyz_m, Vec3(n["xyz_m"]));
    }
    if (n.Has("rpy_rad")) {
      FGC_ASSIGN_OR_RETURN(general->rpy_rad, Vec3(n["rpy_rad"]));
    }
    general->R = util::RotationFromRpy<double>(general->rpy_rad);
    e.general = 0;
    return e;
  }
  if (type != "fixed" && type != "joint")
    return n["type"].ErrorExpected("one of fixed, joint, transform, deflection");
  e.type = type == "fixed" ? ChainElement::Type::kFixed : ChainElement::Type::kJoint;
  if (type == "fixed")
    FGC_RETURN_IF_ERROR(n.CheckKeys({"type", "alpha_rad", "a_m", "theta_rad", "d_m"}));
  else
    FGC_RETURN_IF_ERROR(
        n.CheckKeys({"type", "joint", "axis", "alpha_rad", "a_m", "theta_rad", "d_m"}));
  FGC_ASSIGN_OR_RETURN(e.alpha_rad, n.DoubleOr("alpha_rad", 0.0));
  FGC_ASSIGN_OR_RETURN(e.a_m, n.DoubleOr("a_m", 0.0));
  FGC_ASSIGN_OR_RETURN(e.theta_rad, n.DoubleOr("theta_rad", 0.0));
  FGC_ASSIGN_OR_RETURN(e.d_m, n.DoubleOr("d_m", 0.0));
  if (type == "joint") {
    FGC_ASSIGN_OR_RETURN(e.joint, n.Int("joint", NumberSpec::Index(num_joints, "joints")));
    if (n.Has("axis")) {
      // A joint about its own axis (URDF) has no DH part: put the offset in a transform.
      for (const char* dh : {"alpha_rad", "a_m", "theta_rad", "d_m"})
        if (n.Has(dh))
          return n[dh].Error(std::string("not allowed with 'axis' (a joint about an axis is ") +
                             "Rot(axis, q) only; use a 'transform' element before it)");
      FGC_ASSIGN_OR_RETURN(general->axis, Vec3(n["axis"]));
      if (std::abs(general->axis.norm() - 1.0) > 1e-9)
        return n["axis"].ErrorExpected("a unit vector [x, y, z] (norm 1 within 1e-9)");
      e.general = 0;
    }
  }
  return e;
}

util::Status ParseShoulderRotation(const YamlReader& rn, LegModel* leg) {
  if (!rn.IsSequence() || rn.size() != 3)
    return rn.ErrorExpected("3 rows of 3 numbers (a rotation matrix)");
  for (std::size_t i = 0; i < 3; ++i) {
    FGC_ASSIGN_OR_RETURN(const Eigen::Vector3d row, Vec3(rn[i]));
    leg->body_R_shoulder.row(static_cast<int>(i)) = row.transpose();
  }
  const Eigen::Matrix3d& R = leg->body_R_shoulder;
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-9 || R.determinant() < 0)
    return rn.Error("expected a rotation matrix (orthonormal, determinant +1)");
  return util::Status::Ok();
}

// links, joints, ankle stiffness and nominal angles of one leg.
util::Status ParseLinksAndJoints(const YamlReader& n, LegModel* leg) {
  FGC_ASSIGN_OR_RETURN(const YamlReader links, n.NonEmptyList("links", "links"));
  if (static_cast<int>(links.size()) > kMaxLinks)
    return links.Error("at most " + std::to_string(kMaxLinks) + " links are supported");
  for (std::size_t i = 0; i < links.size(); ++i) {
    FGC_ASSIGN_OR_RETURN(Link link, ParseLink(links[i]));
    leg->links.push_back(std::move(link));
  }

  FGC_ASSIGN_OR_RETURN(const YamlReader joints, n.NonEmptyList("joints", "joints"));
  if (static_cast<int>(joints.size()) > kMaxJoints)
    return joints.Error("at most " + std::to_string(kMaxJoints) + " joints are supported");
  for (std::size_t i = 0; i < joints.size(); ++i) {
    FGC_ASSIGN_OR_RETURN(Joint joint, ParseJoint(joints[i]));
    leg->joints.push_back(std::move(joint));
  }

  if (n.Has("ankle_stiffness_Nm_per_rad")) {
    FGC_ASSIGN_OR_RETURN(const std::vector<double> a,
                         n.Doubles("ankle_stiffness_Nm_per_rad", 3, NumberSpec::NonNegative()));
    leg->ankle_stiffness_Nm_per_rad = Eigen::Vector3d(a[0], a[1], a[2]);
  }

  leg->q_nominal_rad = Eigen::VectorXd::Zero(leg->num_joints());
  if (const YamlReader qn = n["q_nominal_rad"]; qn.IsDefined()) {
    FGC_ASSIGN_OR_RETURN(const std::vector<double> v, qn.AsDoubles(leg->num_joints()));
    for (int i = 0; i < leg->num_joints(); ++i) {
      leg->q_nominal_rad[i] = v[i];
      if (v[i] < leg->joints[i].lower_rad || v[i] > leg->joints[i].upper_rad)
        return qn[i].Error("outside the joint limits of joints[" + std::to_string(i) + "]");
    }
  }
  return util::Status::Ok();
}

// The chain: every joint and every link's deflection exactly once.
util::Status ParseChain(const YamlReader& n, LegModel* leg) {
  FGC_ASSIGN_OR_RETURN(const YamlReader chain, n.NonEmptyList("chain", "chain elements"));
  std::vector<int> joint_uses(leg->num_joints(), 0), link_uses(leg->num_links(), 0);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    GeneralElement general;
    FGC_ASSIGN_OR_RETURN(ChainElement e,
                         ParseElement(chain[i], leg->num_joints(), leg->num_links(), &general));
    if (e.type == ChainElement::Type::kJoint && joint_uses[e.joint]++ > 0)
      return chain[i]["joint"].Error("joint " + std::to_string(e.joint) + " appears twice");
    if (e.type == ChainElement::Type::kLinkDeflection && link_uses[e.link]++ > 0)
      return chain[i]["link"].Error("deflection of link " + std::to_string(e.link) +
                                    " appears twice");
    if (e.general >= 0) {
      e.general = static_cast<int>(leg->general.size());
      leg->general.push_back(general);
    }
    leg->chain.push_back(e);
  }
  for (int j = 0; j < leg->num_joints(); ++j)
    if (!joint_uses[j])
      return chain.Error("joints[" + std::to_string(j) + "] (" + leg->joints[j].name +
                         ") has no 'type: joint' element");
  for (int l = 0; l < leg->num_links(); ++l)
    if (!link_uses[l])
      return chain.Error("links[" + std::to_string(l) + "] (" + leg->links[l].name +
                         ") has no 'type: deflection' element");
  return util::Status::Ok();
}

util::Expected<LegModel> ParseLeg(const YamlReader& n) {
  FGC_RETURN_IF_ERROR(
      n.RequireKeys({"name", "body_p_shoulder_m", "body_R_shoulder", "q_nominal_rad",
                     "closed_form_ik", "links", "joints", "ankle_stiffness_Nm_per_rad", "chain"}));
  LegModel leg;
  FGC_ASSIGN_OR_RETURN(leg.name, Name(n));
  FGC_ASSIGN_OR_RETURN(const YamlReader p, n.Required("body_p_shoulder_m"));
  FGC_ASSIGN_OR_RETURN(leg.body_p_shoulder_m, Vec3(p));
  if (n.Has("body_R_shoulder"))
    FGC_RETURN_IF_ERROR(ParseShoulderRotation(n["body_R_shoulder"], &leg));
  FGC_RETURN_IF_ERROR(ParseLinksAndJoints(n, &leg));
  FGC_RETURN_IF_ERROR(ParseChain(n, &leg));
  OrientLinkSlopes(&leg);
  if (const YamlReader cf = n["closed_form_ik"]; cf.IsDefined())
    FGC_RETURN_IF_ERROR(ReadClosedFormIk(cf, &leg));
  return leg;
}

// format_version, name, mass, gravity, body geometry, bending model.
util::Status ParseBody(const YamlReader& root, RobotModel* robot) {
  FGC_ASSIGN_OR_RETURN(const YamlReader v, root.Required("format_version"));
  FGC_ASSIGN_OR_RETURN(const int version, v.AsInt(NumberSpec::AnyInteger()));
  if (version != kFormatVersion)
    return v.Error("unsupported version " + v.Got() + " (this build reads " +
                   std::to_string(kFormatVersion) + ")");
  FGC_ASSIGN_OR_RETURN(robot->name, Name(root));
  FGC_ASSIGN_OR_RETURN(robot->mass_kg, root.Double("mass_kg", NumberSpec::Positive()));
  if (robot->mass_kg > 1000) return root["mass_kg"].ErrorExpected("a body mass in (0, 1000] kg");
  FGC_ASSIGN_OR_RETURN(robot->gravity_mps2,
                       root.DoubleOr("gravity_mps2", robot->gravity_mps2, NumberSpec::Positive()));
  if (robot->gravity_mps2 > 1000)
    return root["gravity_mps2"].ErrorExpected("a gravity in (0, 1000] m/s^2");
  if (root.Has("body_p_com_m")) {
    FGC_ASSIGN_OR_RETURN(robot->body_p_com_m, Vec3(root["body_p_com_m"]));
  }
  if (root.Has("body_size_m")) {
    FGC_ASSIGN_OR_RETURN(const std::vector<double> s,
                         root.Doubles("body_size_m", 3, NumberSpec::NonNegative()));
    robot->body_size_m = Eigen::Vector3d(s[0], s[1], s[2]);
  }
  if (root.Has("bending_model")) {
    FGC_ASSIGN_OR_RETURN(const std::string s, root.String("bending_model"));
    if (!FromString(s, &robot->bending))
      return root["bending_model"].ErrorExpected("paper_atan or euler_bernoulli");
  }
  return util::Status::Ok();
}

util::Expected<RobotModel> ParseRoot(const YamlReader& root) {
  FGC_RETURN_IF_ERROR(
      root.RequireKeys({"format_version", "name", "mass_kg", "gravity_mps2", "body_p_com_m",
                        "bending_model", "body_size_m", "legs", "provenance"},
                       "a map of keys"));
  // Written by SaveRobot for fitted files; a record for people, not a model parameter.
  if (root.Has("provenance"))
    FGC_RETURN_IF_ERROR(root["provenance"].RequireMap(
        "a map (tool, tool_version, git_revision, command_line, inputs)"));
  RobotModel robot;
  FGC_RETURN_IF_ERROR(ParseBody(root, &robot));
  FGC_ASSIGN_OR_RETURN(const YamlReader legs, root.NonEmptyList("legs", "legs"));
  for (std::size_t i = 0; i < legs.size(); ++i) {
    FGC_ASSIGN_OR_RETURN(LegModel leg, ParseLeg(legs[i]));
    if (robot.LegIndex(leg.name) >= 0)
      return legs[i]["name"].Error("duplicate leg name '" + leg.name + "'");
    robot.legs.push_back(std::move(leg));
  }
  return robot;
}

// Shortest text that round-trips a double exactly; infinities as YAML .inf.
std::string Num(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  for (int digits = 6; digits <= 17; ++digits) {
    std::string s = util::FormatDouble(v, digits);
    double back = 0;
    if (util::ParseDouble(s, &back) && back == v) return s;
  }
  return util::FormatDouble(v, 17);
}

std::string Vec(const Eigen::Vector3d& v) {
  return "[" + Num(v[0]) + ", " + Num(v[1]) + ", " + Num(v[2]) + "]";
}

// Scalar text that YAML reads back as the same string.
std::string Str(const std::string& s) {
  YAML::Emitter e;
  e << s;
  return e.c_str();
}

}  // namespace

util::Status ReadClosedFormIk(const util::YamlReader& cf, LegModel* leg) {
  FGC_ASSIGN_OR_RETURN(const std::vector<double> s, cf.AsDoubles(6));
  for (std::size_t i = 0; i < 6; ++i)
    if (s[i] != 1.0 && s[i] != -1.0) return cf[i].ErrorExpected("+1 or -1");
  leg->closed_form_ik = {true, s[0], s[1], s[2], s[3], s[4], s[5]};
  const util::Status st = CheckClosedFormIk(*leg);
  return st.ok() ? st : cf.Error(st.message());
}

util::Expected<double> ReadStiffness(const util::YamlReader& map, const std::string& key) {
  constexpr double kMinStiffness = 1e-9;  // N/m and N m/rad
  FGC_ASSIGN_OR_RETURN(const double v, map.Double(key, util::NumberSpec::Positive().AllowInf()));
  if (v < kMinStiffness)
    return map[key].ErrorExpected(
        "a stiffness >= 1e-9 (N/m or N m/rad; physical values are 1..1e5)");
  return v;
}

util::Status CheckClosedFormIk(const LegModel& leg) {
  if (leg.num_joints() != 3 || leg.num_links() < 3)
    return util::InvalidArgument("the closed-form IK needs exactly 3 joints and at least 3 links");
  // The sign set must invert this chain: FK -> closed form -> FK on sample angles.
  const double samples[][3] = {{0.0, 0.0, 0.0}, {0.3, -0.2, 0.4},    {-0.4, 0.35, -0.3},
                               {0.2, 0.5, 0.6}, {-0.25, -0.45, 0.2}, {0.45, 0.1, -0.55}};
  for (const auto& dq : samples) {
    double q[3];
    for (int i = 0; i < 3; ++i)
      q[i] = (leg.q_nominal_rad.size() == 3 ? leg.q_nominal_rad[i] : 0.0) + dq[i];
    const Eigen::Vector3d s =
        ShoulderFootPosition<double>(leg, BendingModel::kPaperAtan, q, nullptr);
    double qc[3];
    util::Status st = detail::ClosedFormIkShoulder(leg, s, qc);
    double err = std::numeric_limits<double>::infinity();
    if (st.ok())
      err = (ShoulderFootPosition<double>(leg, BendingModel::kPaperAtan, qc, nullptr) - s).norm();
    if (!(err < 1e-9)) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "this sign set does not invert the leg's chain (foot error %.3g m at q = "
                    "(%.3g, %.3g, %.3g) rad)",
                    err, q[0], q[1], q[2]);
      return util::InvalidArgument(buf);
    }
  }
  return util::Status::Ok();
}

bool IsValidName(const std::string& name) {
  if (name.empty() || name.size() > static_cast<std::size_t>(kMaxNameLength)) return false;
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
          c == '-'))
      return false;
  return true;
}

const char* ToString(BendingModel m) {
  switch (m) {
    case BendingModel::kPaperAtan:
      return "paper_atan";
    case BendingModel::kEulerBernoulli:
      return "euler_bernoulli";
  }
  return "?";
}

bool FromString(const std::string& s, BendingModel* m) {
  if (s == "paper_atan") {
    *m = BendingModel::kPaperAtan;
    return true;
  }
  if (s == "euler_bernoulli") {
    *m = BendingModel::kEulerBernoulli;
    return true;
  }
  return false;
}

int RobotModel::LegIndex(const std::string& leg_name) const {
  for (int i = 0; i < num_legs(); ++i)
    if (legs[i].name == leg_name) return i;
  return -1;
}

util::Expected<int> RobotModel::RequireLeg(const std::string& leg_name) const {
  const int i = LegIndex(leg_name);
  if (i < 0)
    return util::InvalidArgument("unknown leg '" + leg_name + "' (robot has " + LegNames() + ")");
  return i;
}

std::string RobotModel::LegNames() const {
  std::string s;
  for (const LegModel& l : legs) s += (s.empty() ? "" : ", ") + l.name;
  return s;
}

util::Expected<RobotModel> ParseRobotYaml(const std::string& yaml_text, const std::string& source) {
  FGC_ASSIGN_OR_RETURN(const util::YamlReader root, util::YamlReader::Parse(yaml_text, source));
  if (!root.IsDefined() || root.IsNull())
    return util::InvalidArgument(source + ": empty robot file");
  FGC_ASSIGN_OR_RETURN(RobotModel robot, ParseRoot(root));
  robot.source_path = source;
  return robot;
}

util::Expected<RobotModel> LoadRobot(const std::string& path) {
  // Not a regular file (/dev/zero, a folder, a FIFO) or over 16 MiB: rejected before reading.
  FGC_ASSIGN_OR_RETURN(
      const std::string text,
      util::ReadYamlFile(path, "a robot file (YAML)", path + ": cannot open robot file"));
  return ParseRobotYaml(text, path);
}

std::string RobotToYaml(const RobotModel& robot) {
  std::ostringstream o;
  o << "# Robot file (format: docs/robot-format.md). SI units: m, N, rad, kg.\n";
  o << "format_version: " << kFormatVersion << "\n";
  o << "name: " << Str(robot.name) << "\n";
  o << "mass_kg: " << Num(robot.mass_kg) << "\n";
  o << "gravity_mps2: " << Num(robot.gravity_mps2) << "\n";
  o << "body_p_com_m: " << Vec(robot.body_p_com_m) << "\n";
  o << "bending_model: " << ToString(robot.bending) << "\n";
  if (!robot.body_size_m.isZero()) o << "body_size_m: " << Vec(robot.body_size_m) << "\n";
  o << "legs:\n";
  for (const LegModel& leg : robot.legs) {
    o << "  - name: " << Str(leg.name) << "\n";
    o << "    body_p_shoulder_m: " << Vec(leg.body_p_shoulder_m) << "\n";
    if (!leg.body_R_shoulder.isIdentity(0.0)) {
      o << "    body_R_shoulder:\n";
      for (int i = 0; i < 3; ++i)
        o << "      - " << Vec(leg.body_R_shoulder.row(i).transpose()) << "\n";
    }
    o << "    q_nominal_rad: [";
    for (int i = 0; i < leg.q_nominal_rad.size(); ++i)
      o << (i ? ", " : "") << Num(leg.q_nominal_rad[i]);
    o << "]\n";
    if (leg.closed_form_ik.valid) {
      const ClosedFormIk& c = leg.closed_form_ik;
      o << "    closed_form_ik: [" << Num(c.fx) << ", " << Num(c.fy) << ", " << Num(c.fz) << ", "
        << Num(c.f1) << ", " << Num(c.f2) << ", " << Num(c.f0) << "]\n";
    }
    o << "    links:\n";
    for (const Link& l : leg.links)
      o << "      - {name: " << Str(l.name) << ", length_m: " << Num(l.length_m)
        << ", k_x_N_per_m: " << Num(l.k_x_N_per_m) << ", k_z_N_per_m: " << Num(l.k_z_N_per_m)
        << "}\n";
    o << "    joints:\n";
    for (const Joint& j : leg.joints) {
      o << "      - {name: " << Str(j.name)
        << ", stiffness_Nm_per_rad: " << Num(j.stiffness_Nm_per_rad);
      if (j.lower_rad != -util::kPi) o << ", lower_rad: " << Num(j.lower_rad);
      if (j.upper_rad != util::kPi) o << ", upper_rad: " << Num(j.upper_rad);
      o << "}\n";
    }
    o << "    ankle_stiffness_Nm_per_rad: " << Vec(leg.ankle_stiffness_Nm_per_rad) << "\n";
    o << "    chain:\n";
    for (const ChainElement& e : leg.chain) {
      if (e.type == ChainElement::Type::kLinkDeflection) {
        o << "      - {type: deflection, link: " << e.link << "}\n";
        continue;
      }
      if (e.type == ChainElement::Type::kTransform) {
        // Built without AppendTransform (programmer error): no table entry to write.
        FGC_CHECK(e.general >= 0 && e.general < static_cast<int>(leg.general.size()),
                  "transform element without a LegModel::general entry");
        const GeneralElement& g = leg.general[e.general];
        o << "      - {type: transform, xyz_m: " << Vec(g.xyz_m) << ", rpy_rad: " << Vec(g.rpy_rad)
          << "}\n";
        continue;
      }
      if (e.about_axis()) {
        o << "      - {type: joint, joint: " << e.joint
          << ", axis: " << Vec(leg.general[e.general].axis) << "}\n";
        continue;
      }
      o << "      - {type: " << (e.type == ChainElement::Type::kJoint ? "joint" : "fixed");
      if (e.type == ChainElement::Type::kJoint) o << ", joint: " << e.joint;
      if (e.alpha_rad != 0) o << ", alpha_rad: " << Num(e.alpha_rad);
      if (e.a_m != 0) o << ", a_m: " << Num(e.a_m);
      if (e.theta_rad != 0) o << ", theta_rad: " << Num(e.theta_rad);
      if (e.d_m != 0) o << ", d_m: " << Num(e.d_m);
      o << "}\n";
    }
  }
  return o.str();
}

util::Status SaveRobot(const RobotModel& robot, const std::string& path,
                       const util::Provenance& provenance) {
  std::string text = RobotToYaml(robot);
  if (!provenance.empty()) text += util::ProvenanceYaml(provenance);
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(path, text));
  return util::Status::Ok();
}

Eigen::Vector3d GravityInBody(double climbing_angle_rad, double g_mps2) {
  return g_mps2 *
         Eigen::Vector3d(-std::sin(climbing_angle_rad), 0.0, -std::cos(climbing_angle_rad));
}

}  // namespace fgc::model
