#pragma once
// Process-wide allocator policy, for programs (not called by the library: a library must not
// change its host's malloc). The AprilTag library allocates its images (decimated frame,
// threshold, clusters) for every call and frees them; glibc handed that memory back to the kernel
// each time, so every detection paid page faults on fresh pages (~12 % of the tracking thread at
// 1080p, docs/performance.md). RetainFreedHeapMemory() keeps freed memory in the process (trim
// threshold 256 MB, top pad 64 MB, blocks up to 32 MB from the heap). It changes where memory
// comes from, never what is computed. Idempotent; a no-op outside glibc. `fgc` calls it at start;
// a program of yours that tracks video can too.

namespace fgc::util {

void RetainFreedHeapMemory();

}  // namespace fgc::util
