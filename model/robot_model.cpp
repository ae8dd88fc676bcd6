// Robot description: YAML loading with validation, saving, gravity helper.
// Format: docs/robot-format.md.
#include "model/robot_model.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "model/leg_ik.h"
#include "model/leg_kinematics.h"
#include "model/util/atomic_file.h"
#include "model/util/csv.h"
#include "model/util/input_file.h"
#include "model/util/yaml_keys.h"

namespace fgc::model {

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
    R = R * rot_x(e.alpha_rad);
    p += R.col(0) * e.a_m;
    R = R * rot_z(e.theta_rad);  // joint angle 0: the beam is fixed in the joint's frame
    p += R.col(2) * e.d_m;
    if (e.type == ChainElement::Type::kJoint) root = p;
  }
}

namespace {

constexpr double kMinStiffness = 1e-9;  // N/m and N m/rad

constexpr double kPi = 3.14159265358979323846;
constexpr int kFormatVersion = 1;

// Internal: thrown while parsing, turned into a Status at the boundary.
struct LoadError {
  std::string message;
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& what) const {
    throw LoadError{source_ + ": " + (path.empty() ? std::string() : path + ": ") + what};
  }
  [[noreturn]] void Fail(const std::string& path, const std::string& what,
                         const YAML::Node& node) const {
    std::string m = what;
    if (node.IsDefined() && node.Mark().line >= 0)
      m += " (line " + std::to_string(node.Mark().line + 1) + ")";
    Fail(path, m);
  }

  static std::string Text(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    if (n.IsNull()) return "nothing";
    return "?";
  }

  void RequireMap(const YAML::Node& n, const std::string& path) const {
    if (!n.IsMap()) Fail(path, "expected a map of keys, got " + Text(n), n);
  }

