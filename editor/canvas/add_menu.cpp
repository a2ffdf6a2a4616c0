#include "editor/canvas/add_menu.hpp"

#include <algorithm>
#include <cctype>

#include "editor/canvas/frames.hpp"
#include "editor/model/commands.hpp"
#include "editor/model/wiring.hpp"

namespace grotto::editor {
namespace {

constexpr const char* kFrameEntry = "#frame";  // the search's "Comment frame" entry

}  // namespace

void request_add_menu(CanvasState& s, ImVec2 at, graph::Endpoint from) {
  s.is_add_menu_requested = true;
  s.add_menu_canvas_pos = at;
  s.add_menu_from = std::move(from);
}

void add_node_menu(Document& doc, CanvasState& s) {
  if (s.is_add_menu_requested) {
    ImGui::OpenPopup("add_node");
    s.search[0] = '\0';
    s.is_add_menu_requested = false;
  }
  if (!ImGui::BeginPopup("add_node")) {
    s.add_menu_from = {};
    return;
  }
  // The search field swallows Escape (it only reverts the text): close the popup ourselves.
  if (ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false)) {
    s.add_menu_from = {};
    ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
    return;
  }
  const graph::Endpoint from = s.add_menu_from;
  const graph::Node* from_node = from.node.empty() ? nullptr : doc.shown().find_node(from.node);
  const auto* from_port = from_node ? doc.shown().decl(*from_node).find_output(from.port) : nullptr;
  std::vector<std::string> takers;
  if (from_port) {
    takers = types_taking(doc.registry(), from_port->type);
    ImGui::TextDisabled("connect %s (%s) to", from.to_string().c_str(), from_port->type.c_str());
  }
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  const bool is_enter = ImGui::InputTextWithHint(
      "##search", "search nodes", s.search, sizeof s.search, ImGuiInputTextFlags_EnterReturnsTrue);
  std::string needle = s.search;
  std::transform(needle.begin(), needle.end(), needle.begin(), ::tolower);
  std::string chosen;
  for (const auto* d : doc.registry().nodes()) {
    if (d->is_composite) continue;  // made from a selection (Ctrl+G) or a file, not empty
    if (from_port && std::find(takers.begin(), takers.end(), d->type_id) == takers.end()) continue;
    std::string hay = d->type_id + " " + d->category + " " + d->doc;
    std::transform(hay.begin(), hay.end(), hay.begin(), ::tolower);
    if (!needle.empty() && hay.find(needle) == std::string::npos) continue;
    if (is_enter && chosen.empty()) chosen = d->type_id;
    const std::string label = d->type_id + "  [" + d->category + "]";
    if (ImGui::Selectable(label.c_str())) chosen = d->type_id;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", d->doc.c_str());
  }
  // Last, so Enter on an empty search still takes the first node type.
  if (!from_port && doc.scope().empty() &&
      (needle.empty() || std::string("comment frame").find(needle) != std::string::npos)) {
    if (is_enter && chosen.empty()) chosen = kFrameEntry;
    if (ImGui::Selectable("Comment frame  [Layout]")) chosen = kFrameEntry;
  }
  if (chosen == kFrameEntry) {
    doc.selection().clear();
    frame_selection(doc, s, s.add_menu_canvas_pos);
    ImGui::CloseCurrentPopup();
  } else if (!chosen.empty()) {
    const ImVec2 at = s.add_menu_canvas_pos;
    // Dropped from a link: the new node's first input row sits at the drop point.
    auto id = from_port ? add_node_connected(doc, chosen, at.x,
                                             at.y - kTitleHeight - 0.5f * kRowHeight, from)
                        : add_node(doc, chosen, at.x, at.y);
    if (id) {
      doc.selection() = {id.value()};
      s.active_node = id.value();
    } else {
      s.message = id.error().to_string();
    }
    s.add_menu_from = {};
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

}  // namespace grotto::editor
