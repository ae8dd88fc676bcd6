#include "fgc/util/runtime_paths.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>

namespace fgc::util {

namespace {

std::string Parent(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::string ExecutableDir() {
  char exe[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return ".";
  return Parent(std::string(exe, static_cast<std::size_t>(n)));
}

std::string LibraryDir() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&LibraryDir), &info) == 0 || info.dli_fname == nullptr)
    return ExecutableDir();
  char resolved[PATH_MAX];
  if (::realpath(info.dli_fname, resolved) == nullptr) return ExecutableDir();
  return Parent(resolved);
}

std::string ShareDir() {
  if (const char* env = std::getenv("FGC_DATA_DIR"); env != nullptr && *env != '\0') return env;
  return InstalledShareDir();
}

std::string InstalledShareDir() {
  return std::filesystem::path(ExecutableDir() + "/../share/fgc").lexically_normal().string();
}

}  // namespace fgc::util
