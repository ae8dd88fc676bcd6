// URDF + side file -> robot model. Format of the side file and the mapping: docs/robot-format.md,
// "Importing a URDF". urdfdom parses the XML; everything else is checked here so each error names
// the side file's key.
#include "fgc/model/urdf_import.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "fgc/model/robot_yaml_fields.h"
#include "fgc/util/csv.h"
#include "fgc/util/input_file.h"
#include "fgc/util/units.h"
#include "fgc/util/yaml_reader.h"

namespace fgc::model {

Eigen::Vector3d RpyFromRotationExact(const Eigen::Matrix3d& R) {
  // Any yaw works at gimbal lock (R(0,0) = R(1,0) = 0, atan2 gives 0); what follows keeps the
  // product exact: M = Rz(yaw)^T R = Ry(pitch) Rx(roll), whose row 1 is (0, cr, -sr) and column
  // 0 (cp, 0, -sp), both unit vectors.
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const Eigen::Matrix3d M =
      Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose() * R;
  const double roll = std::atan2(-M(1, 2), M(1, 1));
  const double pitch = std::atan2(-M(2, 0), M(0, 0));
  return Eigen::Vector3d(roll, pitch, yaw);
}

namespace {

using util::NumberSpec;
using util::YamlReader;

constexpr int kSideFormatVersion = 1;

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Pose operator*(const Pose& b) const { return {R * b.R, R * b.p + p}; }
  Pose Inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  bool IsIdentity() const { return p.isZero(0.0) && R.isIdentity(0.0); }
};

Pose OriginOf(const urdf::Joint& j) {
  const urdf::Pose& o = j.parent_to_joint_origin_transform;
  Pose t;
  t.p = Eigen::Vector3d(o.position.x, o.position.y, o.position.z);
  t.R = Eigen::Quaterniond(o.rotation.w, o.rotation.x, o.rotation.y, o.rotation.z)
            .normalized()
            .toRotationMatrix();
  return t;
}

// Angles within 1e-12 rad of a multiple of pi/2 become that multiple, and -0 becomes 0:
// urdfdom keeps origins as quaternions, whose round trip leaves ~1e-16 rad on the quarter turns a
// robot file's reader expects to see written as such.
Eigen::Vector3d TidyAngles(Eigen::Vector3d rpy) {
  const double quarter = util::kPi / 2;
  for (int i = 0; i < 3; ++i) {
    const double k = std::round(rpy[i] / quarter);
    if (std::abs(rpy[i] - k * quarter) < 1e-12) rpy[i] = k * quarter;
    rpy[i] += 0.0;
  }
  return rpy;
}

Eigen::Vector3d AxisOf(const urdf::Joint& j) { return {j.axis.x, j.axis.y, j.axis.z}; }

// The joint's own motion at angle q (revolute/continuous) or offset q (prismatic).
Pose MotionOf(const urdf::Joint& j, double q) {
  Pose t;
  if (q == 0.0) return t;
  const Eigen::Vector3d a = AxisOf(j).normalized();
  if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS)
    t.R = Eigen::AngleAxisd(q, a).toRotationMatrix();
  else if (j.type == urdf::Joint::PRISMATIC)
    t.p = q * a;
  return t;
}

