#include "calib/experiment.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "model/leg_ik.h"
#include "model/util/atomic_file.h"
#include "model/util/csv.h"
#include "model/util/input_file.h"
#include "model/util/yaml_keys.h"

namespace fgc::calib {
namespace {

namespace fs = std::filesystem;
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr double kMaxInt = 2147483647.0;  // ids and frame numbers must fit an int

// Parse errors carry "file:line: key: message".
struct ParseError {
  std::string message;
};

class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    std::ostringstream os;
    os << source_;
    if (node.Mark().line >= 0) os << ":" << node.Mark().line + 1;
    os << ": " << key << ": " << what;
    throw ParseError{os.str()};
  }

  double Number(const YAML::Node& parent, const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar()) Fail(n ? n : parent, key, "expected a number");
    double v = 0;
    if (!util::ParseDouble(n.Scalar(), &v) || !std::isfinite(v))
      Fail(n, key, "expected a finite number, got '" + n.Scalar() + "'");
    return v;
  }
  double Required(const YAML::Node& map, const std::string& name, const std::string& path) const {
    YAML::Node n = map[name];
    if (!n) Fail(map, path + name, "missing (required)");
    return Number(map, n, path + name);
  }
  double Optional(const YAML::Node& map, const std::string& name, const std::string& path,
                  double def) const {
    YAML::Node n = map[name];
    if (!n) return def;
    return Number(map, n, path + name);
  }
  std::vector<double> List(const YAML::Node& parent, const YAML::Node& n, const std::string& key,
                           std::size_t count) const {
    if (!n || !n.IsSequence()) Fail(n ? n : parent, key, "expected a list of numbers");
    if (count && n.size() != count)
      Fail(n, key,
           "expected " + std::to_string(count) + " numbers, got " + std::to_string(n.size()));
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i)
      v.push_back(Number(n, n[i], key + "[" + std::to_string(i) + "]"));
    return v;
  }
  Eigen::Vector3d Vec3(const YAML::Node& parent, const YAML::Node& n,
                       const std::string& key) const {
    std::vector<double> v = List(parent, n, key, 3);
    return {v[0], v[1], v[2]};
  }
  std::string String(const YAML::Node& parent, const YAML::Node& n, const std::string& key) const {
    if (!n || !n.IsScalar()) Fail(n ? n : parent, key, "expected a string");
    return n.Scalar();
  }
  FrameRange Range(const YAML::Node& parent, const YAML::Node& n, const std::string& key) const {
    std::vector<double> v = List(parent, n, key, 2);
    if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || v[0] < 0 || v[1] < v[0] ||
        v[1] > kMaxInt)
      Fail(n, key, "expected [first, last] frame indices with 0 <= first <= last <= 2147483647");
    return FrameRange{static_cast<int>(v[0]), static_cast<int>(v[1])};
  }
  // An integer id (tag ids) that fits an int.
  int Int(const YAML::Node& n, double v, const std::string& key) const {
    if (v != std::floor(v) || std::abs(v) > kMaxInt) Fail(n, key, "expected an integer id");
    return static_cast<int>(v);
  }
  // Every key of `map` must be in `allowed`: a typo would otherwise silently
  // change the result. The error names the nearest valid key.
  void Keys(const YAML::Node& map, const std::string& path,
            std::initializer_list<const char*> allowed) const {
    if (!map || !map.IsMap()) return;
    const std::vector<std::string> names(allowed.begin(), allowed.end());
    for (const auto& kv : map) {
      const std::string k = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      const std::string m = util::UnknownKeyMessage(k, names);
      if (!m.empty()) Fail(kv.first, path + k, m);
    }
  }
  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

bool IsPositiveDefinite(const Eigen::Matrix3d& M) {
  Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (M + M.transpose()));
  return llt.info() == Eigen::Success && (M - M.transpose()).norm() <= 1e-9 * M.norm();
}

// A covariance given as 9 numbers, row-major, times `scale` (to SI): symmetric,
// and positive definite (or semi-definite when !definite).
Eigen::Matrix3d Covariance(const Reader& rd, const YAML::Node& m, const std::string& name,
                           const std::string& path, double scale, bool definite) {
  std::vector<double> v = rd.List(m, m[name], path + name, 9);
  Eigen::Matrix3d cov = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data()) * scale;
  const bool symmetric = (cov - cov.transpose()).norm() <= 1e-9 * cov.norm();
  const bool ok =
      definite ? IsPositiveDefinite(cov)
               : symmetric &&
                     Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues().minCoeff() >=
                         -1e-12 * cov.norm();
  if (!ok)
    rd.Fail(m[name], path + name,
            std::string("expected a symmetric positive-") +
                (definite ? "definite" : "semidefinite") + " 3x3 matrix (row-major)");
  return cov;
}

std::string Resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

