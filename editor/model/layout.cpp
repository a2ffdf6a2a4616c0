#include "editor/model/layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace grotto::editor {
namespace {

using nlohmann::json;

graph::Error view_error(const std::string& where, const std::string& what) {
  return graph::Error{"", "", "", where + ": " + what};
}

// Positions within what NodeUi allows in a file (graph/serialize.cpp).
constexpr double kMaxCoordinate = 1e9;

graph::Expected<double> coordinate(const json& j, const std::string& where) {
  if (!j.is_number()) return view_error(where, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || std::fabs(v) > kMaxCoordinate)
    return view_error(where, "is out of range (at most 1e9 either way)");
  return v;
}

graph::Status check_keys(const json& j, const std::string& where,
                         const std::vector<std::string>& known) {
  if (!j.is_object()) return view_error(where, "must be an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (std::find(known.begin(), known.end(), it.key()) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      return view_error(where,
                        "unknown key \"" + it.key().substr(0, 64) + "\" (expected " + list + ")");
    }
  return graph::ok_status();
}

graph::Expected<graph::Endpoint> endpoint(const json& j, const std::string& where) {
  if (!j.is_string()) return view_error(where, "must be a string \"node.port\"");
  const std::string s = j.get<std::string>();
  const auto dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == s.size())
    return view_error(where, "must be \"node.port\", not \"" + s.substr(0, 64) + "\"");
  return graph::Endpoint{s.substr(0, dot), s.substr(dot + 1)};
}

graph::Expected<std::uint32_t> colour(const json& j, const std::string& where) {
  const std::string expected = "must be a colour \"#rrggbb\"";
  if (!j.is_string()) return view_error(where, expected);
  const std::string s = j.get<std::string>();
  if (s.size() != 7 || s[0] != '#' ||
      s.find_first_not_of("0123456789abcdefABCDEF", 1) != std::string::npos)
    return view_error(where, expected + ", not \"" + s.substr(0, 16) + "\"");
  return static_cast<std::uint32_t>(std::stoul(s.substr(1), nullptr, 16));
}

graph::Expected<Frame> parse_frame(const json& j, const std::string& at) {
  if (auto st = check_keys(j, at, {"color", "h", "title", "w", "x", "y"}); !st) return st.error();
  Frame f;
  for (const char* key : {"x", "y", "w", "h"}) {
    if (!j.contains(key)) return view_error(at, std::string("has no \"") + key + "\"");
    auto v = coordinate(j[key], at + "." + key);
    if (!v) return v.error();
    (key[0] == 'x' ? f.x : key[0] == 'y' ? f.y : key[0] == 'w' ? f.w : f.h) = v.value();
  }
  if (f.w < kMinFrameSize || f.h < kMinFrameSize)
    return view_error(at, "is smaller than 60 x 60 canvas units");
  if (j.contains("title")) {
    if (!j["title"].is_string()) return view_error(at + ".title", "must be a string");
    f.title = j["title"].get<std::string>();
    if (f.title.size() > kMaxFrameTitle)
      return view_error(at + ".title", "is longer than 200 bytes");
  }
  if (j.contains("color")) {
    auto c = colour(j["color"], at + ".color");
    if (!c) return c.error();
    f.rgb = c.value();
  }
  return f;
}

graph::Expected<RerouteLink> parse_reroute(const json& j, const std::string& at) {
  if (auto st = check_keys(j, at, {"from", "points", "to"}); !st) return st.error();
  RerouteLink r;
  for (const char* key : {"from", "to"}) {
    if (!j.contains(key)) return view_error(at, std::string("has no \"") + key + "\"");
    auto e = endpoint(j[key], at + "." + key);
    if (!e) return e.error();
    (key[0] == 'f' ? r.link.from : r.link.to) = e.value();
  }
  const auto points = j.find("points");
  if (points == j.end() || !points->is_array() || points->empty())
    return view_error(at + ".points", "must be a non-empty array of [x, y] canvas points");
  for (std::size_t i = 0; i < points->size(); ++i) {
    const std::string where = at + ".points[" + std::to_string(i) + "]";
    const json& p = (*points)[i];
    if (!p.is_array() || p.size() != 2) return view_error(where, "must be [x, y]");
    auto x = coordinate(p[0], where + "[0]");
    if (!x) return x.error();
    auto y = coordinate(p[1], where + "[1]");
    if (!y) return y.error();
    r.points.push_back({x.value(), y.value()});
  }
  return r;
}

}  // namespace

const RerouteLink* Layout::find(const graph::Link& link) const {
  const auto it =
      std::lower_bound(reroutes.begin(), reroutes.end(), link,
                       [](const RerouteLink& r, const graph::Link& l) { return r.link < l; });
  return it != reroutes.end() && it->link == link ? &*it : nullptr;
}

