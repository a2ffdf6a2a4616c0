// Tiny scalar node types for graph tests: the graph core is tested without any geometry.
#pragma once

#include <atomic>
#include <cstring>
#include <map>
#include <mutex>
#include <memory>
#include <stdexcept>
#include <string>

#include "graph/compose.hpp"
#include "graph/graph.hpp"
#include "graph/registry.hpp"

namespace grotto::tests {

// Executions per node type, to prove what re-ran. Nodes may run on several threads.
struct ExecCounter {
  std::mutex mutex;
  std::map<std::string, int> runs;
  void count(const std::string& type) {
    std::lock_guard lock(mutex);
    ++runs[type];
  }
};

// A link from "node.port" to "node.port".
inline graph::Link wire(const std::string& from, const std::string& to) {
  auto split = [](const std::string& s) {
    const auto dot = s.find('.');
    return graph::Endpoint{s.substr(0, dot), s.substr(dot + 1)};
  };
  return graph::Link{split(from), split(to)};
}

inline graph::Registry make_test_registry(ExecCounter& counter) {
  graph::Registry r;
  graph::PortTypeInfo number;
  number.name = "Number";
  number.doc = "a double";
  number.summarize = [](const void* p) {
    return std::vector<std::pair<std::string, std::int64_t>>{
        {"value", static_cast<std::int64_t>(*static_cast<const double*>(p))}};
  };
  number.byte_size = [](const void*) { return sizeof(double); };
  number.serialize = [](const void* p) { return std::string(static_cast<const char*>(p), sizeof(double)); };
  number.deserialize = [](std::string_view bytes) -> std::shared_ptr<const void> {
    if (bytes.size() != sizeof(double)) return nullptr;
    double v;
    std::memcpy(&v, bytes.data(), sizeof v);
    return std::make_shared<const double>(v);
  };
  r.add_port_type(number);
  graph::PortTypeInfo text;  // no serialize: never persisted
  text.name = "Text";
  text.doc = "a string";
  r.add_port_type(text);

  graph::NodeDecl konst;
  konst.type_id = "Const";
  konst.category = "Test";
  konst.doc = "emits its value";
  konst.outputs = {{"out", "Number", true, false, "the value"}};
  konst.params = {graph::float_param("value", 1, -1000, 1000, "", "the value"),
                  graph::bool_param("fail", false, "fail when evaluated"),
                  graph::bool_param("throws", false, "throw when evaluated")};
  konst.execute = [&counter](graph::ExecContext& ctx) {
    counter.count("Const");
    if (ctx.params().get_bool("throws")) throw std::runtime_error("boom");
    if (ctx.params().get_bool("fail")) return ctx.fail("asked to fail");
    ctx.set_output("out", std::make_shared<const double>(ctx.params().get_float("value")));
  };
  r.add_node(konst);

  graph::NodeDecl add;
  add.type_id = "Add";
  add.category = "Test";
  add.doc = "a + b + sum(many)";
  add.inputs = {{"a", "Number", true, false, "first"},
                {"b", "Number", false, false, "second"},
                {"many", "Number", false, true, "any number more"}};
  add.outputs = {{"out", "Number", true, false, "the sum"}};
  add.pass_through = {{"a", "out"}};
  add.params = {graph::float_param("bias", 0, -1000, 1000, "", "added to the sum"),
                graph::float_param("limit", 1000, 0, 1000, "", "must not be below bias")};
  add.validate = [](const graph::ParamSet& ps) -> std::optional<graph::ParamIssue> {
    if (ps.get_float("bias") > ps.get_float("limit"))
      return graph::ParamIssue{"bias", "must not exceed limit"};
    return std::nullopt;
  };
  add.execute = [&counter](graph::ExecContext& ctx) {
    counter.count("Add");
    double sum = ctx.params().get_float("bias") + *static_cast<const double*>(ctx.input("a").data.get());
    if (auto b = ctx.input("b")) sum += *static_cast<const double*>(b.data.get());
    for (const auto& v : ctx.inputs("many")) sum += *static_cast<const double*>(v.data.get());
    ctx.set_output("out", std::make_shared<const double>(sum));
  };
  r.add_node(add);

  graph::NodeDecl label;
  label.type_id = "Label";
  label.category = "Test";
  label.doc = "takes text";
  label.inputs = {{"text", "Text", true, false, "some text"}};
  label.params = {graph::enum_param("mode", "plain", {"plain", "bold"}, "style"),
                  graph::string_param("name", "x", 8, "a name"),
                  graph::vec3_param("offset", {}, -10, 10, "cm", "an offset"),
                  graph::range_param("scale", {0.8, 1.5}, 0.01, 100, "", "a range"),
                  graph::int_param("count", 3, 1, 100, "", "a count"),
                  graph::table_param(
                      "points",
                      {graph::ColumnDecl{"position", graph::ParamType::kVec3, false, graph::Vec3{},
                                         -100, 100, "cm", "where"},
                       graph::ColumnDecl{"tangent", graph::ParamType::kVec3, true, std::monostate{},
                                         -100, 100, "cm", "optional"},
                       graph::ColumnDecl{"weight", graph::ParamType::kFloat, false, 1.0, 0, 10, "",
                                         "weight"}},
                      graph::Table{{{graph::Vec3{0, 0, 0}, std::monostate{}, 1.0},
                                    {graph::Vec3{1, 0, 0}, graph::Vec3{0, 1, 0}, 2.0}}},
                      2, 16, "rows")};
  label.execute = [](graph::ExecContext&) {};
  r.add_node(label);
  graph::register_composite_types(r);
  return r;
}

}  // namespace grotto::tests
