#pragma once
// SHA-256 (FIPS 180-4), as lowercase hex: the fingerprint of input files in the provenance of
// reports (util/provenance.h) and of the robot file in the generated firmware header, so
// `sha256sum robot.yaml` on the build machine confirms which calibration a controller runs.

#include <cstdint>
#include <string>
#include <string_view>

#include "fgc/util/status.h"

namespace fgc::util {

// 64 lowercase hex digits.
std::string Sha256Hex(std::string_view bytes);

// Of a file's contents, read in 1 MiB blocks (IoError naming the file on failure); `size_bytes`
// gets the number of bytes hashed.
Expected<std::string> Sha256OfFile(const std::string& path, std::uint64_t* size_bytes = nullptr);

}  // namespace fgc::util
