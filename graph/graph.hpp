// The node graph: node instances, their parameter values and the links between their ports.
// Every edit goes through the same checks, whether it comes from a file, `--set` or the editor,
// so a Graph is always a well-typed DAG with in-range parameters.
#pragma once

#include <compare>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "graph/error.hpp"
#include "graph/registry.hpp"

namespace grotto::graph {

// Editor view state. Never part of a cache key.
struct NodeUi {
  double x = 0, y = 0;  // canvas position of the node's top-left corner
  bool operator==(const NodeUi&) const = default;
};

struct Node {
  std::string id;    // unique in the graph: [A-Za-z0-9_-], 1..64 chars
  std::string type;  // registered node type id
  std::map<std::string, ParamValue> params;  // every declared param, defaults filled in
  NodeUi ui;
};

struct Endpoint {
  std::string node, port;
  auto operator<=>(const Endpoint&) const = default;
  std::string to_string() const { return node + "." + port; }
};

struct Link {
  Endpoint from;  // an output port
  Endpoint to;    // an input port
  auto operator<=>(const Link&) const = default;
};

constexpr std::size_t kMaxNodes = 10000;
constexpr std::size_t kMaxLinks = 40000;

bool is_valid_node_id(std::string_view id);

class Graph {
 public:
  explicit Graph(const Registry& registry) : registry_(&registry) {}

  Status add_node(const std::string& id, const std::string& type);
  Status remove_node(const std::string& id);  // and its links
  Status set_param(const std::string& id, const std::string& param, ParamValue value);
  Status set_ui(const std::string& id, NodeUi ui);
  // Checks both ends exist, directions, types, a free single input, and that no cycle forms.
  Status connect(const Link& link);
  Status disconnect(const Link& link);

  // Whole-graph checks beyond the per-edit ones: required inputs connected, cross-param rules.
  Status validate() const;
  Status validate_node(const std::string& id) const;

  const Registry& registry() const { return *registry_; }
  const std::map<std::string, Node>& nodes() const { return nodes_; }
  const Node* find_node(std::string_view id) const;
  const NodeDecl& decl(const Node& node) const;  // precondition: node belongs to this graph
  const std::vector<Link>& links() const { return links_; }  // sorted
  std::vector<Link> links_into(const std::string& node, const std::string& port) const;
  // Node ids so that every node comes after the nodes feeding it; ties broken by id.
  std::vector<std::string> topological_order() const;
  // `targets` and every node upstream of them, in topological order.
  std::vector<std::string> upstream_closure(const std::vector<std::string>& targets) const;

 private:
  // Target node ids of each node's outgoing links (one entry per link).
  std::map<std::string, std::vector<std::string>> successors() const;
  // A path of node ids from `from` to `to` following links, or empty if none.
  std::vector<std::string> find_path(const std::string& from, const std::string& to) const;

  const Registry* registry_;
  std::map<std::string, Node> nodes_;
  std::vector<Link> links_;
};

}  // namespace grotto::graph
