#pragma once
// Shared helpers of the model tests.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "fgc/model/robot_model.h"

namespace fgc::model::testing {

inline std::string Ef1Path() { return std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml"; }

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline RobotModel LoadEf1() {
  auto r = LoadRobot(Ef1Path());
  if (!r.ok()) throw std::runtime_error(r.status().ToString());
  return std::move(r).value();
}

// Replaces the n-th (0-based) occurrence of `from` in `s`; fails the test if absent.
inline std::string ReplaceNth(std::string s, const std::string& from, const std::string& to,
                              int n = 0) {
  std::size_t pos = s.find(from);
  for (int i = 0; i < n && pos != std::string::npos; ++i) pos = s.find(from, pos + 1);
  if (pos == std::string::npos) {
    ADD_FAILURE() << "pattern not found: " << from;
    return s;
  }
  return s.replace(pos, from.size(), to);
}

// The closed-form rigid FK of the EF-I legs (docs/ef1-facts.md §2),
// shoulder frame, an independent check of the DH chain in data/robots/ef1.yaml.
inline Eigen::Vector3d FactsFk(const std::string& leg, const double* q) {
  const double L1 = 0.06, L2 = 0.06, L3 = 0.03;
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s2 = std::sin(q[1]), c2 = std::cos(q[1]);
  const double s23 = std::sin(q[1] + q[2]), c23 = std::cos(q[1] + q[2]);
  if (leg == "LF")
    return {-L1 * s2 + L2 * c23, c1 * (L1 * c2 + L2 * s23) + L3 * s1,
            s1 * (L1 * c2 + L2 * s23) - L3 * c1};
  if (leg == "RF")
    return {L1 * s2 + L2 * c23, c1 * (-L1 * c2 + L2 * s23) - L3 * s1,
            s1 * (L1 * c2 - L2 * s23) - L3 * c1};
  if (leg == "LH")
    return {-L1 * s2 - L2 * c23, c1 * (L1 * c2 - L2 * s23) + L3 * s1,
            s1 * (L1 * c2 - L2 * s23) - L3 * c1};
  return {L1 * s2 - L2 * c23, -c1 * (L1 * c2 + L2 * s23) - L3 * s1,
          s1 * (L1 * c2 + L2 * s23) - L3 * c1};
}

}  // namespace fgc::model::testing
