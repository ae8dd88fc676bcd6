#include "fgc/vision/media_io.h"

#include <dlfcn.h>
#include <link.h>
#include <unistd.h>

#include <climits>

namespace fgc::vision {

// The shared object this code is linked into, when it is not the executable (the Python module
// fgc/_fgc*.so carries its own copy of the plugin next to it; its process is python3).
static std::string SharedObjectDir() {
  Dl_info info;
  struct link_map* map = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&SharedObjectDir), &info, reinterpret_cast<void**>(&map),
              RTLD_DL_LINKMAP) == 0 ||
      map == nullptr || map->l_name == nullptr || map->l_name[0] != '/')
    return "";  // the main program (empty l_name) or unknown
  const std::string path(map->l_name);
  return path.substr(0, path.find_last_of('/'));
}

std::string MediaLibraryPath() {
  if (const std::string so_dir = SharedObjectDir(); !so_dir.empty())
    return so_dir + "/libfgc_media.so";
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  std::string dir = ".";
  if (n > 0) {
    const std::string path(exe, static_cast<size_t>(n));
    const size_t slash = path.find_last_of('/');
    if (slash != std::string::npos) dir = path.substr(0, slash);
  }
  return dir + "/libfgc_media.so";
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
        " (built with fgc as the CMake target fgc_media): " + (why ? why : "unknown error"));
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
