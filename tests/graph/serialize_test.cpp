#include "graph/serialize.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/graph/test_nodes.hpp"

using namespace grotto;

namespace {

class SerializeTest : public ::testing::Test {
 protected:
  graph::Expected<graph::Graph> load(const std::string& text) { return graph::load_graph(text, registry); }
  std::string load_error(const std::string& text) {
    auto g = load(text);
    return g ? std::string("loaded") : g.error().to_string();
  }
  tests::ExecCounter counter;
  graph::Registry registry = tests::make_test_registry(counter);
};

const char* kGood = R"({
  "format": "grotto-graph", "version": 1,
  "nodes": {
    "one": {"type": "Const", "params": {"value": 2.5}, "ui": {"x": 10, "y": -4}},
    "two": {"type": "Const"},
    "sum": {"type": "Add", "params": {"bias": 1}}
  },
  "links": [{"from": "two.out", "to": "sum.b"}, {"from": "one.out", "to": "sum.a"}]
})";

std::string with_nodes(const std::string& nodes, const std::string& links = "[]") {
  return R"({"format": "grotto-graph", "version": 1, "nodes": )" + nodes + R"(, "links": )" + links + "}";
}

}  // namespace

TEST_F(SerializeTest, RoundTripIsIdentical) {
  auto g = load(kGood);
  ASSERT_TRUE(g) << g.error().to_string();
  const std::string saved = graph::save_graph(g.value());
  auto again = load(saved);
  ASSERT_TRUE(again) << again.error().to_string();
  EXPECT_EQ(graph::save_graph(again.value()), saved);
  EXPECT_EQ(again.value().find_node("one")->ui, (graph::NodeUi{10, -4}));
  EXPECT_EQ(again.value().links(), g.value().links());
}

TEST_F(SerializeTest, SavedFileHasSortedKeysAndSortedLinks) {
  auto g = load(kGood);
  ASSERT_TRUE(g);
  const std::string saved = graph::save_graph(g.value());
  EXPECT_LT(saved.find("\"format\""), saved.find("\"links\""));
  EXPECT_LT(saved.find("\"links\""), saved.find("\"nodes\""));
  EXPECT_LT(saved.find("\"one\""), saved.find("\"sum\""));
  EXPECT_LT(saved.find("\"one.out\""), saved.find("\"two.out\""));  // links sorted, not file order
  EXPECT_EQ(saved.back(), '\n');
}

TEST_F(SerializeTest, MalformedAndTruncatedJsonGiveTheByteOffset) {
  EXPECT_NE(load_error("{\"format\": ").find("malformed JSON at byte"), std::string::npos);
  // Issue 16: the editor shows where: the line and column.
  EXPECT_NE(load_error("{\n  \"format\": \"grotto-graph\",\n  \"version\": ]\n}")
                .find("(line 3, column 14)"),
            std::string::npos)
      << load_error("{\n  \"format\": \"grotto-graph\",\n  \"version\": ]\n}");
  const std::string good = kGood;
  for (std::size_t cut : {std::size_t{1}, good.size() / 3, good.size() / 2, good.size() - 2})
    EXPECT_NE(load_error(good.substr(0, cut)).find("malformed JSON"), std::string::npos) << cut;
  EXPECT_NE(load_error("").find("malformed JSON"), std::string::npos);
}

TEST_F(SerializeTest, FormatAndVersionAreChecked) {
  EXPECT_NE(load_error(R"({"format": "other", "version": 1, "nodes": {}})").find("not a Grotto graph"),
            std::string::npos);
  EXPECT_NE(load_error(R"({"format": "grotto-graph", "version": 99, "nodes": {}})").find("newer Grotto"),
            std::string::npos);
  EXPECT_NE(load_error(R"({"format": "grotto-graph", "version": "1", "nodes": {}})").find("version"),
            std::string::npos);
  EXPECT_NE(load_error(R"([1, 2])").find("JSON object"), std::string::npos);
}