  // Rejects keys that are not in `allowed` (typos must not be ignored silently).
  void CheckKeys(const YAML::Node& map, const std::string& path,
                 const std::set<std::string>& allowed) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      const std::string m =
          util::UnknownKeyMessage(key, std::vector<std::string>(allowed.begin(), allowed.end()));
      if (!m.empty()) Fail(Join(path, key), m, kv.first);
    }
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  YAML::Node Required(const YAML::Node& map, const std::string& path,
                      const std::string& key) const {
    YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) Fail(Join(path, key), "missing required key", map);
    return n;
  }

  double Number(const YAML::Node& n, const std::string& path, const char* expected) const {
    if (!n.IsScalar()) Fail(path, std::string("expected ") + expected + ", got " + Text(n), n);
    std::string s = n.Scalar();
    double v = 0.0;
    if (s == ".inf" || s == ".Inf" || s == ".INF" || s == "inf" || s == "+.inf" || s == "+inf") {
      v = std::numeric_limits<double>::infinity();
    } else if (s == "-.inf" || s == "-.Inf" || s == "-inf") {
      v = -std::numeric_limits<double>::infinity();
    } else if (!util::ParseDouble(s, &v) || std::isnan(v)) {
      Fail(path, std::string("expected ") + expected + ", got '" + s + "'", n);
    }
    return v;
  }

  double Finite(const YAML::Node& n, const std::string& path) const {
    double v = Number(n, path, "a finite number");
    if (!std::isfinite(v)) Fail(path, "expected a finite number, got " + Text(n), n);
    return v;
  }

  double Positive(const YAML::Node& n, const std::string& path, bool allow_inf = false) const {
    const char* what = allow_inf ? "a positive number (or .inf)" : "a positive number";
    double v = Number(n, path, what);
    if (!(v > 0.0) || (!allow_inf && std::isinf(v)))
      Fail(path, std::string("expected ") + what + ", got " + Text(n), n);
    return v;
  }

  // A stiffness: positive, .inf allowed (rigid), and not so small that its
  // compliance overflows the statics (1e-300 N/m gave a silent 0-iteration failure).
  double Stiffness(const YAML::Node& n, const std::string& path) const {
    const double v = Positive(n, path, true);
    if (v < kMinStiffness)
      Fail(path,
           "expected a stiffness >= 1e-9 (N/m or N m/rad; physical values are 1..1e5), got " +
               Text(n),
           n);
    return v;
  }

  double NonNegative(const YAML::Node& n, const std::string& path) const {
    double v = Number(n, path, "a non-negative number");
    if (!(v >= 0.0) || std::isinf(v))
      Fail(path, "expected a non-negative finite number, got " + Text(n), n);
    return v;
  }

  int Index(const YAML::Node& n, const std::string& path, int size, const char* what) const {
    double v = Number(n, path, "an integer index");
    if (v != std::floor(v) || v < 0 || v >= size)
      Fail(path,
           "expected an index into " + std::string(what) + " (0.." + std::to_string(size - 1) +
               "), got " + Text(n),
           n);
    return static_cast<int>(v);
  }

  std::string String(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar() || n.Scalar().empty())
      Fail(path, "expected a non-empty string, got " + Text(n), n);
    return n.Scalar();
  }

  // Robot, leg, link and joint names end up in generated C headers, CSV columns and file
  // names: 1-32 letters, digits, '_' or '-' (docs/robot-format.md), nothing else.
  std::string Name(const YAML::Node& n, const std::string& path) const {
    const std::string s = String(n, path);
    if (!IsValidName(s)) {
      // Show what was given, cut: the message must stay one line of sensible length.
      const std::string shown = s.size() > 40 ? s.substr(0, 40) + "..." : s;
      Fail(path,
           "expected a name of 1-" + std::to_string(kMaxNameLength) +
               " letters, digits, '_' or '-', got '" + shown + "'",
           n);
    }
    return s;
  }

  std::vector<double> List(const YAML::Node& n, const std::string& path, int expected) const {
    if (!n.IsSequence())
      Fail(path, "expected a list of " + std::to_string(expected) + " numbers, got " + Text(n), n);
    if (expected >= 0 && static_cast<int>(n.size()) != expected)
      Fail(path,
           "expected " + std::to_string(expected) + " numbers, got " + std::to_string(n.size()), n);
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i)
      v.push_back(Finite(n[i], path + "[" + std::to_string(i) + "]"));
    return v;
  }

  Eigen::Vector3d Vec3(const YAML::Node& n, const std::string& path) const {
    std::vector<double> v = List(n, path, 3);
    return {v[0], v[1], v[2]};
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

std::string Idx(const std::string& base, std::size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

Link ParseLink(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.RequireMap(n, path);
  r.CheckKeys(n, path, {"name", "length_m", "k_x_N_per_m", "k_z_N_per_m"});
  Link l;
  l.name = r.Name(r.Required(n, path, "name"), path + ".name");
  l.length_m = r.Positive(r.Required(n, path, "length_m"), path + ".length_m");
  l.k_x_N_per_m = r.Stiffness(r.Required(n, path, "k_x_N_per_m"), path + ".k_x_N_per_m");
  l.k_z_N_per_m = r.Stiffness(r.Required(n, path, "k_z_N_per_m"), path + ".k_z_N_per_m");
  return l;
}

Joint ParseJoint(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.RequireMap(n, path);
  r.CheckKeys(n, path, {"name", "stiffness_Nm_per_rad", "lower_rad", "upper_rad"});
  Joint j;
  j.name = r.Name(r.Required(n, path, "name"), path + ".name");
  j.stiffness_Nm_per_rad =
      r.Stiffness(r.Required(n, path, "stiffness_Nm_per_rad"), path + ".stiffness_Nm_per_rad");
  if (n["lower_rad"]) j.lower_rad = r.Finite(n["lower_rad"], path + ".lower_rad");
  if (n["upper_rad"]) j.upper_rad = r.Finite(n["upper_rad"], path + ".upper_rad");
  if (!(j.lower_rad < j.upper_rad)) r.Fail(path, "lower_rad must be below upper_rad", n);
  return j;
}

ChainElement ParseElement(const Reader& r, const YAML::Node& n, const std::string& path,
                          int num_joints, int num_links) {
  r.RequireMap(n, path);
  ChainElement e;
  const std::string type = r.String(r.Required(n, path, "type"), path + ".type");
  if (type == "fixed" || type == "joint") {
    e.type = type == "fixed" ? ChainElement::Type::kFixed : ChainElement::Type::kJoint;
    if (type == "fixed")
      r.CheckKeys(n, path, {"type", "alpha_rad", "a_m", "theta_rad", "d_m"});
    else
      r.CheckKeys(n, path, {"type", "joint", "alpha_rad", "a_m", "theta_rad", "d_m"});
    if (n["alpha_rad"]) e.alpha_rad = r.Finite(n["alpha_rad"], path + ".alpha_rad");
    if (n["a_m"]) e.a_m = r.Finite(n["a_m"], path + ".a_m");
    if (n["theta_rad"]) e.theta_rad = r.Finite(n["theta_rad"], path + ".theta_rad");
    if (n["d_m"]) e.d_m = r.Finite(n["d_m"], path + ".d_m");
    if (type == "joint")
      e.joint = r.Index(r.Required(n, path, "joint"), path + ".joint", num_joints, "joints");
  } else if (type == "deflection") {
    e.type = ChainElement::Type::kLinkDeflection;
    r.CheckKeys(n, path, {"type", "link"});
    e.link = r.Index(r.Required(n, path, "link"), path + ".link", num_links, "links");
  } else {
    r.Fail(path + ".type", "expected one of fixed, joint, deflection, got '" + type + "'", n);
  }
  return e;
}

void CheckClosedForm(const Reader& r, const LegModel& leg, const std::string& path,
                     const YAML::Node& node) {
  if (leg.num_joints() != 3 || leg.num_links() < 3)
    r.Fail(path, "the closed-form IK needs exactly 3 joints and at least 3 links", node);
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
      r.Fail(path, buf, node);
    }
  }
}

