// The node graph: node instances, their parameter values and the links between their ports.
// Every edit goes through the same checks, whether it comes from a file, `--set` or the editor,
// so a Graph is always a well-typed DAG with in-range parameters.
#pragma once

#include <compare>
#include <map>
#include <memory>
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

struct Composite;

struct Node {
  std::string id;  // unique in the graph: [A-Za-z0-9_-], 1..64 chars
  std::string type;  // registered node type id
  std::map<std::string, ParamValue> params;  // every declared param, defaults filled in
  NodeUi ui;
  bool is_bypassed = false;  // passes its declared input through (NodeDecl::pass_through)
  // Subgraph and Group nodes: the graph inside and the declaration its interface gives this
  // node (ports, params). Shared read-only; an edit replaces it. Null for every other node.
  std::shared_ptr<const Composite> composite;
};

struct Endpoint {
  std::string node, port;
  auto operator<=>(const Endpoint&) const = default;
  std::string to_string() const { return node + "." + port; }
};

// A graph's interface (format version 2): what a graph offers when it is used as a node.
// An exposed parameter drives one or more inner node params: its value is written into each of
// them (for a top-level graph its `decl.default_value` is the value used).
struct ParamTarget {
  std::string node, param;
  auto operator<=>(const ParamTarget&) const = default;
  std::string to_string() const { return node + "." + param; }
};

struct ExposedParam {
  // name (snake_case), type, default, hard range (min/max), unit, doc. Type, choices and
  // columns are those of the params it drives; its hard range lies inside each of theirs.
  ParamDecl decl;
  double soft_min = -kNoLimit, soft_max = kNoLimit;  // the slider's range, inside min/max
  std::vector<ParamTarget> targets;  // sorted, at least one
};

// An interface input feeds one or more inner inputs; an interface output is one inner output.
struct InterfacePort {
  std::string name;  // snake_case
  std::string type;  // a port type name, that of every bound inner port
  std::string doc;
  std::vector<Endpoint> bound;  // sorted; inputs: 1+ inner inputs; outputs: exactly 1 output
};

struct Interface {
  std::vector<ExposedParam> params;  // sorted by name
  std::vector<InterfacePort> inputs, outputs;  // sorted by name
  bool empty() const { return params.empty() && inputs.empty() && outputs.empty(); }
  const ExposedParam* find_param(std::string_view name) const;
  // The exposed param that drives node.param, or null.
  const ExposedParam* driver_of(std::string_view node, std::string_view param) const;
};

// Where a graph's relative file paths start and which folders they may reach.
struct FileContext {
  std::string dir;  // folder of the file this graph was read from ("" = working directory)
  std::string top_dir;  // folder of the top-level graph: paths must stay inside it ...
  std::vector<std::string> asset_roots;  // ... or inside one of these (--asset-root)
  bool operator==(const FileContext&) const = default;
};

struct Link {
  Endpoint from;  // an output port
  Endpoint to;  // an input port
  auto operator<=>(const Link&) const = default;
};

constexpr std::size_t kMaxNodes = 10000;
constexpr std::size_t kMaxLinks = 40000;

// A node id as written in a file or made in the editor: [A-Za-z0-9_-], 1..64 chars.
bool is_valid_node_id(std::string_view id);
// Also the ids of a flattened graph: node ids joined by '/' ("passage_a/noise").
bool is_valid_node_path(std::string_view id);

class Graph {
 public:
  explicit Graph(const Registry& registry) : registry_(&registry) {}

  Status add_node(const std::string& id, const std::string& type);
  // A Subgraph or Group node with the graph inside it; its params start at the interface's
  // defaults. `composite` comes from make_composite (graph/compose.hpp).
  Status add_composite_node(const std::string& id, std::shared_ptr<const Composite> composite);
  // Replaces what is inside a composite node (an edited group, a reloaded file): params keep
  // their values where the new interface still has them, links to vanished ports are dropped.
  Status replace_composite(const std::string& id, std::shared_ptr<const Composite> composite);
  Status remove_node(const std::string& id);  // and its links and interface bindings
  // A param an exposed param drives follows it: setting it sets the exposed param (and so every
  // param that one drives).
  Status set_param(const std::string& id, const std::string& param, ParamValue value);
  Status set_ui(const std::string& id, NodeUi ui);
  // Refused, with a message, for a node type without a pass-through.
  Status set_bypassed(const std::string& id, bool is_bypassed);

  // The interface (graph/interface.cpp). Every target and bound port is checked.
  const Interface& interface() const { return interface_; }
  // Adds or replaces an exposed param and writes its default into every target.
  Status expose_param(ExposedParam param);
  Status unexpose_param(const std::string& name);
  // Checks `value` against the exposed param, stores it as its default, writes the targets.
  Status set_exposed_value(const std::string& name, ParamValue value);
  Status add_interface_input(InterfacePort port);
  Status add_interface_output(InterfacePort port);
  Status remove_interface_port(const std::string& name);  // an input or an output

  const FileContext& file_context() const { return files_; }
  void set_file_context(FileContext files) { files_ = std::move(files); }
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

  Status check_new_id(const std::string& id) const;
  // Sets a param without the driven-param check (the interface writing its targets).
  Status write_param(const std::string& id, const std::string& param, ParamValue value);
  // The interface input that feeds node.port, or null.
  const InterfacePort* interface_input_at(const Endpoint& input) const;

  const Registry* registry_;
  std::map<std::string, Node> nodes_;
  std::vector<Link> links_;
  Interface interface_;
  FileContext files_;
};

// What is inside a Subgraph or Group node.
struct Composite {
  std::shared_ptr<const Graph> body;  // the inner graph (its interface gives the ports, params)
  NodeDecl decl;  // this node's declaration, from the body's interface
  std::string path;  // Subgraph: the file, as written in the param; Group: ""
};

}  // namespace grotto::graph
