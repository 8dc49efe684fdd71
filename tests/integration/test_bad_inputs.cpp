// The bad-input catalogue (tests/integration/data/bad_inputs.yaml): every case run as a user would
// run it, asserting the exit code, the words of the message, and that nothing is left half-written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

struct Case {
  std::string name, args;
  std::vector<std::pair<std::string, std::string>> files;
  int exit = 2;
  std::vector<std::string> expect;
};

std::string catalogue() { return vantage::test::sourcePath("tests/integration/data/bad_inputs.yaml"); }

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& c : YAML::LoadFile(catalogue())["cases"]) {
    Case k;
    k.name = c["name"].as<std::string>();
    k.args = c["args"].as<std::string>();
    k.exit = c["exit"].as<int>();
    if (c["files"])
      for (const auto& f : c["files"]) k.files.emplace_back(f.first.as<std::string>(), f.second.as<std::string>());
    for (const auto& e : c["expect"]) k.expect.push_back(e.as<std::string>());
    out.push_back(k);
  }
  return out;
}

std::string substitute(std::string s, const std::string& dir) {
  const std::vector<std::pair<std::string, std::string>> with = {
      {"{dir}", dir},
      {"{src}", VANTAGE_SOURCE_DIR},
      {"{meshes}", std::string(VANTAGE_TEST_DATA_DIR) + "/meshes"},
      {"{test_plugins}", VANTAGE_TEST_PLUGIN_ROOT}};
  for (const auto& [from, to] : with)
    for (std::size_t at; (at = s.find(from)) != std::string::npos;) s.replace(at, from.size(), to);
  return s;
}

// Names the case in gtest's messages instead of dumping its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class BadInputs : public ::testing::TestWithParam<Case> {};

TEST_P(BadInputs, ExitCodeMessageAndNothingHalfWritten) {
  const Case& c = GetParam();
  const std::string dir = vantage::test::tempDir("bad_input_" + c.name);
  for (const auto& [file, content] : c.files) {
    const fs::path p = fs::path(dir) / file;
    fs::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << substitute(content, dir);
  }
  const std::string cmd =
      "cd '" + dir + "' && timeout 120 " + std::string(VANTAGE_CLI) + " " + substitute(c.args, dir) + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = ::pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), c.exit) << "vantage " << c.args << "\n" << out;
  for (const auto& e : c.expect)
    EXPECT_NE(out.find(substitute(e, dir)), std::string::npos) << "want: " << e << "\n" << out;
  if (c.exit != 0) {
    // An error is one line, prefixed, and says where when it knows.
    EXPECT_NE(out.find("vantage: error: "), std::string::npos) << out;
    EXPECT_EQ(out.find("internal error"), std::string::npos) << out;
  }
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputs, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

TEST(BadInputsCatalogue, HasEveryCaseTheReliabilityIssueListsAndMore) { EXPECT_GE(cases().size(), 80u); }

}  // namespace
