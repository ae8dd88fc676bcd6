// Where a program of the toolkit finds its installed files, relative to itself: no path of the
// source or build tree is compiled in, so an installed or moved prefix keeps working.
//   PREFIX/bin/fgc                      the program
//   PREFIX/share/fgc/{robots,scenes,experiments,samples,plots}
//   PREFIX/lib/fgc/libfgc_media.so      video and image files (vision/media_io.h)
// The build tree has the same shape: build/bin/, build/share/fgc/ (links into data/ and
// scripts/plots/).
#pragma once

#include <string>

namespace fgc::util {

// Folder of the running executable (/proc/self/exe), "." when it cannot be read.
std::string ExecutableDir();

// The folder of the shared library or executable that contains this function (dladdr):
// PREFIX/lib for a shared libfgc_util, the program's folder when linked statically.
std::string LibraryDir();

// share/fgc: $FGC_DATA_DIR when set (non-empty), else InstalledShareDir().
std::string ShareDir();
// ExecutableDir()/../share/fgc, normalised (PREFIX/share/fgc for PREFIX/bin/fgc).
std::string InstalledShareDir();

}  // namespace fgc::util
