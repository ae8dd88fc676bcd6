// Fuzz target: experiment YAML loader (calib::ParseExperimentYaml). An experiment
// that loads is resolved against data/robots/ef1.yaml (leg names, rigid IK of
// foot targets) and written back (ExperimentToYaml).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fgc/calib/experiment.h"

namespace {
const fgc::model::RobotModel& Ef1() {
  static const fgc::model::RobotModel robot = [] {
    auto r = fgc::model::LoadRobot(FGC_TEST_DATA_DIR "/robots/ef1.yaml");
    if (!r.ok()) {
      std::fprintf(stderr, "fuzz_experiment_yaml: %s\n", r.status().ToString().c_str());
      std::abort();
    }
    return *r;
  }();
  return robot;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto ex = fgc::calib::ParseExperimentYaml(text, "fuzz.yaml", "/nonexistent");
  if (!ex.ok()) return 0;
  (void)fgc::calib::ExperimentToYaml(*ex);
  (void)fgc::calib::ResolveExperiment(Ef1(), &*ex);
  return 0;
}
