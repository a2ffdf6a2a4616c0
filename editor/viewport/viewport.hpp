// The viewport panel: the displayed output drawn by the Renderer, the cameras, and the spline
// control points and tangent handles, draggable in 3D. A drag is Graph::set_param on the node's
// control-point table through the command stack (one undo step per drag).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <imgui.h>

#include "editor/model/document.hpp"
#include "editor/model/live_eval.hpp"
#include "editor/model/picked_point.hpp"
#include "editor/platform/frame_damage.hpp"
#include "editor/viewport/camera.hpp"
#include "editor/viewport/coarse_mesh.hpp"
#include "editor/viewport/nav_overlay.hpp"
#include "editor/viewport/output_stats.hpp"
#include "editor/viewport/renderer.hpp"
#include "editor/viewport/scene.hpp"

namespace grotto::editor {

struct ViewportState {
  Camera camera;
  ViewOptions options;
  bool is_framed = false;  // framed the first scene already
  // Handle drag in progress.
  std::string drag_node, drag_param;
  int drag_row = -1;
  bool is_drag_tangent = false;
  glm::vec3 drag_start_world{0}, drag_plane_normal{0};
  glm::vec3 drag_grab_offset{0};
  int axis = -1;  // -1 free (view plane), 0 X, 1 Y, 2 Z
  std::string message;
  // The navigation overlay: shown, and the Navigation node the editor adds to what it
  // evaluates (set by whoever submits the graph).
  bool is_nav_shown = false;
  std::string nav_node;
  // The toolbar's toggles' screen rectangles, by name ("viewport.curve", "viewport.navmesh"),
  // for --test-dir.
  std::map<std::string, std::array<float, 4>> toggle_rects;
};

// A control point or tangent handle on screen.
struct Handle {
  ControlTable table;
  int row = -1;
  bool is_tangent = false;
  glm::vec3 world{0};
  ImVec2 screen;
};
// Radii in pixels, sized by spacing on screen: 128 points of a long cave at frame-all zoom must
// not cover it. A third of the distance to the nearest neighbour on the curve, 2..6 px (up to 7
// for the selected node); tangent handles 4 px.
std::vector<float> handle_radii(const std::vector<Handle>& handles, const std::string& selected);
// The handle under `mouse`, within 10 px: the picked point first, then tangent handles (one near
// its own point stays draggable), then the nearest. Null when none is in reach.
const Handle* pick_handle(const std::vector<Handle>& handles, ImVec2 mouse,
                          const PickedPoint& picked);

class Viewport {
 public:
  Viewport() = default;
  // Uploads a new evaluation result when it differs from the one shown. When the result failed
  // the last good scene stays, marked stale (is_stale(), with the first failure's message).
  void update(const Document& doc, const std::shared_ptr<const LiveResult>& result,
              const std::string& display_node);
  // Draws the panel into the current ImGui window and handles its input. Pressing a control
  // point picks it (`picked`, shared with the inspector's table); the picked point is drawn
  // ringed and wins over overlapping handles.
  void draw(Document& doc, const std::string& selected_node, bool is_busy, PickedPoint& picked);

  ViewportState& state() { return state_; }
  const ViewportState& state() const { return state_; }
  const Scene& scene() const { return scene_; }
  const NavOverlay& nav() const { return nav_; }
  // The revision of the result in the scene (uploaded; its picture may still be drawn).
  std::uint64_t shown_revision() const { return shown_revision_; }
  // The revision of the result whose picture is finished and on screen (for latency
  // measurements and the test hook).
  std::uint64_t picture_revision() const { return picture_revision_; }
  // A picture is being drawn in slices: keep drawing frames.
  bool is_drawing() const { return renderer_ && renderer_->is_drawing(); }
  // The picture on screen is a coarse one, drawn while the camera moves (coarse_mesh.hpp).
  bool is_picture_coarse() const { return is_picture_coarse_; }
  // Where the picture on screen changed since the last call (a new picture finished, or the
  // panel moved or resized), else empty: its pixels change without its draw list changing
  // (EditorWindow::end_frame).
  ScreenRect take_changed_picture() {
    const ScreenRect r = changed_picture_;
    changed_picture_ = {};
    return r;
  }
  // How long each frame may spend drawing the picture (--screenshot draws it whole).
  void set_frame_budget_ms(double ms) { frame_budget_ms_ = ms; }
  // How long the last draw() spent drawing the picture's slices, in ms.
  double picture_ms() const { return picture_ms_; }
  // The scene is an older, good evaluation kept because the newest one failed.
  bool is_stale() const { return !stale_reason_.empty(); }
  const std::string& stale_reason() const { return stale_reason_; }
  // The spreadsheet's statistics of the outputs the scene shows (computed on the first call
  // after the scene changed: one pass over its vertices and instances).
  const OutputStats& output_stats() const;

 private:
  // The parts of draw(), in the order it calls them: viewport_toolbar.cpp, the picture (here),
  // viewport_handles.cpp, viewport_drag.cpp, viewport_camera.cpp.
  void draw_toolbar(bool is_busy);
  bool draw_picture(ImVec2 size);
  std::vector<Handle> draw_handles(const Document& doc, const std::string& selected_node,
                                   const PickedPoint& picked, ImVec2 origin, ImVec2 size);
  // `mouse` is relative to the picture's top-left corner `origin`.
  void start_drag(Document& doc, const Handle& hit, PickedPoint& picked, ImVec2 mouse, ImVec2 size);
  void update_drag(Document& doc, ImVec2 mouse, ImVec2 origin, ImVec2 size);
  void camera_input(ImVec2 size);

  std::unique_ptr<Renderer> renderer_;
  ViewportState state_;
  Scene scene_;
  NavOverlay nav_;  // from the shown result, when state_.is_nav_shown
  std::shared_ptr<const LiveResult> shown_;
  std::string shown_display_;
  std::uint64_t shown_revision_ = 0;
  std::string stale_reason_;  // why the scene is stale ("" = it is the newest result)
  std::uint64_t scene_generation_ = 0;  // bumped on every uploaded scene
  std::shared_ptr<const LiveResult> scene_result_;  // the result scene_ was built from
  std::vector<graph::Endpoint> scene_outputs_;  // the outputs of it scene_ shows
  mutable OutputStats stats_;  // of scene_outputs_, as of stats_generation_
  mutable std::uint64_t stats_generation_ = ~std::uint64_t{0};
  std::array<float, 16> drawn_key_{};  // camera, options, size, scene of the last picture started
  std::array<float, 16> previous_key_{};  // the same, as of the last frame
  bool is_drawing_coarse_ = false;  // the picture in progress is a coarse one
  bool is_picture_coarse_ = false;  // the finished picture on screen is a coarse one
  CoarseBuilder coarse_builder_;
  std::uint64_t coarse_requested_ = 0;  // scene_generation_ coarse buffers were requested for
  bool has_picture_ = false;  // a picture was finished
  std::uint64_t drawn_revision_ = 0;  // shown_revision_ when the picture in progress started
  std::uint64_t picture_revision_ = 0;  // the revision whose scene the finished picture shows
  double frame_budget_ms_ = 12;
  double update_ms_ = 0;  // spent in update() since the last picture step
  static constexpr double kMinSliceMs = 1;
  double picture_ms_ = 0;
  std::array<float, 4> blit_rect_{};  // where the picture goes: x, y, width, height (ImGui px)
  ScreenRect changed_picture_;
};

}  // namespace grotto::editor
