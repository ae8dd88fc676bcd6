// The extension module fgc._fgc (re-exported by the package fgc): the error class and the
// helpers of common.h; each module of the toolkit binds itself in bind_*.cpp.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "fgc/util/runtime_paths.h"
#include "fgc/util/version.h"

#include "fgc/python/common.h"

namespace fgc::python {

int LegIndex(const model::RobotModel& robot, const py::object& leg) {
  if (py::isinstance<py::str>(leg)) return Value(robot.RequireLeg(leg.cast<std::string>()));
  const int i = leg.cast<int>();
  if (i < 0 || i >= robot.num_legs())
    throw py::index_error("leg index " + std::to_string(i) + " out of range (robot has " +
                          std::to_string(robot.num_legs()) + " legs: " + robot.LegNames() + ")");
  return i;
}

StanceSet ToStance(const model::RobotModel& robot, const py::object& stance) {
  if (stance.is_none()) return StanceSet::All(robot.num_legs());
  StanceSet st;
  if (py::isinstance<py::str>(stance)) {  // "RF,LH,RH" as the CLI's --stance
    std::string s = stance.cast<std::string>();
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t comma = s.find(',', start);
      const std::string name = s.substr(start, comma == std::string::npos ? comma : comma - start);
      if (!name.empty()) st.Set(Value(robot.RequireLeg(name)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    return st;
  }
  const py::sequence seq = stance.cast<py::sequence>();
  bool all_bool = seq.size() == static_cast<std::size_t>(robot.num_legs());
  for (const py::handle& h : seq)
    if (py::isinstance<py::str>(h)) all_bool = false;
  for (std::size_t i = 0; i < seq.size(); ++i) {
    if (all_bool)
      st.Set(static_cast<int>(i), seq[i].cast<bool>());
    else
      st.Set(LegIndex(robot, seq[i]));
  }
  return st;
}

py::list StanceNames(const model::RobotModel& robot, const StanceSet& stance) {
  py::list names;
  for (int i = 0; i < robot.num_legs(); ++i)
    if (stance.Has(i)) names.append(robot.legs[i].name);
  return names;
}

LegVectors ToLegVectors(const model::RobotModel& robot, const LegRows& rows, const char* what) {
  if (rows.rows() != robot.num_legs())
    throw py::value_error(std::string(what) + ": expected an array of shape (" +
                          std::to_string(robot.num_legs()) + ", 3), one row per leg (" +
                          robot.LegNames() + "), got " + std::to_string(rows.rows()) + " rows");
  LegVectors v = ZeroLegVectors();
  for (int i = 0; i < robot.num_legs(); ++i) v[i] = rows.row(i).transpose();
  return v;
}

LegRows FromLegVectors(const LegVectors& v, int n) {
  LegRows rows(n, 3);
  for (int i = 0; i < n; ++i) rows.row(i) = v[i].transpose();
  return rows;
}

py::object JsonToPy(const nlohmann::json& j) {
  // NaN / inf (not JSON) are written as null by dump(); json.loads gives None for them.
  return py::module_::import("json").attr("loads")(j.dump());
}

}  // namespace fgc::python

PYBIND11_MODULE(_fgc, m) {
  namespace py = pybind11;
  using namespace fgc::python;
  m.doc() =
      "fgc-toolkit: stiffness calibration and feedforward gravity compensation (FGC) of legged "
      "climbing robots. SI units (m, N, rad, s) and body-frame vectors unless a name says "
      "otherwise; see docs/library.md.";
  // Recoverable failures (bad file, unknown leg, no convergence, ...): the same one-line message
  // as the CLI's "fgc: error: <message>".
  py::register_exception<fgc::util::Error>(m, "Error", PyExc_RuntimeError);
  m.attr("__version__") = fgc::util::ToolVersion();
  m.attr("__git_revision__") = fgc::util::GitRevision();
  m.def(
      "data_dir",
      [] {
        if (const char* env = std::getenv("FGC_DATA_DIR"); env != nullptr && *env != '\0')
          return std::string(env);
        // Relative to this module, no path compiled in: build/python/fgc/_fgc.so ->
        // build/share/fgc; PREFIX/lib/python3.X/site-packages/fgc/_fgc.so -> PREFIX/share/fgc.
        const std::filesystem::path here = fgc::util::LibraryDir();
        for (const char* up : {"../../share/fgc", "../../../../share/fgc"}) {
          const std::filesystem::path p = (here / up).lexically_normal();
          if (std::filesystem::is_directory(p / "robots")) return p.string();
        }
        return (here / "../../share/fgc").lexically_normal().string();
      },
      "The bundled data folder (robots/, samples/, experiments/): $FGC_DATA_DIR, else share/fgc "
      "found relative to this module (build/share/fgc in the build tree, PREFIX/share/fgc "
      "installed).");
  BindModel(m);
  BindFgc(m);
  BindCalib(m);
  BindAnalysis(m);
  BindVision(m);
}
