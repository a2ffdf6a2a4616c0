#include "editor/viewport/viewport.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include <glm/geometric.hpp>

#include "editor/model/commands.hpp"
#include "editor/platform/draw_callbacks.hpp"
#include "editor/platform/gl.hpp"

namespace grotto::editor {
namespace {

glm::vec3 to_glm(const graph::Vec3& v) {
  return {static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)};
}

// Hermite tangent handles are drawn at P + T/3, where a Bézier control point would be.
constexpr float kTangentHandle = 1.0f / 3.0f;

float distance2(ImVec2 a, ImVec2 b) {
  return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

}  // namespace

std::vector<float> handle_radii(const std::vector<Handle>& handles, const std::string& selected) {
  std::vector<float> radii(handles.size(), 4.0f);
  std::vector<std::size_t> points;  // indices of the point handles, in table order per node
  for (std::size_t i = 0; i < handles.size(); ++i)
    if (!handles[i].is_tangent) points.push_back(i);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Handle& h = handles[points[k]];
    float nearest = 1e9f;
    for (const std::size_t j : {k - 1, k + 1}) {
      if (j >= points.size() || handles[points[j]].table.node != h.table.node) continue;
      nearest = std::min(nearest, std::sqrt(distance2(h.screen, handles[points[j]].screen)));
    }
    const float cap = h.table.node == selected ? 7.0f : 6.0f;
    radii[points[k]] = std::clamp(nearest / 3.0f, 2.0f, cap);
  }
  return radii;
}

const Handle* pick_handle(const std::vector<Handle>& handles, ImVec2 mouse,
                          const PickedPoint& picked) {
  constexpr float kReach2 = 100.0f;  // (10 px)^2
  const Handle* best = nullptr;
  float best_score = 1e30f;
  for (const auto& h : handles) {
    const float d2 = distance2(h.screen, mouse);
    if (d2 >= kReach2) continue;
    const float bonus = !h.is_tangent && picked.is(h.table.node, h.row) ? -2 * kReach2
                        : h.is_tangent                                  ? -kReach2
                                                                        : 0;
    if (d2 + bonus < best_score) best_score = d2 + bonus, best = &h;
  }
  return best;
}

void Viewport::update(const Document& doc, const std::shared_ptr<const LiveResult>& result,
                      const std::string& display_node) {
  (void)doc;
  if (!result || (result == shown_ && display_node == shown_display_)) return;
  std::vector<std::string> curve_nodes;
  for (const auto& t : control_tables(*result->graph)) curve_nodes.push_back(t.node);
  Scene next = build_scene(*result->graph, result->result,
                           displayed_outputs(*result->graph, display_node), curve_nodes);
  const bool is_same_display = display_node == shown_display_;
  shown_ = result;
  shown_display_ = display_node;
  shown_revision_ = result->revision;
  stale_reason_.clear();
  nav_ = state_.is_nav_shown ? build_nav_overlay(*result->graph, result->result, state_.nav_node)
                             : NavOverlay{};
  if (!result->result.ok()) {
    for (const auto& n : result->result.nodes)
      if (n.status == graph::NodeStatus::kFailed) {
        stale_reason_ = n.error.to_string();
        break;
      }
    if (stale_reason_.empty()) stale_reason_ = "the graph does not evaluate";
    // Keep the last good picture while the graph is broken: a failed evaluation has at most
    // a part of it (often only the guide curve).
    if (!scene_.is_empty && is_same_display) return;
  }
  scene_ = std::move(next);
  ++scene_generation_;
  if (renderer_) renderer_->set_scene(scene_);
  if (!state_.is_framed && !scene_.is_empty) {
    state_.camera.frame(scene_.bounds_min, scene_.bounds_max);
    state_.is_framed = true;
  }
}

