// The inspector: one widget per declared param, chosen from its ParamDecl (type, range, unit).
#include <imgui.h>
#include <imgui_internal.h>  // GetItemID: which field the typing belongs to
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "editor/canvas/canvas.hpp"
#include "editor/canvas/number_field.hpp"
#include "editor/model/commands.hpp"
#include "editor/model/grouping.hpp"
#include "graph/compose.hpp"

namespace grotto::editor {
namespace {

// The printf format of a float widget showing `v`: whole numbers from 10,000 up (22030, not
// 2.203e+04), else four significant digits.
const char* float_format(double v) { return std::fabs(v) >= 1e4 ? "%.0f" : "%.4g"; }

void tooltip_for(const graph::ParamDecl& p) {
  if (!ImGui::IsItemHovered()) return;
  ImGui::BeginTooltip();
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 28);
  ImGui::TextUnformatted(p.doc.c_str());
  ImGui::TextDisabled("%s%s%s, default %s", graph::param_type_name(p.type),
                      p.unit.empty() ? "" : ", ", p.unit.c_str(),
                      graph::param_to_text(p, p.default_value).c_str());
  if (p.type == graph::ParamType::kInt || p.type == graph::ParamType::kFloat ||
      p.type == graph::ParamType::kRange || p.type == graph::ParamType::kVec3) {
    ImGui::TextDisabled("range %s .. %s", format_number(p.min).c_str(),
                        format_number(p.max).c_str());
    if (const NumberSpan span = number_span(p); span.is_finite())
      ImGui::TextDisabled("drag: %s .. %s; click to type any value in range",
                          format_number(span.min).c_str(), format_number(span.max).c_str());
    else
      ImGui::TextDisabled("drag to scrub; click to type");
  }
  ImGui::PopTextWrapPos();
  ImGui::EndTooltip();
}

// Sets a param, coalescing while the widget is held; refusals are reported on the state.
void commit(Document& doc, CanvasState& s, const std::string& node, const graph::ParamDecl& p,
            graph::ParamValue value) {
  const std::string key = ImGui::IsItemActive() ? coalesce_key_for(node, p.name) : "";
  if (auto st = set_param(doc, node, p.name, std::move(value), key); !st)
    s.message = st.error().to_string();
}

// The param value a number field's `numbers` stand for: the param itself, or for a table the
// cell at (row, column) of `current`. Empty when they do not fit (the table changed size).
std::optional<graph::ParamValue> numbers_to_value(const graph::ParamDecl& p,
                                                  const graph::ParamValue& current, int row,
                                                  int column, const std::vector<double>& v) {
  auto vec3 = [&] { return graph::Vec3{v[0], v[1], v[2]}; };
  switch (p.type) {
    case graph::ParamType::kInt:
      if (v.size() == 1) return static_cast<std::int64_t>(std::llround(v[0]));
      break;
    case graph::ParamType::kFloat:
      if (v.size() == 1) return v[0];
      break;
    case graph::ParamType::kVec3:
      if (v.size() == 3) return vec3();
      break;
    case graph::ParamType::kRange:
      if (v.size() == 2) return graph::Range{std::min(v[0], v[1]), std::max(v[0], v[1])};
      break;
    case graph::ParamType::kTable: {
      const auto* table = std::get_if<graph::Table>(&current);
      if (!table || row < 0 || column < 0 || static_cast<std::size_t>(row) >= table->rows.size() ||
          static_cast<std::size_t>(column) >= p.columns.size())
        break;
      const bool is_vec3 = p.columns[column].type == graph::ParamType::kVec3;
      if (v.size() != (is_vec3 ? 3u : 1u)) break;
      graph::Table edited = *table;
      edited.rows[row][column] = is_vec3 ? graph::Cell{vec3()} : graph::Cell{v[0]};
      return edited;
    }
    default:
      break;
  }
  return std::nullopt;
}

// number_field, remembering which param (or cell) a value being typed belongs to.
bool param_number_field(Document& doc, CanvasState& s, const std::string& node,
                        const graph::ParamDecl& p, int row, int column, const char* label,
                        double* values, int count, const NumberSpan& span, const char* format) {
  const bool is_changed = number_field(label, s.typing, values, count, span, format);
  if (s.typing.id != 0 && s.typing.id == ImGui::GetItemID())
    s.typing_target = {doc.scope(), node, p.name, row, column};
  return is_changed;
}

// A value being typed whose field was not drawn this frame (the user clicked another node, or
// left the group) is committed as a click elsewhere commits it.
void commit_abandoned_typing(Document& doc, CanvasState& s) {
  if (s.typing.id == 0 || s.typing.drawn_frame == ImGui::GetFrameCount()) return;
  const std::vector<double> typed = std::move(s.typing.values);
  const CanvasState::TypingTarget target = std::move(s.typing_target);
  s.typing = {};
  s.typing_target = {};
  const graph::Graph* g = graph_at(doc.graph(), target.scope);
  const graph::Node* n = g ? g->find_node(target.node) : nullptr;
  const graph::ParamDecl* p = n ? g->decl(*n).find_param(target.param) : nullptr;
  if (!p || !n->params.count(p->name)) return;
  const auto value = numbers_to_value(*p, n->params.at(p->name), target.row, target.column, typed);
  if (!value || *value == n->params.at(p->name)) return;
  const std::string node = target.node, param = target.param;
  const auto st = doc.apply_top("Set " + node + "." + param, [&](graph::Graph& top) {
    return edit_at(top, target.scope,
                   [&](graph::Graph& inner) { return inner.set_param(node, param, *value); });
  });
  if (!st) s.message = st.error().to_string();
}

// The last item's screen rectangle, for the test hook.
void note_rect(CanvasState& s, const std::string& name) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  s.param_rects[name] = {a.x, a.y, b.x, b.y};
}

