#include "editor/viewport/viewport.hpp"

#include <imgui.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

#include "editor/platform/draw_callbacks.hpp"
#include "editor/platform/gl.hpp"
#include "editor/viewport/coarse_mesh.hpp"

namespace grotto::editor {

void Viewport::update(const Document& doc, const std::shared_ptr<const LiveResult>& result,
                      const std::string& display_node) {
  (void)doc;
  if (!result || (result == shown_ && display_node == shown_display_)) return;
  // Its time comes out of this frame's picture budget (draw_picture).
  const auto begin = std::chrono::steady_clock::now();
  struct AddTime {
    double& total;
    std::chrono::steady_clock::time_point begin;
    ~AddTime() {
      total += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - begin)
                   .count();
    }
  } add_time{update_ms_, begin};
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
  scene_result_ = result;
  scene_outputs_ = displayed_outputs(*result->graph, display_node);
  ++scene_generation_;
  if (renderer_) renderer_->set_scene(scene_);
  if (!state_.is_framed && !scene_.is_empty) {
    state_.camera.frame(scene_.bounds_min, scene_.bounds_max);
    state_.is_framed = true;
  }
}

// The picture of the scene as an image item of `size` pixels; true when the mouse is over it.
bool Viewport::draw_picture(ImVec2 size) {
  const ViewportState& s = state_;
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
  // While the camera moves over a big scene, a coarse picture follows it in every frame (its
  // buffers are built in the background the first time the camera moves after a new scene);
  // once the camera rests, the full picture is drawn in slices over the coarse one.
  const bool is_moving =
      has_picture_ && !std::equal(key.begin(), key.end() - 1, previous_key_.begin());
  previous_key_ = key;
  if (is_moving && coarse_requested_ != scene_generation_) {
    coarse_requested_ = scene_generation_;
    if (auto targets = coarse_targets(scene_, kCoarseTriangleBudget); !targets.empty())
      coarse_builder_.request(scene_, std::move(targets), scene_generation_);
  }
  // The renderer drops coarse buffers with each new scene (set_scene).
  if (auto coarse = coarse_builder_.take(); coarse && coarse->generation == scene_generation_)
    renderer_->set_coarse(scene_, coarse->indices);
  const bool is_coarse = is_moving && renderer_->has_coarse();
  auto start = [&](bool coarse) {
    renderer_->start(static_cast<int>(size.x), static_cast<int>(size.y), s.camera, s.options,
                     coarse);
    drawn_key_ = key;
    drawn_revision_ = shown_revision_;
    is_drawing_coarse_ = coarse;
  };
  if (is_coarse) {
    start(true);
  } else if ((key != drawn_key_ || !has_picture_ || is_picture_coarse_) &&
             !renderer_->is_drawing()) {
    // A full picture in progress is finished (in slices, a few milliseconds a frame) before the
    // next one starts: while the camera moves over a big scene without coarse buffers yet, the
    // view lags by one picture but never freezes.
    start(false);
  }
  const auto step_begin = std::chrono::steady_clock::now();
  // A coarse picture is drawn whole: it is small by construction.
  constexpr double kWholePictureMs = 1e9;
  // A frame that uploaded a new scene has spent part of its budget already.
  const bool is_finished = renderer_->step(
      is_coarse ? kWholePictureMs : std::max(frame_budget_ms_ - update_ms_, kMinSliceMs));
  update_ms_ = 0;
  picture_ms_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - step_begin)
          .count();
  if (is_finished) {
    has_picture_ = true;
    picture_revision_ = drawn_revision_;
    is_picture_coarse_ = is_drawing_coarse_;
  }
  // A failed evaluation keeps the scene: the picture on screen is that revision's.
  if (has_picture_ && !renderer_->is_drawing() && key == drawn_key_)
    picture_revision_ = shown_revision_;
  // The picture is copied straight into the window's framebuffer where the panel is, when ImGui
  // renders this draw list (an ImGui::Image would be a textured, blended quad: on software GL
  // a third of a frame's cost). The panel has no background of its own to draw under it.
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::Dummy(size);
  const std::array<float, 4> rect = {origin.x, origin.y, size.x, size.y};
  if (is_finished || rect != blit_rect_) {
    auto screen = [](const std::array<float, 4>& r) {
      return ScreenRect{r[0], r[1], r[0] + r[2], r[1] + r[3]};
    };
    changed_picture_ = united(changed_picture_, united(screen(blit_rect_), screen(rect)));
  }
  blit_rect_ = rect;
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
  return ImGui::IsItemHovered();
}

void Viewport::draw(Document& doc, const std::string& selected_node, bool is_busy,
                    PickedPoint& picked) {
  if (!renderer_) {
    renderer_ = std::make_unique<Renderer>();
    renderer_->set_scene(scene_);
  }
  ViewportState& s = state_;
  draw_toolbar(is_busy);

  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.x = std::max(size.x, 16.0f);
  size.y = std::max(size.y, 16.0f);
  if (!renderer_->ok()) {
    ImGui::TextWrapped("viewport renderer failed: %s", renderer_->error().c_str());
    return;
  }
  const bool is_hovered = draw_picture(size);
  ImGuiIO& io = ImGui::GetIO();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  if (s.is_nav_shown) draw_nav_overlay(dl, s.camera, origin, size, nav_);
  const ImVec2 m{io.MousePos.x - origin.x, io.MousePos.y - origin.y};
  const std::vector<Handle> handles = draw_handles(doc, selected_node, picked, origin, size);

  // Input: handle drags first, then the camera.
  if (is_hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left))
    if (const Handle* hit = pick_handle(handles, io.MousePos, picked))
      start_drag(doc, *hit, picked, m, size);
  if (!s.drag_node.empty()) {
    update_drag(doc, m, origin, size);
    return;
  }
  if (is_hovered) camera_input(size);
}

const OutputStats& Viewport::output_stats() const {
  if (stats_generation_ != scene_generation_) {
    stats_ = scene_result_ ? editor::output_stats(*scene_result_->graph, scene_result_->result,
                                                  scene_outputs_)
                           : OutputStats{};
    stats_generation_ = scene_generation_;
  }
  return stats_;
}

}  // namespace grotto::editor
