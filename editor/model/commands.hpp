// The edits the editor makes, each one undo step on a Document, and the clipboard format.
// They go through Graph's checks; a refused edit returns the graph's message and changes nothing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "editor/model/document.hpp"

namespace grotto::editor {

// An id not used in `graph`: `base` itself, else base_2, base_3, ... `base` is reduced to the
// allowed characters; an empty base becomes "node".
std::string unique_node_id(const graph::Graph& graph, const std::string& base);

// The snake_case form of a type id ("ExportGltf" -> "export_gltf"), the base for new node ids.
std::string id_base_for_type(const std::string& type_id);

// Adds a node of `type` at canvas position (x, y) with default params; returns its new id.
graph::Expected<std::string> add_node(Document& doc, const std::string& type, double x, double y);
// Removes the nodes and their links (one undo step). Unknown ids are ignored.
graph::Status remove_nodes(Document& doc, const std::vector<std::string>& ids);
graph::Status connect(Document& doc, const graph::Link& link);
graph::Status disconnect(Document& doc, const graph::Link& link);
// Sets one param. Pass a coalesce key (e.g. from coalesce_key_for) while a slider is dragged.
graph::Status set_param(Document& doc, const std::string& node, const std::string& param,
                        graph::ParamValue value, const std::string& coalesce_key = "");
// Resets a param to its declared default.
graph::Status reset_param(Document& doc, const std::string& node, const std::string& param);
// Moves nodes by (dx, dy) canvas units. A view-only change: cache keys do not change.
graph::Status move_nodes(Document& doc, const std::vector<std::string>& ids, double dx, double dy,
                         const std::string& coalesce_key = "");
// "set:node.param" / "move": one undo step per continuous gesture.
std::string coalesce_key_for(const std::string& node, const std::string& param);

// `table` with a new row after `row`, for the inspector's `+`. With a Vec3 position column
// (`position_column` >= 0) the new point lies halfway to the next one, or after the last one a
// segment's length further along the last segment (100 cm along +X for a single point), so it
// never coincides with a neighbour; an optional tangent column (`tangent_column` >= 0) is left
// derived. Other cells are copied from `row`. `row` must be a valid row index.
graph::Table insert_row_after(const graph::Table& table, std::size_t row, int position_column,
                              int tangent_column);

// Clipboard: the selected nodes and the links between them, as a graph file (JSON text), so
// it can be pasted into another editor, or saved as a file and loaded by `grotto`.
std::string copy_nodes(const graph::Graph& graph, const std::vector<std::string>& ids);
// Adds the nodes of a clipboard graph file, renamed where their ids are taken, offset by
// (dx, dy), with their internal links; one undo step. Returns the new ids (in file order).
// Text that is not a valid graph file returns the loader's message and changes nothing.
graph::Expected<std::vector<std::string>> paste_nodes(Document& doc, const std::string& text,
                                                      double dx, double dy);
// paste_nodes placing the pasted group's top-left node corner (its smallest x and y) at canvas
// position (x, y): Ctrl+V pastes at the cursor.
graph::Expected<std::vector<std::string>> paste_nodes_at(Document& doc, const std::string& text,
                                                         double x, double y);
// copy + paste of the selection, offset; selects the copies.
graph::Status duplicate_selection(Document& doc, double dx, double dy);

// Renames node `id` to `new_id`, keeping its params, position and links (one undo step). The
// graph's checks apply: a malformed or taken id is refused with its message. The selection
// follows the rename.
graph::Status rename_node(Document& doc, const std::string& id, const std::string& new_id);

// Comment frames (editor/model/layout.hpp), at the top level; each is one undo step (a drag or
// resize coalesced by `coalesce_key`). A bad index or a title past kMaxFrameTitle is refused.
// Adds `frame` on top of the others; returns its index.
graph::Expected<std::size_t> add_frame(Document& doc, Frame frame);
// Moves frame `index` and the nodes `ids` (those inside it) by (dx, dy) canvas units.
graph::Status move_frame(Document& doc, std::size_t index, const std::vector<std::string>& ids,
                         double dx, double dy, const std::string& coalesce_key = "");
// Sets its size, at least kMinFrameSize each way.
graph::Status resize_frame(Document& doc, std::size_t index, double w, double h,
                           const std::string& coalesce_key = "");
// Renames and recolours it (0xRRGGBB).
graph::Status edit_frame(Document& doc, std::size_t index, const std::string& title,
                         std::uint32_t rgb);
graph::Status remove_frame(Document& doc, std::size_t index);

}  // namespace grotto::editor