Eigen::Matrix3d RpyDegToR(const Eigen::Vector3d& rpy_deg) {
  Eigen::Vector3d r = rpy_deg * kDegToRad;
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Load block: {force_N: [..]} or {mass_kg: m, direction_body: [..]}.
void ParseLoad(const Reader& rd, const YAML::Node& n, const std::string& key, double g,
               Eigen::Vector3d* force, double* mass) {
  if (!n.IsMap())
    rd.Fail(n, key, "expected {force_N: [fx, fy, fz]} or {mass_kg: m, direction_body: [x, y, z]}");
  rd.Keys(n, key + ".", {"force_N", "mass_kg", "direction_body"});
  if (n["force_N"]) {
    if (n["mass_kg"]) rd.Fail(n, key, "give either force_N or mass_kg, not both");
    *force = rd.Vec3(n, n["force_N"], key + ".force_N");
    return;
  }
  double m = rd.Required(n, "mass_kg", key + ".");
  if (m < 0) rd.Fail(n["mass_kg"], key + ".mass_kg", "expected a mass >= 0 kg");
  Eigen::Vector3d dir = rd.Vec3(n, n["direction_body"], key + ".direction_body");
  if (dir.norm() < 1e-12)
    rd.Fail(n["direction_body"], key + ".direction_body", "expected a non-zero direction");
  *force = m * g * dir.normalized();
  if (mass) *mass = m;
}

// One `type: sag` case (format: docs/calibration.md, "Sag test").
SagCase ParseSagCase(const Reader& rd, const YAML::Node& c, const std::string& key,
                     const std::string& base_dir) {
  rd.Keys(c, key + ".",
          {"name", "type", "climbing_angle_deg", "climbing_angle_rad", "stance_legs", "q_cmd_rad",
           "q_cmd_deg", "payload_kg", "reference_payload_kg", "video", "measured"});
  SagCase sc;
  sc.source_line = c.Mark().line + 1;
  sc.name = c["name"] ? rd.String(c, c["name"], key + ".name") : key;
  if (c["climbing_angle_deg"] && c["climbing_angle_rad"])
    rd.Fail(c, key, "give climbing_angle_deg or climbing_angle_rad, not both");
  if (c["climbing_angle_deg"])
    sc.climbing_angle_rad =
        rd.Number(c, c["climbing_angle_deg"], key + ".climbing_angle_deg") * kDegToRad;
  else if (c["climbing_angle_rad"])
    sc.climbing_angle_rad = rd.Number(c, c["climbing_angle_rad"], key + ".climbing_angle_rad");
  else
    rd.Fail(c, key + ".climbing_angle_deg", "missing (required; 0 floor, 90 wall, 180 ceiling)");
  YAML::Node st = c["stance_legs"];
  if (!st || !st.IsSequence() || st.size() == 0)
    rd.Fail(st ? st : c, key + ".stance_legs", "expected a non-empty list of leg names");
  for (std::size_t i = 0; i < st.size(); ++i)
    sc.stance_legs.push_back(rd.String(st, st[i], key + ".stance_legs[" + std::to_string(i) + "]"));
  for (const char* qk : {"q_cmd_rad", "q_cmd_deg"}) {
    YAML::Node q = c[qk];
    if (!q) continue;
    if (q.IsScalar() && q.Scalar() == "nominal") continue;
    if (!q.IsMap()) rd.Fail(q, key + "." + qk, "expected 'nominal' or a map leg -> [q1, q2, ...]");
    sc.q_cmd_given_line = q.Mark().line + 1;
    const double f = std::string(qk) == "q_cmd_deg" ? kDegToRad : 1.0;
    for (const auto& kv : q) {
      const std::string leg = kv.first.as<std::string>();
      std::vector<double> v = rd.List(q, kv.second, key + "." + qk + "." + leg, 0);
      sc.q_cmd_given_rad.emplace_back(leg, Eigen::Map<Eigen::VectorXd>(v.data(), v.size()) * f);
    }
  }
  if (c["q_cmd_rad"] && c["q_cmd_deg"]) rd.Fail(c, key, "give q_cmd_rad or q_cmd_deg, not both");
  sc.payload_kg = rd.Required(c, "payload_kg", key + ".");
  sc.reference_payload_kg = rd.Optional(c, "reference_payload_kg", key + ".", 0.0);
  if (sc.payload_kg < 0 || sc.reference_payload_kg < 0 || sc.payload_kg == sc.reference_payload_kg)
    rd.Fail(c["payload_kg"], key + ".payload_kg",
            "expected payload_kg >= 0, reference_payload_kg >= 0 and different from it");
  if (YAML::Node v = c["video"]) {
    const std::string vk = key + ".video";
    if (!v.IsMap())
      rd.Fail(v, vk,
              "expected {tracks, unloaded_frames, loaded_frames, surface_tags, body_tags, "
              "tag_size_mm}");
    rd.Keys(
        v, vk + ".",
        {"tracks", "unloaded_frames", "loaded_frames", "surface_tags", "body_tags", "tag_size_mm"});
    SagVideo sv;
    sv.tracks_path = Resolve(base_dir, rd.String(v, v["tracks"], vk + ".tracks"));
    sv.unloaded = rd.Range(v, v["unloaded_frames"], vk + ".unloaded_frames");
    sv.loaded = rd.Range(v, v["loaded_frames"], vk + ".loaded_frames");
    auto ids = [&](const char* name) {
      std::vector<double> d = rd.List(v, v[name], vk + "." + name, 0);
      std::vector<int> out;
      for (double x : d) {
        if (x < 0 || x != std::floor(x) || x > kMaxInt)
          rd.Fail(v[name], vk + "." + name, "expected integer tag ids in 0..2147483647");
        out.push_back(static_cast<int>(x));
      }
      if (out.empty()) rd.Fail(v[name], vk + "." + name, "expected a non-empty list of tag ids");
      return out;
    };
    sv.surface_tag_ids = ids("surface_tags");
    sv.body_tag_ids = ids("body_tags");
    for (int id : sv.body_tag_ids)
      if (std::find(sv.surface_tag_ids.begin(), sv.surface_tag_ids.end(), id) !=
          sv.surface_tag_ids.end())
        rd.Fail(v["body_tags"], vk + ".body_tags",
                "tag " + std::to_string(id) + " is also a surface tag");
    sv.tag_size_m = rd.Required(v, "tag_size_mm", vk + ".") * 1e-3;
    if (sv.tag_size_m <= 0) rd.Fail(v["tag_size_mm"], vk + ".tag_size_mm", "expected > 0 mm");
    sc.video = sv;
  }
  if (YAML::Node m = c["measured"]) {
    if (!m.IsMap())
      rd.Fail(m, key + ".measured",
              "expected {translation_mm: [dx, dy, dz], rotation_deg: [droll, dpitch, dyaw]}");
    rd.Keys(m, key + ".measured.", {"translation_mm", "rotation_deg", "sigma_mm", "sigma_deg"});
    sc.has_measurement = true;
    sc.measured_pose_change.head<3>() =
        rd.Vec3(m, m["translation_mm"], key + ".measured.translation_mm") * 1e-3;
    sc.measured_pose_change.tail<3>() =
        rd.Vec3(m, m["rotation_deg"], key + ".measured.rotation_deg") * kDegToRad;
    if (m["sigma_mm"]) {
      Eigen::Vector3d s = rd.Vec3(m, m["sigma_mm"], key + ".measured.sigma_mm");
      if ((s.array() <= 0).any())
        rd.Fail(m["sigma_mm"], key + ".measured.sigma_mm", "expected 3 sigmas > 0 mm");
      sc.sigma_translation_m = s * 1e-3;
    }
    if (m["sigma_deg"]) {
      Eigen::Vector3d s = rd.Vec3(m, m["sigma_deg"], key + ".measured.sigma_deg");
      if ((s.array() <= 0).any())
        rd.Fail(m["sigma_deg"], key + ".measured.sigma_deg", "expected 3 sigmas > 0 deg");
      sc.sigma_rotation_rad = s * kDegToRad;
    }
  }
  return sc;
}

}  // namespace

