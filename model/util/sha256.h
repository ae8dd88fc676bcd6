#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex: the fingerprint the generated firmware
// header records of the robot file it came from, so `sha256sum robot.yaml` on the build machine
// can confirm which calibration a controller runs.

#include <string>

namespace fgc::util {

// 64 lowercase hex digits.
std::string Sha256Hex(const std::string& bytes);

}  // namespace fgc::util