TEST_F(SerializeTest, UnknownKeysAreRejectedWhereTheyAre) {
  EXPECT_NE(load_error(R"({"format": "grotto-graph", "version": 1, "nodes": {}, "extra": 1})")
                .find("unknown top-level key \"extra\""),
            std::string::npos);
  EXPECT_EQ(load_error(with_nodes(R"({"a": {"type": "Const", "colour": 1}})")),
            "node \"a\": unknown key \"colour\" (expected \"type\", \"params\", \"ui\", \"bypass\")");
  EXPECT_EQ(load_error(with_nodes(R"({"a": {"type": "Const", "params": {"valu": 1}}})")),
            "node \"a\", param \"valu\": Const has no such parameter (known: value, fail, throws)");
}

TEST_F(SerializeTest, WrongParamTypesAndRangesNameTheParam) {
  EXPECT_EQ(load_error(with_nodes(R"({"a": {"type": "Const", "params": {"value": "big"}}})")),
            "node \"a\", param \"value\": expects a number, got string");
  EXPECT_EQ(load_error(with_nodes(R"({"a": {"type": "Const", "params": {"value": 1e9}}})")),
            "node \"a\", param \"value\": 1000000000 is above max 1000");
  EXPECT_NE(load_error(with_nodes(R"({"a": {"type": "Const", "params": {"value": 1e999}}})"))
                .find("number is too large"),
            std::string::npos);
}

TEST_F(SerializeTest, BadLinksAreRejectedAtLoad) {
  const std::string nodes = R"({"c": {"type": "Const"}, "l": {"type": "Label"}, "a": {"type": "Add"}})";
  EXPECT_NE(load_error(with_nodes(nodes, R"([{"from": "c.out", "to": "l.text"}])")).find("expects Text"),
            std::string::npos);
  EXPECT_NE(load_error(with_nodes(nodes, R"([{"from": "gone.out", "to": "a.a"}])")).find("does not exist"),
            std::string::npos);
  EXPECT_NE(load_error(with_nodes(nodes, R"([{"from": "c", "to": "a.a"}])")).find("node.port"),
            std::string::npos);
  EXPECT_NE(load_error(with_nodes(nodes, R"([{"from": "c.out"}])")).find("links[0]"), std::string::npos);
}

TEST_F(SerializeTest, CycleInFileIsRejectedWithNames) {
  const std::string nodes = R"({"p": {"type": "Add"}, "q": {"type": "Add"}})";
  const std::string e =
      load_error(with_nodes(nodes, R"([{"from": "p.out", "to": "q.a"}, {"from": "q.out", "to": "p.a"}])"));
  EXPECT_NE(e.find("cycle"), std::string::npos) << e;
  EXPECT_NE(e.find("p -> q"), std::string::npos) << e;
}

TEST_F(SerializeTest, HugeCountsAreRefusedUpFront) {
  std::string nodes = "{";
  for (int i = 0; i < 10001; ++i) nodes += (i ? "," : "") + std::string("\"n") + std::to_string(i) + "\": {\"type\": \"Const\"}";
  nodes += "}";
  EXPECT_NE(load_error(with_nodes(nodes)).find("at most 10000"), std::string::npos);
  EXPECT_NE(load_error(std::string(graph::kMaxGraphFileBytes + 1, ' ')).find("larger than"), std::string::npos);
}

TEST_F(SerializeTest, DeeplyNestedJsonDoesNotCrash) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_NE(load_error(deep), "loaded");
}

TEST_F(SerializeTest, AtomicWriteReplacesWholeFileAndLeavesNothingOnFailure) {
  const auto dir = std::filesystem::temp_directory_path() / "grotto_atomic_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "out.txt").string();
  ASSERT_TRUE(graph::write_file_atomic(path, "first"));
  ASSERT_TRUE(graph::write_file_atomic(path, "second"));
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second");
  EXPECT_FALSE(graph::write_file_atomic((dir / "missing" / "x.txt").string(), "data"));
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
  std::filesystem::remove_all(dir);
}
