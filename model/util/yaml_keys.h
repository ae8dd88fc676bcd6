#pragma once
// Strict key checking shared by every YAML loader (robot, experiment, scene,
// board, camera files): a misspelt key must be an error, not silently ignored,
// and the message names the nearest valid key.

#include <string>
#include <vector>

namespace fgc::util {

// Levenshtein distance (insertions, deletions, substitutions).
std::size_t EditDistance(const std::string& a, const std::string& b);

// "" when `key` is in `allowed`; otherwise
// "unknown key (allowed: a, b, c); did you mean b?" (the suggestion only when a
// key is within max(2, len/3) edits).
std::string UnknownKeyMessage(const std::string& key, const std::vector<std::string>& allowed);

}  // namespace fgc::util