// The explicit tangent "derived: set" gives row `r`: the one the last evaluation derived there,
// so the curve does not change; before any evaluation (or when the table changed size since),
// the chord to the next point (from the previous one for the last): never zero, never a
// tangent handle sitting on its point.
graph::Vec3 seed_tangent(const CanvasState& s, const std::string& node, const graph::ParamDecl& p,
                         const graph::Table& table, std::size_t r) {
  if (const auto it = s.derived_tangents.find(node);
      it != s.derived_tangents.end() && it->second.size() == table.rows.size()) {
    const graph::Vec3 t = it->second[r];
    return {std::round(t.x), std::round(t.y), std::round(t.z)};
  }
  const int pc = p.column_index("position");
  if (pc < 0 || table.rows.size() < 2) return {100, 0, 0};
  const std::size_t a = r + 1 < table.rows.size() ? r : r - 1;
  const auto& p0 = std::get<graph::Vec3>(table.rows[a][pc]);
  const auto& p1 = std::get<graph::Vec3>(table.rows[a + 1][pc]);
  return {p1.x - p0.x, p1.y - p0.y, p1.z - p0.z};
}

void table_widget(Document& doc, CanvasState& s, const std::string& node, const graph::ParamDecl& p,
                  const graph::Table& table) {
  const int cols = static_cast<int>(p.columns.size());
  ImGui::TextDisabled("%zu rows", table.rows.size());
  if (!ImGui::BeginTable(
          p.name.c_str(), cols + 2,
          ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_Resizable |
              ImGuiTableFlags_ScrollY,
          {0, std::min(320.0f, 30.0f + 26.0f * static_cast<float>(table.rows.size()))}))
    return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("#", ImGuiTableColumnFlags_WidthFixed, 24);
  for (const auto& c : p.columns) ImGui::TableSetupColumn(c.name.c_str());
  ImGui::TableSetupColumn("", ImGuiTableColumnFlags_WidthFixed, 44);
  ImGui::TableHeadersRow();
  for (int c = 0; c < cols; ++c)
    if (ImGui::TableGetColumnFlags(c + 1) & ImGuiTableColumnFlags_IsHovered)
      ImGui::SetTooltip("%s (%s)", p.columns[c].doc.c_str(), p.columns[c].unit.c_str());
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    ImGui::PushID(static_cast<int>(r));
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    // Picks the point: the viewport rings it and prefers it where handles overlap.
    const bool is_picked = s.picked_point.is(node, static_cast<int>(r));
    if (ImGui::Selectable(std::to_string(r).c_str(), is_picked))
      s.picked_point = is_picked ? PickedPoint{} : PickedPoint{node, static_cast<int>(r)};
    if (is_picked && s.is_pick_from_viewport) {
      ImGui::SetScrollHereY();  // picked in the viewport: show its row
      s.is_pick_from_viewport = false;
    }
    note_rect(s, p.name + "[" + std::to_string(r) + "].#");
    for (int c = 0; c < cols; ++c) {
      ImGui::TableNextColumn();
      ImGui::PushID(c);
      ImGui::SetNextItemWidth(-1);
      const auto& col = p.columns[c];
      const graph::Cell& cell = table.rows[r][c];
      graph::Table edited = table;
      bool is_changed = false;
      if (col.type == graph::ParamType::kVec3) {
        if (std::holds_alternative<graph::Vec3>(cell)) {
          graph::Vec3 v = std::get<graph::Vec3>(cell);
          double xyz[3] = {v.x, v.y, v.z};
          if (col.is_optional) {
            if (ImGui::SmallButton("x")) {
              edited.rows[r][c] = std::monostate{};
              is_changed = true;
            }
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("Clear: derive it from the neighbours");
            ImGui::SameLine();
            ImGui::SetNextItemWidth(-1);
          }
          if (param_number_field(doc, s, node, p, static_cast<int>(r), c, "##v", xyz, 3,
                                 number_span(col), "%.0f")) {
            edited.rows[r][c] = graph::Vec3{xyz[0], xyz[1], xyz[2]};
            is_changed = true;
          }
        } else if (ImGui::SmallButton("derived: set")) {
          edited.rows[r][c] = seed_tangent(s, node, p, table, r);
          is_changed = true;
        }
      } else {
        double v = std::holds_alternative<double>(cell) ? std::get<double>(cell) : 0.0;
        if (param_number_field(doc, s, node, p, static_cast<int>(r), c, "##f", &v, 1,
                               number_span(col), "%.2f")) {
          edited.rows[r][c] = v;
          is_changed = true;
        }
      }
      note_rect(s, p.name + "[" + std::to_string(r) + "]." + col.name);
      if (is_changed) commit(doc, s, node, p, std::move(edited));
      ImGui::PopID();
    }
    ImGui::TableNextColumn();
    if (ImGui::SmallButton("+")) {
      const int pc = p.column_index("position"), tc = p.column_index("tangent");
      commit(doc, s, node, p, insert_row_after(table, r, pc, tc));
    }
    note_rect(s, p.name + "[" + std::to_string(r) + "].+");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("Insert a point after this one, halfway to the next (or beyond the last)");
    ImGui::SameLine();
    if (ImGui::SmallButton("-")) {
      graph::Table edited = table;
      edited.rows.erase(edited.rows.begin() + static_cast<std::ptrdiff_t>(r));
      commit(doc, s, node, p, std::move(edited));
    }
    ImGui::PopID();
  }
  ImGui::EndTable();
}

