#include "graph/registry.hpp"

#include <cassert>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

namespace grotto::graph {

void Registry::add_port_type(PortTypeInfo info) {
  assert(is_upper_camel(info.name) && "port type names are UpperCamel");
  const std::string name = info.name;
  [[maybe_unused]] const bool inserted = port_types_.emplace(name, std::move(info)).second;
  assert(inserted && "port type registered twice");
}

void Registry::add_node(NodeDecl decl) {
  const std::string id = decl.type_id;
  [[maybe_unused]] const bool inserted = nodes_.emplace(id, std::move(decl)).second;
  assert(inserted && "node type registered twice");
}

const NodeDecl* Registry::find_node(std::string_view type_id) const {
  auto it = nodes_.find(type_id);
  return it == nodes_.end() ? nullptr : &it->second;
}

const PortTypeInfo* Registry::find_port_type(std::string_view name) const {
  auto it = port_types_.find(name);
  return it == port_types_.end() ? nullptr : &it->second;
}

std::vector<const NodeDecl*> Registry::nodes() const {
  std::vector<const NodeDecl*> out;
  for (const auto& [id, decl] : nodes_) out.push_back(&decl);
  return out;
}

std::vector<const PortTypeInfo*> Registry::port_types() const {
  std::vector<const PortTypeInfo*> out;
  for (const auto& [name, info] : port_types_) out.push_back(&info);
  return out;
}

bool is_snake_case(std::string_view name) {
  if (name.empty() || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

bool is_upper_camel(std::string_view name) {
  if (name.empty() || !(name[0] >= 'A' && name[0] <= 'Z')) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9'))) return false;
  return true;
}

std::vector<std::string> declaration_problems(const NodeDecl& decl, const Registry& registry) {
  std::vector<std::string> problems;
  const std::string where = "node type \"" + decl.type_id + "\"";
  if (!is_upper_camel(decl.type_id)) problems.push_back(where + ": type id is not UpperCamel");
  if (decl.category.empty()) problems.push_back(where + ": no category");
  if (decl.doc.empty()) problems.push_back(where + ": no doc");
  if (decl.version < 1) problems.push_back(where + ": version must be >= 1");
  if (!decl.execute) problems.push_back(where + ": no execute function");
  std::set<std::string> names;
  auto check_ports = [&](const std::vector<PortDecl>& ports, const char* kind) {
    for (const auto& p : ports) {
      const std::string at = where + ", " + kind + " \"" + p.name + "\"";
      if (!is_snake_case(p.name)) problems.push_back(at + ": name is not snake_case");
      if (!names.insert(std::string(kind) + p.name).second) problems.push_back(at + ": duplicate");
      if (!registry.find_port_type(p.type))
        problems.push_back(at + ": unknown port type \"" + p.type + "\"");
      if (p.doc.empty()) problems.push_back(at + ": no doc");
    }
  };
  check_ports(decl.inputs, "input");
  check_ports(decl.outputs, "output");
  for (const auto& p : decl.outputs)
    if (p.is_multi) problems.push_back(where + ", output \"" + p.name + "\": outputs cannot be multi");
  for (const auto& pass : decl.pass_through) {
    const PortDecl* in = decl.find_input(pass.input);
    const PortDecl* out = decl.find_output(pass.output);
    if (!in || !out || in->type != out->type || in->is_multi)
      problems.push_back(where + ": pass-through " + pass.input + " -> " + pass.output +
                         " must join a single input and an output of the same type");
  }
  // A soft range (the editor's slider) is optional; when declared it lies within min..max.
  auto check_soft = [&](const std::string& where_soft, double lo, double hi, double min, double max,
                        bool is_number) {
    if (lo == -kNoLimit && hi == kNoLimit) return;  // none declared
    if (!is_number)
      problems.push_back(where_soft + ": a soft range on a param that is not a number");
    else if (!(std::isfinite(lo) && std::isfinite(hi) && lo < hi))
      problems.push_back(where_soft + ": soft range needs finite soft_min < soft_max");
    else if (lo < min || hi > max)
      problems.push_back(where_soft + ": soft range is outside min..max");
  };
  for (const auto& p : decl.params) {
    const std::string at = where + ", param \"" + p.name + "\"";
    if (!is_snake_case(p.name)) problems.push_back(at + ": name is not snake_case");
    if (!names.insert("param" + p.name).second) problems.push_back(at + ": duplicate");
    if (p.doc.empty()) problems.push_back(at + ": no doc");
    if (p.min > p.max) problems.push_back(at + ": min is above max");
    check_soft(at, p.soft_min, p.soft_max, p.min, p.max,
               p.type == ParamType::kInt || p.type == ParamType::kFloat ||
                   p.type == ParamType::kVec3 || p.type == ParamType::kRange);
    if (auto e = check_param_value(p, p.default_value)) problems.push_back(at + ": default " + *e);
    if (p.type == ParamType::kTable && p.columns.empty()) problems.push_back(at + ": no columns");
    for (const auto& c : p.columns) {
      if (!is_snake_case(c.name)) problems.push_back(at + ", column \"" + c.name + "\": not snake_case");
      if (c.type != ParamType::kFloat && c.type != ParamType::kVec3)
        problems.push_back(at + ", column \"" + c.name + "\": columns are float or vec3");
      check_soft(at + ", column \"" + c.name + "\"", c.soft_min, c.soft_max, c.min, c.max, true);
    }
  }
  return problems;
}

}  // namespace grotto::graph

namespace grotto::graph {

std::string registry_json(const Registry& registry) {
  using nlohmann::json;
  auto bound = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  // The editor's slider range, when declared.
  auto soft_range = [](json& j, const auto& decl) {
    if (!std::isfinite(decl.soft_min)) return;
    j["soft_min"] = decl.soft_min;
    j["soft_max"] = decl.soft_max;
  };
  json types = json::array();
  for (const auto* t : registry.port_types())
    types.push_back({{"name", t->name}, {"doc", t->doc}});
  json nodes = json::array();
  for (const auto* d : registry.nodes()) {
    auto ports = [](const std::vector<PortDecl>& list, bool is_input) {
      json out = json::array();
      for (const auto& p : list) {
        json j = {{"name", p.name}, {"type", p.type}, {"doc", p.doc}};
        if (is_input) {
          j["required"] = p.is_required;
          j["multi"] = p.is_multi;
        }
        out.push_back(std::move(j));
      }
      return out;
    };
    json params = json::array();
    for (const auto& p : d->params) {
      json j = {{"name", p.name}, {"type", param_type_name(p.type)}, {"doc", p.doc},
                {"default", param_to_json(p, p.default_value)}, {"unit", p.unit}};
      if (p.type == ParamType::kTable) {
        j["min_rows"] = p.min;
        j["max_rows"] = p.max;
        json cols = json::array();
        for (const auto& c : p.columns)
          cols.push_back({{"name", c.name}, {"type", param_type_name(c.type)},
                          {"optional", c.is_optional}, {"min", bound(c.min)},
                          {"max", bound(c.max)}, {"unit", c.unit}, {"doc", c.doc}});
        for (std::size_t i = 0; i < p.columns.size(); ++i) soft_range(cols[i], p.columns[i]);
        j["columns"] = std::move(cols);
      } else if (p.type == ParamType::kEnum) {
        j["choices"] = p.choices;
      } else if (p.type == ParamType::kString) {
        j["max_length"] = p.max;
      } else if (p.type != ParamType::kBool) {
        j["min"] = bound(p.min);
        j["max"] = bound(p.max);
        soft_range(j, p);
      }
      params.push_back(std::move(j));
    }
    nodes.push_back({{"type", d->type_id}, {"category", d->category}, {"doc", d->doc},
                     {"version", d->version}, {"inputs", ports(d->inputs, true)},
                     {"outputs", ports(d->outputs, false)}, {"params", std::move(params)}});
    json pass = json::array();
    for (const auto& p : d->pass_through) pass.push_back({{"input", p.input}, {"output", p.output}});
    nodes.back()["bypass"] = std::move(pass);
  }
  return json{{"port_types", std::move(types)}, {"nodes", std::move(nodes)}}.dump(2) + "\n";
}

}  // namespace grotto::graph
