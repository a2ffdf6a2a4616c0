#include "editor/test_hook.hpp"

#include <imgui.h>

#include <cstdio>

#include "editor/viewport/scene.hpp"

namespace grotto::editor {
namespace {

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string test_hook_state(const TestHookView& v) {
  const Scene& sc = v.viewport.scene();
  std::string j = "{";
  j += "\"frame\": " + std::to_string(ImGui::GetFrameCount());
  j += ", \"revision\": " + std::to_string(v.doc.revision());
  j += ", \"is_dirty\": " + std::string(v.doc.is_dirty() ? "true" : "false");
  j += ", \"path\": " + json_string(v.doc.path());
  j += ", \"node_count\": " + std::to_string(v.doc.graph().nodes().size());
  j += ", \"scope\": [";
  for (std::size_t i = 0; i < v.doc.scope().size(); ++i)
    j += (i ? ", " : "") + json_string(v.doc.scope()[i]);
  j += "]";
  j += ", \"exposed\": [";  // the exposed params of the graph shown
  const auto& exposed = v.doc.shown().interface().params;
  for (std::size_t i = 0; i < exposed.size(); ++i)
    j += (i ? ", " : "") + json_string(exposed[i].decl.name);
  j += "]";
  j += ", \"bypassed\": [";  // the bypassed nodes of the graph shown
  bool is_first_bypassed = true;
  for (const auto& [id, n] : v.doc.shown().nodes())
    if (n.is_bypassed) {
      j += (is_first_bypassed ? "" : ", ") + json_string(id);
      is_first_bypassed = false;
    }
  j += "]";
  j += ", \"undo_count\": " + std::to_string(v.doc.undo_count());
  j += ", \"is_busy\": " + std::string(v.is_busy ? "true" : "false");
  j += ", \"shown_revision\": " + std::to_string(v.viewport.picture_revision());
  // The picture on screen is the coarse one drawn while the camera moves over a big scene.
  j += ", \"is_picture_coarse\": " + std::string(v.viewport.is_picture_coarse() ? "true" : "false");
  j += ", \"triangles\": " + std::to_string(sc.triangle_count);
  j += ", \"instances\": " + std::to_string(sc.instance_count);
  j += ", \"curves\": " + std::to_string(sc.curves.size());  // guide curves and Curve outputs
  j += ", \"is_stale\": " + std::string(v.viewport.is_stale() ? "true" : "false");
  j += ", \"nav\": {\"is_shown\": " +
       std::string(v.viewport.state().is_nav_shown ? "true" : "false") +
       ", \"has_result\": " + (v.viewport.nav().has_result ? "true" : "false") +
       ", \"is_passable\": " + (v.viewport.nav().is_passable ? "true" : "false") +
       ", \"is_blocked\": " + (v.viewport.nav().is_blocked ? "true" : "false") +
       ", \"edges\": " + std::to_string(v.viewport.nav().edges.size() / 2) +
       ", \"summary\": " + json_string(v.viewport.nav().summary) + "}";
  j += ", \"modal\": " + json_string(v.open_modal);
  j += ", \"is_typing\": " + std::string(ImGui::GetIO().WantTextInput ? "true" : "false");
  j += ", \"status\": " + json_string(v.canvas.message.empty() ? v.status : v.canvas.message);
  j += ", \"active_node\": " + json_string(v.canvas.active_node);
  j += ", \"display_node\": " + json_string(v.canvas.display_node);
  j += ", \"zoom\": " + std::to_string(v.canvas.zoom);
  j += ", \"selection\": [";
  bool is_first = true;
  for (const auto& id : v.doc.selection()) {
    j += (is_first ? "" : ", ") + json_string(id);
    is_first = false;
  }
  auto rects = [&](const char* key, const std::map<std::string, std::array<float, 4>>& m) {
    j += std::string(", \"") + key + "\": {";
    bool is_first_rect = true;
    for (const auto& [name, r] : m) {
      char buf[128];
      std::snprintf(buf, sizeof buf, "[%.0f, %.0f, %.0f, %.0f]", r[0], r[1], r[2], r[3]);
      j += (is_first_rect ? "" : ", ") + json_string(name) + ": " + buf;
      is_first_rect = false;
    }
    j += "}";
  };
  j += "]";
  std::map<std::string, std::array<float, 4>> nodes;  // those the canvas shows
  for (const auto& [id, n] : v.doc.shown().nodes()) {
    ImVec2 a, b;
    node_rect(v.canvas, v.doc.shown(), id, a, b);
    nodes[id] = {a.x, a.y, b.x, b.y};
  }
  rects("nodes", nodes);
  rects("params", v.canvas.param_rects);
  j += ", \"values\": {";  // the active node's params, as grotto nodes writes them
  if (const auto* n = v.doc.shown().find_node(v.canvas.active_node)) {
    bool is_first_value = true;
    for (const auto& p : v.doc.shown().decl(*n).params)
      if (const auto it = n->params.find(p.name); it != n->params.end()) {
        j += (is_first_value ? "" : ", ") + json_string(p.name) + ": " +
             json_string(graph::param_to_text(p, it->second));
        is_first_value = false;
      }
  }
  j += "}";
  auto items = v.item_rects;
  for (const auto& [key, r] : v.viewport.state().toggle_rects) items[key] = r;
  for (const auto& [key, r] : v.canvas.item_rects) items[key] = r;
  rects("items", items);
  j += ", \"spreadsheet\": ";
  if (const OutputStats* st = v.spreadsheet) {
    j += "{\"vertices\": " + std::to_string(st->vertex_count) +
         ", \"triangles\": " + std::to_string(st->triangle_count) +
         ", \"instances\": " + std::to_string(st->instance_count) +
         ", \"instance_rows\": " + std::to_string(st->instances.size()) + ", \"attributes\": [";
    for (std::size_t i = 0; i < st->attributes.size(); ++i)
      j += (i ? ", " : "") + json_string(st->attributes[i].name);
    j += "]}";
  } else {
    j += "null";
  }
  char frames[160];
  std::snprintf(frames, sizeof frames,
                ", \"frames\": {\"is_partial\": %s, \"partial\": %ld, \"redrawn_fraction\": %.4f}",
                v.frames.is_partial ? "true" : "false", v.frames.partial_frames,
                v.frames.redrawn_fraction);
  j += frames;
  return j + "}\n";
}

}  // namespace grotto::editor
