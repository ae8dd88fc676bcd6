#include "fgc/util/version.h"

#include "fgc_revision.h"  // generated at every build (CMakeLists.txt, target fgc_revision)

namespace fgc::util {

std::string ToolVersion() { return FGC_VERSION; }

std::string GitRevision() { return FGC_GIT_REVISION; }

}  // namespace fgc::util
