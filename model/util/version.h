// The toolkit's version and the source revision it was built from: `fgc --version` and the
// provenance record of every report (util/provenance.h).
#pragma once

#include <string>

namespace fgc::util {

// CMake project version, e.g. "0.1.0".
std::string ToolVersion();

// The git commit the build was made from (12 hex digits), "-dirty" appended when tracked files
// differed from it, "unknown" when built outside a git checkout.
std::string GitRevision();

}  // namespace fgc::util
