#include "cli/cli_common.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>

#include "cli/commands.h"
#include "model/util/atomic_file.h"
#include "model/util/csv.h"
#include "model/util/json_text.h"

namespace fgc::cli {

std::string DataDir() {
  if (const char* env = std::getenv("FGC_DATA_DIR")) return env;
  return FGC_DEFAULT_DATA_DIR;
}

std::string ScriptsDir() {
  if (const char* env = std::getenv("FGC_SCRIPTS_DIR")) return env;
  return FGC_DEFAULT_SCRIPTS_DIR;
}

std::string DefaultRobotPath() { return DataDir() + "/robots/ef1.yaml"; }

std::vector<double> ParseListFlag(const std::string& flag, const std::string& value,
                                  std::size_t expected_count) {
  try {
    return util::ParseDoubleList(value, flag, expected_count);
  } catch (const util::Error& e) {
    throw UsageError(e.what());
  }
}

std::array<double, 3> ParseVec3Flag(const std::string& flag, const std::string& value) {
  std::vector<double> v = ParseListFlag(flag, value, 3);
  return {v[0], v[1], v[2]};
}

std::vector<std::string> ParseNamesFlag(const std::string& flag, const std::string& value) {
  try {
    return util::SplitNames(value);
  } catch (const util::Error& e) {
    throw UsageError(flag + ": " + e.what());
  }
}

std::vector<int> ParseIdsFlag(const std::string& flag, const std::string& value) {
  auto id = [&](const std::string& item, const std::string& digits) {
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError(flag + ": expected tag ids like 0,1,4-7, got '" + item + "'");
    return std::stoi(digits);
  };
  std::vector<int> ids;
  for (const std::string& item : ParseNamesFlag(flag, value)) {
    const auto dash = item.find('-');
    if (dash == std::string::npos) {
      ids.push_back(id(item, item));
      continue;
    }
    const int a = id(item, item.substr(0, dash)), b = id(item, item.substr(dash + 1));
    if (b < a || b - a > 1000)
      throw UsageError(flag + ": expected a range FIRST-LAST of at most 1001 ids, got '" + item +
                       "'");
    for (int i = a; i <= b; ++i) ids.push_back(i);
  }
  return ids;
}

void CheckOutputsAreNotInputs(const std::vector<PathArg>& inputs,
                              const std::vector<PathArg>& outputs) {
  // stat() follows symlinks and resolves ., .. and relative paths, so (st_dev, st_ino) is the
  // identity of the file (or folder) itself, whatever path or hard link names it.
  for (const PathArg& in : inputs) {
    struct stat si {};
    if (in.path.empty() || ::stat(in.path.c_str(), &si) != 0) continue;
    for (const PathArg& out : outputs) {
      struct stat so {};
      if (out.path.empty() || ::stat(out.path.c_str(), &so) != 0) continue;
      if (si.st_dev == so.st_dev && si.st_ino == so.st_ino)
        throw UsageError(out.what + ": " + out.path +
                         (out.path == in.path
                              ? " is also the input " + in.what
                              : " is the same file as the input " + in.what + " " + in.path) +
                         "; writing it would destroy the input, expected another output path");
    }
  }
}

void PrintJson(const nlohmann::json& j) { std::cout << util::JsonText(j) << std::flush; }

void WriteJsonFile(const std::string& path, const nlohmann::json& j) {
  util::WriteFileAtomic(path, util::JsonText(j));
}

std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

bool RunPython(const std::string& script_path, const std::vector<std::string>& args) {
  // Debian's interpreter has python3-matplotlib; a pyenv/venv python3 first on
  // PATH may not, so prefer /usr/bin/python3 when it exists.
  const char* env = std::getenv("FGC_PYTHON");
  std::string python =
      env ? env : (::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3");
  std::string cmd = ShellQuote(python) + " " + ShellQuote(script_path);
  for (const std::string& a : args) cmd += " " + ShellQuote(a);
  int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cerr << "warning: figure script failed (" << script_path
              << "); the CSV/JSON data were written\n";
    return false;
  }
  return true;
}

}  // namespace fgc::cli
