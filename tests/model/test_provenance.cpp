// util::Sha256Hex / Sha256OfFile against the FIPS 180-2 example digests and sha256sum, the
// provenance record as JSON / YAML, robot files carrying one, and the CLI's records.
#include "fgc/util/provenance.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>

#include "fgc/model/robot_model.h"
#include "fgc/util/runtime_paths.h"
#include "fgc/util/version.h"

namespace fgc::util {
namespace {

namespace fs = std::filesystem;

// Sha256Hex itself: tests/model/test_util.cpp (FIPS examples, padding edges).
std::string ShellOutput(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  return out;
}

// Files over the 1 MiB read block and of every length mod 64 around the padding boundary,
// against coreutils' sha256sum.
TEST(Sha256, FilesAgreeWithSha256sum) {
  if (ShellOutput("command -v sha256sum").empty()) GTEST_SKIP() << "no sha256sum";
  const fs::path dir = fs::temp_directory_path() / ("fgc_sha." + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (std::size_t size : {std::size_t{0}, std::size_t{55}, std::size_t{56}, std::size_t{64},
                           std::size_t{119}, std::size_t{(1 << 20) + 3}}) {
    std::string bytes(size, '\0');
    for (std::size_t i = 0; i < size; ++i) bytes[i] = static_cast<char>((i * 131 + 7) % 256);
    const fs::path f = dir / ("f" + std::to_string(size));
    std::ofstream(f, std::ios::binary) << bytes;
    std::uint64_t read = 0;
    auto hash = Sha256OfFile(f.string(), &read);
    ASSERT_TRUE(hash.ok()) << hash.status().message();
    EXPECT_EQ(read, size);
    EXPECT_EQ(*hash, ShellOutput("sha256sum " + f.string()).substr(0, 64)) << size;
  }
  fs::remove_all(dir);
  EXPECT_FALSE(Sha256OfFile((dir / "missing").string()).ok());
}

TEST(Provenance, JsonAndYamlCarryTheSameRecord) {
  Provenance p = CurrentProvenance({"fgc", "calibrate", "a b.yaml", "--note", "x: \"#1\""});
  p.inputs.push_back({"dir/a b.yaml", std::string(64, 'f'), 12});
  EXPECT_EQ(p.tool_version, ToolVersion());
  EXPECT_FALSE(p.git_revision.empty());
  const nlohmann::json j = ProvenanceJson(p);
  EXPECT_EQ(j["command_line"][4], "x: \"#1\"");
  EXPECT_EQ(j["inputs"][0]["size_bytes"], 12);
  const YAML::Node y = YAML::Load(ProvenanceYaml(p))["provenance"];
  EXPECT_EQ(y["tool"].as<std::string>(), "fgc");
  EXPECT_EQ(y["tool_version"].as<std::string>(), p.tool_version);
  EXPECT_EQ(y["git_revision"].as<std::string>(), p.git_revision);
  ASSERT_EQ(y["command_line"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_EQ(y["command_line"][i].as<std::string>(), p.command_line[i]);
  EXPECT_EQ(y["inputs"][0]["path"].as<std::string>(), "dir/a b.yaml");
  EXPECT_EQ(y["inputs"][0]["sha256"].as<std::string>(), std::string(64, 'f'));
  EXPECT_EQ(YAML::Load(ProvenanceYaml(CurrentProvenance({})))["provenance"]["inputs"].size(), 0u);
}

TEST(Provenance, VersionAndRevisionHaveTheDocumentedShape) {
  EXPECT_TRUE(std::regex_match(ToolVersion(), std::regex(R"(\d+\.\d+\.\d+)"))) << ToolVersion();
  EXPECT_TRUE(std::regex_match(GitRevision(), std::regex(R"(([0-9a-f]{12}(-dirty)?)|unknown)")))
      << GitRevision();
}

TEST(Provenance, RobotFilesCarryItAndStillLoad) {
  const std::string source = std::string(FGC_TEST_DATA_DIR) + "/robots/ef1.yaml";
  auto robot = model::LoadRobot(source);
  ASSERT_TRUE(robot.ok()) << robot.status().message();
  Provenance p = CurrentProvenance({"fgc", "calibrate"});
  AddInput(p, source);
  ASSERT_EQ(p.inputs.size(), 1u);
  EXPECT_EQ(p.inputs[0].sha256.size(), 64u);
  const fs::path out =
      fs::temp_directory_path() / ("fgc_prov." + std::to_string(::getpid()) + ".yaml");
  ASSERT_TRUE(model::SaveRobot(*robot, out.string(), p).ok());
  auto back = model::LoadRobot(out.string());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(model::RobotToYaml(*back), model::RobotToYaml(*robot));
  EXPECT_EQ(YAML::LoadFile(out.string())["provenance"]["inputs"][0]["sha256"].as<std::string>(),
            p.inputs[0].sha256);
  fs::remove(out);
  auto bad = model::ParseRobotYaml(model::RobotToYaml(*robot) + "provenance: 3\n", "r.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("provenance: expected a map"), std::string::npos)
      << bad.status().message();
}

TEST(RuntimePaths, ShareDirIsBesideTheProgramUnlessOverridden) {
  ::unsetenv("FGC_DATA_DIR");
  EXPECT_EQ(ShareDir(), fs::path(ExecutableDir()).parent_path() / "share" / "fgc");
  EXPECT_EQ(ShareDir(), InstalledShareDir());
  ::setenv("FGC_DATA_DIR", "/somewhere/else", 1);
  EXPECT_EQ(ShareDir(), "/somewhere/else");
  ::unsetenv("FGC_DATA_DIR");
  EXPECT_TRUE(fs::is_directory(ExecutableDir()));
}

}  // namespace
}  // namespace fgc::util
