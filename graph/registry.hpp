// The node types and port types a build knows about.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "graph/node_decl.hpp"

namespace grotto::graph {

class Registry {
 public:
  // Programmer errors (duplicate ids, invalid declarations) assert; see declaration_problems().
  void add_port_type(PortTypeInfo info);
  void add_node(NodeDecl decl);

  const NodeDecl* find_node(std::string_view type_id) const;
  const PortTypeInfo* find_port_type(std::string_view name) const;
  std::vector<const NodeDecl*> nodes() const;            // sorted by type id
  std::vector<const PortTypeInfo*> port_types() const;  // sorted by name

 private:
  std::map<std::string, NodeDecl, std::less<>> nodes_;
  std::map<std::string, PortTypeInfo, std::less<>> port_types_;
};

// Everything wrong with a declaration: names not snake_case / UpperCamel, duplicate names,
// unknown port types, defaults outside their own range, missing docs or execute. Empty if valid.
std::vector<std::string> declaration_problems(const NodeDecl& decl, const Registry& registry);

// Every node type with its ports and params (types, defaults, ranges, docs) as JSON text, for
// `grotto nodes --json` and tools. Stable order.
std::string registry_json(const Registry& registry);

bool is_snake_case(std::string_view name);
bool is_upper_camel(std::string_view name);

}  // namespace grotto::graph