const char* TypeName(const urdf::Joint& j) {
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

bool Movable(const urdf::Joint& j) { return j.type != urdf::Joint::FIXED; }

// Collects urdfdom's error messages (it reports through console_bridge) for the status text,
// instead of letting them reach stderr. console_bridge's handler is process-global, so the
// previous one is restored at once.
class CaptureErrors : public console_bridge::OutputHandler {
 public:
  CaptureErrors() { console_bridge::useOutputHandler(this); }
  ~CaptureErrors() override { console_bridge::restorePreviousOutputHandler(); }
  CaptureErrors(const CaptureErrors&) = delete;
  CaptureErrors& operator=(const CaptureErrors&) = delete;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

util::Expected<std::string> NameAt(const YamlReader& map, const std::string& key) {
  FGC_ASSIGN_OR_RETURN(std::string s, map.String(key));
  if (!IsValidName(s))
    return map[key].ErrorExpected("a name of 1-" + std::to_string(kMaxNameLength) +
                                  " letters, digits, '_' or '-'");
  return s;
}

util::Expected<Eigen::Vector3d> Vec3At(const YamlReader& map, const std::string& key,
                                       const NumberSpec& spec = NumberSpec::Finite()) {
  FGC_ASSIGN_OR_RETURN(const std::vector<double> v, map.Doubles(key, 3, spec));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::string Quoted(const std::vector<std::string>& names, std::size_t max = 12) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < max; ++i)
    s += (i ? ", " : "") + ("'" + names[i] + "'");
  if (names.size() > max) s += ", ...";
  return s.empty() ? "none" : s;
}

// One leg of the side file against the URDF tree.
struct LegContext {
  const urdf::ModelInterface& urdf;
  const std::string& urdf_source;
  const std::string& base_link;
  // Joint angles of every movable URDF joint used for the CoM (the legs' q_nominal, else 0).
  std::map<std::string, double>* q_for_com;
};

// Joints from `base` down to `tip`, base first; error (at `node`) when tip is not below base.
util::Expected<std::vector<urdf::JointConstSharedPtr>> PathBetween(const LegContext& c,
                                                                   const std::string& base,
                                                                   const std::string& tip,
                                                                   const YamlReader& node) {
  std::vector<urdf::JointConstSharedPtr> path;
  urdf::LinkConstSharedPtr link = c.urdf.getLink(tip);
  while (link && link->name != base) {
    if (!link->parent_joint)
      return node.Error("link '" + tip + "' is not below the base link '" + base + "' in " +
                        c.urdf_source);
    path.push_back(link->parent_joint);
    link = c.urdf.getLink(link->parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

util::Expected<std::string> LinkName(const LegContext& c, const YamlReader& map,
                                     const std::string& key) {
  FGC_ASSIGN_OR_RETURN(const std::string name, map.String(key));
  if (!c.urdf.getLink(name)) {
    std::vector<std::string> all;
    for (const auto& [n, l] : c.urdf.links_) all.push_back(n);
    return map[key].Error("unknown link '" + name + "' (" + c.urdf_source + " has links " +
                          Quoted(all) + ")");
  }
  return name;
}

struct SideLink {
  Link link;
  Eigen::Vector3d bending_rpy_rad = Eigen::Vector3d::Zero();
  std::size_t at = 0;  // index of the URDF joint in the leg's path
};

util::Expected<LegModel> ImportLeg(const LegContext& c, const YamlReader& n) {
  FGC_RETURN_IF_ERROR(
      n.RequireKeys({"name", "foot_link", "shoulder_link", "q_nominal_rad", "closed_form_ik",
                     "ankle_stiffness_Nm_per_rad", "joints", "links"}));
  LegModel leg;
  FGC_ASSIGN_OR_RETURN(leg.name, NameAt(n, "name"));
  FGC_ASSIGN_OR_RETURN(const YamlReader foot_node, n.Required("foot_link"));
  FGC_ASSIGN_OR_RETURN(const std::string foot, LinkName(c, n, "foot_link"));
  std::string shoulder = c.base_link;
  if (n.Has("shoulder_link")) {
    FGC_ASSIGN_OR_RETURN(shoulder, LinkName(c, n, "shoulder_link"));
  }
  FGC_ASSIGN_OR_RETURN(const auto to_shoulder,
                       PathBetween(c, c.base_link, shoulder, n["shoulder_link"]));
  FGC_ASSIGN_OR_RETURN(const auto path, PathBetween(c, shoulder, foot, foot_node));
  if (path.empty()) return foot_node.Error("the foot link is the shoulder link: no chain");

  // Shoulder: the fixed transforms from the base link.
  Pose body_T_shoulder;
  for (const auto& j : to_shoulder) {
    if (Movable(*j))
      return n["shoulder_link"].Error("joint '" + j->name + "' between the base link '" +
                                      c.base_link + "' and the shoulder is " + TypeName(*j) +
                                      "; expected only fixed joints there");
    body_T_shoulder = body_T_shoulder * OriginOf(*j);
  }
  leg.body_p_shoulder_m = body_T_shoulder.p;
  leg.body_R_shoulder = body_T_shoulder.R;

  // Movable joints of the chain, in chain order; each needs a side-file entry.
  std::vector<std::size_t> movable;
  std::vector<std::string> movable_names;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const urdf::Joint& j = *path[i];
    if (!Movable(j)) continue;
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS)
      return foot_node.Error("the chain to '" + foot + "' passes joint '" + j.name +
                             "', which is " + TypeName(j) +
                             "; expected only revolute, continuous or fixed joints");
    if (j.mimic)
      return foot_node.Error("the chain to '" + foot + "' passes joint '" + j.name +
                             "', which mimics another joint; expected independent joints");
    if (AxisOf(j).norm() == 0)
      return foot_node.Error("joint '" + j.name + "' has a zero axis in " + c.urdf_source);
    movable.push_back(i);
    movable_names.push_back(j.name);
  }
  if (movable.empty()) return foot_node.Error("the chain to '" + foot + "' has no revolute joint");
  if (static_cast<int>(movable.size()) > 8)
    return foot_node.Error("the chain to '" + foot + "' has " + std::to_string(movable.size()) +
                           " movable joints; at most 8 are supported");

  FGC_ASSIGN_OR_RETURN(const YamlReader joints, n.NonEmptyList("joints", "joints"));
  leg.joints.resize(movable.size());
  std::vector<int> joint_line(movable.size(), 0);
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const YamlReader jn = joints[k];
    FGC_RETURN_IF_ERROR(
        jn.RequireKeys({"urdf_joint", "name", "stiffness_Nm_per_rad", "lower_rad", "upper_rad"}));
    FGC_ASSIGN_OR_RETURN(const std::string uj, jn.String("urdf_joint"));
    const auto it = std::find(movable_names.begin(), movable_names.end(), uj);
    if (it == movable_names.end())
      return jn["urdf_joint"].Error("'" + uj + "' is not a movable joint of the chain from '" +
                                    shoulder + "' to '" + foot +
                                    "' (its joints: " + Quoted(movable_names) + ")");
    const std::size_t idx = static_cast<std::size_t>(it - movable_names.begin());
    if (joint_line[idx] != 0)
      return jn["urdf_joint"].Error("'" + uj + "' is listed twice (also at line " +
                                    std::to_string(joint_line[idx]) + ")");
    joint_line[idx] = jn.line();
    Joint& joint = leg.joints[idx];
    const urdf::Joint& u = *path[movable[idx]];
    if (jn.Has("name")) {
      FGC_ASSIGN_OR_RETURN(joint.name, NameAt(jn, "name"));
    } else if (IsValidName(uj)) {
      joint.name = uj;
    } else {
      return jn.Error("the URDF joint name '" + uj + "' is not a valid robot-file name; " +
                      "expected a 'name' key (1-32 letters, digits, '_' or '-')");
    }
    FGC_ASSIGN_OR_RETURN(joint.stiffness_Nm_per_rad, ReadStiffness(jn, "stiffness_Nm_per_rad"));
    // Limits: the URDF's for a revolute joint, +-pi for a continuous one; the side file may
    // override either.
    if (u.type == urdf::Joint::REVOLUTE && u.limits) {
      joint.lower_rad = u.limits->lower;
      joint.upper_rad = u.limits->upper;
    }
    FGC_ASSIGN_OR_RETURN(joint.lower_rad, jn.DoubleOr("lower_rad", joint.lower_rad));
    FGC_ASSIGN_OR_RETURN(joint.upper_rad, jn.DoubleOr("upper_rad", joint.upper_rad));
    if (!(joint.lower_rad < joint.upper_rad))
      return jn.Error("joint limits of '" + uj + "' (URDF or lower_rad/upper_rad here): expected " +
                      "lower < upper, got " + util::FormatDouble(joint.lower_rad, 9) + " and " +
                      util::FormatDouble(joint.upper_rad, 9));
  }
  for (std::size_t i = 0; i < movable.size(); ++i)
    if (joint_line[i] == 0)
      return joints.Error("no entry for URDF joint '" + movable_names[i] + "' (" +
                          TypeName(*path[movable[i]]) + ", on the chain to '" + foot +
                          "'); expected {urdf_joint: " + movable_names[i] +
                          ", stiffness_Nm_per_rad: ...}");

  // Links: where each bends (at a joint of the chain, before that joint's motion).
  FGC_ASSIGN_OR_RETURN(const YamlReader links, n.NonEmptyList("links", "links"));
  if (links.size() > 8) return links.Error("at most 8 links are supported");
  std::vector<std::string> path_names;
  for (const auto& j : path) path_names.push_back(j->name);
  std::vector<SideLink> side_links;
  std::map<std::size_t, int> used_at;
  for (std::size_t k = 0; k < links.size(); ++k) {
    const YamlReader ln = links[k];
    FGC_RETURN_IF_ERROR(ln.RequireKeys(
        {"name", "at_joint", "length_m", "k_x_N_per_m", "k_z_N_per_m", "bending_rpy_rad"}));
    SideLink s;
    FGC_ASSIGN_OR_RETURN(s.link.name, NameAt(ln, "name"));
    FGC_ASSIGN_OR_RETURN(s.link.length_m, ln.Double("length_m", NumberSpec::Positive()));
    FGC_ASSIGN_OR_RETURN(s.link.k_x_N_per_m, ReadStiffness(ln, "k_x_N_per_m"));
    FGC_ASSIGN_OR_RETURN(s.link.k_z_N_per_m, ReadStiffness(ln, "k_z_N_per_m"));
    FGC_ASSIGN_OR_RETURN(const std::string at, ln.String("at_joint"));
    const auto it = std::find(path_names.begin(), path_names.end(), at);
    if (it == path_names.end())
      return ln["at_joint"].Error("'" + at + "' is not a joint of the chain from '" + shoulder +
                                  "' to '" + foot + "' (its joints: " + Quoted(path_names) + ")");
    s.at = static_cast<std::size_t>(it - path_names.begin());
    if (used_at.count(s.at))
      return ln["at_joint"].Error("joint '" + at + "' already holds link " +
                                  std::to_string(used_at[s.at]) + "'s bending");
    used_at[s.at] = static_cast<int>(k);
    if (ln.Has("bending_rpy_rad")) {
      FGC_ASSIGN_OR_RETURN(s.bending_rpy_rad, Vec3At(ln, "bending_rpy_rad"));
    }
    side_links.push_back(std::move(s));
  }
  // Link index = chain order (the deflection vector and the closed form's L1..L3 follow it).
  std::stable_sort(side_links.begin(), side_links.end(),
                   [](const SideLink& a, const SideLink& b) { return a.at < b.at; });

  // The chain: per URDF joint its origin (a transform), the bending placed there, its motion.
  std::vector<int> link_at(path.size(), -1);
  for (std::size_t l = 0; l < side_links.size(); ++l) {
    leg.links.push_back(side_links[l].link);
    link_at[side_links[l].at] = static_cast<int>(l);
  }
  int joint_index = 0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const urdf::Joint& j = *path[i];
    const Pose origin = OriginOf(j);
    if (!origin.IsIdentity()) {
      AppendTransform(&leg, origin.p, TidyAngles(RpyFromRotationExact(origin.R)));
    }
    if (link_at[i] >= 0) {
      const SideLink& s = side_links[static_cast<std::size_t>(link_at[i])];
      const bool turned = !s.bending_rpy_rad.isZero(0.0);
      if (turned) AppendTransform(&leg, Eigen::Vector3d::Zero(), s.bending_rpy_rad);
      ChainElement d;
      d.type = ChainElement::Type::kLinkDeflection;
      d.link = link_at[i];
      leg.chain.push_back(d);
      if (turned) {  // back to the joint's frame
        AppendTransform(&leg, Eigen::Vector3d::Zero(),
                        TidyAngles(RpyFromRotationExact(
                            util::RotationFromRpy<double>(s.bending_rpy_rad).transpose())));
      }
    }
    if (!Movable(j)) continue;
    const int joint = joint_index++;
    const Eigen::Vector3d axis = AxisOf(j).normalized();
    // About +z exactly: today's DH joint (RotZ(q)), the fast path; any other axis: Rot(axis, q).
    if (axis != Eigen::Vector3d::UnitZ()) {
      AppendAxisJoint(&leg, joint, axis);
    } else {
      ChainElement e;
      e.type = ChainElement::Type::kJoint;
      e.joint = joint;
      leg.chain.push_back(e);
    }
  }

  leg.q_nominal_rad = Eigen::VectorXd::Zero(leg.num_joints());
  if (const YamlReader qn = n["q_nominal_rad"]; qn.IsDefined()) {
    FGC_ASSIGN_OR_RETURN(const std::vector<double> v, qn.AsDoubles(leg.joints.size()));
    for (int i = 0; i < leg.num_joints(); ++i) {
      leg.q_nominal_rad[i] = v[static_cast<std::size_t>(i)];
      if (v[static_cast<std::size_t>(i)] < leg.joints[static_cast<std::size_t>(i)].lower_rad ||
          v[static_cast<std::size_t>(i)] > leg.joints[static_cast<std::size_t>(i)].upper_rad)
        return qn[static_cast<std::size_t>(i)].Error(
            "outside the joint limits of '" + movable_names[static_cast<std::size_t>(i)] + "'");
    }
  }
  for (int i = 0; i < leg.num_joints(); ++i)
    (*c.q_for_com)[movable_names[static_cast<std::size_t>(i)]] = leg.q_nominal_rad[i];
  if (n.Has("ankle_stiffness_Nm_per_rad")) {
    FGC_ASSIGN_OR_RETURN(leg.ankle_stiffness_Nm_per_rad,
                         Vec3At(n, "ankle_stiffness_Nm_per_rad", NumberSpec::NonNegative()));
  }
  OrientLinkSlopes(&leg);
  if (const YamlReader cf = n["closed_form_ik"]; cf.IsDefined())
    FGC_RETURN_IF_ERROR(ReadClosedFormIk(cf, &leg));
  return leg;
}