LegModel ParseLeg(const Reader& r, const YAML::Node& n, const std::string& path) {
  r.RequireMap(n, path);
  r.CheckKeys(n, path,
              {"name", "body_p_shoulder_m", "body_R_shoulder", "q_nominal_rad", "closed_form_ik",
               "links", "joints", "ankle_stiffness_Nm_per_rad", "chain"});
  LegModel leg;
  leg.name = r.Name(r.Required(n, path, "name"), path + ".name");
  leg.body_p_shoulder_m =
      r.Vec3(r.Required(n, path, "body_p_shoulder_m"), path + ".body_p_shoulder_m");
  if (YAML::Node rn = n["body_R_shoulder"]) {
    const std::string rp = path + ".body_R_shoulder";
    if (!rn.IsSequence() || rn.size() != 3)
      r.Fail(rp, "expected 3 rows of 3 numbers (a rotation matrix)", rn);
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d row = r.Vec3(rn[i], Idx(rp, i));
      leg.body_R_shoulder.row(i) = row.transpose();
    }
    const double orth =
        (leg.body_R_shoulder.transpose() * leg.body_R_shoulder - Eigen::Matrix3d::Identity())
            .cwiseAbs()
            .maxCoeff();
    if (orth > 1e-9 || leg.body_R_shoulder.determinant() < 0)
      r.Fail(rp, "expected a rotation matrix (orthonormal, determinant +1)", rn);
  }

  const YAML::Node links = r.Required(n, path, "links");
  if (!links.IsSequence() || links.size() == 0)
    r.Fail(path + ".links", "expected a non-empty list of links", links);
  if (static_cast<int>(links.size()) > kMaxLinks)
    r.Fail(path + ".links", "at most " + std::to_string(kMaxLinks) + " links are supported", links);
  for (std::size_t i = 0; i < links.size(); ++i)
    leg.links.push_back(ParseLink(r, links[i], Idx(path + ".links", i)));

  const YAML::Node joints = r.Required(n, path, "joints");
  if (!joints.IsSequence() || joints.size() == 0)
    r.Fail(path + ".joints", "expected a non-empty list of joints", joints);
  if (static_cast<int>(joints.size()) > kMaxJoints)
    r.Fail(path + ".joints", "at most " + std::to_string(kMaxJoints) + " joints are supported",
           joints);
  for (std::size_t i = 0; i < joints.size(); ++i)
    leg.joints.push_back(ParseJoint(r, joints[i], Idx(path + ".joints", i)));

  if (YAML::Node a = n["ankle_stiffness_Nm_per_rad"]) {
    const std::string ap = path + ".ankle_stiffness_Nm_per_rad";
    r.List(a, ap, 3);
    for (int i = 0; i < 3; ++i) leg.ankle_stiffness_Nm_per_rad[i] = r.NonNegative(a[i], Idx(ap, i));
  }

  leg.q_nominal_rad = Eigen::VectorXd::Zero(leg.num_joints());
  if (YAML::Node qn = n["q_nominal_rad"]) {
    const std::string qp = path + ".q_nominal_rad";
    std::vector<double> v = r.List(qn, qp, leg.num_joints());
    for (int i = 0; i < leg.num_joints(); ++i) {
      leg.q_nominal_rad[i] = v[i];
      if (v[i] < leg.joints[i].lower_rad || v[i] > leg.joints[i].upper_rad)
        r.Fail(Idx(qp, i), "outside the joint limits of joints[" + std::to_string(i) + "]", qn);
    }
  }

  const YAML::Node chain = r.Required(n, path, "chain");
  const std::string cp = path + ".chain";
  if (!chain.IsSequence() || chain.size() == 0)
    r.Fail(cp, "expected a non-empty list of chain elements", chain);
  std::vector<int> joint_uses(leg.num_joints(), 0), link_uses(leg.num_links(), 0);
  for (std::size_t i = 0; i < chain.size(); ++i) {
    ChainElement e = ParseElement(r, chain[i], Idx(cp, i), leg.num_joints(), leg.num_links());
    if (e.type == ChainElement::Type::kJoint && joint_uses[e.joint]++ > 0)
      r.Fail(Idx(cp, i) + ".joint", "joint " + std::to_string(e.joint) + " appears twice",
             chain[i]);
    if (e.type == ChainElement::Type::kLinkDeflection && link_uses[e.link]++ > 0)
      r.Fail(Idx(cp, i) + ".link",
             "deflection of link " + std::to_string(e.link) + " appears twice", chain[i]);
    leg.chain.push_back(e);
  }
  for (int j = 0; j < leg.num_joints(); ++j)
    if (!joint_uses[j])
      r.Fail(cp,
             "joints[" + std::to_string(j) + "] (" + leg.joints[j].name +
                 ") has no 'type: joint' element",
             chain);
  for (int l = 0; l < leg.num_links(); ++l)
    if (!link_uses[l])
      r.Fail(cp,
             "links[" + std::to_string(l) + "] (" + leg.links[l].name +
                 ") has no 'type: deflection' element",
             chain);

  OrientLinkSlopes(&leg);
  if (YAML::Node cf = n["closed_form_ik"]) {
    const std::string fp = path + ".closed_form_ik";
    std::vector<double> s = r.List(cf, fp, 6);
    for (int i = 0; i < 6; ++i)
      if (s[i] != 1.0 && s[i] != -1.0) r.Fail(Idx(fp, i), "expected +1 or -1", cf);
    leg.closed_form_ik = {true, s[0], s[1], s[2], s[3], s[4], s[5]};
    CheckClosedForm(r, leg, fp, cf);
  }
  return leg;
}

