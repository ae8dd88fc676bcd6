#pragma once
// Up-front checks of the files fgc reads, shared by every CSV reader and YAML loader: a file
// that is missing, is not a regular file (/dev/zero, /dev/urandom, a folder, a FIFO, a socket)
// or is larger than its documented limit is rejected before a byte is read, with one message
// naming the file. Without this, /dev/zero as a robot file ran out of memory after 10-19 s.
//
// Limits (docs/reliability.md):
//   CSV read as a stream (IMU logs, DLTdv/`fgc track-points` tracks, `fgc track` CSVs): 2 GiB
//   CSV read as a whole table (feet, q-cmd, anchors, scene poses, ground truth):       64 MiB
//   YAML (robot, experiment, camera, board, scene, trial manifest):                    16 MiB
//   one CSV line:                                                                        1 MiB
// $FGC_MAX_INPUT_BYTES (a whole number of bytes) replaces the three file-size limits: lower
// them to test, or raise them for a bigger file. The line limit stays.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fgc/util/status.h"

namespace fgc::util {

inline constexpr std::uint64_t kMiB = std::uint64_t{1} << 20;
inline constexpr std::uint64_t kGiB = std::uint64_t{1} << 30;
inline constexpr std::uint64_t kMaxCsvStreamBytes = 2 * kGiB;
inline constexpr std::uint64_t kMaxCsvTableBytes = 64 * kMiB;
inline constexpr std::uint64_t kMaxYamlBytes = 16 * kMiB;
inline constexpr std::size_t kMaxCsvLineBytes = 1 << 20;

// `default_limit`, or $FGC_MAX_INPUT_BYTES when set; InvalidArgument
// "FGC_MAX_INPUT_BYTES: expected a whole number of bytes > 0, got 'x'" when it is malformed.
Expected<std::uint64_t> MaxInputBytes(std::uint64_t default_limit);

// "2 GiB", "16 MiB", "1.5 MiB", "812 bytes": sizes in messages.
std::string DescribeBytes(std::uint64_t bytes);

// Checks an input before it is opened (stat(), following symlinks; a FIFO is not opened, so
// the check cannot block). `what` names the expected input with its article ("a robot file",
// "a track CSV"). Errors:
//   missing:            NotFound        "<path>: cannot open file (no such file); expected <what>"
//   not a regular file: InvalidArgument "<path>: not a regular file (a character device);
//                                        expected <what>"
//   over max_bytes:     InvalidArgument "<path>: 3 GiB (3221225472 bytes) is over the 2 GiB
//                                        limit for <what>; ... FGC_MAX_INPUT_BYTES ..."
//   other stat errors:  IoError         "<path>: cannot read <what>: <reason>"
Status CheckInputFile(const std::string& path, std::uint64_t max_bytes, const std::string& what);

// Opens `path` for reading with the same checks done on the opened descriptor (fstat after an
// O_NONBLOCK open: no race with a file replaced meanwhile, and a FIFO does not block). Returns
// the descriptor (the caller closes it); `size` gets the file size.
Expected<int> OpenInputFile(const std::string& path, std::uint64_t max_bytes,
                            const std::string& what, std::uint64_t* size = nullptr);

// The whole contents of a small input (YAML), after OpenInputFile; a file that grows past
// max_bytes while it is read is rejected too.
Expected<std::string> ReadInputFile(const std::string& path, std::uint64_t max_bytes,
                                    const std::string& what);

// YAML inputs: ReadInputFile / CheckInputFile with MaxInputBytes(kMaxYamlBytes). A missing
// file gives NotFound with `missing_message` when it is not empty (the loaders' own wording,
// e.g. "<path>: cannot open robot file").
Expected<std::string> ReadYamlFile(const std::string& path, const std::string& what,
                                   const std::string& missing_message = "");
Status CheckYamlFile(const std::string& path, const std::string& what,
                     const std::string& missing_message = "");

}  // namespace fgc::util
