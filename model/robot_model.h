#pragma once
// The robot description (Pinocchio's "Model"): const after loading; solvers
// keep their own workspaces. n legs, each a modified-DH chain (Craig) with m
// active joints and one compliance pseudo-joint per link (bending in x and z).
// SI units: m, N, rad. Frames: body (origin at the body centre, x forward,
// y left, z away from the climbing surface), shoulder (per leg, chain base).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "fgc/util/provenance.h"
#include "fgc/util/status.h"
#include "fgc/util/units.h"

namespace fgc::model {

// How a link's tip deflection w (m) rotates the tip section.
enum class BendingModel {
  kPaperAtan,       // theta = atan(w / L): the paper's formulation (default)
  kEulerBernoulli,  // theta = 3 w / (2 L): cantilever with a tip load
};
const char* ToString(BendingModel m);
bool FromString(const std::string& s, BendingModel* m);

// One element of a leg chain, shoulder -> foot.
//  kFixed / kJoint: modified DH  RotX(alpha) TransX(a) RotZ(theta + q) TransZ(d)
//                   (q = 0 for kFixed, q = joint variable for kJoint).
//  kJoint with general >= 0: Rot(axis, q) about the unit axis LegModel::general[general].axis
//                   of the current frame (a URDF joint; the DH fields are not used and stay 0).
//  kTransform:      general fixed transform TransXYZ(xyz_m) Rot(rpy_rad) (LegModel::general
//                   [general]), the rotation R = Rz(yaw) Ry(pitch) Rx(roll) (URDF's origin
//                   convention, util::RotationFromRpy).
//  kLinkDeflection: pseudo-joint of link `link` with length L, deflections (wx, wz):
//                   RotX(phi(wz)) TransX(wx) RotZ(phi(wx)) TransZ(wz), phi from BendingModel.
// The non-DH data lives in LegModel::general so that the DH elements stay 48 bytes; the
// kinematics evaluate those elements out of line, which keeps the DH loop as fast as before.
// Build such elements with AppendTransform / AppendAxisJoint.
struct ChainElement {
  enum class Type { kFixed, kJoint, kLinkDeflection, kTransform };
  Type type = Type::kFixed;
  int general = -1;  // kTransform, kJoint about an axis: index into LegModel::general
  double alpha_rad = 0.0;
  double a_m = 0.0;
  double theta_rad = 0.0;
  double d_m = 0.0;
  int joint = -1;  // kJoint: index into LegModel::joints
  int link = -1;   // kLinkDeflection: index into LegModel::links

  bool about_axis() const { return type == Type::kJoint && general >= 0; }
};

// Data of a kTransform element or of a joint about an axis (see ChainElement).
struct GeneralElement {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();    // kTransform: RotationFromRpy(rpy_rad)
  Eigen::Vector3d xyz_m = Eigen::Vector3d::Zero();    // kTransform: translation (m)
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();  // kTransform: roll, pitch, yaw (rad)
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();    // joint about an axis: unit vector
};

struct Link {
  std::string name;
  double length_m = 0.0;
  // Tip stiffness per bending direction, K = 3 EI / L^3 (N/m), positive.
  double k_x_N_per_m = 0.0;
  double k_z_N_per_m = 0.0;
  // Sign of the tip-section rotation per bending direction in the
  // euler_bernoulli model (+1 or -1): the tip section turns WITH its deflection
  // (a cantilever's slope points the way its tip moves). Set by the loader
  // from the chain (OrientLinkSlopes). The paper's deflection transform turns
  // both directions by +phi, so for every link one direction's slope has the
  // opposite sign of its deflection; paper_atan keeps that (reproduction).
  double slope_sign_x = 1.0, slope_sign_z = 1.0;
  // Flexural rigidity (N m^2), consistent with k: EI = k L^3 / 3.
  double EI_x_Nm2() const { return k_x_N_per_m * length_m * length_m * length_m / 3.0; }
  double EI_z_Nm2() const { return k_z_N_per_m * length_m * length_m * length_m / 3.0; }
};

struct Joint {
  std::string name;
  double stiffness_Nm_per_rad = 0.0;  // positive; +inf = rigid
  double lower_rad = -util::kPi;
  double upper_rad = util::kPi;
};

// Sign set of the verified closed-form IK of the EF-I legs (docs/ef1-facts.md §2):
// (fx, fy, fz, f1, f2, f0). `valid == false`: no closed form, numeric IK only.
// The loader checks that the sign set really inverts the leg's rigid chain.
struct ClosedFormIk {
  bool valid = false;
  double fx = 1, fy = 1, fz = 1, f1 = 1, f2 = 1, f0 = 1;
  // Link lengths used by the closed form: L1, L2, L3 (from links 0..2).
};

struct LegModel {
  std::string name;
  Eigen::Vector3d body_p_shoulder_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d body_R_shoulder = Eigen::Matrix3d::Identity();
  std::vector<ChainElement> chain;
  std::vector<GeneralElement> general;  // referenced by ChainElement::general
  std::vector<Link> links;
  std::vector<Joint> joints;
  // Passive ankle (x, y, z) stiffness, N m/rad. It cannot move the foot point.
  Eigen::Vector3d ankle_stiffness_Nm_per_rad = Eigen::Vector3d::Zero();
  Eigen::VectorXd q_nominal_rad;  // nominal joint angles (size = joints)
  ClosedFormIk closed_form_ik;