RobotModel ParseRoot(const Reader& r, const YAML::Node& root) {
  r.RequireMap(root, "");
  r.CheckKeys(root, "",
              {"format_version", "name", "mass_kg", "gravity_mps2", "body_p_com_m", "bending_model",
               "body_size_m", "legs"});
  RobotModel robot;
  const YAML::Node v = r.Required(root, "", "format_version");
  if (r.Number(v, "format_version", "an integer") != kFormatVersion)
    r.Fail("format_version",
           "unsupported version " + Reader::Text(v) + " (this build reads " +
               std::to_string(kFormatVersion) + ")",
           v);
  robot.name = r.Name(r.Required(root, "", "name"), "name");
  robot.mass_kg = r.Positive(r.Required(root, "", "mass_kg"), "mass_kg");
  if (robot.mass_kg > 1000)
    r.Fail("mass_kg", "expected a body mass in (0, 1000] kg, got " + r.Text(root["mass_kg"]),
           root["mass_kg"]);
  if (root["gravity_mps2"]) {
    robot.gravity_mps2 = r.Positive(root["gravity_mps2"], "gravity_mps2");
    if (robot.gravity_mps2 > 1000)
      r.Fail("gravity_mps2",
             "expected a gravity in (0, 1000] m/s^2, got " + r.Text(root["gravity_mps2"]),
             root["gravity_mps2"]);
  }
  if (root["body_p_com_m"]) robot.body_p_com_m = r.Vec3(root["body_p_com_m"], "body_p_com_m");
  if (root["body_size_m"]) {
    robot.body_size_m = r.Vec3(root["body_size_m"], "body_size_m");
    for (int i = 0; i < 3; ++i)
      if (robot.body_size_m[i] < 0)
        r.Fail(Idx("body_size_m", i), "expected a non-negative number", root["body_size_m"]);
  }
  if (YAML::Node b = root["bending_model"]) {
    const std::string s = r.String(b, "bending_model");
    if (!FromString(s, &robot.bending))
      r.Fail("bending_model", "expected paper_atan or euler_bernoulli, got '" + s + "'", b);
  }
  const YAML::Node legs = r.Required(root, "", "legs");
  if (!legs.IsSequence() || legs.size() == 0)
    r.Fail("legs", "expected a non-empty list of legs", legs);
  for (std::size_t i = 0; i < legs.size(); ++i) {
    LegModel leg = ParseLeg(r, legs[i], Idx("legs", i));
    if (robot.LegIndex(leg.name) >= 0)
      r.Fail(Idx("legs", i) + ".name", "duplicate leg name '" + leg.name + "'", legs[i]);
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
  Reader r(source);
  try {
    // Classic-Mac line ends (CR only) read as one line to yaml-cpp: accept them.
    const bool cr_only =
        yaml_text.find('\r') != std::string::npos && yaml_text.find('\n') == std::string::npos;
    std::string text = yaml_text;
    if (cr_only) std::replace(text.begin(), text.end(), '\r', '\n');
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) r.Fail("", "empty robot file");
    RobotModel robot = ParseRoot(r, root);
    robot.source_path = source;
    return robot;
  } catch (const LoadError& e) {
    return util::InvalidArgument(e.message);
  } catch (const YAML::Exception& e) {
    return util::InvalidArgument(source + ":" + std::to_string(e.mark.line + 1) +
                                 ": YAML syntax error: " + e.msg);
  }
}