graph::Expected<Layout> parse_layout(const std::string& view_json) {
  Layout layout;
  if (view_json.empty()) return layout;
  const json view = json::parse(view_json, nullptr, false);
  if (auto st = check_keys(view, "view", {"frames", "reroutes"}); !st) return st.error();
  if (const auto frames = view.find("frames"); frames != view.end()) {
    if (!frames->is_array()) return view_error("view.frames", "must be an array");
    if (frames->size() > kMaxFrames)
      return view_error("view.frames", "has " + std::to_string(frames->size()) +
                                           " frames; at most 1000 are allowed");
    for (std::size_t i = 0; i < frames->size(); ++i) {
      auto f = parse_frame((*frames)[i], "view.frames[" + std::to_string(i) + "]");
      if (!f) return f.error();
      layout.frames.push_back(std::move(f).value());
    }
  }
  if (const auto reroutes = view.find("reroutes"); reroutes != view.end()) {
    if (!reroutes->is_array()) return view_error("view.reroutes", "must be an array");
    std::size_t point_count = 0;
    for (std::size_t i = 0; i < reroutes->size(); ++i) {
      const std::string at = "view.reroutes[" + std::to_string(i) + "]";
      auto r = parse_reroute((*reroutes)[i], at);
      if (!r) return r.error();
      point_count += r.value().points.size();
      if (point_count > kMaxReroutePoints)
        return view_error("view.reroutes", "has more than 10000 dots");
      if (layout.find(r.value().link))
        return view_error(at, "repeats the link " + r.value().link.from.to_string() + " -> " +
                                  r.value().link.to.to_string() + "; give it one entry");
      const auto pos =
          std::lower_bound(layout.reroutes.begin(), layout.reroutes.end(), r.value().link,
                           [](const RerouteLink& a, const graph::Link& l) { return a.link < l; });
      layout.reroutes.insert(pos, std::move(r).value());
    }
  }
  return layout;
}

std::string layout_json(const Layout& layout) {
  if (layout.empty()) return "";
  json view = json::object();
  if (!layout.frames.empty()) {
    json frames = json::array();
    for (const auto& f : layout.frames) {
      char rgb[8];
      std::snprintf(rgb, sizeof rgb, "#%06x", static_cast<unsigned>(f.rgb & 0xffffff));
      frames.push_back(
          {{"color", rgb}, {"h", f.h}, {"title", f.title}, {"w", f.w}, {"x", f.x}, {"y", f.y}});
    }
    view["frames"] = std::move(frames);
  }
  if (!layout.reroutes.empty()) {
    json reroutes = json::array();
    for (const auto& r : layout.reroutes) {
      json points = json::array();
      for (const auto& p : r.points) points.push_back({p.x, p.y});
      reroutes.push_back({{"from", r.link.from.to_string()},
                          {"points", std::move(points)},
                          {"to", r.link.to.to_string()}});
    }
    view["reroutes"] = std::move(reroutes);
  }
  return view.dump();
}

void prune_layout(Layout& layout, const graph::Graph& graph) {
  const auto& links = graph.links();  // sorted
  std::erase_if(layout.reroutes, [&](const RerouteLink& r) {
    return !std::binary_search(links.begin(), links.end(), r.link);
  });
}

std::size_t add_reroute(Layout& layout, const graph::Link& link, CanvasPoint at,
                        std::size_t index) {
  auto it = std::lower_bound(layout.reroutes.begin(), layout.reroutes.end(), link,
                             [](const RerouteLink& r, const graph::Link& l) { return r.link < l; });
  if (it == layout.reroutes.end() || it->link != link) it = layout.reroutes.insert(it, {link, {}});
  index = std::min(index, it->points.size());
  it->points.insert(it->points.begin() + static_cast<std::ptrdiff_t>(index), at);
  return index;
}

bool remove_reroute(Layout& layout, const graph::Link& link, std::size_t index) {
  const auto it = std::find_if(layout.reroutes.begin(), layout.reroutes.end(),
                               [&](const RerouteLink& r) { return r.link == link; });
  if (it == layout.reroutes.end() || index >= it->points.size()) return false;
  it->points.erase(it->points.begin() + static_cast<std::ptrdiff_t>(index));
  if (it->points.empty()) layout.reroutes.erase(it);
  return true;
}

bool move_reroute(Layout& layout, const graph::Link& link, std::size_t index, CanvasPoint at) {
  const auto it = std::find_if(layout.reroutes.begin(), layout.reroutes.end(),
                               [&](const RerouteLink& r) { return r.link == link; });
  if (it == layout.reroutes.end() || index >= it->points.size()) return false;
  it->points[index] = at;
  return true;
}

}  // namespace grotto::editor