double Experiment::SectionPrior::I_x_m4() const {
  // Bending with tip displacement along x: the extent along x is cubed.
  const double b = extent_z_m, h = extent_x_m;
  const double bi = wall_m > 0 ? b - 2 * wall_m : 0.0, hi = wall_m > 0 ? h - 2 * wall_m : 0.0;
  return (b * h * h * h - bi * hi * hi * hi) / 12.0;
}
double Experiment::SectionPrior::I_z_m4() const {
  const double b = extent_x_m, h = extent_z_m;
  const double bi = wall_m > 0 ? b - 2 * wall_m : 0.0, hi = wall_m > 0 ? h - 2 * wall_m : 0.0;
  return (b * h * h * h - bi * hi * hi * hi) / 12.0;
}

util::Expected<Experiment> ParseExperimentYaml(const std::string& text, const std::string& source,
                                               const std::string& base_dir) {
  Reader rd(source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return util::InvalidArgument(source + ":" + std::to_string(e.mark.line + 1) +
                                 ": not valid YAML: " + e.msg);
  }
  try {
    Experiment ex;
    ex.source_path = source;
    if (!root.IsMap()) rd.Fail(root, "(top level)", "expected a map with format_version, cases");
    rd.Keys(root, "",
            {"format_version", "name", "type", "robot", "truth_robot", "camera", "gravity_mps2",
             "default_sigma_mm", "default_sigma_deg", "tags", "priors", "cases"});
    double version = rd.Required(root, "format_version", "");
    if (version != 1) rd.Fail(root["format_version"], "format_version", "expected 1");
    if (root["name"]) ex.name = rd.String(root, root["name"], "name");
    if (root["type"]) {
      ex.type = rd.String(root, root["type"], "type");
      if (ex.type != "bench" && ex.type != "sag")
        rd.Fail(root["type"], "type",
                "expected 'bench' (single-leg bench test) or 'sag' (whole-robot sag test), got '" +
                    ex.type + "'");
    }
    if (root["robot"]) ex.robot_path = Resolve(base_dir, rd.String(root, root["robot"], "robot"));
    if (root["truth_robot"])
      ex.truth_robot_path = Resolve(base_dir, rd.String(root, root["truth_robot"], "truth_robot"));
    if (root["camera"])
      ex.camera_path = Resolve(base_dir, rd.String(root, root["camera"], "camera"));
    ex.gravity_mps2 = rd.Optional(root, "gravity_mps2", "", 9.81);
    if (ex.gravity_mps2 <= 0) rd.Fail(root["gravity_mps2"], "gravity_mps2", "expected > 0");
    ex.default_sigma_mm = rd.Optional(root, "default_sigma_mm", "", 0.05);
    if (ex.default_sigma_mm <= 0)
      rd.Fail(root["default_sigma_mm"], "default_sigma_mm", "expected > 0 mm");
    ex.default_sigma_deg = rd.Optional(root, "default_sigma_deg", "", 0.02);
    if (ex.default_sigma_deg <= 0)
      rd.Fail(root["default_sigma_deg"], "default_sigma_deg", "expected > 0 deg");

    if (YAML::Node t = root["tags"]) {
      if (!t.IsMap()) rd.Fail(t, "tags", "expected a map");
      rd.Keys(t, "tags.",
              {"family", "foot_tag_size_mm", "foot_tag_id", "body_tag_ids", "body_tag_size_mm",
               "body_group", "body_R_group_rpy_deg", "foot_rotation"});
      TagSetup tags;
      if (t["family"]) tags.family = rd.String(t, t["family"], "tags.family");
      tags.tag_size_m = rd.Required(t, "foot_tag_size_mm", "tags.") * 1e-3;
      if (tags.tag_size_m <= 0)
        rd.Fail(t["foot_tag_size_mm"], "tags.foot_tag_size_mm", "expected > 0");
      tags.foot_tag_id =
          rd.Int(t["foot_tag_id"], rd.Required(t, "foot_tag_id", "tags."), "tags.foot_tag_id");
      for (double id : rd.List(t, t["body_tag_ids"], "tags.body_tag_ids", 0))
        tags.body_tag_ids.push_back(rd.Int(t["body_tag_ids"], id, "tags.body_tag_ids"));
      if (tags.body_tag_ids.empty())
        rd.Fail(t, "tags.body_tag_ids", "expected at least one tag id");
      tags.body_tag_size_m = rd.Optional(t, "body_tag_size_mm", "tags.", 0.0) * 1e-3;
      if (tags.body_tag_size_m < 0)
        rd.Fail(t["body_tag_size_mm"], "tags.body_tag_size_mm", "expected > 0");
      if (t["body_group"])
        tags.body_group_path = Resolve(base_dir, rd.String(t, t["body_group"], "tags.body_group"));
      if (t["body_R_group_rpy_deg"])
        tags.body_R_group =
            RpyDegToR(rd.Vec3(t, t["body_R_group_rpy_deg"], "tags.body_R_group_rpy_deg"));
      if (YAML::Node fr = t["foot_rotation"]) {
        if (!fr.IsScalar() || (fr.Scalar() != "true" && fr.Scalar() != "false"))
          rd.Fail(fr, "tags.foot_rotation", "expected true or false");
        tags.foot_rotation = fr.Scalar() == "true";
      }
      ex.tags = tags;
    }

    if (YAML::Node p = root["priors"]) {
      if (!p.IsMap()) rd.Fail(p, "priors", "expected a map with weight, links");
      rd.Keys(p, "priors.", {"weight", "links"});
      ex.prior_weight = rd.Optional(p, "weight", "priors.", 1.0);
      if (ex.prior_weight < 0) rd.Fail(p["weight"], "priors.weight", "expected >= 0");
      YAML::Node links = p["links"];
      if (!links || !links.IsSequence()) rd.Fail(p, "priors.links", "expected a list");
      for (std::size_t i = 0; i < links.size(); ++i) {
        const std::string key = "priors.links[" + std::to_string(i) + "].";
        YAML::Node l = links[i];
        if (!l.IsMap()) rd.Fail(l, key.substr(0, key.size() - 1), "expected a map");
        rd.Keys(l, key, {"link", "E_GPa", "E_rel_sigma", "extent_x_mm", "extent_z_mm", "wall_mm"});
        Experiment::SectionPrior sp;
        sp.link = rd.String(l, l["link"], key + "link");
        sp.E_Pa = rd.Optional(l, "E_GPa", key, 2.3) * 1e9;
        sp.E_rel_sigma = rd.Optional(l, "E_rel_sigma", key, 0.12);
        sp.extent_x_m = rd.Required(l, "extent_x_mm", key) * 1e-3;
        sp.extent_z_m = rd.Required(l, "extent_z_mm", key) * 1e-3;
        sp.wall_m = rd.Optional(l, "wall_mm", key, 0.0) * 1e-3;
        if (sp.E_Pa <= 0 || sp.E_rel_sigma <= 0 || sp.extent_x_m <= 0 || sp.extent_z_m <= 0 ||
            sp.wall_m < 0 || 2 * sp.wall_m >= std::min(sp.extent_x_m, sp.extent_z_m))
          rd.Fail(l, key.substr(0, key.size() - 1),
                  "expected E_GPa > 0, E_rel_sigma > 0, extents > 0 and 0 <= 2 wall < extents");
        ex.priors.push_back(sp);
      }
    }

    YAML::Node cases = root["cases"];
    if (!cases || !cases.IsSequence() || cases.size() == 0)
      rd.Fail(cases ? cases : root, "cases", "expected a non-empty list of cases");
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const YAML::Node c = cases[i];
      const std::string key = "cases[" + std::to_string(i) + "]";
      if (!c.IsMap()) rd.Fail(c, key, "expected a map");
      const std::string type = c["type"] ? rd.String(c, c["type"], key + ".type") : ex.type;
      if (type == "sag") {
        ex.sag_cases.push_back(ParseSagCase(rd, c, key, base_dir));
        continue;
      }
      if (type != "bench")
        rd.Fail(c["type"], key + ".type", "expected 'bench' or 'sag', got '" + type + "'");
      rd.Keys(c, key + ".",
              {"name", "type", "leg", "q_cmd_rad", "q_cmd_deg", "foot_target_mm", "load",
               "reference_load", "measured", "video"});
      BenchCase bc;
      bc.source_line = c.Mark().line + 1;
      bc.name = c["name"] ? rd.String(c, c["name"], key + ".name") : "case" + std::to_string(i + 1);
      bc.leg = rd.String(c, c["leg"], key + ".leg");
      int configs =
          (c["q_cmd_rad"] ? 1 : 0) + (c["q_cmd_deg"] ? 1 : 0) + (c["foot_target_mm"] ? 1 : 0);
      if (configs != 1)
        rd.Fail(c, key, "expected exactly one of q_cmd_rad, q_cmd_deg, foot_target_mm");
      if (c["q_cmd_rad"]) {
        std::vector<double> q = rd.List(c, c["q_cmd_rad"], key + ".q_cmd_rad", 0);
        bc.q_cmd_rad = Eigen::Map<Eigen::VectorXd>(q.data(), q.size());
      } else if (c["q_cmd_deg"]) {
        std::vector<double> q = rd.List(c, c["q_cmd_deg"], key + ".q_cmd_deg", 0);
        bc.q_cmd_rad = Eigen::Map<Eigen::VectorXd>(q.data(), q.size()) * kDegToRad;
      } else {
        bc.body_p_foot_target_m = rd.Vec3(c, c["foot_target_mm"], key + ".foot_target_mm") * 1e-3;
      }
      if (!c["load"]) rd.Fail(c, key + ".load", "missing (required)");
      ParseLoad(rd, c["load"], key + ".load", ex.gravity_mps2, &bc.force_N, &bc.mass_kg);
      if (c["reference_load"])
        ParseLoad(rd, c["reference_load"], key + ".reference_load", ex.gravity_mps2,
                  &bc.reference_force_N, nullptr);
      if (YAML::Node m = c["measured"]) {
        if (!m.IsMap())
          rd.Fail(m, key + ".measured", "expected {displacement_mm: [dx, dy, dz], sigma_mm: [..]}");
        rd.Keys(m, key + ".measured.",
                {"displacement_mm", "sigma_mm", "cov_mm2", "cov_static_mm2", "rotation_deg",
                 "sigma_deg", "cov_deg2", "cov_static_deg2"});
        bc.has_measurement = true;
        bc.measured_displacement_m =
            rd.Vec3(m, m["displacement_mm"], key + ".measured.displacement_mm") * 1e-3;
        if (m["sigma_mm"] && m["cov_mm2"])
          rd.Fail(m, key + ".measured", "give sigma_mm or cov_mm2, not both");
        if (m["sigma_mm"]) {
          Eigen::Vector3d s = rd.Vec3(m, m["sigma_mm"], key + ".measured.sigma_mm");
          if ((s.array() <= 0).any())
            rd.Fail(m["sigma_mm"], key + ".measured.sigma_mm", "expected 3 sigmas > 0 mm");
          bc.measurement_cov_m2 = (s * 1e-3).array().square().matrix().asDiagonal();
        } else if (m["cov_mm2"]) {
          bc.measurement_cov_m2 = Covariance(rd, m, "cov_mm2", key + ".measured.", 1e-6, true);
        }
        if (m["cov_static_mm2"]) {
          if (!m["cov_mm2"]) rd.Fail(m, key + ".measured", "cov_static_mm2 needs cov_mm2");
          bc.measurement_static_cov_m2 =
              Covariance(rd, m, "cov_static_mm2", key + ".measured.", 1e-6, false);
          if (!IsPositiveDefinite(bc.measurement_cov_m2 - bc.measurement_static_cov_m2))
            rd.Fail(m["cov_static_mm2"], key + ".measured.cov_static_mm2",
                    "expected the static-bias part of cov_mm2 (cov_mm2 - cov_static_mm2 "
                    "positive definite)");
        }
        if (m["rotation_deg"]) {
          bc.has_rotation = true;
          bc.measured_rotation_rad =
              rd.Vec3(m, m["rotation_deg"], key + ".measured.rotation_deg") * kDegToRad;
          if (bc.measured_rotation_rad.norm() > 3.14159265358979323846 / 2)
            rd.Fail(m["rotation_deg"], key + ".measured.rotation_deg",
                    "expected a rotation vector (axis * angle, deg) under 90 deg");
        }
        if (m["sigma_deg"] && m["cov_deg2"])
          rd.Fail(m, key + ".measured", "give sigma_deg or cov_deg2, not both");
        if ((m["sigma_deg"] || m["cov_deg2"]) && !bc.has_rotation)
          rd.Fail(m, key + ".measured", "sigma_deg / cov_deg2 given without rotation_deg");
        if (m["sigma_deg"]) {
          Eigen::Vector3d s = rd.Vec3(m, m["sigma_deg"], key + ".measured.sigma_deg");
          if ((s.array() <= 0).any())
            rd.Fail(m["sigma_deg"], key + ".measured.sigma_deg", "expected 3 sigmas > 0 deg");
          bc.rotation_cov_rad2 = (s * kDegToRad).array().square().matrix().asDiagonal();
        } else if (m["cov_deg2"]) {
          bc.rotation_cov_rad2 =
              Covariance(rd, m, "cov_deg2", key + ".measured.", kDegToRad * kDegToRad, true);
        }
        if (m["cov_static_deg2"]) {
          if (!m["cov_deg2"]) rd.Fail(m, key + ".measured", "cov_static_deg2 needs cov_deg2");
          bc.rotation_static_cov_rad2 = Covariance(rd, m, "cov_static_deg2", key + ".measured.",
                                                   kDegToRad * kDegToRad, false);
          if (!IsPositiveDefinite(bc.rotation_cov_rad2 - bc.rotation_static_cov_rad2))
            rd.Fail(m["cov_static_deg2"], key + ".measured.cov_static_deg2",
                    "expected the static-bias part of cov_deg2 (cov_deg2 - cov_static_deg2 "
                    "positive definite)");
        }
      }
      if (YAML::Node v = c["video"]) {
        if (!v.IsMap())
          rd.Fail(v, key + ".video",
                  "expected {tracks: FILE, unloaded_frames: [a, b], loaded_frames: [c, d]}");
        rd.Keys(v, key + ".video.", {"tracks", "unloaded_frames", "loaded_frames"});
        CaseVideo cv;
        cv.tracks_path = Resolve(base_dir, rd.String(v, v["tracks"], key + ".video.tracks"));
        cv.unloaded = rd.Range(v, v["unloaded_frames"], key + ".video.unloaded_frames");
        cv.loaded = rd.Range(v, v["loaded_frames"], key + ".video.loaded_frames");
        bc.video = cv;
      }
      ex.cases.push_back(std::move(bc));
    }
    // Case names are how reports, segments and videos refer to cases; a repeated
    // name (e.g. a YAML alias of one case) would also weight that case twice.
    std::map<std::string, int> first_line;
    auto unique = [&](const std::string& name, int line) {
      auto [it, inserted] = first_line.emplace(name, line);
      if (!inserted)
        throw ParseError{source + ":" + std::to_string(line) + ": cases: duplicate case name '" +
                         name + "' (first at line " + std::to_string(it->second) +
                         "); expected unique names"};
    };
    for (const BenchCase& c : ex.cases) unique(c.name, c.source_line);
    for (const SagCase& c : ex.sag_cases) unique(c.name, c.source_line);
    return ex;
  } catch (const ParseError& e) {
    return util::InvalidArgument(e.message);
  } catch (const YAML::Exception& e) {
    return util::InvalidArgument(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

util::Expected<Experiment> LoadExperiment(const std::string& path) {
  auto text =
      util::ReadYamlFile(path, "an experiment file (YAML)", path + ": cannot open experiment file");
  if (!text.ok()) return text.status();
  std::string base = fs::path(path).parent_path().string();
  return ParseExperimentYaml(*text, path, base.empty() ? "." : base);
}

namespace {
// Command angles inside the joints' limits (degrees typed into a rad field give 100 rad).
util::Status CheckJointLimits(const model::LegModel& leg, const Eigen::VectorXd& q,
                              const std::string& where) {
  for (int j = 0; j < q.size() && j < leg.num_joints(); ++j) {
    const model::Joint& jt = leg.joints[j];
    if (q[j] >= jt.lower_rad && q[j] <= jt.upper_rad) continue;
    return util::InvalidArgument(
        where + ": joint " + jt.name + " of leg " + leg.name + ": " + util::FormatDouble(q[j], 6) +
        " rad is outside its limits [" + util::FormatDouble(jt.lower_rad, 4) + ", " +
        util::FormatDouble(jt.upper_rad, 4) + "] rad (degrees given as q_cmd_rad? use q_cmd_deg)");
  }
  return util::Status::Ok();
}
}  // namespace

util::Status ResolveExperiment(const model::RobotModel& robot, Experiment* ex) {
  for (BenchCase& c : ex->cases) {
    const std::string where =
        ex->source_path + ":" + std::to_string(c.source_line) + ": case '" + c.name + "'";
    c.leg_index = robot.LegIndex(c.leg);
    if (c.leg_index < 0)
      return util::InvalidArgument(where + ": leg: unknown leg '" + c.leg + "' (robot has " +
                                   robot.LegNames() + ")");
    const model::LegModel& leg = robot.legs[c.leg_index];
    if (c.body_p_foot_target_m) {
      Eigen::VectorXd q = leg.q_nominal_rad.size() == leg.num_joints()
                              ? leg.q_nominal_rad
                              : Eigen::VectorXd::Zero(leg.num_joints());
      util::Status s = model::SolveRigidIk(leg, *c.body_p_foot_target_m, model::IkOptions{}, &q);
      if (!s.ok()) return util::InvalidArgument(where + ": foot_target_mm: " + s.message());
      c.q_cmd_rad = q;
    }
    if (c.q_cmd_rad.size() != leg.num_joints())
      return util::InvalidArgument(where + ": q_cmd: expected " + std::to_string(leg.num_joints()) +
                                   " joint angles for leg " + leg.name + ", got " +
                                   std::to_string(c.q_cmd_rad.size()));
    if (util::Status st = CheckJointLimits(leg, c.q_cmd_rad, where + ": q_cmd"); !st.ok())
      return st;
  }
  for (SagCase& c : ex->sag_cases) {
    const std::string where =
        ex->source_path + ":" + std::to_string(c.source_line) + ": case '" + c.name + "'";
    c.stance_indices.clear();
    for (const std::string& name : c.stance_legs) {
      const int l = robot.LegIndex(name);
      if (l < 0)
        return util::InvalidArgument(where + ": stance_legs: unknown leg '" + name +
                                     "' (robot has " + robot.LegNames() + ")");
      c.stance_indices.push_back(l);
    }
    c.q_cmd_rad.assign(robot.num_legs(), Eigen::VectorXd());
    for (int l = 0; l < robot.num_legs(); ++l) {
      const model::LegModel& leg = robot.legs[l];
      c.q_cmd_rad[l] = leg.q_nominal_rad.size() == leg.num_joints()
                           ? leg.q_nominal_rad
                           : Eigen::VectorXd::Zero(leg.num_joints());
    }
    for (const auto& [name, q] : c.q_cmd_given_rad) {
      const int l = robot.LegIndex(name);
      if (l < 0)
        return util::InvalidArgument(where + ": q_cmd." + name + ": unknown leg '" + name +
                                     "' (robot has " + robot.LegNames() + ")");
      if (q.size() != robot.legs[l].num_joints())
        return util::InvalidArgument(where + ": q_cmd." + name + ": expected " +
                                     std::to_string(robot.legs[l].num_joints()) +
                                     " joint angles, got " + std::to_string(q.size()));
      if (util::Status st = CheckJointLimits(robot.legs[l], q, where + ": q_cmd." + name); !st.ok())
        return st;
      c.q_cmd_rad[l] = q;
    }
  }
  return util::Status::Ok();
}

namespace {
std::string Relative(const std::string& p, const std::string& base_dir) {
  if (p.empty() || base_dir.empty()) return p;
  std::error_code ec;
  fs::path rel = fs::relative(fs::absolute(p), fs::absolute(base_dir), ec);
  return ec || rel.empty() ? p : rel.string();
}
std::string Num(double v) { return util::FormatDouble(v, 10); }
// 9 numbers, row-major, times scale.
std::string Matrix9(const Eigen::Matrix3d& M, double scale) {
  std::string out = "[";
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) out += (r || k ? ", " : "") + Num(M(r, k) * scale);
  return out + "]";
}
std::string Vec(const Eigen::Vector3d& v, double scale) {
  // + 0.0 turns -0 into 0 in the file.
  return "[" + Num(v.x() * scale + 0.0) + ", " + Num(v.y() * scale + 0.0) + ", " +
         Num(v.z() * scale + 0.0) + "]";
}
}  // namespace

std::string ExperimentToYaml(const Experiment& ex, const std::string& base_dir) {
  std::ostringstream os;
  os << "# Load-test experiment (format: docs/calibration.md). SI units unless a key says "
        "mm/deg.\n";
  os << "format_version: 1\n";
  if (!ex.name.empty()) os << "name: \"" << ex.name << "\"\n";
  os << "type: " << ex.type << "\n";
  if (!ex.robot_path.empty()) os << "robot: " << Relative(ex.robot_path, base_dir) << "\n";
  if (!ex.truth_robot_path.empty())
    os << "truth_robot: " << Relative(ex.truth_robot_path, base_dir) << "\n";
  if (!ex.camera_path.empty()) os << "camera: " << Relative(ex.camera_path, base_dir) << "\n";
  os << "gravity_mps2: " << Num(ex.gravity_mps2) << "\n";
  os << "default_sigma_mm: " << Num(ex.default_sigma_mm) << "\n";
  if (ex.tags) {
    const TagSetup& t = *ex.tags;
    Eigen::Vector3d ypr = t.body_R_group.eulerAngles(2, 1, 0) * (180.0 / 3.14159265358979323846);
    os << "tags:\n  family: " << t.family << "\n  foot_tag_size_mm: " << Num(t.tag_size_m * 1e3)
       << "\n  foot_tag_id: " << t.foot_tag_id << "\n  body_tag_ids: [";
    for (std::size_t i = 0; i < t.body_tag_ids.size(); ++i)
      os << (i ? ", " : "") << t.body_tag_ids[i];
    os << "]\n";
    if (t.body_tag_size_m > 0) os << "  body_tag_size_mm: " << Num(t.body_tag_size_m * 1e3) << "\n";
    if (!t.body_group_path.empty())
      os << "  body_group: " << Relative(t.body_group_path, base_dir) << "\n";
    os << "  body_R_group_rpy_deg: [" << Num(ypr[2]) << ", " << Num(ypr[1]) << ", " << Num(ypr[0])
       << "]\n";
    if (!t.foot_rotation) os << "  foot_rotation: false\n";
  }
  if (!ex.priors.empty()) {
    os << "priors:\n  weight: " << Num(ex.prior_weight) << "\n  links:\n";
    for (const auto& p : ex.priors)
      os << "    - {link: " << p.link << ", E_GPa: " << Num(p.E_Pa * 1e-9)
         << ", E_rel_sigma: " << Num(p.E_rel_sigma) << ", extent_x_mm: " << Num(p.extent_x_m * 1e3)
         << ", extent_z_mm: " << Num(p.extent_z_m * 1e3) << ", wall_mm: " << Num(p.wall_m * 1e3)
         << "}\n";
  }
  // Also for bench-only files when not the default (a plan made for a rotation sigma).
  if (ex.sag_cases.size() > 0 || ex.default_sigma_deg != Experiment{}.default_sigma_deg)
    os << "default_sigma_deg: " << Num(ex.default_sigma_deg) << "\n";
  os << "cases:\n";
  for (const SagCase& c : ex.sag_cases) {
    const double d = 180.0 / 3.14159265358979323846;
    os << "  - name: " << c.name
       << "\n    type: sag\n    climbing_angle_deg: " << Num(c.climbing_angle_rad * d)
       << "\n    stance_legs: [";
    for (std::size_t i = 0; i < c.stance_legs.size(); ++i)
      os << (i ? ", " : "") << c.stance_legs[i];
    os << "]\n";
    if (!c.q_cmd_given_rad.empty()) {
      os << "    q_cmd_rad: {";
      for (std::size_t i = 0; i < c.q_cmd_given_rad.size(); ++i) {
        os << (i ? ", " : "") << c.q_cmd_given_rad[i].first << ": [";
        const Eigen::VectorXd& q = c.q_cmd_given_rad[i].second;
        for (int j = 0; j < q.size(); ++j) os << (j ? ", " : "") << Num(q[j]);
        os << "]";
      }
      os << "}\n";
    }
    os << "    payload_kg: " << Num(c.payload_kg) << "\n";
    if (c.reference_payload_kg > 0)
      os << "    reference_payload_kg: " << Num(c.reference_payload_kg) << "\n";
    if (c.has_measurement) {
      const Eigen::Vector3d t = c.measured_pose_change.head<3>(),
                            r = c.measured_pose_change.tail<3>();
      os << "    measured: {translation_mm: " << Vec(t, 1e3) << ", rotation_deg: " << Vec(r, d);
      if (c.sigma_translation_m) os << ", sigma_mm: " << Vec(*c.sigma_translation_m, 1e3);
      if (c.sigma_rotation_rad) os << ", sigma_deg: " << Vec(*c.sigma_rotation_rad, d);
      os << "}\n";
    }
    if (c.video) {
      auto ids = [&](const std::vector<int>& v) {
        std::string out;
        for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + std::to_string(v[i]);
        return out;
      };
      os << "    video: {tracks: " << Relative(c.video->tracks_path, base_dir)
         << ", unloaded_frames: [" << c.video->unloaded.first << ", " << c.video->unloaded.last
         << "], loaded_frames: [" << c.video->loaded.first << ", " << c.video->loaded.last
         << "], surface_tags: [" << ids(c.video->surface_tag_ids) << "], body_tags: ["
         << ids(c.video->body_tag_ids) << "], tag_size_mm: " << Num(c.video->tag_size_m * 1e3)
         << "}\n";
    }
  }
  for (const BenchCase& c : ex.cases) {
    os << "  - name: " << c.name << "\n    leg: " << c.leg << "\n";
    if (ex.type != "bench") os << "    type: bench\n";
    if (c.q_cmd_rad.size() > 0) {
      os << "    q_cmd_rad: [";
      for (int j = 0; j < c.q_cmd_rad.size(); ++j) os << (j ? ", " : "") << Num(c.q_cmd_rad[j]);
      os << "]\n";
    } else if (c.body_p_foot_target_m) {
      os << "    foot_target_mm: " << Vec(*c.body_p_foot_target_m, 1e3) << "\n";
    }
    if (c.mass_kg > 0 && c.force_N.norm() > 0)
      os << "    load: {mass_kg: " << Num(c.mass_kg)
         << ", direction_body: " << Vec(c.force_N.normalized(), 1.0) << "}\n";
    else
      os << "    load: {force_N: " << Vec(c.force_N, 1.0) << "}\n";
    if (c.reference_force_N.norm() > 0)
      os << "    reference_load: {force_N: " << Vec(c.reference_force_N, 1.0) << "}\n";
    if (c.has_measurement) {
      os << "    measured: {displacement_mm: " << Vec(c.measured_displacement_m, 1e3);
      if (c.measurement_cov_m2.norm() > 0) {
        os << ", cov_mm2: " << Matrix9(c.measurement_cov_m2, 1e6);
        if (c.measurement_static_cov_m2.norm() > 0)
          os << ", cov_static_mm2: " << Matrix9(c.measurement_static_cov_m2, 1e6);
      }
      if (c.has_rotation) {
        const double d = 180.0 / 3.14159265358979323846;
        os << ", rotation_deg: " << Vec(c.measured_rotation_rad, d);
        if (c.rotation_cov_rad2.norm() > 0) {
          os << ", cov_deg2: " << Matrix9(c.rotation_cov_rad2, d * d);
          if (c.rotation_static_cov_rad2.norm() > 0)
            os << ", cov_static_deg2: " << Matrix9(c.rotation_static_cov_rad2, d * d);
        }
      }
      os << "}\n";
    }
    if (c.video) {
      os << "    video: {tracks: " << Relative(c.video->tracks_path, base_dir)
         << ", unloaded_frames: [" << c.video->unloaded.first << ", " << c.video->unloaded.last
         << "], loaded_frames: [" << c.video->loaded.first << ", " << c.video->loaded.last
         << "]}\n";
    }
  }
  return os.str();
}

util::Status SaveExperiment(const Experiment& ex, const std::string& path) {
  std::string base = fs::path(path).parent_path().string();
  FGC_RETURN_IF_ERROR(util::WriteFileAtomic(path, ExperimentToYaml(ex, base.empty() ? "." : base)));
  return util::Status::Ok();
}

}  // namespace fgc::calib
