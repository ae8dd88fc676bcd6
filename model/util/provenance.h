// Provenance of an output: which tool version and revision wrote it, from which command line and
// which input files (SHA-256 of their bytes), so a report or a fitted robot file found later
// can be traced to exactly what produced it. Written as the "provenance" object of JSON reports
// and the `provenance:` mapping of fitted robot files.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "fgc/util/sha256.h"
#include "fgc/util/status.h"

namespace fgc::util {

struct InputRecord {
  std::string path;    // as given (relative paths stay relative)
  std::string sha256;  // 64 lower-case hex digits of the file's bytes
  std::uint64_t size_bytes = 0;
};

struct Provenance {
  std::string tool = "fgc";
  std::string tool_version;               // util::ToolVersion()
  std::string git_revision;               // util::GitRevision()
  std::vector<std::string> command_line;  // argv, unquoted
  std::vector<InputRecord> inputs;        // in the order they were named, each once

  bool empty() const { return tool_version.empty(); }
};

// The version and revision of this build, the command line, no inputs yet.
Provenance CurrentProvenance(const std::vector<std::string>& command_line);

// Adds `path` (once) with its hash; a file that cannot be read is recorded with an empty hash
// (the command that reads it reports the error itself).
void AddInput(Provenance& provenance, const std::string& path);

// {"tool", "tool_version", "git_revision", "command_line": [...], "inputs": [{"path", "sha256",
// "size_bytes"}]}
nlohmann::json ProvenanceJson(const Provenance& provenance);

// The same as a YAML block mapping under `provenance:` (keys as in the JSON), ending in '\n'.
std::string ProvenanceYaml(const Provenance& provenance);

}  // namespace fgc::util
