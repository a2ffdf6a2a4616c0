#include "graph/node_decl.hpp"

#include <cassert>
#include <filesystem>

namespace grotto::graph {

const ParamValue& ParamSet::get(std::string_view name) const {
  auto it = values_->find(std::string(name));
  assert(it != values_->end() && "ParamSet: parameter not declared on this node");
  return it->second;
}
bool ParamSet::get_bool(std::string_view name) const { return std::get<bool>(get(name)); }
std::int64_t ParamSet::get_int(std::string_view name) const {
  return std::get<std::int64_t>(get(name));
}
double ParamSet::get_float(std::string_view name) const { return std::get<double>(get(name)); }
Vec3 ParamSet::get_vec3(std::string_view name) const { return std::get<Vec3>(get(name)); }
Range ParamSet::get_range(std::string_view name) const { return std::get<Range>(get(name)); }
const std::string& ParamSet::get_string(std::string_view name) const {
  return std::get<std::string>(get(name));
}
const Table& ParamSet::get_table(std::string_view name) const {
  return std::get<Table>(get(name));
}
const ParamDecl& ParamSet::decl(std::string_view name) const {
  for (const auto& d : *decls_)
    if (d.name == name) return d;
  assert(false && "ParamSet::decl: parameter not declared on this node");
  return decls_->front();
}

const PortDecl* NodeDecl::find_input(std::string_view name) const {
  for (const auto& p : inputs)
    if (p.name == name) return &p;
  return nullptr;
}
const PortDecl* NodeDecl::find_output(std::string_view name) const {
  for (const auto& p : outputs)
    if (p.name == name) return &p;
  return nullptr;
}
const ParamDecl* NodeDecl::find_param(std::string_view name) const {
  for (const auto& p : params)
    if (p.name == name) return &p;
  return nullptr;
}
int NodeDecl::output_index(std::string_view name) const {
  for (std::size_t i = 0; i < outputs.size(); ++i)
    if (outputs[i].name == name) return static_cast<int>(i);
  return -1;
}

ExecContext::ExecContext(std::string node_id, const NodeDecl& decl, ParamSet params,
                         std::vector<std::vector<Value>> inputs, const std::atomic<bool>* cancel)
    : node_id_(std::move(node_id)),
      decl_(&decl),
      params_(params),
      inputs_(std::move(inputs)),
      outputs_(decl.outputs.size()),
      cancel_(cancel) {}

Value ExecContext::input(std::string_view port) const {
  const auto& values = inputs(port);
  return values.empty() ? Value{} : values.front();
}

const std::vector<Value>& ExecContext::inputs(std::string_view port) const {
  for (std::size_t i = 0; i < decl_->inputs.size(); ++i)
    if (decl_->inputs[i].name == port) return inputs_[i];
  assert(false && "ExecContext::inputs: port not declared on this node");
  static const std::vector<Value> kNone;
  return kNone;
}

void ExecContext::set_output(std::string_view port, std::shared_ptr<const void> data) {
  const int index = decl_->output_index(port);
  assert(index >= 0 && "ExecContext::set_output: port not declared on this node");
  const PortTypeInfo* type = resolve_type ? resolve_type(decl_->outputs[index].type) : nullptr;
  outputs_[index] = Value{type, std::move(data)};
}

void ExecContext::fail(std::string message) {
  if (!failure_) failure_ = Failure{"", "", std::move(message), false};
}
void ExecContext::fail_param(std::string param, std::string message) {
  if (!failure_) failure_ = Failure{"", std::move(param), std::move(message), true};
}
void ExecContext::fail_input(std::string port, std::string message) {
  if (!failure_) failure_ = Failure{std::move(port), "", std::move(message), false};
}

std::string ExecContext::resolve_file(const std::string& value) const {
  const std::filesystem::path p(value);
  if (p.is_absolute() || base_dir.empty()) return value;
  return (std::filesystem::path(base_dir) / p).string();
}

}  // namespace grotto::graph
