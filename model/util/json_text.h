#pragma once
// The toolkit's JSON text: 2-space indent, a trailing newline. Strings are escaped by nlohmann
// (control characters as \u00XX); a byte that is not UTF-8 (a Latin-1 file name used as a key)
// becomes U+FFFD instead of aborting the dump with a type_error.

#include <nlohmann/json.hpp>
#include <string>

namespace fgc::util {

inline std::string JsonText(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

}  // namespace fgc::util