void param_widget(Document& doc, CanvasState& s, const std::string& node, const graph::ParamDecl& p,
                  const graph::ParamValue& value) {
  ImGui::PushID(p.name.c_str());
  const std::string label = p.unit.empty() ? p.name : p.name + " (" + p.unit + ")";
  const bool is_default = value == p.default_value;
  if (ImGui::SmallButton(is_default ? " " : "R") && !is_default)
    if (auto st = reset_param(doc, node, p.name); !st) s.message = st.error().to_string();
  if (ImGui::IsItemHovered() && !is_default)
    ImGui::SetTooltip("Reset to default (%s)", graph::param_to_text(p, p.default_value).c_str());
  ImGui::SameLine();
  switch (p.type) {
    case graph::ParamType::kBool: {
      bool v = std::get<bool>(value);
      if (ImGui::Checkbox(label.c_str(), &v)) commit(doc, s, node, p, v);
      tooltip_for(p);
      break;
    }
    case graph::ParamType::kInt:
    case graph::ParamType::kFloat:
    case graph::ParamType::kVec3:
    case graph::ParamType::kRange: {
      std::vector<double> v;
      const char* format = "%.4g";
      if (const auto* i = std::get_if<std::int64_t>(&value)) {
        v = {static_cast<double>(*i)};
        format = "%.0f";
      } else if (const auto* f = std::get_if<double>(&value)) {
        v = {*f};
        format = float_format(*f);
      } else if (const auto* x = std::get_if<graph::Vec3>(&value)) {
        v = {x->x, x->y, x->z};
      } else if (const auto* r = std::get_if<graph::Range>(&value)) {
        v = {r->min, r->max};
        format = "%.3g";
      }
      if (param_number_field(doc, s, node, p, -1, -1, label.c_str(), v.data(),
                             static_cast<int>(v.size()), number_span(p), format))
        if (auto typed = numbers_to_value(p, value, -1, -1, v)) commit(doc, s, node, p, *typed);
      tooltip_for(p);
      break;
    }
    case graph::ParamType::kEnum: {
      const auto& cur = std::get<std::string>(value);
      if (ImGui::BeginCombo(label.c_str(), cur.c_str())) {
        for (const auto& c : p.choices)
          if (ImGui::Selectable(c.c_str(), c == cur)) commit(doc, s, node, p, c);
        ImGui::EndCombo();
      }
      tooltip_for(p);
      break;
    }
    case graph::ParamType::kString: {
      std::string text = std::get<std::string>(value);
      if (ImGui::InputText(label.c_str(), &text, ImGuiInputTextFlags_EnterReturnsTrue))
        commit(doc, s, node, p, text);
      tooltip_for(p);
      break;
    }
    case graph::ParamType::kTable:
      ImGui::TextUnformatted(label.c_str());
      tooltip_for(p);
      table_widget(doc, s, node, p, std::get<graph::Table>(value));
      break;
  }
  ImGui::PopID();
}

