// A graph's interface: exposed parameters and interface ports (graph/graph.hpp). Every edit is
// checked here, whether it comes from a file, the CLI or the editor.
#include <algorithm>
#include <cmath>

#include "graph/format.hpp"
#include "graph/graph.hpp"

namespace grotto::graph {
namespace {

Error interface_error(std::string message) { return Error{"", "", "", std::move(message)}; }

template <class T>
void insert_sorted_by_name(std::vector<T>& list, T item, const std::string& (*name)(const T&)) {
  auto at =
      std::find_if(list.begin(), list.end(), [&](const T& x) { return name(x) == name(item); });
  if (at != list.end()) {
    *at = std::move(item);
    return;
  }
  at = std::lower_bound(list.begin(), list.end(), item,
                        [&](const T& a, const T& b) { return name(a) < name(b); });
  list.insert(at, std::move(item));
}

const std::string& param_name(const ExposedParam& p) { return p.decl.name; }
const std::string& port_name(const InterfacePort& p) { return p.name; }

bool is_numeric(ParamType t) {
  return t == ParamType::kInt || t == ParamType::kFloat || t == ParamType::kVec3 ||
         t == ParamType::kRange;
}

}  // namespace

const ExposedParam* Interface::find_param(std::string_view name) const {
  for (const auto& p : params)
    if (p.decl.name == name) return &p;
  return nullptr;
}

const ExposedParam* Interface::driver_of(std::string_view node, std::string_view param) const {
  for (const auto& p : params)
    for (const auto& t : p.targets)
      if (t.node == node && t.param == param) return &p;
  return nullptr;
}

const InterfacePort* Graph::interface_input_at(const Endpoint& input) const {
  for (const auto& port : interface_.inputs)
    if (std::binary_search(port.bound.begin(), port.bound.end(), input)) return &port;
  return nullptr;
}

Status Graph::expose_param(ExposedParam param) {
  const std::string at = "interface param \"" + param.decl.name.substr(0, 64) + "\"";
  if (!is_snake_case(param.decl.name) || param.decl.name.size() > 64)
    return interface_error(at + ": names are snake_case (a-z, 0-9, '_'), at most 64 characters");
  if (param.targets.empty())
    return interface_error(at + ": drives no node param; list at least one as \"node.param\"");
  std::sort(param.targets.begin(), param.targets.end());
  param.targets.erase(std::unique(param.targets.begin(), param.targets.end()), param.targets.end());
  ParamDecl& d = param.decl;
  if (d.min > d.max) return interface_error(at + ": min is above max");
  for (const auto& t : param.targets) {
    const Node* node = find_node(t.node);
    if (!node)
      return interface_error(at + ": drives \"" + t.to_string().substr(0, 130) +
                             "\", but there is no node \"" + t.node.substr(0, 64) + "\"");
    const ParamDecl* inner = decl(*node).find_param(t.param);
    if (!inner)
      return param_error(t.node, t.param.substr(0, 64),
                         node->type + " has no such parameter (driven by " + at + ")");
    if (node->composite && node->type == "Subgraph" && t.param == "path")
      return param_error(t.node, t.param, "a Subgraph's file cannot be exposed");
    if (inner->type != d.type)
      return interface_error(at + ": is " + param_type_name(d.type) + " but it drives " +
                             t.to_string() + ", which is " + param_type_name(inner->type));
    if (const ExposedParam* other = interface_.driver_of(t.node, t.param);
        other && other->decl.name != d.name)
      return interface_error(at + ": " + t.to_string() + " is already driven by \"" +
                             other->decl.name + "\"");
    if (is_numeric(d.type) || d.type == ParamType::kString || d.type == ParamType::kTable) {
      if (d.min < inner->min || d.max > inner->max)
        return interface_error(at + ": its range [" + format_number(d.min) + ", " +
                               format_number(d.max) + "] must lie inside that of " + t.to_string() +
                               " [" + format_number(inner->min) + ", " + format_number(inner->max) +
                               "]");
    }
    if (d.type == ParamType::kEnum) {
      for (const auto& c : d.choices)
        if (std::find(inner->choices.begin(), inner->choices.end(), c) == inner->choices.end())
          return interface_error(at + ": choice \"" + c + "\" is not one of " + t.to_string() +
                                 "'s");
    }
    if (d.type == ParamType::kTable && d.columns.size() != inner->columns.size())
      return interface_error(at + ": its columns differ from those of " + t.to_string());
  }
  if (param.soft_min > param.soft_max || param.soft_min < d.min || param.soft_max > d.max) {
    if (std::isfinite(param.soft_min) || std::isfinite(param.soft_max))
      return interface_error(at + ": the soft range must lie inside min and max, low to high");
  }
  if (std::isfinite(param.soft_min) && std::isfinite(param.soft_max)) {
    d.soft_min = param.soft_min;  // the inspector's slider for the exposed param
    d.soft_max = param.soft_max;
  } else if (d.soft_min < d.min || d.soft_max > d.max) {
    d.soft_min = -kNoLimit;  // the driven param's soft range does not fit the exposed range
    d.soft_max = kNoLimit;
  }
  if (auto e = check_param_value(d, d.default_value))
    return interface_error(at + ": default " + *e);
  for (const auto& t : param.targets)
    if (auto s = write_param(t.node, t.param, d.default_value); !s) return s;
  insert_sorted_by_name(interface_.params, std::move(param), &param_name);
  return ok_status();
}

Status Graph::unexpose_param(const std::string& name) {
  const auto before = interface_.params.size();
  std::erase_if(interface_.params, [&](const ExposedParam& p) { return p.decl.name == name; });
  if (interface_.params.size() == before)
    return interface_error("the graph exposes no parameter \"" + name.substr(0, 64) + "\"");
  return ok_status();
}

Status Graph::set_exposed_value(const std::string& name, ParamValue value) {
  auto it = std::find_if(interface_.params.begin(), interface_.params.end(),
                         [&](const ExposedParam& p) { return p.decl.name == name; });
  if (it == interface_.params.end()) {
    std::string known;
    for (const auto& p : interface_.params) known += (known.empty() ? "" : ", ") + p.decl.name;
    return interface_error("the graph exposes no parameter \"" + name.substr(0, 64) +
                           "\" (exposed: " + (known.empty() ? "none" : known) + ")");
  }
  if (it->decl.type == ParamType::kFloat && std::holds_alternative<std::int64_t>(value))
    value = static_cast<double>(std::get<std::int64_t>(value));
  if (auto e = check_param_value(it->decl, value))
    return interface_error("exposed param \"" + name + "\": " + *e);
  for (const auto& t : it->targets)
    if (auto s = write_param(t.node, t.param, value); !s) return s;
  it->decl.default_value = std::move(value);
  return ok_status();
}

Status Graph::add_interface_input(InterfacePort port) {
  const std::string at = "interface input \"" + port.name.substr(0, 64) + "\"";
  if (!is_snake_case(port.name) || port.name.size() > 64)
    return interface_error(at + ": names are snake_case, at most 64 characters");
  for (const auto& o : interface_.outputs)
    if (o.name == port.name) return interface_error(at + ": an interface output has this name");
  if (port.bound.empty()) return interface_error(at + ": feeds no inner input");
  std::sort(port.bound.begin(), port.bound.end());
  port.bound.erase(std::unique(port.bound.begin(), port.bound.end()), port.bound.end());
  for (const auto& e : port.bound) {
    const Node* node = find_node(e.node);
    if (!node) return interface_error(at + ": feeds " + e.to_string() + ", which does not exist");
    const PortDecl* in = decl(*node).find_input(e.port);
    if (!in) return port_error(e.node, e.port, node->type + " has no such input (" + at + ")");
    if (in->type != port.type)
      return port_error(e.node, e.port, "expects " + in->type + " but " + at + " is " + port.type);
    if (!in->is_multi && !links_into(e.node, e.port).empty())
      return port_error(e.node, e.port,
                        "is already linked inside the graph; " + at + " cannot feed it too");
    const InterfacePort* other = interface_input_at(e);
    if (other && other->name != port.name && !in->is_multi)
      return port_error(e.node, e.port,
                        "is already fed by interface input \"" + other->name + "\"");
  }
  insert_sorted_by_name(interface_.inputs, std::move(port), &port_name);
  return ok_status();
}

Status Graph::add_interface_output(InterfacePort port) {
  const std::string at = "interface output \"" + port.name.substr(0, 64) + "\"";
  if (!is_snake_case(port.name) || port.name.size() > 64)
    return interface_error(at + ": names are snake_case, at most 64 characters");
  for (const auto& i : interface_.inputs)
    if (i.name == port.name) return interface_error(at + ": an interface input has this name");
  if (port.bound.size() != 1) return interface_error(at + ": must be one inner output");
  const Endpoint& e = port.bound.front();
  const Node* node = find_node(e.node);
  if (!node) return interface_error(at + ": is " + e.to_string() + ", which does not exist");
  const PortDecl* out = decl(*node).find_output(e.port);
  if (!out) return port_error(e.node, e.port, node->type + " has no such output (" + at + ")");
  if (out->type != port.type)
    return port_error(e.node, e.port, "gives " + out->type + " but " + at + " is " + port.type);
  insert_sorted_by_name(interface_.outputs, std::move(port), &port_name);
  return ok_status();
}

Status Graph::remove_interface_port(const std::string& name) {
  const auto before = interface_.inputs.size() + interface_.outputs.size();
  std::erase_if(interface_.inputs, [&](const InterfacePort& p) { return p.name == name; });
  std::erase_if(interface_.outputs, [&](const InterfacePort& p) { return p.name == name; });
  if (interface_.inputs.size() + interface_.outputs.size() == before)
    return interface_error("the graph has no interface port \"" + name.substr(0, 64) + "\"");
  return ok_status();
}

}  // namespace grotto::graph
