// The editing model: the graph being edited, its file, and undo/redo. Every edit runs on a copy
// of the graph through Graph's own checks (the same as the loader's); it becomes the document's
// graph only when every step succeeded, so a failed edit changes nothing. No ImGui, no GL.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "editor/model/layout.hpp"
#include "graph/graph.hpp"

namespace grotto::editor {

// Which nodes are selected. View state: never saved, never part of a cache key.
using Selection = std::set<std::string>;

using EditFn = std::function<graph::Status(graph::Graph&)>;
using LayoutFn = std::function<graph::Status(Layout&)>;

// Where the canvas is: the ids of the groups entered from the top level, outermost first
// (empty = the top level). View state, like the selection; the breadcrumb shows it.
using GroupPath = std::vector<std::string>;

// The graph shown at `path` (`top` itself for an empty path), or null when the path no longer
// leads to a Group node (e.g. after an undo removed it).
const graph::Graph* graph_at(const graph::Graph& top, const GroupPath& path);

// Runs `edit` on the graph at `path` inside `top`, then puts the edited graph back into each
// enclosing group (their interfaces are re-read, so ports and params follow).
graph::Status edit_at(graph::Graph& top, const GroupPath& path, const EditFn& edit);

class Document {
 public:
  explicit Document(const graph::Registry& registry);

  // The whole document (what is saved and evaluated).
  const graph::Graph& graph() const { return *graph_; }
  // The graph the canvas shows: the group at scope(), or the whole graph at the top level.
  const graph::Graph& shown() const { return *graph_at(*graph_, scope_); }
  // The groups entered, outermost first. An edit, undo or redo that removes one of them leaves
  // the scope at the deepest group still there.
  const GroupPath& scope() const { return scope_; }
  // Enters (or leaves) groups; the selection is cleared. Returns false and changes nothing when
  // `scope` does not lead to a Group node.
  bool set_scope(GroupPath scope);
  // Shared read-only snapshot of the current graph (for the evaluation worker). Cheap.
  std::shared_ptr<const graph::Graph> snapshot() const { return graph_; }
  const graph::Registry& registry() const { return *registry_; }

  // Runs `edit` on a copy of the shown graph (the group at scope(), put back into its enclosing
  // groups, or the whole graph at the top level). On success the copy becomes the graph and one
  // undo step named `label`; on failure nothing changes and the error is returned. When
  // `coalesce_key` is non-empty and equals the key of the step on top of the undo stack (and
  // end_coalescing() was not called since), the edit joins that step: a whole slider drag undoes in
  // one go.
  graph::Status apply(const std::string& label, const EditFn& edit,
                      const std::string& coalesce_key = "");
  // apply() on the whole graph, whatever the scope (for edits that name their own GroupPath,
  // and for the viewport's control points, which belong to top-level nodes).
  // `layout_edit`, when given, edits the layout in the same step (a frame moving its nodes).
  graph::Status apply_top(const std::string& label, const EditFn& edit,
                          const std::string& coalesce_key = "", const LayoutFn& layout_edit = {});
  // The reroute dots and comment frames (view state, saved in the file's "view"). A graph edit
  // that removes a link also removes its dots, in the same undo step.
  const Layout& layout() const { return layout_; }
  // Runs `edit` on a copy of the layout; on success it becomes one undo step named `label`
  // (coalescing as apply() does). The graph does not change, so no cache key does either.
  graph::Status apply_layout(const std::string& label, const LayoutFn& edit,
                             const std::string& coalesce_key = "");
  // The graph file's text, with the layout: what save() writes and recovery keeps.
  std::string file_text() const;

  // A continuous gesture ended (mouse released): the next edit starts a new undo step.
  void end_coalescing() { is_coalescing_open_ = false; }

  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  const std::string& undo_label() const;  // "" when nothing to undo
  const std::string& redo_label() const;
  bool undo();
  bool redo();
  std::size_t undo_count() const { return undo_.size(); }

  // Increases on every change of the graph (edit, undo, redo, open, new).
  std::uint64_t revision() const { return revision_; }
  // The graph differs from what was last opened or saved (undoing back to it makes it clean).
  bool is_dirty() const { return state_id_ != saved_state_id_; }

  const std::string& path() const { return path_; }  // "" for an untitled document
  // Replaces the document with an empty, untitled, clean graph; clears undo history.
  void reset();
  // Loads a graph file. On failure returns the loader's message (it names the node, port or
  // param, or the field of "view") and leaves the document, its history and its selection
  // untouched.
  graph::Status open(const std::string& path);
  // Replaces the document with a graph parsed from `json_text` (e.g. a recovery file), keeping
  // `path` as the document's file and marking it dirty. On failure nothing changes.
  graph::Status restore(const std::string& json_text, const std::string& path);
  // Writes the graph atomically (temp file + rename) to path() / `path`; marks it clean.
  graph::Status save();
  graph::Status save_as(const std::string& path);

  // Folders outside the document's own that its Subgraph and LoadMesh paths may reach (the
  // editor's `--asset-root`, like grotto's); used by the next open() or restore().
  void set_asset_roots(std::vector<std::string> roots) { asset_roots_ = std::move(roots); }
  const std::vector<std::string>& asset_roots() const { return asset_roots_; }

  Selection& selection() { return selection_; }
  const Selection& selection() const { return selection_; }

  // Maximum undo steps kept; older ones are dropped.
  static constexpr std::size_t kMaxUndo = 256;

 private:
  struct Step {
    std::shared_ptr<const graph::Graph> graph;  // the graph before (undo) or after (redo)
    Layout layout;  // and the layout with it
    std::uint64_t state_id = 0;
    std::string label, coalesce_key;
  };
  void set_graph(std::shared_ptr<const graph::Graph> g, std::uint64_t state_id);
  // Pushes the current state as an undo step (or joins the open one) before a change.
  void push_undo(const std::string& label, const std::string& coalesce_key);
  // Replaces the document with a loaded graph and its file's text (for its view).
  graph::Status load(graph::Expected<graph::Graph> loaded, std::string_view text,
                     const std::string& path);
  void prune_selection();

  const graph::Registry* registry_;
  std::shared_ptr<const graph::Graph> graph_;
  Layout layout_;
  std::vector<Step> undo_, redo_;
  bool is_coalescing_open_ = false;
  std::uint64_t revision_ = 0;
  std::uint64_t state_id_ = 0, saved_state_id_ = 0, next_state_id_ = 1;
  std::string path_;
  std::vector<std::string> asset_roots_;
  GroupPath scope_;
  Selection selection_;
};

}  // namespace grotto::editor