constexpr const char* kParamMenu = "param_menu";

// Right-click on a param's row: Expose it to the enclosing graph's interface (the group's inside
// a group, else the top-level graph's), under a name typed here, or Unexpose it.
void param_menu(Document& doc, CanvasState& s, const std::string& node) {
  if (!ImGui::BeginPopup(kParamMenu)) return;
  const std::string& param = s.param_menu;
  const std::string where =
      doc.scope().empty() ? "the graph's interface" : "group \"" + doc.scope().back() + "\"";
  const std::string name = exposed_name(doc, doc.scope(), node, param);
  ImGui::TextDisabled("%s.%s", node.c_str(), param.c_str());
  if (!name.empty()) {
    ImGui::Text("exposed as \"%s\" on %s", name.c_str(), where.c_str());
    const bool is_unexpose = ImGui::MenuItem("Unexpose");
    s.param_rects["menu/Unexpose"] = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y,
                                      ImGui::GetItemRectMax().x, ImGui::GetItemRectMax().y};
    if (is_unexpose) {
      if (auto st = unexpose_param(doc, doc.scope(), node, param); !st)
        s.message = st.error().to_string();
      ImGui::CloseCurrentPopup();
    }
  } else {
    ImGui::Text("Expose on %s as", where.c_str());
    ImGui::SetNextItemWidth(200);
    // Asked again every frame until the field has the keys: a popup's first frames may drop it.
    if (s.is_expose_focus_wanted) ImGui::SetKeyboardFocusHere();
    const bool is_enter =
        ImGui::InputText("##expose_name", &s.expose_name, ImGuiInputTextFlags_EnterReturnsTrue);
    if (ImGui::IsItemActive() && ImGui::GetIO().WantTextInput) s.is_expose_focus_wanted = false;
    ImGui::SameLine();
    const bool is_pressed = ImGui::Button("Expose");
    s.param_rects["menu/Expose"] = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y,
                                    ImGui::GetItemRectMax().x, ImGui::GetItemRectMax().y};
    if (is_enter || is_pressed) {
      if (auto exposed = expose_param(doc, doc.scope(), node, param, s.expose_name); exposed) {
        ImGui::CloseCurrentPopup();
      } else {
        s.expose_message = exposed.error().to_string();
        s.is_expose_focus_wanted = true;  // Enter left the field: give it the keys again
      }
    }
    if (!s.expose_message.empty())
      ImGui::TextColored({1.0f, 0.45f, 0.4f, 1.0f}, "%s", s.expose_message.c_str());
    ImGui::TextDisabled("type, range, unit and doc from the param; default: its value now");
  }
  ImGui::EndPopup();
}

}  // namespace

