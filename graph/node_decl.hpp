// What a node type declares (ports, params, docs) and the context its execute function sees.
// graph/ never knows what a value is: port types are names with a few callbacks, values are
// shared, immutable, type-erased objects.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "graph/param.hpp"

namespace grotto::graph {

// A port type ("Curve", "Mesh", "Instances"...), registered by the layer that defines the data.
struct PortTypeInfo {
  std::string name;  // UpperCamel, stable once shipped
  std::string doc;
  std::uint32_t color = 0xffaaaaaa;  // ABGR, for the editor's pins and links
  // Counts for summaries and stats, e.g. {{"vertices", 120}, {"triangles", 200}}.
  std::function<std::vector<std::pair<std::string, std::int64_t>>(const void*)> summarize;
  std::function<std::size_t(const void*)> byte_size;  // approximate memory held, for the cache
  // For values that are files (an encoded .glb): the bytes to write, and the file extension.
  std::function<std::string_view(const void*)> file_bytes;
  std::string file_extension;  // ".glb"
  // For the on-disk cache: a value as bytes and back. Types without them are never persisted.
  // deserialize returns nullptr for bytes it cannot read (the entry is then recomputed).
  std::function<std::string(const void*)> serialize;
  std::function<std::shared_ptr<const void>(std::string_view)> deserialize;
};

// A value on a port: immutable once emitted, shared read-only by the cache and every consumer.
struct Value {
  const PortTypeInfo* type = nullptr;
  std::shared_ptr<const void> data;
  explicit operator bool() const { return data != nullptr; }
};

struct PortDecl {
  std::string name;  // snake_case, stable once shipped
  std::string type;  // a registered PortTypeInfo name
  bool is_required = true;  // inputs only: evaluation fails when nothing is connected
  bool is_multi = false;  // inputs only: accepts several links (ordered by source id)
  std::string doc;
};

// Read access to a node's parameter values, all present and range-checked.
class ParamSet {
 public:
  ParamSet(const std::vector<ParamDecl>& decls, const std::map<std::string, ParamValue>& values)
      : decls_(&decls), values_(&values) {}

  bool get_bool(std::string_view name) const;
  std::int64_t get_int(std::string_view name) const;
  double get_float(std::string_view name) const;
  Vec3 get_vec3(std::string_view name) const;
  Range get_range(std::string_view name) const;
  const std::string& get_string(std::string_view name) const;  // kString and kEnum
  const Table& get_table(std::string_view name) const;
  const ParamDecl& decl(std::string_view name) const;

 private:
  const ParamValue& get(std::string_view name) const;
  const std::vector<ParamDecl>* decls_;
  const std::map<std::string, ParamValue>* values_;
};

// A problem with a node's parameters as a whole (e.g. inner_radius >= outer_radius).
struct ParamIssue {
  std::string param;
  std::string message;
};

class ExecContext;
using ExecuteFn = std::function<void(ExecContext&)>;
using ValidateFn = std::function<std::optional<ParamIssue>(const ParamSet&)>;

// Bypass: an input a bypassed node hands on, unchanged, as an output of the same port type.
struct PassThrough {
  std::string input, output;
};

struct NodeDecl {
  std::string type_id;  // UpperCamel, stable once shipped ("Sweep")
  std::string category;  // "Curve", "Mesh", "Output"...: colours and groups nodes in the editor
  std::string doc;  // one line
  int version = 1;  // bump when the same params give different output; part of cache keys
  std::vector<PortDecl> inputs;
  std::vector<PortDecl> outputs;
  std::vector<ParamDecl> params;
  ValidateFn validate;  // optional cross-parameter checks, run on load/validate and before execute
  // The pairs a bypassed node passes through (docs/graph-format.md): it does not run; each
  // pair's output is the value on its input (the first pair's input must be connected, the
  // others are passed when connected), other outputs are empty. Empty: bypass is refused.
  std::vector<PassThrough> pass_through;
  // Subgraph and Group: each node of these types carries its own declaration, made from the
  // graph inside it (graph/compose.hpp); the graph is flattened before evaluation.
  bool is_composite = false;
  ExecuteFn execute;  // must not throw; reports failure through the context

  const PortDecl* find_input(std::string_view name) const;
  const PortDecl* find_output(std::string_view name) const;
  const ParamDecl* find_param(std::string_view name) const;
  int output_index(std::string_view name) const;  // -1 when absent
};

// What a node's execute function sees: its params, its inputs, where to put outputs and errors.
class ExecContext {
 public:
  struct Failure {
    std::string port, param, message;
    bool is_bad_input = false;
  };

  ExecContext(std::string node_id, const NodeDecl& decl, ParamSet params,
              std::vector<std::vector<Value>> inputs, const std::atomic<bool>* cancel);

  const std::string& node_id() const { return node_id_; }
  const NodeDecl& decl() const { return *decl_; }
  const ParamSet& params() const { return params_; }
  // The value on a single input port, or an empty Value when nothing is connected.
  Value input(std::string_view port) const;
  // Every value on a multi input port, in link order.
  const std::vector<Value>& inputs(std::string_view port) const;
  // Stores an output; `data` must point to the C++ type registered for the port's type.
  void set_output(std::string_view port, std::shared_ptr<const void> data);

  // Evaluation failed on valid input (CLI exit 1).
  void fail(std::string message);
  // A parameter value is unusable (CLI exit 2, like a bad graph file).
  void fail_param(std::string param, std::string message);
  // An input value is unusable (an evaluation failure).
  void fail_input(std::string port, std::string message);
  // The node succeeded but changed or limited something the user should know about (e.g. a bend
  // too tight for the tube, eased). Kept with the outputs in the cache, shown by --stats and the
  // editor. A sentence for a level designer: what happened and what to change.
  void warn(std::string message) { warnings_.push_back(std::move(message)); }
  const std::vector<std::string>& warnings() const { return warnings_; }
  bool is_cancelled() const { return cancel_ != nullptr && cancel_->load(); }
  // Long nodes (Boolean, rendering) report how far they are, 0..1, for progress bars. Cheap;
  // call it from any thread of the node, as often as is natural.
  void report_progress(double fraction) const {
    if (on_progress) on_progress(fraction);
  }
  // Set by the evaluator before execute.
  std::function<void(double)> on_progress;

  const std::optional<Failure>& failure() const { return failure_; }
  std::vector<Value>& outputs() { return outputs_; }
  // Set by the evaluator before execute: resolves a port type name to its info.
  std::function<const PortTypeInfo*(std::string_view)> resolve_type;
  // Set by the evaluator before execute: the folder relative file-path params start from (the
  // top-level graph's folder; "" = the working directory). Paths were checked when the graph
  // was flattened (graph/compose.hpp).
  std::string base_dir;
  // A file-path param's value as a path to open: `base_dir`/value, or value if absolute.
  std::string resolve_file(const std::string& value) const;

 private:
  std::string node_id_;
  const NodeDecl* decl_;
  ParamSet params_;
  std::vector<std::vector<Value>> inputs_;
  std::vector<Value> outputs_;
  const std::atomic<bool>* cancel_;
  std::optional<Failure> failure_;
  std::vector<std::string> warnings_;
};

}  // namespace grotto::graph