util::Expected<RobotModel> LoadRobot(const std::string& path) {
  // Not a regular file (/dev/zero, a folder, a FIFO) or over 16 MiB: rejected before reading.
  auto text = util::ReadYamlFile(path, "a robot file (YAML)", path + ": cannot open robot file");
  if (!text.ok()) return text.status();
  return ParseRobotYaml(*text, path);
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
      if (j.lower_rad != -kPi) o << ", lower_rad: " << Num(j.lower_rad);
      if (j.upper_rad != kPi) o << ", upper_rad: " << Num(j.upper_rad);
      o << "}\n";
    }
    o << "    ankle_stiffness_Nm_per_rad: " << Vec(leg.ankle_stiffness_Nm_per_rad) << "\n";
    o << "    chain:\n";
    for (const ChainElement& e : leg.chain) {
      if (e.type == ChainElement::Type::kLinkDeflection) {
        o << "      - {type: deflection, link: " << e.link << "}\n";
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

util::Status SaveRobot(const RobotModel& robot, const std::string& path) {
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(path, RobotToYaml(robot)));
  return util::Status::Ok();
}

Eigen::Vector3d GravityInBody(double climbing_angle_rad, double g_mps2) {
  return g_mps2 *
         Eigen::Vector3d(-std::sin(climbing_angle_rad), 0.0, -std::cos(climbing_angle_rad));
}

}  // namespace fgc::model
