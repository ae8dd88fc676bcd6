#include "fgc/util/yaml_keys.h"

#include <algorithm>

namespace fgc::util {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] =
          std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string UnknownKeyMessage(const std::string& key, const std::vector<std::string>& allowed) {
  if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) return "";
  std::string list, best;
  std::size_t best_d = std::string::npos;
  for (const std::string& a : allowed) {
    list += (list.empty() ? "" : ", ") + a;
    const std::size_t d = EditDistance(key, a);
    if (d < best_d) best_d = d, best = a;
  }
  std::string m = "unknown key (allowed: " + list + ")";
  if (!best.empty() && best_d <= std::max<std::size_t>(2, best.size() / 3))
    m += "; did you mean " + best + "?";
  return m;
}

}  // namespace fgc::util
