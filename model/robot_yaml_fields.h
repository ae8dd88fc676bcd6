#pragma once
// Fields that both robot files (robot_model.cpp) and URDF side files (urdf_import.cpp) read, so
// the two accept and reject the same values with the same words.

#include <string>

#include "fgc/util/status.h"
#include "fgc/util/yaml_reader.h"

namespace fgc::model {

struct LegModel;

// A stiffness value at map[key]: positive, .inf allowed (rigid), and not so small that its
// compliance overflows the statics (1e-300 N/m gave a silent 0-iteration failure): >= 1e-9
// (N/m or N m/rad). The error names the file, line and key.
util::Expected<double> ReadStiffness(const util::YamlReader& map, const std::string& key);

// leg->closed_form_ik from the node `cf` (6 signs of +-1, docs/robot-format.md), after checking
// it inverts the leg's chain (CheckClosedFormIk; needs the chain and OrientLinkSlopes done).
// Errors name the file, line and key.
util::Status ReadClosedFormIk(const util::YamlReader& cf, LegModel* leg);

}  // namespace fgc::model
