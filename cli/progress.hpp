// Per-node progress on stderr while a graph evaluates (issue 6): the node and its type, the time
// it has run, and a bar for nodes that report progress (Boolean, Render). Shown only when stderr
// is a terminal and --quiet is not given, so logs, pipes and --stats JSON stay clean.
#pragma once

#include <memory>

#include "graph/evaluator.hpp"

namespace grotto::cli {

class Progress {
 public:
  // Draws nothing unless `is_enabled`; see should_show().
  explicit Progress(bool is_enabled);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // True when stderr is a terminal and the user did not ask for quiet.
  static bool should_show(bool is_quiet);

  // Installs the evaluator callbacks (on_node_start, on_node_done, on_progress), keeping any
  // on_node_done already set. The Progress must outlive the evaluation.
  void attach(graph::EvalOptions& options);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace grotto::cli