void draw_inspector(Document& doc, CanvasState& s) {
  const graph::Node* n = doc.shown().find_node(s.active_node);
  if (!n && doc.selection().size() == 1) {
    s.active_node = *doc.selection().begin();
    n = doc.shown().find_node(s.active_node);
  }
  if (!n) {
    ImGui::TextDisabled("Select a node to edit its parameters.");
    commit_abandoned_typing(doc, s);
    return;
  }
  const std::string id = n->id;  // `n` dies with the next edit
  const auto& decl = doc.shown().decl(*n);
  ImGui::Text("%s", id.c_str());
  ImGui::SameLine();
  ImGui::TextDisabled("%s v%d, %s", decl.type_id.c_str(), decl.version, decl.category.c_str());
  ImGui::PushTextWrapPos();
  ImGui::TextDisabled("%s", decl.doc.c_str());
  ImGui::PopTextWrapPos();
  // The node's problem, in a box of fixed height that is there with or without one: a message
  // appearing must not push the rows down under the cursor while the user is typing.
  const auto problem = doc.shown().validate_node(id);
  ImGui::BeginChild("##problem", {0, ImGui::GetTextLineHeightWithSpacing() * 2}, false,
                    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  if (!problem) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(235, 120, 100, 255));
    ImGui::PushTextWrapPos();
    ImGui::TextUnformatted(problem.error().to_string().c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopStyleColor();
    if (ImGui::IsWindowHovered()) ImGui::SetTooltip("%s", problem.error().to_string().c_str());
  } else {
    ImGui::TextDisabled("no problems");
  }
  ImGui::EndChild();
  ImGui::Separator();
  if (decl.is_composite)
    ImGui::TextDisabled(
        "Exposed params: each sets the params it drives inside (as grotto eval "
        "--set %s.NAME=VALUE).",
        id.c_str());
  s.param_rects.clear();
  ImGui::PushID(id.c_str());  // a field being typed into never carries over to another node
  const bool is_right_click = ImGui::IsMouseReleased(ImGuiMouseButton_Right) &&
                              ImGui::IsWindowHovered(ImGuiHoveredFlags_ChildWindows) &&
                              !ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId);
  const float mouse_y = ImGui::GetIO().MousePos.y;
  for (const auto& p : decl.params) {
    const auto* node = doc.shown().find_node(id);
    if (!node) break;
    const auto it = node->params.find(p.name);
    if (it == node->params.end()) continue;
    const graph::ParamValue value = it->second;  // copy: the edit below replaces the graph
    const float row_top = ImGui::GetCursorScreenPos().y;
    param_widget(doc, s, id, p, value);
    const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
    s.param_rects[p.name] = {a.x, a.y, b.x, b.y};
    if (const std::string name = exposed_name(doc, doc.scope(), id, p.name);
        !name.empty() && p.type != graph::ParamType::kTable) {
      ImGui::SameLine();
      ImGui::TextDisabled("[exposed: %s]", name.c_str());
    }
    if (is_right_click && mouse_y >= row_top && mouse_y <= b.y &&
        !(p.name == "path" && decl.type_id == graph::kSubgraphType)) {
      s.param_menu = p.name;
      s.expose_name = free_exposed_name(doc.shown().interface(), p.name);
      s.expose_message.clear();
      s.is_expose_focus_wanted = true;
      ImGui::OpenPopup(kParamMenu);
    }
  }
  if (doc.shown().find_node(id)) param_menu(doc, s, id);
  ImGui::PopID();
  commit_abandoned_typing(doc, s);
}

}  // namespace grotto::editor
