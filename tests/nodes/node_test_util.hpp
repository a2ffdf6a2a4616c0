// Helpers for node tests: graphs from JSON text with the built-in registry, typed outputs.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "tests/common/paths.hpp"

#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"
#include "nodes/kernels/gltf.hpp"
#include "nodes/port_types.hpp"
#include "nodes/register_all.hpp"

namespace grotto::tests {

inline graph::Graph load_or_die(const std::string& json_text) {
  auto g = graph::load_graph(json_text, nodes::builtin_registry());
  if (!g) ADD_FAILURE() << g.error().to_string();
  return g ? std::move(g).value() : graph::Graph(nodes::builtin_registry());
}

template <class T>
const T* output_of(const graph::EvalResult& r, const graph::Graph& g, const std::string& node,
                   const std::string& port) {
  return nodes::input_as<T>(r.output(node, port, g));
}

// Spline -> Sweep -> Noise -> ExportGltf with the given params objects (JSON text).
inline std::string pipeline_json(const std::string& spline_params, const std::string& sweep_params = "{}",
                                 const std::string& noise_params = "{}") {
  return R"({"format": "grotto-graph", "version": 1, "nodes": {
    "spline": {"type": "Spline", "params": )" + spline_params + R"(},
    "sweep": {"type": "Sweep", "params": )" + sweep_params + R"(},
    "noise": {"type": "Noise", "params": )" + noise_params + R"(},
    "export": {"type": "ExportGltf"}},
    "links": [{"from": "spline.curve", "to": "sweep.curve"}, {"from": "sweep.tube", "to": "noise.mesh"},
              {"from": "sweep.tunnel", "to": "noise.tunnel"}, {"from": "noise.mesh", "to": "export.mesh"}]})";
}

// Evaluates the graph twice with fresh caches and expects the same .glb bytes from `node`.
inline void expect_same_glb_twice(const std::string& json_text, const std::string& node = "export") {
  auto g = load_or_die(json_text);
  graph::Cache a, b;
  auto ra = graph::evaluate(g, a);
  auto rb = graph::evaluate(g, b);
  ASSERT_TRUE(ra.ok() && rb.ok());
  EXPECT_EQ(output_of<kernels::GlbDocument>(ra, g, node, "glb")->bytes,
            output_of<kernels::GlbDocument>(rb, g, node, "glb")->bytes);
}

inline const char* kThreePoints =
    R"({"points": [{"position": [0, 0, 0]}, {"position": [1000, 0, 0]}, {"position": [2000, 500, 800]}],
        "subdivisions": 8})";

}  // namespace grotto::tests
