// Every broken graph in tests/io/corpus gets a clear message naming where, and exit code 2,
// from both `grotto validate` and `grotto eval` (which must not leave an output file).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "tests/io/cli_runner.hpp"

using namespace grotto;

namespace {

struct Case {
  std::string file;
  int exit_code;
  std::string expected;
};

std::vector<Case> load_cases() {
  std::vector<Case> cases;
  std::ifstream in(tests::source_dir() + "/tests/io/corpus/expected.tsv");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t'), t2 = line.find('\t', t1 + 1);
    cases.push_back({line.substr(0, t1), std::stoi(line.substr(t1 + 1, t2 - t1 - 1)), line.substr(t2 + 1)});
  }
  return cases;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class Corpus : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST(CorpusManifest, ListsEveryFile) {
  std::size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(tests::source_dir() + "/tests/io/corpus")) files += e.path().extension() == ".json";
  EXPECT_EQ(load_cases().size(), files);
  EXPECT_GE(files, 25u);
}

TEST_P(Corpus, ValidateAndEvalRejectWithANamedMessage) {
  const Case& c = GetParam();
  const std::string graph = "tests/io/corpus/" + c.file;
  const auto v = tests::run_grotto("validate " + graph);
  EXPECT_EQ(v.exit_code, c.exit_code) << v.err;
  EXPECT_NE(v.err.find(c.expected), std::string::npos) << "stderr: " << v.err;

  const auto dir = tests::scratch_dir("corpus");
  const auto out = dir / "cave.glb";
  const auto e = tests::run_grotto("eval " + graph + " -o '" + out.string() + "'");
  EXPECT_EQ(e.exit_code, c.exit_code) << e.err;
  EXPECT_NE(e.err.find(c.expected), std::string::npos) << "stderr: " << e.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BrokenGraphs, Corpus, ::testing::ValuesIn(load_cases()),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           std::string name = param_info.param.file.substr(0, param_info.param.file.size() - 5);
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });
