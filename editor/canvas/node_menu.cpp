#include "editor/canvas/node_menu.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <cmath>

#include "editor/canvas/grouping.hpp"
#include "editor/model/commands.hpp"
#include "editor/model/grouping.hpp"
#include "graph/compose.hpp"

namespace grotto::editor {
namespace {

constexpr const char* kMenu = "node_menu";

// The last item's screen rectangle as "node_menu/<label>", for tests and --test-dir.
void note_item(CanvasState& s, const std::string& label) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  s.item_rects["node_menu/" + label] = {a.x, a.y, b.x, b.y};
}

std::string range_text(const graph::ParamDecl& p) {
  if (p.type != graph::ParamType::kInt && p.type != graph::ParamType::kFloat &&
      p.type != graph::ParamType::kVec3 && p.type != graph::ParamType::kRange)
    return "";
  std::string t = ", " + format_number(p.min) + " .. " + format_number(p.max);
  if (std::isfinite(p.soft_min))
    t += " (slider " + format_number(p.soft_min) + " .. " + format_number(p.soft_max) + ")";
  return t;
}

// Bypass (disabled with the reason for a type without a pass-through), and for a group: enter,
// ungroup, save as file. `id` is a node of the graph shown.
void composition_items(Document& doc, CanvasState& s, const std::string& id) {
  const graph::Node& node = *doc.shown().find_node(id);
  const std::string refusal = bypass_refusal(doc.shown().decl(node));
  const bool is_bypassed = node.is_bypassed;
  const bool is_group = node.type == graph::kGroupType;
  const bool is_bypass = ImGui::MenuItem("Bypass", nullptr, is_bypassed, refusal.empty());
  note_item(s, "Bypass");
  if (is_bypass)
    if (auto st = set_bypassed(doc, doc.scope(), {id}, !is_bypassed); !st)
      s.message = st.error().to_string();
  if (!refusal.empty() && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip("%s", refusal.c_str());
  if (!is_group) return;
  ImGui::Separator();
  const bool is_enter = ImGui::MenuItem("Enter group", "double-click");
  note_item(s, "Enter group");
  const bool is_ungroup = ImGui::MenuItem("Ungroup", "Ctrl+Shift+G");
  note_item(s, "Ungroup");
  const bool is_save = ImGui::MenuItem("Save group as file...");
  note_item(s, "Save group as file");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Write the group as its own graph file and use it here as a Subgraph node (the cave "
        "stays the same)");
  ImGui::Separator();
  if (is_enter) enter_group(doc, s, id);
  if (is_ungroup) handle_group_key(doc, s, {id}, true);
  if (is_save) s.save_group_node = id;
}

}  // namespace

std::string node_help(const graph::NodeDecl& d) {
  std::string t = d.type_id + " (" + d.category + ", version " + std::to_string(d.version) + ")\n" +
                  d.doc + "\n";
  auto ports = [&](const char* title, const std::vector<graph::PortDecl>& list, bool is_input) {
    if (list.empty()) return;
    t += std::string("\n") + title + "\n";
    for (const auto& p : list)
      t += "  " + p.name + " (" + p.type + (is_input && !p.is_required ? ", optional" : "") +
           (p.is_multi ? ", several links" : "") + "): " + p.doc + "\n";
  };
  ports("Inputs", d.inputs, true);
  ports("Outputs", d.outputs, false);
  if (!d.params.empty()) t += "\nParams\n";
  for (const auto& p : d.params)
    t += "  " + p.name + " (" + graph::param_type_name(p.type) +
         (p.unit.empty() ? "" : ", " + p.unit) + range_text(p) + ", default " +
         graph::param_to_text(p, p.default_value) + "): " + p.doc + "\n";
  return t;
}

void open_node_menu(CanvasState& s, const GroupPath& scope, const std::string& node) {
  s.menu_node = node;
  s.menu_scope = scope;
  s.rename_text = node;
  s.is_node_menu_requested = true;
}

void draw_node_menu(Document& doc, CanvasState& s) {
  if (s.is_node_menu_requested) {
    ImGui::OpenPopup(kMenu);
    s.is_node_menu_requested = false;
    s.rename_message.clear();
  }
  if (ImGui::BeginPopup(kMenu)) {
    const std::string id = s.menu_node;
    if (!doc.shown().find_node(id) || s.menu_scope != doc.scope()) {
      ImGui::CloseCurrentPopup();
    } else {
      ImGui::TextDisabled("%s", id.c_str());
      ImGui::SetNextItemWidth(200);
      if (ImGui::IsWindowAppearing() || s.is_rename_focus_wanted) ImGui::SetKeyboardFocusHere();
      s.is_rename_focus_wanted = false;
      if (ImGui::InputText("rename (Enter)", &s.rename_text,
                           ImGuiInputTextFlags_EnterReturnsTrue)) {
        if (auto st = rename_node(doc, id, s.rename_text); st) {
          if (s.active_node == id) s.active_node = s.rename_text;
          if (s.display_node == scope_prefix(doc) + id)
            s.display_node = scope_prefix(doc) + s.rename_text;
          ImGui::CloseCurrentPopup();
        } else {
          s.rename_message = st.error().to_string();
          s.is_rename_focus_wanted = true;  // Enter left the field: give it the keys again
        }
      }
      if (!s.rename_message.empty())
        ImGui::TextColored({1.0f, 0.45f, 0.4f, 1.0f}, "%s", s.rename_message.c_str());
      ImGui::Separator();
      if (ImGui::MenuItem("Duplicate", "Ctrl+D")) {
        doc.selection() = {id};
        if (auto st = duplicate_selection(doc, 40, 40); !st) s.message = st.error().to_string();
      }
      if (ImGui::MenuItem("Delete", "Del")) {
        if (auto st = remove_nodes(doc, {id}); !st) s.message = st.error().to_string();
      }
      if (doc.shown().find_node(id)) composition_items(doc, s, id);
      const std::string shown = scope_prefix(doc) + id;  // as the evaluation names it
      if (ImGui::MenuItem("Show output", nullptr, s.display_node == shown))
        s.display_node = s.display_node == shown ? "" : shown;
      if (ImGui::MenuItem("Help")) s.help_node = id;
    }
    ImGui::EndPopup();
  }
  if (s.help_node.empty()) return;
  const graph::Node* n = doc.shown().find_node(s.help_node);
  bool is_open = n != nullptr;
  ImGui::SetNextWindowSize({520, 420}, ImGuiCond_Appearing);
  if (is_open && ImGui::Begin(("Help: " + n->type + "###node_help").c_str(), &is_open)) {
    ImGui::PushTextWrapPos();
    ImGui::TextUnformatted(node_help(doc.shown().decl(*n)).c_str());
    ImGui::PopTextWrapPos();
  }
  if (n) ImGui::End();
  if (!is_open) s.help_node.clear();
}

}  // namespace grotto::editor
