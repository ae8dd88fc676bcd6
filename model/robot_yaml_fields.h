#pragma once
// Fields that both robot files (robot_model.cpp) and URDF side files (urdf_import.cpp) read, so
// the two accept and reject the same values with the same words.

#include <string>

#include "fgc/util/status.h"
#include "fgc/util/yaml_reader.h"

namespace fgc::model {

// A stiffness value at map[key]: positive, .inf allowed (rigid), and not so small that its
// compliance overflows the statics (1e-300 N/m gave a silent 0-iteration failure): >= 1e-9
// (N/m or N m/rad). The error names the file, line and key.
util::Expected<double> ReadStiffness(const util::YamlReader& map, const std::string& key);

}  // namespace fgc::model
