#include "fgc/util/provenance.h"

#include <sstream>

#include "fgc/util/version.h"

namespace fgc::util {

Provenance CurrentProvenance(const std::vector<std::string>& command_line) {
  Provenance p;
  p.tool_version = ToolVersion();
  p.git_revision = GitRevision();
  p.command_line = command_line;
  return p;
}

void AddInput(Provenance& provenance, const std::string& path) {
  for (const InputRecord& r : provenance.inputs)
    if (r.path == path) return;
  InputRecord r;
  r.path = path;
  if (auto hash = Sha256OfFile(path, &r.size_bytes); hash.ok()) r.sha256 = *hash;
  provenance.inputs.push_back(std::move(r));
}

nlohmann::json ProvenanceJson(const Provenance& p) {
  nlohmann::json inputs = nlohmann::json::array();
  for (const InputRecord& r : p.inputs)
    inputs.push_back({{"path", r.path}, {"sha256", r.sha256}, {"size_bytes", r.size_bytes}});
  return {{"tool", p.tool},
          {"tool_version", p.tool_version},
          {"git_revision", p.git_revision},
          {"command_line", p.command_line},
          {"inputs", inputs}};
}

std::string ProvenanceYaml(const Provenance& p) {
  // JSON strings are valid YAML flow scalars: quoting through nlohmann keeps any path or
  // argument (quotes, colons, '#', non-ASCII) readable back exactly.
  auto q = [](const std::string& s) { return nlohmann::json(s).dump(); };
  std::ostringstream y;
  y << "provenance:\n"
    << "  tool: " << q(p.tool) << "\n"
    << "  tool_version: " << q(p.tool_version) << "\n"
    << "  git_revision: " << q(p.git_revision) << "\n"
    << "  command_line: [";
  for (std::size_t i = 0; i < p.command_line.size(); ++i)
    y << (i ? ", " : "") << q(p.command_line[i]);
  y << "]\n  inputs:" << (p.inputs.empty() ? " []\n" : "\n");
  for (const InputRecord& r : p.inputs)
    y << "    - {path: " << q(r.path) << ", sha256: " << q(r.sha256)
      << ", size_bytes: " << r.size_bytes << "}\n";
  return y.str();
}

}  // namespace fgc::util
