#include "graph/evaluator.hpp"

#include <tbb/collaborative_call_once.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <atomic>
#include <cassert>

#include <chrono>
#include <mutex>
#include <nlohmann/json.hpp>

namespace grotto::graph {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

Hash128 node_key(const Graph& graph, const Node& node, const std::map<std::string, Hash128>& keys) {
  const NodeDecl& decl = graph.decl(node);
  Hasher h;
  if (node.is_bypassed && !decl.pass_through.empty()) {
    // A bypassed node's outputs are its pass-through inputs: its params do not matter.
    h.add("bypassed").add(decl.type_id);
    for (const auto& pass : decl.pass_through) {
      h.add(pass.input).add(pass.output);
      for (const auto& l : graph.links_into(node.id, pass.input))
        h.add(keys.at(l.from.node)).add(l.from.port);
    }
    return h.digest();
  }
  h.add(decl.type_id).add(static_cast<std::uint64_t>(decl.version));
  for (const auto& p : decl.params)
    h.add(p.name).add(param_to_json(p, node.params.at(p.name)).dump());
  for (const auto& in : decl.inputs) {
    h.add(in.name);
    for (const auto& l : graph.links_into(node.id, in.name))
      h.add(keys.at(l.from.node)).add(l.from.port);
  }
  return h.digest();
}

std::vector<PortSummary> summarize(const NodeDecl& decl, const CachedOutputs& outputs) {
  std::vector<PortSummary> out;
  for (std::size_t i = 0; i < decl.outputs.size(); ++i) {
    const Value& v = outputs.outputs[i];
    if (!v) continue;  // an optional output left empty (its input was not connected)
    PortSummary s{decl.outputs[i].name, decl.outputs[i].type, {}};
    if (v && v.type && v.type->summarize) s.counts = v.type->summarize(v.data.get());
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

const char* node_status_name(NodeStatus status) {
  switch (status) {
    case NodeStatus::kComputed:
      return "computed";
    case NodeStatus::kCached:
      return "cached";
    case NodeStatus::kFailed:
      return "failed";
    case NodeStatus::kUpstreamFailed:
      return "upstream_failed";
    case NodeStatus::kCancelled:
      return "cancelled";
    case NodeStatus::kNotNeeded:
      return "not_needed";
  }
  return "?";
}

bool EvalResult::ok() const {
  for (const auto& n : nodes)
    if (n.status != NodeStatus::kComputed && n.status != NodeStatus::kCached &&
        n.status != NodeStatus::kNotNeeded)
      return false;
  return true;
}

bool EvalResult::has_bad_input() const {
  for (const auto& n : nodes)
    if (n.status == NodeStatus::kFailed && n.error.is_bad_input) return true;
  return false;
}

const NodeReport* EvalResult::report(const std::string& id) const {
  for (const auto& n : nodes)
    if (n.id == id) return &n;
  return nullptr;
}

Value EvalResult::output(const std::string& node, const std::string& port,
                         const Graph& graph) const {
  auto it = outputs.find(node);
  const Node* n = graph.find_node(node);
  if (it == outputs.end() || !n) return {};
  const int index = graph.decl(*n).output_index(port);
  return index < 0 ? Value{} : it->second->outputs[static_cast<std::size_t>(index)];
}

std::map<std::string, Hash128> cache_keys(const Graph& graph) {
  std::map<std::string, Hash128> keys;
  for (const auto& id : graph.topological_order())
    keys[id] = node_key(graph, *graph.find_node(id), keys);
  return keys;
}

EvalResult evaluate(const Graph& graph, Cache& cache, const EvalOptions& options) {
  const auto start = Clock::now();
  const std::vector<std::string> order =
      options.targets.empty() ? graph.topological_order() : graph.upstream_closure(options.targets);
  const std::map<std::string, Hash128> keys = cache_keys(graph);

  std::map<std::string, std::size_t> index_of;
  for (std::size_t i = 0; i < order.size(); ++i) index_of[order[i]] = i;
  // twin[i]: the first node of the order with node i's key (i itself when none came before).
  std::vector<std::size_t> twin(order.size());
  std::map<Hash128, std::size_t> first_with_key;
  for (std::size_t i = 0; i < order.size(); ++i)
    twin[i] = first_with_key.emplace(keys.at(order[i]), i).first->second;
  EvalResult result;
  result.nodes.resize(order.size());
  std::vector<std::shared_ptr<const CachedOutputs>> produced(order.size());
  std::vector<tbb::collaborative_once_flag> once(order.size());
  std::mutex callback_mutex;
  for (std::size_t i = 0; i < order.size(); ++i) {
    result.nodes[i].id = order[i];
    result.nodes[i].type = graph.find_node(order[i])->type;
    result.nodes[i].key = keys.at(order[i]);
    result.nodes[i].status = NodeStatus::kNotNeeded;
  }

  // Demand-driven: a node whose output is cached never asks for its inputs, so a cached export
  // means nothing upstream is loaded or run. Each node runs once, its distinct inputs
  // concurrently. A thread that needs a node another thread is running joins in its parallel
  // work (collaborative_call_once) instead of blocking: with std::call_once, Scatter's wait for
  // the Boolean kept the second core out of the Boolean's parallel loops.
  std::function<void(std::size_t)> ensure;
  auto run_node = [&](std::size_t i) {
    const Node& node = *graph.find_node(order[i]);
    const NodeDecl& decl = graph.decl(node);
    NodeReport& report = result.nodes[i];
    auto finish = [&] {
      if (options.on_node_done) {
        std::lock_guard lock(callback_mutex);
        options.on_node_done(report);
      }
    };
    if (options.cancel && options.cancel->load()) {
      report.status = NodeStatus::kCancelled;
      report.error = node_error(node.id, "evaluation cancelled");
      return finish();
    }
    if (twin[i] != i) {
      // Same content as an earlier node (e.g. two instances of one subgraph): its work is shared.
      ensure(twin[i]);
      const NodeReport& first = result.nodes[twin[i]];
      report.warnings = first.warnings;
      report.outputs = first.outputs;
      report.is_bypassed = first.is_bypassed;
      if (produced[twin[i]]) {
        produced[i] = produced[twin[i]];
        report.status = NodeStatus::kCached;
      } else {
        report.status = first.status;
        report.error = first.error;
        report.error.node = node.id;
      }
      return finish();
    }
    if (auto cached = cache.find(report.key)) {
      produced[i] = cached;
      report.status = NodeStatus::kCached;
      report.outputs = summarize(decl, *cached);
      report.warnings = cached->warnings;
      return finish();
    }

    const bool is_bypassed = node.is_bypassed && !decl.pass_through.empty();
    auto is_passed = [&](const std::string& input) {
      for (const auto& pass : decl.pass_through)
        if (pass.input == input) return true;
      return false;
    };
    std::vector<std::size_t> sources;
    for (const auto& l : graph.links())
      if (l.to.node == node.id && (!is_bypassed || is_passed(l.to.port)))
        sources.push_back(index_of.at(l.from.node));
    std::sort(sources.begin(), sources.end());
    sources.erase(std::unique(sources.begin(), sources.end()), sources.end());
    if (options.is_parallel && sources.size() > 1) {
      // Isolation keeps this thread from picking up unrelated tasks while it waits, which could
      // re-enter a call_once it already holds.
      tbb::this_task_arena::isolate([&] {
        tbb::task_group group;
        for (std::size_t src : sources) group.run([&ensure, src] { ensure(src); });
        group.wait();
      });
    } else {
      for (std::size_t src : sources) ensure(src);
    }

    // Gather inputs; any failed or missing upstream stops this node.
    std::vector<std::vector<Value>> inputs(decl.inputs.size());
    for (std::size_t p = 0; p < decl.inputs.size(); ++p) {
      if (is_bypassed && !is_passed(decl.inputs[p].name)) continue;
      for (const auto& l : graph.links_into(node.id, decl.inputs[p].name)) {
        const std::size_t src = index_of.at(l.from.node);
        if (!produced[src]) {
          report.status = result.nodes[src].status == NodeStatus::kCancelled
                              ? NodeStatus::kCancelled
                              : NodeStatus::kUpstreamFailed;
          report.error = port_error(node.id, decl.inputs[p].name,
                                    "not evaluated because \"" + l.from.node + "\" failed");
          report.error.is_bad_input = result.nodes[src].error.is_bad_input;
          return finish();
        }
        const Node& src_node = *graph.find_node(l.from.node);
        const int out = graph.decl(src_node).output_index(l.from.port);
        Value v = produced[src]->outputs[static_cast<std::size_t>(out)];
        if (!v) {
          report.status = NodeStatus::kFailed;
          report.error =
              port_error(node.id, decl.inputs[p].name,
                         l.from.to_string() + " produced nothing (is its own input connected?)");
          report.error.is_bad_input = true;
          return finish();
        }
        inputs[p].push_back(std::move(v));
      }
      if (decl.inputs[p].is_required && inputs[p].empty()) {
        report.status = NodeStatus::kFailed;
        report.error =
            port_error(node.id, decl.inputs[p].name,
                       "required input is not connected (expects " + decl.inputs[p].type + ")");
        return finish();
      }
    }
    if (is_bypassed) {
      auto outputs = std::make_shared<CachedOutputs>();
      outputs->outputs.resize(decl.outputs.size());
      for (const auto& pass : decl.pass_through) {
        std::size_t in = 0;
        while (decl.inputs[in].name != pass.input) ++in;  // declared: checked at registration
        if (inputs[in].empty()) {
          if (&pass != &decl.pass_through.front()) continue;
          report.status = NodeStatus::kFailed;
          report.error = port_error(node.id, pass.input,
                                    "the node is bypassed, so it passes this input on, but "
                                    "nothing is connected to it");
          return finish();
        }
        outputs->outputs[static_cast<std::size_t>(decl.output_index(pass.output))] =
            inputs[in].front();
      }
      report.is_bypassed = true;
      report.outputs = summarize(decl, *outputs);
      report.status = NodeStatus::kComputed;
      produced[i] = std::move(outputs);
      return finish();
    }
    if (node.composite) {
      report.status = NodeStatus::kFailed;
      report.error =
          node_error(node.id, "internal error: a " + node.type +
                                  " node reached the evaluator (flatten the graph first)");
      return finish();
    }
    const ParamSet params(decl.params, node.params);
    if (decl.validate) {
      if (auto issue = decl.validate(params)) {
        report.status = NodeStatus::kFailed;
        report.error = param_error(node.id, issue->param, issue->message);
        return finish();
      }
    }
    if (options.on_node_start) {
      std::lock_guard lock(callback_mutex);
      options.on_node_start(node.id, node.type);
    }
    ExecContext ctx(node.id, decl, params, std::move(inputs), options.cancel);
    const Registry& registry = graph.registry();
    ctx.resolve_type = [&registry](std::string_view name) { return registry.find_port_type(name); };
    ctx.base_dir = graph.file_context().dir;
    if (options.on_progress)
      ctx.on_progress = [&options, &callback_mutex, &id = node.id](double fraction) {
        std::lock_guard lock(callback_mutex);
        options.on_progress(id, fraction);
      };
    const auto t0 = Clock::now();
    try {
      decl.execute(ctx);
    } catch (const std::bad_alloc&) {
      ctx.fail("ran out of memory; lower the resolution or subdivisions");
    } catch (const std::exception& e) {
      ctx.fail(std::string("internal error: ") + e.what());
    }
    report.ms = ms_since(t0);
    if (const auto& f = ctx.failure()) {
      report.status = ctx.is_cancelled() ? NodeStatus::kCancelled : NodeStatus::kFailed;
      report.error = Error{node.id, f->port, f->param, f->message, f->is_bad_input};
      return finish();
    }
    auto outputs = std::make_shared<CachedOutputs>();
    outputs->outputs = std::move(ctx.outputs());
    outputs->warnings = ctx.warnings();
    report.warnings = outputs->warnings;
    for (const auto& v : outputs->outputs)
      if (v && v.type && v.type->byte_size) outputs->byte_size += v.type->byte_size(v.data.get());
    report.outputs = summarize(decl, *outputs);
    report.status = NodeStatus::kComputed;
    cache.insert(report.key, outputs);
    produced[i] = std::move(outputs);
    finish();
  };

  // The nodes each node reads from (its sources, and the node it shares its work with), and
  // how many readers of each have yet to finish (is_releasing_read_outputs).
  std::vector<std::vector<std::size_t>> read_from(order.size());
  std::vector<std::atomic<std::size_t>> unread(order.size());
  std::vector<bool> is_target(order.size(), false);
  if (options.is_releasing_read_outputs) {
    for (const auto& l : graph.links())
      if (index_of.count(l.from.node) && index_of.count(l.to.node))
        read_from[index_of.at(l.to.node)].push_back(index_of.at(l.from.node));
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (twin[i] != i) read_from[i].push_back(twin[i]);
      std::sort(read_from[i].begin(), read_from[i].end());
      read_from[i].erase(std::unique(read_from[i].begin(), read_from[i].end()), read_from[i].end());
      for (std::size_t from : read_from[i]) unread[from].fetch_add(1, std::memory_order_relaxed);
    }
    for (const auto& t : options.targets)
      if (auto it = index_of.find(t); it != index_of.end()) is_target[it->second] = true;
  }
  auto release_read = [&](std::size_t i) {
    for (std::size_t from : read_from[i]) {
      if (unread[from].fetch_sub(1, std::memory_order_acq_rel) != 1 || is_target[from]) continue;
      produced[from].reset();  // its last reader is done: nothing reads it again
      cache.forget(result.nodes[from].key);
    }
  };
  ensure = [&](std::size_t i) {
    tbb::collaborative_call_once(once[i], [&] {
      run_node(i);
      release_read(i);
    });
  };
  // Sinks of the evaluated set (nodes nothing in it consumes) and every target drive the
  // evaluation: a target that feeds another target must produce its output even when the one
  // it feeds is a cache hit (the editor shows Noise's mesh, which also feeds Scatter).
  std::vector<bool> is_consumed(order.size(), false);
  for (const auto& l : graph.links())
    if (index_of.count(l.from.node) && index_of.count(l.to.node))
      is_consumed[index_of.at(l.from.node)] = true;
  for (const auto& t : options.targets)
    if (auto it = index_of.find(t); it != index_of.end()) is_consumed[it->second] = false;
  std::vector<std::size_t> sinks;
  for (std::size_t i = 0; i < order.size(); ++i)
    if (!is_consumed[i]) sinks.push_back(i);
  if (options.is_parallel && sinks.size() > 1) {
    tbb::this_task_arena::isolate([&] {
      tbb::task_group group;
      for (std::size_t i : sinks) group.run([&ensure, i] { ensure(i); });
      group.wait();
    });
  } else {
    for (std::size_t i : sinks) ensure(i);
  }
  for (std::size_t i = 0; i < order.size(); ++i)
    if (produced[i]) result.outputs[order[i]] = produced[i];
  result.total_ms = ms_since(start);
  return result;
}

}  // namespace grotto::graph
