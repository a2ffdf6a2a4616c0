// Shipped graphs evaluated once, for benchmarks that time one kernel on a stage's output.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::bench {

struct EvaluatedGraph {
  graph::Graph graph;
  graph::EvalResult result;
  // The value on an output port of the evaluated graph as T; aborts when it is not there.
  template <class T>
  const T& output(const std::string& node, const std::string& port) const {
    const T* v = nodes::input_as<T>(result.output(node, port, graph));
    if (!v) std::abort();
    return *v;
  }
};

// graphs/<name> ($GROTTO_SOURCE_DIR or the source folder). Aborts with the loader's message on
// a bad file.
inline graph::Graph load_shipped(const char* name) {
  const char* dir = std::getenv("GROTTO_SOURCE_DIR");
  const std::string path = std::string(dir ? dir : GROTTO_SOURCE_DIR_DEFAULT) + "/graphs/" + name;
  auto g = graph::load_graph_file(path, nodes::builtin_registry());
  if (!g) {
    std::fprintf(stderr, "%s\n", g.error().to_string().c_str());
    std::abort();
  }
  return std::move(g).value();
}

// graphs/<name>, evaluated up to `targets` (empty: every node) with a fresh cache.
inline std::unique_ptr<EvaluatedGraph> evaluate_shipped(const char* name,
                                                        std::vector<std::string> targets = {}) {
  auto e = std::make_unique<EvaluatedGraph>(EvaluatedGraph{load_shipped(name), {}});
  graph::Cache cache;
  graph::EvalOptions options;
  options.targets = std::move(targets);
  e->result = graph::evaluate(e->graph, cache, options);
  return e;
}

}  // namespace grotto::bench
