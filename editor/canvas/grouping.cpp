#include "editor/canvas/grouping.hpp"

#include <imgui.h>

#include "editor/model/grouping.hpp"
#include "graph/compose.hpp"

namespace grotto::editor {

void handle_group_key(Document& doc, CanvasState& state, const std::vector<std::string>& selected,
                      bool is_ungroup) {
  if (selected.empty()) return;
  if (!is_ungroup) {
    auto id = group_selection(doc, doc.scope(), selected);
    if (!id) {
      state.message = "group: " + id.error().to_string();
      return;
    }
    state.active_node = id.value();
    return;
  }
  for (const auto& id : selected) {
    const graph::Node* n = doc.shown().find_node(id);
    if (!n || n->type != graph::kGroupType) continue;
    if (auto s = ungroup_node(doc, doc.scope(), id); !s)
      state.message = "ungroup: " + s.error().to_string();
  }
}

void enter_group(Document& doc, CanvasState& s, const std::string& id) {
  const graph::Node* n = doc.shown().find_node(id);
  if (!n || n->type != graph::kGroupType) return;
  GroupPath inside = doc.scope();
  inside.push_back(id);
  if (!doc.set_scope(std::move(inside))) return;
  s.active_node.clear();
  s.drag = CanvasState::Drag::kNone;
  s.is_frame_wanted = true;
}

void leave_group(Document& doc, CanvasState& s, std::size_t depth) {
  if (depth >= doc.scope().size()) return;
  const std::string came_from = doc.scope()[depth];
  (void)doc.set_scope(GroupPath(doc.scope().begin(), doc.scope().begin() + depth));
  doc.selection() = {came_from};  // the group just left, ready to be entered again
  s.active_node = came_from;
  s.drag = CanvasState::Drag::kNone;
  s.is_frame_wanted = true;
}

void draw_breadcrumb(Document& doc, CanvasState& s) {
  if (doc.scope().empty()) return;
  const GroupPath scope = doc.scope();  // a click below changes it
  std::string key = "graph";
  for (std::size_t i = 0; i <= scope.size(); ++i) {
    if (i > 0) {
      ImGui::SameLine();
      ImGui::TextDisabled(">");
      ImGui::SameLine();
      key += "/" + scope[i - 1];
    }
    const std::string label = i == 0 ? "graph" : scope[i - 1];
    const bool is_current = i == scope.size();
    ImGui::PushID(static_cast<int>(i));
    if (is_current)
      ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_Header));
    const bool is_clicked = ImGui::SmallButton(label.c_str());
    if (is_current) ImGui::PopStyleColor();
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    s.item_rects["crumb/" + key] = {a.x, a.y, b.x, b.y};
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          i == 0 ? "Back to the top-level graph (Escape goes up one level)" : "Group \"%s\"",
          label.c_str());
    ImGui::PopID();
    if (is_clicked && !is_current) leave_group(doc, s, i);
  }
  ImGui::SameLine();
  ImGui::TextDisabled("  (inside a group: Escape goes up)");
}

std::string scope_prefix(const Document& doc) {
  std::string prefix;
  for (const auto& id : doc.scope()) prefix += id + "/";
  return prefix;
}

std::optional<graph::NodeReport> report_for(const graph::EvalResult& result,
                                            const std::string& id) {
  if (const auto* r = result.report(id)) return *r;
  const std::string prefix = id + "/";
  std::optional<graph::NodeReport> out;
  const graph::NodeReport* failed = nullptr;
  const graph::NodeReport* upstream = nullptr;
  bool has_computed = false, has_cancelled = false;
  double ms = 0;
  std::vector<std::string> warnings;
  for (const auto& r : result.nodes) {
    if (r.id.compare(0, prefix.size(), prefix) != 0) continue;
    if (!out) {
      out.emplace();
      out->id = id;
      out->status = graph::NodeStatus::kCached;
    }
    switch (r.status) {
      case graph::NodeStatus::kFailed:
        if (!failed) failed = &r;
        break;
      case graph::NodeStatus::kUpstreamFailed:
        if (!upstream) upstream = &r;
        break;
      case graph::NodeStatus::kComputed:
        has_computed = true;
        ms += r.ms;
        break;
      case graph::NodeStatus::kCancelled:
        has_cancelled = true;
        break;
      default:
        break;
    }
    warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  }
  if (!out) return out;
  out->warnings = std::move(warnings);
  out->ms = ms;
  if (failed) {
    out->status = graph::NodeStatus::kFailed;
    out->error = failed->error;
  } else if (upstream) {
    out->status = graph::NodeStatus::kUpstreamFailed;
    out->error = upstream->error;
  } else if (has_cancelled) {
    out->status = graph::NodeStatus::kCancelled;
  } else if (has_computed) {
    out->status = graph::NodeStatus::kComputed;
  }
  return out;
}

}  // namespace grotto::editor