// Pose of every link in the root frame with the given joint angles (others 0).
void LinkPoses(const urdf::Link& link, const Pose& root_T_link,
               const std::map<std::string, double>& q, std::map<std::string, Pose>* out) {
  (*out)[link.name] = root_T_link;
  for (const auto& child : link.child_links) {
    const urdf::Joint& j = *child->parent_joint;
    const auto it = q.find(j.name);
    const Pose t = root_T_link * OriginOf(j) * MotionOf(j, it == q.end() ? 0.0 : it->second);
    LinkPoses(*child, t, q, out);
  }
}

util::Expected<urdf::ModelInterfaceSharedPtr> ParseUrdf(const std::string& xml,
                                                        const std::string& source) {
  urdf::ModelInterfaceSharedPtr model;
  std::string why;
  {
    CaptureErrors capture;
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {  // urdfdom throws on some malformed numbers
      why = e.what();
    }
    if (why.empty()) why = capture.text();
  }
  if (!model)
    return util::InvalidArgument(source + ": not a valid URDF file" +
                                 (why.empty() ? std::string() : " (urdfdom: " + why + ")"));
  return model;
}

}  // namespace

util::Expected<RobotModel> ImportUrdfText(const std::string& urdf_xml,
                                          const std::string& urdf_source,
                                          const std::string& side_yaml,
                                          const std::string& side_source) {
  FGC_ASSIGN_OR_RETURN(const urdf::ModelInterfaceSharedPtr urdf, ParseUrdf(urdf_xml, urdf_source));
  FGC_ASSIGN_OR_RETURN(const YamlReader root, YamlReader::Parse(side_yaml, side_source));
  if (!root.IsDefined() || root.IsNull())
    return util::InvalidArgument(side_source + ": empty side file");
  FGC_RETURN_IF_ERROR(root.RequireKeys({"format_version", "name", "base_link", "gravity_mps2",
                                        "bending_model", "body_size_m", "legs"},
                                       "a map of keys"));
  FGC_ASSIGN_OR_RETURN(const YamlReader v, root.Required("format_version"));
  FGC_ASSIGN_OR_RETURN(const int version, v.AsInt(NumberSpec::AnyInteger()));
  if (version != kSideFormatVersion)
    return v.Error("unsupported version " + v.Got() + " (this build reads " +
                   std::to_string(kSideFormatVersion) + ")");

  RobotModel robot;
  if (root.Has("name")) {
    FGC_ASSIGN_OR_RETURN(robot.name, NameAt(root, "name"));
  } else if (IsValidName(urdf->getName())) {
    robot.name = urdf->getName();
  } else {
    return root.Error("the URDF robot name '" + urdf->getName() +
                      "' is not a valid robot-file name; expected a 'name' key");
  }
  std::string base = urdf->getRoot()->name;
  if (root.Has("base_link")) {
    FGC_ASSIGN_OR_RETURN(base, root.String("base_link"));
    if (!urdf->getLink(base))
      return root["base_link"].Error("unknown link '" + base + "' in " + urdf_source);
  }
  FGC_ASSIGN_OR_RETURN(robot.gravity_mps2,
                       root.DoubleOr("gravity_mps2", robot.gravity_mps2, NumberSpec::Positive()));
  if (root.Has("bending_model")) {
    FGC_ASSIGN_OR_RETURN(const std::string s, root.String("bending_model"));
    if (!FromString(s, &robot.bending))
      return root["bending_model"].ErrorExpected("paper_atan or euler_bernoulli");
  }
  if (root.Has("body_size_m")) {
    FGC_ASSIGN_OR_RETURN(robot.body_size_m, Vec3At(root, "body_size_m", NumberSpec::NonNegative()));
  }

  std::map<std::string, double> q_for_com;
  const LegContext c{*urdf, urdf_source, base, &q_for_com};
  FGC_ASSIGN_OR_RETURN(const YamlReader legs, root.NonEmptyList("legs", "legs"));
  for (std::size_t i = 0; i < legs.size(); ++i) {
    FGC_ASSIGN_OR_RETURN(LegModel leg, ImportLeg(c, legs[i]));
    if (robot.LegIndex(leg.name) >= 0)
      return legs[i]["name"].Error("duplicate leg name '" + leg.name + "'");
    robot.legs.push_back(std::move(leg));
  }

  // Mass and CoM: every link's inertial, legs at q_nominal, other joints at 0, in the base frame.
  std::map<std::string, Pose> poses;
  LinkPoses(*urdf->getRoot(), Pose(), q_for_com, &poses);
  const Pose base_T_root = poses[base].Inverse();
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& [name, link] : urdf->links_) {
    if (!link->inertial || link->inertial->mass == 0.0) continue;
    const urdf::Vector3& c_link = link->inertial->origin.position;
    const Pose base_T_link = base_T_root * poses[name];
    mass += link->inertial->mass;
    moment += link->inertial->mass *
              (base_T_link.R * Eigen::Vector3d(c_link.x, c_link.y, c_link.z) + base_T_link.p);
  }
  if (!(mass > 0.0))
    return util::InvalidArgument(urdf_source +
                                 ": no link has an <inertial> mass; expected the links' "
                                 "masses (kg), whose sum is the robot's mass");
  robot.mass_kg = mass;
  robot.body_p_com_m = moment / mass;

  // Every rule of the robot file, once more, on exactly what will be written.
  auto reread = ParseRobotYaml(RobotToYaml(robot), side_source + " (imported robot)");
  if (!reread.ok()) return reread.status();
  reread->source_path = urdf_source;
  return reread;
}

util::Expected<RobotModel> ImportUrdf(const std::string& urdf_path, const std::string& side_path) {
  FGC_ASSIGN_OR_RETURN(
      const std::string xml,
      util::ReadYamlFile(urdf_path, "a URDF file (XML)", urdf_path + ": cannot open URDF file"));
  FGC_ASSIGN_OR_RETURN(const std::string side,
                       util::ReadYamlFile(side_path, "a URDF side file (YAML)",
                                          side_path + ": cannot open side file"));
  return ImportUrdfText(xml, urdf_path, side, side_path);
}

}  // namespace fgc::model
