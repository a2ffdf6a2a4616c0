// What part of the window a frame changes, from its ImGui draw lists and the last frame's.
//
// On software GL (llvmpipe) a frame's fixed cost is pixels: ImGui's triangles over the whole
// window and the copy of the window to the X server, ~9 ms of a 17 ms frame while the camera
// orbits, although only the viewport's picture changed. When the window can show part of its
// back buffer (GLX_MESA_copy_sub_buffer, editor/platform/editor_window.cpp), the frame redraws
// and shows only the rectangle whose pixels can differ: the union of the clip rectangles of the
// draw lists that changed (where they were, and where they are), and what the caller adds
// (a picture blitted by a draw callback changes pixels without changing its list).
#pragma once

#include <imgui.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace grotto::editor {

// A rectangle in ImGui's screen coordinates (pixels, rows from the top); empty when x1 <= x0 or
// y1 <= y0.
struct ScreenRect {
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool is_empty() const { return x1 <= x0 || y1 <= y0; }
  float area() const { return is_empty() ? 0.0f : (x1 - x0) * (y1 - y0); }
  bool operator==(const ScreenRect&) const = default;
};
// The smallest rectangle holding both (an empty one adds nothing).
ScreenRect united(const ScreenRect& a, const ScreenRect& b);
ScreenRect intersected(const ScreenRect& a, const ScreenRect& b);
// Grown outward to whole pixels.
ScreenRect whole_pixels(const ScreenRect& r);

// What a frame redraws: a few disjoint whole-pixel rectangles (a camera moving in the viewport
// and a badge changing in the graph are two, not the rectangle spanning both).
constexpr std::size_t kMaxRects = 4;
// Adds `rect` (grown to whole pixels) to `rects`, merged with each one it overlaps or touches;
// past kMaxRects, the two whose union adds the least area are merged.
void add_rect(std::vector<ScreenRect>& rects, const ScreenRect& rect);

class FrameDamage {
 public:
  // Compares `data`'s draw lists with the last frame's (list by list, in order: vertices,
  // indices and commands, byte for byte) and keeps them for the next call. Returns the
  // rectangles of the display that this frame must redraw (add_rect), with `extra`; the whole
  // display after invalidate(), on the first frame, and when the display's size changed.
  // Of a list that changed, that is the triangles using the vertices that changed (the run
  // between the longest common prefix and suffix of its vertices), before and now, when every
  // other triangle and draw callback is drawn the same, in the same order, with the same clip
  // rectangle and texture (a node's badge in the graph); else all it drew and draws.
  std::vector<ScreenRect> update(const ImDrawData& data, const std::vector<ScreenRect>& extra);
  // The next update() returns the whole display (the window's pixels were lost: exposed).
  void invalidate() { is_valid_ = false; }

 private:
  // A draw command's state and its place in the list, without padding bytes.
  struct Command {
    float clip[4];
    const void* texture;
    unsigned int vertex_offset, index_offset, index_count;
    const void* callback;
    const void* callback_data;
    bool is_same_state(const Command& o) const;  // clip, texture, callback
  };
  struct List {  // a copy of one ImDrawList
    std::vector<ImDrawVert> vertices;
    std::vector<ImDrawIdx> indices;
    std::vector<Command> commands;
    ScreenRect bounds;  // where it draws on the display
  };
  struct Step {  // a triangle (vertex names) or a callback (-2), and its command
    std::int64_t a, b, c;
    std::size_t command;
  };
  static void copy(const ImDrawList& from, List& to, const ScreenRect& display);
  static ScreenRect triangle_box(const List& list, unsigned int vertex_offset,
                                 unsigned int first_index);
  static bool is_same(const List& a, const List& b);
  static void walk(const List& list, std::size_t first_changed, std::size_t end_changed,
                   const ScreenRect& display, std::vector<Step>& steps, ScreenRect& area);
  // Between two frames of one list: true, with `area` covering the changed triangles (before
  // and now), when all its other triangles and callbacks are drawn the same in the same order.
  bool changed_part(const List& before, const List& now, const ScreenRect& display,
                    ScreenRect& area);

  bool is_valid_ = false;
  ImVec2 display_size_{0, 0};
  std::vector<List> lists_;
  List scratch_;
  std::vector<Step> steps_before_, steps_now_;
};

// Clips every command of `data` to `rect`: ImGui's OpenGL backend then draws nothing outside it
// (commands left empty are skipped; draw callbacks scissor to their clip rectangle).
void clip_draw_data(ImDrawData& data, const ScreenRect& rect);

}  // namespace grotto::editor
