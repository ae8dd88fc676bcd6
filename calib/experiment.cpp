#include "fgc/calib/experiment.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "fgc/model/leg_ik.h"
#include "fgc/util/atomic_file.h"
#include "fgc/util/csv.h"
#include "fgc/util/input_file.h"
#include "fgc/util/units.h"
#include "fgc/util/yaml_reader.h"

namespace fgc::calib {
namespace {

namespace fs = std::filesystem;
constexpr double kMaxInt = 2147483647.0;  // ids and frame numbers must fit an int

using util::NumberSpec;
using util::YamlReader;

bool IsPositiveDefinite(const Eigen::Matrix3d& M) {
  Eigen::LLT<Eigen::Matrix3d> llt(0.5 * (M + M.transpose()));
  return llt.info() == Eigen::Success && (M - M.transpose()).norm() <= 1e-9 * M.norm();
}

util::Expected<Eigen::Vector3d> Vec3(const YamlReader& map, const std::string& key,
                                     const NumberSpec& spec = NumberSpec::Finite()) {
  FGC_ASSIGN_OR_RETURN(const std::vector<double> v, map.Doubles(key, 3, spec));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

util::Expected<Eigen::VectorXd> VecX(const YamlReader& n, const NumberSpec& spec) {
  FGC_ASSIGN_OR_RETURN(std::vector<double> v, n.AsDoubles(0, spec));
  return Eigen::VectorXd(
      Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
}

// Three standard deviations > 0, in the file's unit, times `to_si`.
util::Expected<Eigen::Vector3d> Sigmas(const YamlReader& map, const std::string& key,
                                       const std::string& unit, double to_si) {
  FGC_ASSIGN_OR_RETURN(const Eigen::Vector3d s, Vec3(map, key));
  if ((s.array() <= 0).any()) return map[key].Error("expected 3 sigmas > 0 " + unit);
  return Eigen::Vector3d(s * to_si);
}

// A covariance given as 9 numbers, row-major, times `scale` (to SI): symmetric,
// and positive definite (or semi-definite when !definite).
util::Expected<Eigen::Matrix3d> Covariance(const YamlReader& m, const std::string& key,
                                           double scale, bool definite) {
  FGC_ASSIGN_OR_RETURN(std::vector<double> v, m.Doubles(key, 9));
  Eigen::Matrix3d cov = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v.data()) * scale;
  const bool symmetric = (cov - cov.transpose()).norm() <= 1e-9 * cov.norm();
  const bool ok =
      definite ? IsPositiveDefinite(cov)
               : symmetric &&
                     Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvalues().minCoeff() >=
                         -1e-12 * cov.norm();
  if (!ok)
    return m[key].Error(std::string("expected a symmetric positive-") +
                        (definite ? "definite" : "semidefinite") + " 3x3 matrix (row-major)");
  return cov;
}

util::Expected<FrameRange> Frames(const YamlReader& map, const std::string& key) {
  FGC_ASSIGN_OR_RETURN(const std::vector<double> v, map.Doubles(key, 2));
  if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || v[0] < 0 || v[1] < v[0] ||
      v[1] > kMaxInt)
    return map[key].Error(
        "expected [first, last] frame indices with 0 <= first <= last <= 2147483647");
  return FrameRange{static_cast<int>(v[0]), static_cast<int>(v[1])};
}

std::string Resolve(const std::string& base_dir, const std::string& p) {
  if (p.empty() || fs::path(p).is_absolute()) return p;
  return (fs::path(base_dir) / p).lexically_normal().string();
}

util::Expected<std::string> PathOr(const YamlReader& map, const std::string& key,
                                   const std::string& base_dir) {
  FGC_ASSIGN_OR_RETURN(const std::string p, map.StringOr(key, ""));
  return Resolve(base_dir, p);
}

Eigen::Matrix3d RpyDegToR(const Eigen::Vector3d& rpy_deg) {
  Eigen::Vector3d r = rpy_deg * util::kRadPerDeg;
  return (Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Load block: {force_N: [..]} or {mass_kg: m, direction_body: [..]}.
util::Status ParseLoad(const YamlReader& n, double g, Eigen::Vector3d* force, double* mass) {
  FGC_RETURN_IF_ERROR(
      n.RequireKeys({"force_N", "mass_kg", "direction_body"},
                    "{force_N: [fx, fy, fz]} or {mass_kg: m, direction_body: [x, y, z]}"));
  if (n.Has("force_N")) {
    if (n.Has("mass_kg")) return n.Error("give either force_N or mass_kg, not both");
    FGC_ASSIGN_OR_RETURN(*force, Vec3(n, "force_N"));
    return util::Status::Ok();
  }
  FGC_ASSIGN_OR_RETURN(const double m,
                       n.Double("mass_kg", NumberSpec::AtLeast(0).Expect("a mass >= 0 kg")));
  FGC_ASSIGN_OR_RETURN(const Eigen::Vector3d dir, Vec3(n, "direction_body"));
  if (dir.norm() < 1e-12) return n["direction_body"].Error("expected a non-zero direction");
  *force = m * g * dir.normalized();
  if (mass) *mass = m;
  return util::Status::Ok();
}

// Integer tag ids, at least one.
util::Expected<std::vector<int>> TagIds(const YamlReader& map, const std::string& key,
                                        const NumberSpec& spec) {
  FGC_ASSIGN_OR_RETURN(const std::vector<double> d, map.Doubles(key, 0, spec));
  if (d.empty()) return map[key].Error("expected a non-empty list of tag ids");
  return std::vector<int>(d.begin(), d.end());
}

const NumberSpec& SagTagId() {
  static const NumberSpec spec =
      NumberSpec::Integer(0, kMaxInt).Expect("integer tag ids in 0..2147483647");
  return spec;
}

// tracks, unloaded_frames and loaded_frames: what a bench and a sag case's video share.
template <typename Video>
util::Status ParseTracksAndFrames(const YamlReader& v, const std::string& base_dir, Video* out) {
  FGC_ASSIGN_OR_RETURN(const std::string tracks, v.String("tracks"));
  out->tracks_path = Resolve(base_dir, tracks);
  FGC_ASSIGN_OR_RETURN(out->unloaded, Frames(v, "unloaded_frames"));
  FGC_ASSIGN_OR_RETURN(out->loaded, Frames(v, "loaded_frames"));
  return util::Status::Ok();
}

util::Expected<SagVideo> ParseSagVideo(const YamlReader& v, const std::string& base_dir) {
  FGC_RETURN_IF_ERROR(v.RequireKeys(
      {"tracks", "unloaded_frames", "loaded_frames", "surface_tags", "body_tags", "tag_size_mm"},
      "{tracks, unloaded_frames, loaded_frames, surface_tags, body_tags, tag_size_mm}"));
  SagVideo sv;
  FGC_RETURN_IF_ERROR(ParseTracksAndFrames(v, base_dir, &sv));
  FGC_ASSIGN_OR_RETURN(sv.surface_tag_ids, TagIds(v, "surface_tags", SagTagId()));
  FGC_ASSIGN_OR_RETURN(sv.body_tag_ids, TagIds(v, "body_tags", SagTagId()));
  for (int id : sv.body_tag_ids)
    if (std::find(sv.surface_tag_ids.begin(), sv.surface_tag_ids.end(), id) !=
        sv.surface_tag_ids.end())
      return v["body_tags"].Error("tag " + std::to_string(id) + " is also a surface tag");
  FGC_ASSIGN_OR_RETURN(sv.tag_size_m,
                       v.Double("tag_size_mm", NumberSpec::Positive().Unit("mm", 1e-3)));
  return sv;
}

util::Status ParseSagMeasured(const YamlReader& m, SagCase* sc) {
  FGC_RETURN_IF_ERROR(
      m.RequireKeys({"translation_mm", "rotation_deg", "sigma_mm", "sigma_deg"},
                    "{translation_mm: [dx, dy, dz], rotation_deg: [droll, dpitch, dyaw]}"));
  sc->has_measurement = true;
  FGC_ASSIGN_OR_RETURN(const Eigen::Vector3d t, Vec3(m, "translation_mm"));
  FGC_ASSIGN_OR_RETURN(const Eigen::Vector3d r, Vec3(m, "rotation_deg"));
  sc->measured_pose_change.head<3>() = t * 1e-3;
  sc->measured_pose_change.tail<3>() = r * util::kRadPerDeg;
  if (m.Has("sigma_mm")) {
    FGC_ASSIGN_OR_RETURN(sc->sigma_translation_m, Sigmas(m, "sigma_mm", "mm", 1e-3));
  }
  if (m.Has("sigma_deg")) {
    FGC_ASSIGN_OR_RETURN(sc->sigma_rotation_rad, Sigmas(m, "sigma_deg", "deg", util::kRadPerDeg));
  }
  return util::Status::Ok();
}

// The commanded angles of a sag case: 'nominal' or a map leg -> angles, in rad or deg.
util::Status ParseSagCommands(const YamlReader& c, SagCase* sc) {
  if (c.Has("q_cmd_rad") && c.Has("q_cmd_deg"))
    return c.Error("give q_cmd_rad or q_cmd_deg, not both");
  for (const char* qk : {"q_cmd_rad", "q_cmd_deg"}) {
    const YamlReader q = c[qk];
    if (!q.IsDefined() || (q.IsScalar() && q.Scalar() == "nominal")) continue;
    FGC_RETURN_IF_ERROR(q.RequireMap("'nominal' or a map leg -> [q1, q2, ...]"));
    sc->q_cmd_given_line = q.line();
    const NumberSpec spec = std::string(qk) == "q_cmd_deg"
                                ? NumberSpec::Finite().Unit("deg", util::kRadPerDeg)
                                : NumberSpec::Finite();
    FGC_ASSIGN_OR_RETURN(const auto entries, q.Entries());
    for (const auto& [leg, angles] : entries) {
      FGC_ASSIGN_OR_RETURN(Eigen::VectorXd v, VecX(angles, spec));
      sc->q_cmd_given_rad.emplace_back(leg, std::move(v));
    }
  }
  return util::Status::Ok();
}

// One `type: sag` case (format: docs/calibration.md, "Sag test").
util::Expected<SagCase> ParseSagCase(const YamlReader& c, const std::string& base_dir) {
  FGC_RETURN_IF_ERROR(c.CheckKeys({"name", "type", "climbing_angle_deg", "climbing_angle_rad",
                                   "stance_legs", "q_cmd_rad", "q_cmd_deg", "payload_kg",
                                   "reference_payload_kg", "video", "measured"}));
  SagCase sc;
  sc.source_line = c.line();
  FGC_ASSIGN_OR_RETURN(sc.name, c.StringOr("name", c.path()));
  if (c.Has("climbing_angle_deg") && c.Has("climbing_angle_rad"))
    return c.Error("give climbing_angle_deg or climbing_angle_rad, not both");
  if (c.Has("climbing_angle_deg")) {
    FGC_ASSIGN_OR_RETURN(
        sc.climbing_angle_rad,
        c.Double("climbing_angle_deg", NumberSpec::Finite().Unit("deg", util::kRadPerDeg)));
  } else if (c.Has("climbing_angle_rad")) {
    FGC_ASSIGN_OR_RETURN(sc.climbing_angle_rad, c.Double("climbing_angle_rad"));
  } else {
    return c["climbing_angle_deg"].Error("missing (required; 0 floor, 90 wall, 180 ceiling)");
  }
  FGC_ASSIGN_OR_RETURN(const YamlReader st, c.NonEmptyList("stance_legs", "leg names"));
  for (std::size_t i = 0; i < st.size(); ++i) {
    FGC_ASSIGN_OR_RETURN(sc.stance_legs.emplace_back(), st[i].AsString());
  }
  FGC_RETURN_IF_ERROR(ParseSagCommands(c, &sc));
  FGC_ASSIGN_OR_RETURN(sc.payload_kg, c.Double("payload_kg"));
  FGC_ASSIGN_OR_RETURN(sc.reference_payload_kg, c.DoubleOr("reference_payload_kg", 0.0));
  if (sc.payload_kg < 0 || sc.reference_payload_kg < 0 || sc.payload_kg == sc.reference_payload_kg)
    return c["payload_kg"].Error(
        "expected payload_kg >= 0, reference_payload_kg >= 0 and different from it");
  if (c.Has("video")) {
    FGC_ASSIGN_OR_RETURN(sc.video, ParseSagVideo(c["video"], base_dir));
  }
  if (c.Has("measured")) FGC_RETURN_IF_ERROR(ParseSagMeasured(c["measured"], &sc));
  return sc;
}

// A bench case's foot rotation: rotation_deg with sigma_deg or cov_deg2 (+ cov_static_deg2).
util::Status ParseBenchRotation(const YamlReader& m, BenchCase* bc) {
  if (m.Has("rotation_deg")) {
    bc->has_rotation = true;
    FGC_ASSIGN_OR_RETURN(
        bc->measured_rotation_rad,
        Vec3(m, "rotation_deg", NumberSpec::Finite().Unit("deg", util::kRadPerDeg)));
    if (bc->measured_rotation_rad.norm() > util::kPi / 2)
      return m["rotation_deg"].Error("expected a rotation vector (axis * angle, deg) under 90 deg");
  }
  if (m.Has("sigma_deg") && m.Has("cov_deg2"))
    return m.Error("give sigma_deg or cov_deg2, not both");
  if ((m.Has("sigma_deg") || m.Has("cov_deg2")) && !bc->has_rotation)
    return m.Error("sigma_deg / cov_deg2 given without rotation_deg");
  if (m.Has("sigma_deg")) {
    FGC_ASSIGN_OR_RETURN(const Eigen::Vector3d s, Sigmas(m, "sigma_deg", "deg", util::kRadPerDeg));
    bc->rotation_cov_rad2 = s.array().square().matrix().asDiagonal();
  } else if (m.Has("cov_deg2")) {
    FGC_ASSIGN_OR_RETURN(bc->rotation_cov_rad2,
                         Covariance(m, "cov_deg2", util::kRadPerDeg * util::kRadPerDeg, true));
  }
  if (m.Has("cov_static_deg2")) {
    if (!m.Has("cov_deg2")) return m.Error("cov_static_deg2 needs cov_deg2");
    FGC_ASSIGN_OR_RETURN(
        bc->rotation_static_cov_rad2,
        Covariance(m, "cov_static_deg2", util::kRadPerDeg * util::kRadPerDeg, false));
    if (!IsPositiveDefinite(bc->rotation_cov_rad2 - bc->rotation_static_cov_rad2))
      return m["cov_static_deg2"].Error(
          "expected the static-bias part of cov_deg2 (cov_deg2 - cov_static_deg2 positive "
          "definite)");
  }
  return util::Status::Ok();
}

util::Status ParseBenchMeasured(const YamlReader& m, BenchCase* bc) {
  FGC_RETURN_IF_ERROR(m.RequireKeys({"displacement_mm", "sigma_mm", "cov_mm2", "cov_static_mm2",
                                     "rotation_deg", "sigma_deg", "cov_deg2", "cov_static_deg2"},
                                    "{displacement_mm: [dx, dy, dz], sigma_mm: [..]}"));
  bc->has_measurement = true;
  FGC_ASSIGN_OR_RETURN(bc->measured_displacement_m,
                       Vec3(m, "displacement_mm", NumberSpec::Finite().Unit("mm", 1e-3)));
  if (m.Has("sigma_mm") && m.Has("cov_mm2")) return m.Error("give sigma_mm or cov_mm2, not both");
  if (m.Has("sigma_mm")) {
    FGC_ASSIGN_OR_RETURN(const Eigen::Vector3d s, Sigmas(m, "sigma_mm", "mm", 1e-3));
    bc->measurement_cov_m2 = s.array().square().matrix().asDiagonal();
  } else if (m.Has("cov_mm2")) {
    FGC_ASSIGN_OR_RETURN(bc->measurement_cov_m2, Covariance(m, "cov_mm2", 1e-6, true));
  }
  if (m.Has("cov_static_mm2")) {
    if (!m.Has("cov_mm2")) return m.Error("cov_static_mm2 needs cov_mm2");
    FGC_ASSIGN_OR_RETURN(bc->measurement_static_cov_m2,
                         Covariance(m, "cov_static_mm2", 1e-6, false));
    if (!IsPositiveDefinite(bc->measurement_cov_m2 - bc->measurement_static_cov_m2))
      return m["cov_static_mm2"].Error(
          "expected the static-bias part of cov_mm2 (cov_mm2 - cov_static_mm2 positive definite)");
  }
  return ParseBenchRotation(m, bc);
}

util::Expected<CaseVideo> ParseCaseVideo(const YamlReader& v, const std::string& base_dir) {
  FGC_RETURN_IF_ERROR(
      v.RequireKeys({"tracks", "unloaded_frames", "loaded_frames"},
                    "{tracks: FILE, unloaded_frames: [a, b], loaded_frames: [c, d]}"));
  CaseVideo cv;
  FGC_RETURN_IF_ERROR(ParseTracksAndFrames(v, base_dir, &cv));
  return cv;
}

// One bench case (`index` names it when it has no name).
util::Expected<BenchCase> ParseBenchCase(const YamlReader& c, std::size_t index, double g,
                                         const std::string& base_dir) {
  FGC_RETURN_IF_ERROR(
      c.CheckKeys({"name", "type", "leg", "q_cmd_rad", "q_cmd_deg", "foot_target_mm", "load",
                   "reference_load", "measured", "video"}));
  BenchCase bc;
  bc.source_line = c.line();
  FGC_ASSIGN_OR_RETURN(bc.name, c.StringOr("name", "case" + std::to_string(index + 1)));
  FGC_ASSIGN_OR_RETURN(bc.leg, c.String("leg"));
  const int configs = c.Has("q_cmd_rad") + c.Has("q_cmd_deg") + c.Has("foot_target_mm");
  if (configs != 1) return c.Error("expected exactly one of q_cmd_rad, q_cmd_deg, foot_target_mm");
  if (c.Has("q_cmd_rad")) {
    FGC_ASSIGN_OR_RETURN(bc.q_cmd_rad, VecX(c["q_cmd_rad"], NumberSpec::Finite()));
  } else if (c.Has("q_cmd_deg")) {
    FGC_ASSIGN_OR_RETURN(bc.q_cmd_rad,
                         VecX(c["q_cmd_deg"], NumberSpec::Finite().Unit("deg", util::kRadPerDeg)));
  } else {
    FGC_ASSIGN_OR_RETURN(bc.body_p_foot_target_m,
                         Vec3(c, "foot_target_mm", NumberSpec::Finite().Unit("mm", 1e-3)));
  }
  FGC_ASSIGN_OR_RETURN(const YamlReader load, c.Required("load"));
  FGC_RETURN_IF_ERROR(ParseLoad(load, g, &bc.force_N, &bc.mass_kg));
  if (c.Has("reference_load"))
    FGC_RETURN_IF_ERROR(ParseLoad(c["reference_load"], g, &bc.reference_force_N, nullptr));
  if (c.Has("measured")) FGC_RETURN_IF_ERROR(ParseBenchMeasured(c["measured"], &bc));
  if (c.Has("video")) {
    FGC_ASSIGN_OR_RETURN(bc.video, ParseCaseVideo(c["video"], base_dir));
  }
  return bc;
}

// Top-level scalars: version, name, default case type, files, gravity, default sigmas.
util::Status ParseHeader(const YamlReader& root, const std::string& base_dir, Experiment* ex) {
  FGC_RETURN_IF_ERROR(root.RequireKeys(
      {"format_version", "name", "type", "robot", "truth_robot", "camera", "gravity_mps2",
       "default_sigma_mm", "default_sigma_deg", "tags", "priors", "cases"},
      "a map with format_version, cases"));
  FGC_ASSIGN_OR_RETURN(const double version, root.Double("format_version"));
  if (version != 1) return root["format_version"].ErrorExpected("1");
  FGC_ASSIGN_OR_RETURN(ex->name, root.StringOr("name", ""));
  FGC_ASSIGN_OR_RETURN(ex->type, root.StringOr("type", ex->type));
  if (ex->type != "bench" && ex->type != "sag")
    return root["type"].ErrorExpected(
        "'bench' (single-leg bench test) or 'sag' (whole-robot sag test)");
  FGC_ASSIGN_OR_RETURN(ex->robot_path, PathOr(root, "robot", base_dir));
  FGC_ASSIGN_OR_RETURN(ex->truth_robot_path, PathOr(root, "truth_robot", base_dir));
  FGC_ASSIGN_OR_RETURN(ex->camera_path, PathOr(root, "camera", base_dir));
  FGC_ASSIGN_OR_RETURN(ex->gravity_mps2,
                       root.DoubleOr("gravity_mps2", 9.81, NumberSpec::Positive()));
  FGC_ASSIGN_OR_RETURN(ex->default_sigma_mm,
                       root.DoubleOr("default_sigma_mm", 0.05, NumberSpec::Positive().Unit("mm")));
  FGC_ASSIGN_OR_RETURN(ex->default_sigma_deg, root.DoubleOr("default_sigma_deg", 0.02,
                                                            NumberSpec::Positive().Unit("deg")));
  return util::Status::Ok();
}

util::Expected<TagSetup> ParseTags(const YamlReader& t, const std::string& base_dir) {
  FGC_RETURN_IF_ERROR(
      t.RequireKeys({"family", "foot_tag_size_mm", "foot_tag_id", "body_tag_ids",
                     "body_tag_size_mm", "body_group", "body_R_group_rpy_deg", "foot_rotation"}));
  const NumberSpec id_spec = NumberSpec::AnyInteger().Expect("an integer id");
  TagSetup tags;
  FGC_ASSIGN_OR_RETURN(tags.family, t.StringOr("family", tags.family));
  FGC_ASSIGN_OR_RETURN(tags.tag_size_m,
                       t.Double("foot_tag_size_mm", NumberSpec::Positive().Unit("mm", 1e-3)));
  FGC_ASSIGN_OR_RETURN(tags.foot_tag_id, t.Int("foot_tag_id", id_spec));
  FGC_ASSIGN_OR_RETURN(const std::vector<double> ids, t.Doubles("body_tag_ids", 0, id_spec));
  if (ids.empty()) return t["body_tag_ids"].Error("expected at least one tag id");
  tags.body_tag_ids.assign(ids.begin(), ids.end());
  FGC_ASSIGN_OR_RETURN(
      tags.body_tag_size_m,
      t.DoubleOr("body_tag_size_mm", 0.0, NumberSpec::NonNegative().Unit("mm", 1e-3)));
  FGC_ASSIGN_OR_RETURN(tags.body_group_path, PathOr(t, "body_group", base_dir));
  if (t.Has("body_R_group_rpy_deg")) {
    FGC_ASSIGN_OR_RETURN(const Eigen::Vector3d rpy, Vec3(t, "body_R_group_rpy_deg"));
    tags.body_R_group = RpyDegToR(rpy);
  }
  FGC_ASSIGN_OR_RETURN(tags.foot_rotation, t.BoolOr("foot_rotation", tags.foot_rotation));
  return tags;
}

util::Status ParsePriors(const YamlReader& p, Experiment* ex) {
  FGC_RETURN_IF_ERROR(p.RequireKeys({"weight", "links"}, "a map with weight, links"));
  FGC_ASSIGN_OR_RETURN(ex->prior_weight, p.DoubleOr("weight", 1.0, NumberSpec::NonNegative()));
  FGC_ASSIGN_OR_RETURN(const YamlReader links, p.Required("links"));
  if (!links.IsSequence()) return links.ErrorExpected("a list");
  for (std::size_t i = 0; i < links.size(); ++i) {
    const YamlReader l = links[i];
    FGC_RETURN_IF_ERROR(
        l.RequireKeys({"link", "E_GPa", "E_rel_sigma", "extent_x_mm", "extent_z_mm", "wall_mm"}));
    const NumberSpec mm = NumberSpec::Finite().Unit("mm", 1e-3);
    Experiment::SectionPrior sp;
    FGC_ASSIGN_OR_RETURN(sp.link, l.String("link"));
    FGC_ASSIGN_OR_RETURN(sp.E_Pa,
                         l.DoubleOr("E_GPa", 2.3e9, NumberSpec::Finite().Unit("GPa", 1e9)));
    FGC_ASSIGN_OR_RETURN(sp.E_rel_sigma, l.DoubleOr("E_rel_sigma", 0.12));
    FGC_ASSIGN_OR_RETURN(sp.extent_x_m, l.Double("extent_x_mm", mm));
    FGC_ASSIGN_OR_RETURN(sp.extent_z_m, l.Double("extent_z_mm", mm));
    FGC_ASSIGN_OR_RETURN(sp.wall_m, l.DoubleOr("wall_mm", 0.0, mm));
    if (sp.E_Pa <= 0 || sp.E_rel_sigma <= 0 || sp.extent_x_m <= 0 || sp.extent_z_m <= 0 ||
        sp.wall_m < 0 || 2 * sp.wall_m >= std::min(sp.extent_x_m, sp.extent_z_m))
      return l.Error("expected E_GPa > 0, E_rel_sigma > 0, extents > 0 and 0 <= 2 wall < extents");
    ex->priors.push_back(sp);
  }
  return util::Status::Ok();
}

util::Status ParseCases(const YamlReader& root, const std::string& base_dir, Experiment* ex) {
  FGC_ASSIGN_OR_RETURN(const YamlReader cases, root.NonEmptyList("cases", "cases"));
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const YamlReader c = cases[i];
    FGC_RETURN_IF_ERROR(c.RequireMap());
    FGC_ASSIGN_OR_RETURN(const std::string type, c.StringOr("type", ex->type));
    if (type == "sag") {
      FGC_ASSIGN_OR_RETURN(SagCase sc, ParseSagCase(c, base_dir));
      ex->sag_cases.push_back(std::move(sc));
    } else if (type == "bench") {
      FGC_ASSIGN_OR_RETURN(BenchCase bc, ParseBenchCase(c, i, ex->gravity_mps2, base_dir));
      ex->cases.push_back(std::move(bc));
    } else {
      return c["type"].ErrorExpected("'bench' or 'sag'");
    }
  }
  // Case names are how reports, segments and videos refer to cases; a repeated
  // name (e.g. a YAML alias of one case) would also weight that case twice.
  std::map<std::string, int> first_line;
  auto unique = [&](const std::string& name, int line) {
    auto [it, inserted] = first_line.emplace(name, line);
    if (inserted) return util::Status::Ok();
    return cases.ErrorAtLine(line, "duplicate case name '" + name + "' (first at line " +
                                       std::to_string(it->second) + "); expected unique names");
  };
  for (const BenchCase& c : ex->cases) FGC_RETURN_IF_ERROR(unique(c.name, c.source_line));
  for (const SagCase& c : ex->sag_cases) FGC_RETURN_IF_ERROR(unique(c.name, c.source_line));
  return util::Status::Ok();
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
  FGC_ASSIGN_OR_RETURN(const YamlReader root, YamlReader::Parse(text, source));
  Experiment ex;
  ex.source_path = source;
  FGC_RETURN_IF_ERROR(ParseHeader(root, base_dir, &ex));
  if (root.Has("tags")) {
    FGC_ASSIGN_OR_RETURN(ex.tags, ParseTags(root["tags"], base_dir));
  }
  if (root.Has("priors")) FGC_RETURN_IF_ERROR(ParsePriors(root["priors"], &ex));
  FGC_RETURN_IF_ERROR(ParseCases(root, base_dir, &ex));
  return ex;
}

util::Expected<Experiment> LoadExperiment(const std::string& path) {
  FGC_ASSIGN_OR_RETURN(const std::string text,
                       util::ReadYamlFile(path, "an experiment file (YAML)",
                                          path + ": cannot open experiment file"));
  std::string base = fs::path(path).parent_path().string();
  return ParseExperimentYaml(text, path, base.empty() ? "." : base);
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
    Eigen::Vector3d ypr = t.body_R_group.eulerAngles(2, 1, 0) * util::kDegPerRad;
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
    const double d = util::kDegPerRad;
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
        const double d = util::kDegPerRad;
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
