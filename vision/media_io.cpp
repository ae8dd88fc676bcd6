#include "fgc/vision/media_io.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>

#include "fgc/util/runtime_paths.h"

namespace fgc::vision {

std::string MediaLibraryPath() {
  if (const char* env = std::getenv("FGC_MEDIA_LIBRARY"); env != nullptr && *env != '\0')
    return env;
  // The build tree keeps it beside the programs; an install in PREFIX/lib/fgc/, found from
  // PREFIX/bin/ or, for a program of the user linking a shared libfgc_util, from PREFIX/lib/;
  // the Python module fgc/_fgc*.so (its process is python3) has a copy beside it.
  const std::string exe = util::ExecutableDir(), lib = util::LibraryDir();
  const std::string candidates[] = {exe + "/libfgc_media.so", exe + "/../lib/fgc/libfgc_media.so",
                                    lib + "/libfgc_media.so", lib + "/fgc/libfgc_media.so"};
  for (const std::string& path : candidates)
    if (::access(path.c_str(), R_OK) == 0) return path;
  return candidates[0];
}

namespace {

util::Expected<const MediaIo*> LoadMedia() {
  const std::string path = MediaLibraryPath();
  // RTLD_LOCAL: the codecs' symbols stay out of the global namespace of the process.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    return util::IoError(
        "cannot load the video/image library " + path +
        " (built with fgc as the CMake target fgc_media, installed in PREFIX/lib/fgc/; "
        "$FGC_MEDIA_LIBRARY names it elsewhere): " +
        (why ? why : "unknown error"));
  }
  auto entry = reinterpret_cast<MediaEntryPoint>(dlsym(handle, kMediaEntryPoint));
  const MediaIo* media = entry ? entry() : nullptr;
  if (media == nullptr)
    return util::IoError(path + ": not the video/image library of this build (no " +
                         std::string(kMediaEntryPoint) + ")");
  return media;  // never dlclose'd: readers and writers it made may outlive any owner
}

}  // namespace

util::Expected<const MediaIo*> Media() {
  static const util::Expected<const MediaIo*> media = LoadMedia();
  return media;
}

}  // namespace fgc::vision
