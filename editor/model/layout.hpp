// The canvas layout that is not node positions: reroute dots on links and comment frames. View
// state: saved in the graph file's top-level "view" object (graph/serialize.hpp), never in a
// Graph, a cache key or graph_content_hash. Top level only (not inside groups). No ImGui.
//
//   "view": {
//     "frames": [{"color": "#3a6ea5", "h": 300, "title": "Tunnel", "w": 520, "x": 0, "y": -40}],
//     "reroutes": [{"from": "noise.mesh", "points": [[640, 180]], "to": "boolean.solid"}]
//   }
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "graph/graph.hpp"

namespace grotto::editor {

struct CanvasPoint {
  double x = 0, y = 0;  // canvas units, as NodeUi
  bool operator==(const CanvasPoint&) const = default;
};

// The dots one link's drawn path goes through, in order from its output to its input.
struct RerouteLink {
  graph::Link link;
  std::vector<CanvasPoint> points;  // at least one
  bool operator==(const RerouteLink&) const = default;
};

// A titled, coloured rectangle drawn behind the nodes; dragging it moves the nodes inside.
struct Frame {
  std::string title;
  std::uint32_t rgb = 0x3a6ea5;  // 0xRRGGBB; written "#rrggbb"
  double x = 0, y = 0;  // top-left corner, canvas units
  double w = 400, h = 240;  // size, canvas units, at least kMinFrameSize
  bool operator==(const Frame&) const = default;
};

struct Layout {
  std::vector<Frame> frames;  // drawn in this order (later ones on top)
  std::vector<RerouteLink> reroutes;  // sorted by link, one entry per link
  bool empty() const { return frames.empty() && reroutes.empty(); }
  bool operator==(const Layout&) const = default;
  // The dots of `link`, or null when it has none.
  const RerouteLink* find(const graph::Link& link) const;
};

inline constexpr double kMinFrameSize = 60;
inline constexpr std::size_t kMaxFrames = 1000;
inline constexpr std::size_t kMaxReroutePoints = 10000;  // over all links
inline constexpr std::size_t kMaxFrameTitle = 200;  // bytes

// Parses the "view" object's text ("" = empty layout). Untrusted: every problem is an error
// naming the field ("view.frames[1].color: ..."); unknown keys are refused.
graph::Expected<Layout> parse_layout(const std::string& view_json);
// The "view" object's text, keys sorted; "" for an empty layout.
std::string layout_json(const Layout& layout);
// Drops the reroutes of links `graph` does not have (a link removed takes its dots with it).
void prune_layout(Layout& layout, const graph::Graph& graph);

// Reroute edits on `layout` (Document::apply_layout makes each one undo step).
// Inserts a dot on `link` at canvas point `at`, as dot number `index` (0 = nearest the output;
// clamped to the end). Returns the index it got.
std::size_t add_reroute(Layout& layout, const graph::Link& link, CanvasPoint at, std::size_t index);
// Removes dot `index` of `link`; false when there is none.
bool remove_reroute(Layout& layout, const graph::Link& link, std::size_t index);
// Moves dot `index` of `link` to `at`; false when there is none.
bool move_reroute(Layout& layout, const graph::Link& link, std::size_t index, CanvasPoint at);

}  // namespace grotto::editor
