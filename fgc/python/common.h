#pragma once
// Shared helpers of the Python bindings (module fgc._fgc): the error route (util::Status ->
// fgc.Error), keyword-argument construction of options structs, leg / stance arguments, and
// nlohmann::json -> Python objects. Only the binding sources include this.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "fgc/model/robot_model.h"
#include "fgc/stance.h"
#include "fgc/util/status.h"

namespace fgc::python {

namespace py = pybind11;

// The robot as Python holds it: shared, so solvers built from it can keep it alive.
using RobotPtr = std::shared_ptr<model::RobotModel>;

// One row per leg, (n, 3): feet positions (m) or forces (N).
using LegRows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// A failed Status becomes fgc.Error (util::Error, registered in module.cpp) with the same
// one-line message the CLI prints after "fgc: error: ".
inline void Check(const util::Status& s) { util::ThrowIfError(s); }
template <typename T>
T Value(util::Expected<T>&& e) {
  return util::ValueOrThrow(std::move(e));
}

// Options validation as the CLI does before running (fgc.Error with Validate()'s message).
template <typename Options>
void CheckOptions(const Options& o) {
  Check(o.Validate());
}

// Leg by index or name ("unknown leg 'X' (robot has LF, RF, ...)" as the library says it).
int LegIndex(const model::RobotModel& robot, const py::object& leg);

// Stance set from leg names, a sequence of bools (one per leg) or None (all legs).
StanceSet ToStance(const model::RobotModel& robot, const py::object& stance);
py::list StanceNames(const model::RobotModel& robot, const StanceSet& stance);

// (n, 3) array -> LegVectors (n = the robot's legs).
LegVectors ToLegVectors(const model::RobotModel& robot, const LegRows& rows, const char* what);
LegRows FromLegVectors(const LegVectors& v, int n);

// nlohmann::json -> dict / list / float ... (through the json module: exact for doubles).
py::object JsonToPy(const nlohmann::json& j);

// Binds `T` with def_readwrite fields added by the caller and a constructor taking every field
// as a keyword argument (unknown names: TypeError), and a readable __repr__.
template <typename T>
py::class_<T> OptionsClass(py::module_& m, const char* name, const char* doc) {
  py::class_<T> c(m, name, doc);
  c.def(py::init([](const py::kwargs& kw) {
          py::object o = py::cast(T{});
          for (const auto& item : kw) {
            const std::string key = py::str(item.first);
            if (!py::hasattr(o, key.c_str()) || key.rfind("_", 0) == 0)
              throw py::type_error(std::string(py::str(o.get_type().attr("__name__"))) +
                                   "() got an unexpected keyword argument '" + key + "'");
            o.attr(key.c_str()) = item.second;
          }
          return o.cast<T>();
        }),
        "Every field may be given as a keyword argument; the others keep their defaults.");
  c.def(
      "validate", [](const T& o) { Check(o.Validate()); },
      "Raises fgc.Error naming the field, the allowed range and the value when invalid.");
  c.def("__repr__", [name](const py::object& self) {
    std::string s = std::string(name) + "(";
    bool first = true;
    for (const py::handle& k : self.get_type().attr("__dict__").attr("keys")()) {
      const std::string key = py::str(k);
      if (key.rfind("_", 0) == 0) continue;
      py::object attr = self.get_type().attr("__dict__")[k];
      if (!py::isinstance(attr, py::module_::import("builtins").attr("property"))) continue;
      s += (first ? "" : ", ") + key + "=" + std::string(py::repr(self.attr(k)));
      first = false;
    }
    return s + ")";
  });
  return c;
}

void BindModel(py::module_& m);
void BindFgc(py::module_& m);
void BindCalib(py::module_& m);
void BindAnalysis(py::module_& m);
void BindVision(py::module_& m);

}  // namespace fgc::python