  int num_joints() const { return static_cast<int>(joints.size()); }
  int num_links() const { return static_cast<int>(links.size()); }
  int num_deflections() const { return 2 * num_links(); }  // per link [wx, wz]
};

// Append a kTransform element TransXYZ(xyz_m) Rot(rpy_rad) (its rotation matrix computed here,
// once), and a joint `joint` about the unit `axis`, to leg->chain.
void AppendTransform(LegModel* leg, const Eigen::Vector3d& xyz_m, const Eigen::Vector3d& rpy_rad);
void AppendAxisJoint(LegModel* leg, int joint, const Eigen::Vector3d& axis);

// Sets every link's slope_sign_x/z from the chain: the beam runs from the
// previous joint or deflection element to the link's deflection element; when it
// lies along +-y of the deflection frame (the two deflection directions x and z
// are across it), x-bending turns about z by -sign(y) phi and z-bending about x
// by +sign(y) phi. Other layouts keep +1 (the paper's). The loader calls it.
void OrientLinkSlopes(LegModel* leg);

// The closed-form IK sign set of `leg` (closed_form_ik.valid) inverts its rigid chain: FK ->
// closed form -> FK reproduces the foot to 1e-9 m at six poses around q_nominal. InvalidArgument
// saying where it fails otherwise (the loader adds file and key).
util::Status CheckClosedFormIk(const LegModel& leg);

struct RobotModel {
  std::string name;
  std::string source_path;  // file it was loaded from (for messages)
  double mass_kg = 0.0;
  double gravity_mps2 = 9.8;
  Eigen::Vector3d body_p_com_m = Eigen::Vector3d::Zero();
  // Body box (length x, width y, height z), m; figures only (zero = not given).
  Eigen::Vector3d body_size_m = Eigen::Vector3d::Zero();
  BendingModel bending = BendingModel::kPaperAtan;
  std::vector<LegModel> legs;

  int num_legs() const { return static_cast<int>(legs.size()); }
  // Index of a leg by name, or -1.
  int LegIndex(const std::string& name) const;
  // Index by name; InvalidArgument "unknown leg 'X' (robot has LF, RF, ...)" otherwise.
  util::Expected<int> RequireLeg(const std::string& name) const;
  std::string LegNames() const;  // "LF, RF, LH, RH"
};

// Robot, leg, link and joint names: 1-32 characters, each a letter, digit, '_' or '-'
// (the loader rejects others; writers still quote/escape, a RobotModel built in code may hold
// anything).
constexpr int kMaxNameLength = 32;
bool IsValidName(const std::string& name);

// Loads and validates a robot YAML file (format: docs/robot-format.md).
// Errors name the file and the key path, e.g. "ef1.yaml: legs[2].links[0].length_m:
// expected a positive number, got -0.06".
util::Expected<RobotModel> LoadRobot(const std::string& path);
util::Expected<RobotModel> ParseRobotYaml(const std::string& yaml_text, const std::string& source);
// Writes a robot file in the same format (atomically); a non-empty `provenance` is appended as
// the file's `provenance:` mapping (which tool, command line and inputs fitted it; the loader
// accepts and ignores it).
util::Status SaveRobot(const RobotModel& robot, const std::string& path,
                       const util::Provenance& provenance = {});
std::string RobotToYaml(const RobotModel& robot);

// Gravity acceleration in the body frame for a climbing angle (0 floor, 90 wall
// with x pointing up the wall, 180 ceiling), body parallel to the surface:
// g_body = g * (-sin(angle), 0, -cos(angle)).
Eigen::Vector3d GravityInBody(double climbing_angle_rad, double g_mps2);

}  // namespace fgc::model
