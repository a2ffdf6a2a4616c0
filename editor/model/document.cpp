#include "editor/model/document.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "graph/compose.hpp"
#include "graph/serialize.hpp"

namespace grotto::editor {

const graph::Graph* graph_at(const graph::Graph& top, const GroupPath& path) {
  const graph::Graph* g = &top;
  for (const auto& id : path) {
    const graph::Node* n = g->find_node(id);
    if (!n || !n->composite || n->type != graph::kGroupType) return nullptr;
    g = n->composite->body.get();
  }
  return g;
}

graph::Status edit_at(graph::Graph& top, const GroupPath& path, const EditFn& edit) {
  if (path.empty()) return edit(top);
  const graph::Node* n = top.find_node(path.front());
  if (!n || !n->composite || n->type != graph::kGroupType)
    return graph::node_error(path.front(), "is not a group (any more); go back up");
  graph::Graph body = *n->composite->body;
  if (auto s = edit_at(body, GroupPath(path.begin() + 1, path.end()), edit); !s) return s;
  auto composite = graph::make_composite(std::make_shared<const graph::Graph>(std::move(body)),
                                         graph::kGroupType, "");
  return top.replace_composite(path.front(), std::move(composite));
}

Document::Document(const graph::Registry& registry)
    : registry_(&registry), graph_(std::make_shared<const graph::Graph>(registry)) {}

void Document::set_graph(std::shared_ptr<const graph::Graph> g, std::uint64_t state_id) {
  graph_ = std::move(g);
  state_id_ = state_id;
  ++revision_;
  bool is_scope_cut = false;
  while (!graph_at(*graph_, scope_)) {
    scope_.pop_back();
    is_scope_cut = true;
  }
  if (is_scope_cut) selection_.clear();  // its ids were those of the group that went
  prune_selection();
}

void Document::prune_selection() {
  const graph::Graph& g = shown();
  for (auto it = selection_.begin(); it != selection_.end();)
    it = g.find_node(*it) ? std::next(it) : selection_.erase(it);
}

bool Document::set_scope(GroupPath scope) {
  if (!graph_at(*graph_, scope)) return false;
  if (scope != scope_) selection_.clear();
  scope_ = std::move(scope);
  return true;
}

graph::Status Document::apply(const std::string& label, const EditFn& edit,
                              const std::string& coalesce_key) {
  if (scope_.empty()) return apply_top(label, edit, coalesce_key);
  const GroupPath scope = scope_;
  return apply_top(
      label, [&](graph::Graph& top) { return edit_at(top, scope, edit); }, coalesce_key);
}

void Document::push_undo(const std::string& label, const std::string& coalesce_key) {
  const bool is_joining = !coalesce_key.empty() && is_coalescing_open_ && !undo_.empty() &&
                          undo_.back().coalesce_key == coalesce_key && redo_.empty();
  if (!is_joining) {
    undo_.push_back({graph_, layout_, state_id_, label, coalesce_key});
    if (undo_.size() > kMaxUndo) undo_.erase(undo_.begin());
  }
  redo_.clear();
  is_coalescing_open_ = !coalesce_key.empty();
}

graph::Status Document::apply_top(const std::string& label, const EditFn& edit,
                                  const std::string& coalesce_key, const LayoutFn& layout_edit) {
  auto copy = std::make_shared<graph::Graph>(*graph_);
  if (auto s = edit(*copy); !s) return s;
  Layout layout = layout_;
  if (layout_edit)
    if (auto s = layout_edit(layout); !s) return s;
  push_undo(label, coalesce_key);
  layout_ = std::move(layout);
  prune_layout(layout_, *copy);
  set_graph(std::move(copy), next_state_id_++);
  return graph::ok_status();
}

graph::Status Document::apply_layout(const std::string& label, const LayoutFn& edit,
                                     const std::string& coalesce_key) {
  Layout copy = layout_;
  if (auto s = edit(copy); !s) return s;
  push_undo(label, coalesce_key);
  layout_ = std::move(copy);
  set_graph(graph_, next_state_id_++);
  return graph::ok_status();
}

std::string Document::file_text() const { return graph::save_graph(*graph_, layout_json(layout_)); }

const std::string& Document::undo_label() const {
  static const std::string kNone;
  return undo_.empty() ? kNone : undo_.back().label;
}

const std::string& Document::redo_label() const {
  static const std::string kNone;
  return redo_.empty() ? kNone : redo_.back().label;
}

bool Document::undo() {
  if (undo_.empty()) return false;
  Step step = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back({graph_, layout_, state_id_, step.label, ""});
  is_coalescing_open_ = false;
  layout_ = std::move(step.layout);
  set_graph(std::move(step.graph), step.state_id);
  return true;
}

bool Document::redo() {
  if (redo_.empty()) return false;
  Step step = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back({graph_, layout_, state_id_, step.label, ""});
  is_coalescing_open_ = false;
  layout_ = std::move(step.layout);
  set_graph(std::move(step.graph), step.state_id);
  return true;
}

void Document::reset() {
  undo_.clear();
  redo_.clear();
  selection_.clear();
  scope_.clear();
  path_.clear();
  layout_ = {};
  is_coalescing_open_ = false;
  const auto id = next_state_id_++;
  set_graph(std::make_shared<const graph::Graph>(*registry_), id);
  saved_state_id_ = id;
}

graph::Status Document::load(graph::Expected<graph::Graph> loaded, std::string_view text,
                             const std::string& path) {
  if (!loaded) return loaded.error();
  auto view = graph::load_view(text);
  if (!view) return view.error();
  auto layout = parse_layout(view.value());
  if (!layout) return layout.error();
  prune_layout(layout.value(), loaded.value());  // dots of links a hand merge removed
  undo_.clear();
  redo_.clear();
  selection_.clear();
  scope_.clear();
  path_ = path;
  is_coalescing_open_ = false;
  layout_ = std::move(layout).value();
  set_graph(std::make_shared<const graph::Graph>(std::move(loaded).value()), next_state_id_++);
  return graph::ok_status();
}

graph::Status Document::open(const std::string& path) {
  auto loaded = graph::load_graph_file(path, *registry_, {"", asset_roots_});
  if (!loaded) return loaded.error();
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();  // read once more for its "view": the loader keeps no layout
  if (auto s = load(std::move(loaded), text.str(), path); !s) return s;
  saved_state_id_ = state_id_;
  return graph::ok_status();
}

graph::Status Document::restore(const std::string& json_text, const std::string& path) {
  // Subgraph and LoadMesh paths start from the document's folder, as when it is opened.
  const std::string dir = std::filesystem::path(path).parent_path().string();
  if (auto s = load(graph::load_graph(json_text, *registry_, {dir, asset_roots_}), json_text, path);
      !s)
    return s;
  saved_state_id_ = 0;  // a recovered graph is unsaved work
  return graph::ok_status();
}

graph::Status Document::save() {
  if (path_.empty()) return graph::Error{"", "", "", "the graph has no file yet; use Save As"};
  return save_as(path_);
}

graph::Status Document::save_as(const std::string& path) {
  if (auto s = graph::write_file_atomic(path, file_text()); !s) return s;
  path_ = path;
  saved_state_id_ = state_id_;
  return graph::ok_status();
}

}  // namespace grotto::editor
