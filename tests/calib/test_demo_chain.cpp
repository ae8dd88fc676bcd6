// Reduced end-to-end chain (what `fgc demo` runs, smaller): plan -> simulate
// with the true EF-I stiffness -> synthetic video (noise + MJPG) -> AprilTag
// tracking -> displacements -> fit -> FGC tables fitted vs true. Checks the
// acceptance numbers of issue 5 on summary.json.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fgc/calib/demo.h"

namespace fgc::calib {
namespace {

TEST(DemoChain, ReducedChainMeetsTheAcceptance) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("fgc_demo_chain_" + std::to_string(::getpid()));
  DemoOptions o;
  o.truth_robot_path = std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml";
  o.out_dir = dir.string();
  o.num_cases = 12;
  // Full demo resolution (1280x720; at 960x540 with 2x2 supersampling the
  // link-2/3 z errors reach ~6 %), fewer cases and frames: ~16 s on 2 cores.
  o.video.frames_per_segment = 4;
  o.video.progress = false;
  // As the CLI runs it: out_dir is a staging folder, renamed to recorded_out_dir at the end.
  o.recorded_out_dir = "/final/demo";
  util::Expected<DemoSummary> s = RunDemo(o);
  ASSERT_TRUE(s.ok()) << s.status().message();
  nlohmann::json j = nlohmann::json::parse(std::ifstream((dir / "summary.json").string()));
  ASSERT_TRUE(j["parameter_errors_pct"].is_object());
  EXPECT_EQ(j["parameter_errors_pct"].size(), 6u);  // all six link EI; joints unidentifiable
  for (const auto& [name, e] : j["parameter_errors_pct"].items())
    EXPECT_LT(std::abs(e.get<double>()), 5.0) << name;
  EXPECT_LT(j["compensation_max_diff_mm"].get<double>(), 0.2);
  EXPECT_TRUE(j["acceptance"]["passed"].get<bool>());
  for (const char* f : {"fitted_robot.yaml", "experiment.yaml", "tracks.csv", "report/report.json",
                        "compensation_compare.csv", "compensation_true.csv"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  // The report names the experiment where it will be, not the staging copy.
  nlohmann::json report =
      nlohmann::json::parse(std::ifstream((dir / "report/report.json").string()));
  EXPECT_EQ(report["experiment"].get<std::string>(), "/final/demo/experiment.yaml");
  // The fitted YAML loads as a robot.
  EXPECT_TRUE(model::LoadRobot((dir / "fitted_robot.yaml").string()).ok());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fgc::calib