void Viewport::draw(Document& doc, const std::string& selected_node, bool is_busy,
                    PickedPoint& picked) {
  if (!renderer_) {
    renderer_ = std::make_unique<Renderer>();
    renderer_->set_scene(scene_);
  }
  ViewportState& s = state_;
  // Toolbar.
  int mode = static_cast<int>(s.options.shade);
  ImGui::SetNextItemWidth(110);
  ImGui::Combo("##shade", &mode, "shaded\0normals\0UV checker\0");
  s.options.shade = static_cast<ShadeMode>(mode);
  ImGui::SameLine();
  ImGui::Checkbox("wireframe", &s.options.is_wireframe);
  ImGui::SameLine();
  ImGui::Checkbox("curve", &s.options.is_curve_shown);
  ImGui::SameLine();
  ImGui::Checkbox("navmesh", &s.is_nav_shown);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip(
        "Can a 40 cm agent walk the cave? Draws the navmesh, the paths between "
        "the passage ends and where the walk is blocked (as `grotto check`)");
  s.nav_toggle_rect = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y,
                       ImGui::GetItemRectMax().x, ImGui::GetItemRectMax().y};
  ImGui::SameLine();
  bool is_fly = s.camera.is_fly;
  if (ImGui::Checkbox("fly (WASD)", &is_fly)) s.camera.set_fly(is_fly);
  ImGui::SameLine();
  if (ImGui::Button("frame") && !scene_.is_empty)
    s.camera.frame(scene_.bounds_min, scene_.bounds_max);
  ImGui::SameLine();
  ImGui::TextDisabled("%zu tris, %zu inst%s", scene_.triangle_count, scene_.instance_count,
                      is_busy ? "  | evaluating..." : "");
  if (s.is_nav_shown) {
    const bool is_ok = nav_.is_passable && nav_.error.empty();
    ImGui::TextColored(is_ok ? ImVec4{0.4f, 0.95f, 0.45f, 1.0f} : ImVec4{1.0f, 0.4f, 0.35f, 1.0f},
                       "navigation: %s",
                       nav_.has_result ? nav_.summary.c_str()
                       : is_busy       ? "evaluating..."
                                 : "not checked (the graph needs an export node and a Spline)");
  }
  if (is_stale()) {
    ImGui::TextColored({1.0f, 0.55f, 0.3f, 1.0f}, "stale: last good cave shown; %s",
                       stale_reason_.c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", stale_reason_.c_str());
  }

  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.x = std::max(size.x, 16.0f);
  size.y = std::max(size.y, 16.0f);
  if (!renderer_->ok()) {
    ImGui::TextWrapped("viewport renderer failed: %s", renderer_->error().c_str());
    return;
  }
  // Software GL makes a redraw costly: re-render only when the picture can have changed.
  const std::array<float, 16> key = {s.camera.target.x,
                                     s.camera.target.y,
                                     s.camera.target.z,
                                     s.camera.distance,
                                     s.camera.yaw_deg,
                                     s.camera.pitch_deg,
                                     s.camera.fly_position.x,
                                     s.camera.fly_position.y,
                                     s.camera.fly_position.z,
                                     s.camera.is_fly ? 1.0f : 0.0f,
                                     static_cast<float>(s.options.shade),
                                     s.options.is_wireframe ? 1.0f : 0.0f,
                                     s.options.is_curve_shown ? 1.0f : 0.0f,
                                     size.x,
                                     size.y,
                                     static_cast<float>(scene_generation_)};
  // A picture in progress is finished (in slices, a few milliseconds a frame) before the next
  // one starts: while orbiting a big cave the view lags by one picture but never freezes.
  if ((key != drawn_key_ || !has_picture_) && !renderer_->is_drawing()) {
    renderer_->start(static_cast<int>(size.x), static_cast<int>(size.y), s.camera, s.options);
    drawn_key_ = key;
    drawn_revision_ = shown_revision_;
  }
  const auto step_begin = std::chrono::steady_clock::now();
  const bool is_finished = renderer_->step(frame_budget_ms_);
  picture_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - step_begin)
          .count();
  if (is_finished) {
    has_picture_ = true;
    picture_revision_ = drawn_revision_;
  }
  // A failed evaluation keeps the scene: the picture on screen is that revision's.
  if (has_picture_ && !renderer_->is_drawing() && key == drawn_key_)
    picture_revision_ = shown_revision_;
  // The picture is copied straight into the window's framebuffer where the panel is, when ImGui
  // renders this draw list (an ImGui::Image would be a textured, blended quad: on software GL
  // a third of a frame's cost). The panel has no background of its own to draw under it.
  ImGui::Dummy(size);
  blit_rect_ = {origin.x, origin.y, size.x, size.y};
  ImDrawList* const list = ImGui::GetWindowDrawList();
  list->AddCallback(
      [](const ImDrawList*, const ImDrawCmd* cmd) {
        const auto* self = static_cast<const Viewport*>(cmd->UserCallbackData);
        const auto& r = self->blit_rect_;
        const gl::PixelRect clip = gl::framebuffer_rect(cmd->ClipRect);
        const gl::PixelRect to = gl::framebuffer_rect({r[0], r[1], r[0] + r[2], r[1] + r[3]});
        gl::Enable(GL_SCISSOR_TEST);
        gl::Scissor(clip.x, clip.y, clip.width, clip.height);
        self->renderer_->blit(to.x, to.y, to.width, to.height);
      },
      this);
  list->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
  const bool is_hovered = ImGui::IsItemHovered();
  ImGuiIO& io = ImGui::GetIO();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (s.is_nav_shown) draw_nav_overlay(dl, s.camera, origin, size, nav_);
  const ImVec2 m{io.MousePos.x - origin.x, io.MousePos.y - origin.y};

  // Control points and tangent handles, in screen space.
  std::vector<Handle> handles;
  // Handles are shown with the guide curve (and while one is dragged), inside the viewport only.
  // They belong to top-level Spline nodes: while the canvas shows a group (whose edits and
  // selection are the group's), they are not offered.
  const bool is_handles_shown =
      doc.scope().empty() && (s.options.is_curve_shown || !s.drag_node.empty());
  dl->PushClipRect(origin, {origin.x + size.x, origin.y + size.y}, true);
  for (const auto& t :
       is_handles_shown ? control_tables(doc.graph()) : std::vector<ControlTable>{}) {
    const auto& value = doc.graph().find_node(t.node)->params.at(t.param);
    const auto& table = std::get<graph::Table>(value);
    const bool is_selected = t.node == selected_node;
    ImVec2 prev{};
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const glm::vec3 p = to_glm(std::get<graph::Vec3>(table.rows[r][t.position_column]));
      float x, y;
      if (!project(s.camera, p, size.x, size.y, x, y)) continue;
      const ImVec2 sp{origin.x + x, origin.y + y};
      if (r > 0 && is_selected) dl->AddLine(prev, sp, IM_COL32(255, 200, 60, 90));
      prev = sp;
      handles.push_back({t, static_cast<int>(r), false, p, sp});
      if (t.tangent_column >= 0 && is_selected &&
          std::holds_alternative<graph::Vec3>(table.rows[r][t.tangent_column])) {
        const glm::vec3 tp =
            p + to_glm(std::get<graph::Vec3>(table.rows[r][t.tangent_column])) * kTangentHandle;
        float tx, ty;
        if (project(s.camera, tp, size.x, size.y, tx, ty)) {
          const ImVec2 tsp{origin.x + tx, origin.y + ty};
          dl->AddLine(sp, tsp, IM_COL32(120, 200, 255, 200), 1.5f);
          handles.push_back({t, static_cast<int>(r), true, tp, tsp});
        }
      }
    }
  }
  const std::vector<float> radii = handle_radii(handles, selected_node);
  for (std::size_t i = 0; i < handles.size(); ++i) {
    const Handle& h = handles[i];
    const bool is_dragged =
        h.table.node == s.drag_node && h.row == s.drag_row && h.is_tangent == s.is_drag_tangent;
    const bool is_picked = !h.is_tangent && picked.is(h.table.node, h.row);
    const ImU32 col = h.is_tangent                ? IM_COL32(120, 200, 255, 255)
                      : (is_dragged || is_picked) ? IM_COL32(255, 255, 255, 255)
                                                  : IM_COL32(255, 200, 60, 255);
    const float r = radii[i];
    if (h.is_tangent)
      dl->AddRectFilled({h.screen.x - r, h.screen.y - r}, {h.screen.x + r, h.screen.y + r}, col);
    else
      dl->AddCircleFilled(h.screen, r, col);
    if (is_picked) dl->AddCircle(h.screen, r + 4, IM_COL32(255, 255, 255, 220), 0, 1.5f);
  }
  dl->PopClipRect();

  // Input: handle drags first, then the camera.
  if (is_hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const Handle* hit = pick_handle(handles, io.MousePos, picked);
    if (hit) {
      if (!hit->is_tangent) picked = {hit->table.node, hit->row};
      s.drag_node = hit->table.node;
      s.drag_param = hit->table.param;
      s.drag_row = hit->row;
      s.is_drag_tangent = hit->is_tangent;
      s.drag_start_world = hit->world;
      s.drag_plane_normal = s.camera.forward();
      const Ray ray = pixel_ray(s.camera, m.x, m.y, size.x, size.y);
      const float t = glm::dot(hit->world - ray.origin, s.drag_plane_normal) /
                      glm::dot(ray.direction, s.drag_plane_normal);
      s.drag_grab_offset = hit->world - (ray.origin + ray.direction * t);
      s.axis = -1;
      doc.selection() = {s.drag_node};
    }
  }
  if (!s.drag_node.empty()) {
    if (ImGui::IsKeyPressed('X', false)) s.axis = s.axis == 0 ? -1 : 0;
    if (ImGui::IsKeyPressed('Y', false)) s.axis = s.axis == 1 ? -1 : 1;
    if (ImGui::IsKeyPressed('Z', false) && !io.KeyCtrl) s.axis = s.axis == 2 ? -1 : 2;
    const Ray ray = pixel_ray(s.camera, m.x, m.y, size.x, size.y);
    const float denom = glm::dot(ray.direction, s.drag_plane_normal);
    const auto* node = doc.graph().find_node(s.drag_node);
    if (node && std::fabs(denom) > 1e-6f) {
      const float t = glm::dot(s.drag_start_world - ray.origin, s.drag_plane_normal) / denom;
      glm::vec3 target = ray.origin + ray.direction * t + s.drag_grab_offset;
      if (s.axis >= 0) {
        glm::vec3 axis(0);
        axis[s.axis] = 1;
        target = s.drag_start_world + axis * glm::dot(target - s.drag_start_world, axis);
        const ImU32 axis_col = s.axis == 0   ? IM_COL32(230, 70, 70, 255)
                               : s.axis == 1 ? IM_COL32(70, 230, 70, 255)
                                             : IM_COL32(70, 120, 230, 255);
        dl->AddText({origin.x + 8, origin.y + size.y - 20}, axis_col,
                    s.axis == 0   ? "constrained to X"
                    : s.axis == 1 ? "constrained to Y"
                                  : "constrained to Z");
      }
      graph::Table table = std::get<graph::Table>(node->params.at(s.drag_param));
      const auto& decl = *doc.graph().decl(*node).find_param(s.drag_param);
      if (s.drag_row < static_cast<int>(table.rows.size())) {
        auto& row = table.rows[s.drag_row];
        const int pc = decl.column_index("position"), tc = decl.column_index("tangent");
        if (s.is_drag_tangent && tc >= 0) {
          const glm::vec3 p = to_glm(std::get<graph::Vec3>(row[pc]));
          const glm::vec3 tan = (target - p) / kTangentHandle;
          row[tc] = graph::Vec3{tan.x, tan.y, tan.z};
        } else {
          row[pc] = graph::Vec3{std::round(target.x), std::round(target.y), std::round(target.z)};
        }
        if (auto st = set_param(doc, s.drag_node, s.drag_param, std::move(table),
                                coalesce_key_for(s.drag_node, s.drag_param));
            !st)
          s.message = st.error().to_string();
      }
    }
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      s.drag_node.clear();
      doc.end_coalescing();
    }
    return;
  }
  if (!is_hovered) return;
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
      ImGui::IsMouseDragging(ImGuiMouseButton_Right)) {
    if (s.camera.is_fly)
      s.camera.orbit(io.MouseDelta.x * 0.25f, io.MouseDelta.y * 0.25f);
    else
      s.camera.orbit(io.MouseDelta.x * 0.4f, io.MouseDelta.y * 0.4f);
  }
  if (ImGui::IsMouseDragging(ImGuiMouseButton_Middle))
    s.camera.pan(io.MouseDelta.x, io.MouseDelta.y, size.y);
  if (io.MouseWheel != 0) s.camera.dolly(io.MouseWheel);
  if (s.camera.is_fly && !io.WantTextInput) {
    const float speed = (io.KeyShift ? 2000.0f : 500.0f) * io.DeltaTime;  // cm per second
    glm::vec3 move(0);
    if (ImGui::IsKeyDown('W')) move.z += speed;
    if (ImGui::IsKeyDown('S')) move.z -= speed;
    if (ImGui::IsKeyDown('D')) move.x += speed;
    if (ImGui::IsKeyDown('A')) move.x -= speed;
    if (ImGui::IsKeyDown('E')) move.y += speed;
    if (ImGui::IsKeyDown('Q')) move.y -= speed;
    s.camera.fly(move);
  }
}

}  // namespace grotto::editor
