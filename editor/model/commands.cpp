#include "editor/model/commands.hpp"

#include <algorithm>
#include <cassert>
#include <cctype>
#include <functional>
#include <map>

#include "graph/serialize.hpp"

namespace grotto::editor {

std::string id_base_for_type(const std::string& type_id) {
  std::string out;
  for (std::size_t i = 0; i < type_id.size(); ++i) {
    const auto c = static_cast<unsigned char>(type_id[i]);
    if (std::isupper(c) && i > 0 && !std::isupper(static_cast<unsigned char>(type_id[i - 1])))
      out += '_';
    out += static_cast<char>(std::tolower(c));
  }
  return out;
}

std::string unique_node_id(const graph::Graph& graph, const std::string& base) {
  std::string clean;
  for (char c : base)
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') clean += c;
  if (clean.empty()) clean = "node";
  if (clean.size() > 48) clean.resize(48);
  if (!graph.find_node(clean)) return clean;
  // Strip an existing "_N" suffix so copies of "noise_2" become "noise_3", not "noise_2_2".
  std::string stem = clean;
  if (const auto u = stem.rfind('_');
      u != std::string::npos && u + 1 < stem.size() &&
      stem.find_first_not_of("0123456789", u + 1) == std::string::npos)
    stem.resize(u);
  for (int n = 2;; ++n) {
    std::string id = stem + "_" + std::to_string(n);
    if (!graph.find_node(id)) return id;
  }
}

graph::Expected<std::string> add_node(Document& doc, const std::string& type, double x, double y) {
  const std::string id = unique_node_id(doc.shown(), id_base_for_type(type));
  auto s = doc.apply("Add " + type, [&](graph::Graph& g) -> graph::Status {
    if (auto st = g.add_node(id, type); !st) return st;
    return g.set_ui(id, {x, y});
  });
  if (!s) return s.error();
  return id;
}

graph::Status remove_nodes(Document& doc, const std::vector<std::string>& ids) {
  if (ids.empty()) return graph::ok_status();
  return doc.apply(ids.size() == 1 ? "Delete " + ids[0] : "Delete nodes", [&](graph::Graph& g) {
    for (const auto& id : ids)
      if (g.find_node(id))
        if (auto st = g.remove_node(id); !st) return st;
    return graph::ok_status();
  });
}

graph::Status connect(Document& doc, const graph::Link& link) {
  return doc.apply("Connect " + link.from.to_string() + " -> " + link.to.to_string(),
                   [&](graph::Graph& g) { return g.connect(link); });
}

graph::Status disconnect(Document& doc, const graph::Link& link) {
  return doc.apply("Disconnect " + link.to.to_string(),
                   [&](graph::Graph& g) { return g.disconnect(link); });
}

std::string coalesce_key_for(const std::string& node, const std::string& param) {
  return "set:" + node + "." + param;
}

graph::Status set_param(Document& doc, const std::string& node, const std::string& param,
                        graph::ParamValue value, const std::string& coalesce_key) {
  if (const auto* n = doc.shown().find_node(node)) {
    const auto it = n->params.find(param);
    if (it != n->params.end() && it->second == value) return graph::ok_status();  // no-op step
  }
  return doc.apply(
      "Set " + node + "." + param, [&](graph::Graph& g) { return g.set_param(node, param, value); },
      coalesce_key);
}

graph::Status reset_param(Document& doc, const std::string& node, const std::string& param) {
  const auto* n = doc.shown().find_node(node);
  if (!n) return graph::node_error(node, "is not in the graph");
  const auto* p = doc.shown().decl(*n).find_param(param);
  if (!p) return graph::param_error(node, param, "is not a parameter of this node");
  return set_param(doc, node, param, p->default_value);
}

graph::Status move_nodes(Document& doc, const std::vector<std::string>& ids, double dx, double dy,
                         const std::string& coalesce_key) {
  return doc.apply(
      "Move nodes",
      [&](graph::Graph& g) {
        for (const auto& id : ids)
          if (const auto* n = g.find_node(id))
            if (auto st = g.set_ui(id, {n->ui.x + dx, n->ui.y + dy}); !st) return st;
        return graph::ok_status();
      },
      coalesce_key);
}

std::string copy_nodes(const graph::Graph& graph, const std::vector<std::string>& ids) {
  graph::Graph part(graph.registry());
  for (const auto& id : ids) {
    const auto* n = graph.find_node(id);
    if (!n || part.find_node(id)) continue;
    // The source graph's values already passed these checks, so they cannot fail here.
    [[maybe_unused]] auto a = part.add_node(id, n->type);
    assert(a.ok() && "copy_nodes: a node of the graph must be addable");
    for (const auto& [name, value] : n->params) (void)part.set_param(id, name, value);
    (void)part.set_ui(id, n->ui);
  }
  for (const auto& l : graph.links())
    if (part.find_node(l.from.node) && part.find_node(l.to.node)) (void)part.connect(l);
  return graph::save_graph(part);
}

graph::Expected<std::vector<std::string>> paste_nodes(Document& doc, const std::string& text,
                                                      double dx, double dy) {
  auto loaded = graph::load_graph(text, doc.registry());
  if (!loaded) return loaded.error();
  const graph::Graph& src = loaded.value();
  std::vector<std::string> new_ids;
  auto s = doc.apply("Paste", [&](graph::Graph& g) -> graph::Status {
    new_ids.clear();
    std::map<std::string, std::string> renamed;
    for (const auto& [id, n] : src.nodes()) {
      const std::string new_id = unique_node_id(g, id);
      if (auto st = g.add_node(new_id, n.type); !st) return st;
      for (const auto& [name, value] : n.params)
        if (auto st = g.set_param(new_id, name, value); !st) return st;
      if (auto st = g.set_ui(new_id, {n.ui.x + dx, n.ui.y + dy}); !st) return st;
      renamed[id] = new_id;
      new_ids.push_back(new_id);
    }
    for (const auto& l : src.links())
      if (auto st =
              g.connect({{renamed[l.from.node], l.from.port}, {renamed[l.to.node], l.to.port}});
          !st)
        return st;
    return graph::ok_status();
  });
  if (!s) return s.error();
  return new_ids;
}

graph::Expected<std::vector<std::string>> paste_nodes_at(Document& doc, const std::string& text,
                                                         double x, double y) {
  auto loaded = graph::load_graph(text, doc.registry());
  if (!loaded) return loaded.error();
  double min_x = 0, min_y = 0;
  bool is_first = true;
  for (const auto& [id, n] : loaded.value().nodes()) {
    min_x = is_first ? n.ui.x : std::min(min_x, n.ui.x);
    min_y = is_first ? n.ui.y : std::min(min_y, n.ui.y);
    is_first = false;
  }
  return paste_nodes(doc, text, x - min_x, y - min_y);
}

graph::Status duplicate_selection(Document& doc, double dx, double dy) {
  const std::vector<std::string> ids(doc.selection().begin(), doc.selection().end());
  if (ids.empty()) return graph::ok_status();
  auto pasted = paste_nodes(doc, copy_nodes(doc.shown(), ids), dx, dy);
  if (!pasted) return pasted.error();
  doc.selection() = Selection(pasted.value().begin(), pasted.value().end());
  return graph::ok_status();
}

graph::Table insert_row_after(const graph::Table& table, std::size_t row, int position_column,
                              int tangent_column) {
  assert(row < table.rows.size() && "insert_row_after needs an existing row");
  graph::Table out = table;
  std::vector<graph::Cell> added = table.rows[row];
  auto position = [&](std::size_t r) -> const graph::Vec3* {
    return position_column < 0 ? nullptr
                               : std::get_if<graph::Vec3>(&table.rows[r][position_column]);
  };
  if (const graph::Vec3* p = position(row)) {
    graph::Vec3 q{p->x + 100, p->y, p->z};
    if (row + 1 < table.rows.size()) {
      if (const graph::Vec3* next = position(row + 1))
        q = {(p->x + next->x) / 2, (p->y + next->y) / 2, (p->z + next->z) / 2};
    } else if (row > 0) {
      if (const graph::Vec3* prev = position(row - 1))
        q = {2 * p->x - prev->x, 2 * p->y - prev->y, 2 * p->z - prev->z};
    }
    added[position_column] = q;
    if (tangent_column >= 0) added[tangent_column] = std::monostate{};
  }
  out.rows.insert(out.rows.begin() + static_cast<std::ptrdiff_t>(row) + 1, std::move(added));
  return out;
}

graph::Status rename_node(Document& doc, const std::string& id, const std::string& new_id) {
  if (id == new_id) return graph::ok_status();
  auto st = doc.apply("Rename " + id + " to " + new_id, [&](graph::Graph& g) {
    const graph::Node* n = g.find_node(id);
    if (!n) return graph::Status(graph::node_error(id, "no such node"));
    const graph::Node old = *n;
    std::vector<graph::Link> links;
    for (const auto& l : g.links())
      if (l.from.node == id || l.to.node == id) links.push_back(l);
    if (auto s = g.add_node(new_id, old.type); !s) return s;
    for (const auto& [name, value] : old.params)
      if (auto s = g.set_param(new_id, name, value); !s) return s;
    if (auto s = g.set_ui(new_id, old.ui); !s) return s;
    if (auto s = g.remove_node(id); !s) return s;
    for (auto l : links) {
      if (l.from.node == id) l.from.node = new_id;
      if (l.to.node == id) l.to.node = new_id;
      if (auto s = g.connect(l); !s) return s;
    }
    return graph::ok_status();
  });
  if (st && doc.selection().erase(id)) doc.selection().insert(new_id);
  return st;
}

namespace {

graph::Status frame_edit(Document& doc, std::size_t index, const std::string& label,
                         const std::function<void(Frame&)>& edit,
                         const std::string& coalesce_key = "") {
  return doc.apply_layout(
      label,
      [&](Layout& layout) -> graph::Status {
        if (index >= layout.frames.size())
          return graph::Error{"", "", "", "there is no frame " + std::to_string(index)};
        edit(layout.frames[index]);
        return graph::ok_status();
      },
      coalesce_key);
}

graph::Status check_title(const std::string& title) {
  if (title.size() > kMaxFrameTitle)
    return graph::Error{"", "", "", "a frame title has at most 200 bytes; shorten it"};
  return graph::ok_status();
}

}  // namespace

graph::Expected<std::size_t> add_frame(Document& doc, Frame frame) {
  if (auto st = check_title(frame.title); !st) return st.error();
  frame.w = std::max(frame.w, kMinFrameSize);
  frame.h = std::max(frame.h, kMinFrameSize);
  std::size_t index = 0;
  auto st = doc.apply_layout("Add frame", [&](Layout& layout) -> graph::Status {
    if (layout.frames.size() >= kMaxFrames)
      return graph::Error{"", "", "", "the graph has 1000 frames already"};
    index = layout.frames.size();
    layout.frames.push_back(frame);
    return graph::ok_status();
  });
  if (!st) return st.error();
  return index;
}

graph::Status move_frame(Document& doc, std::size_t index, const std::vector<std::string>& ids,
                         double dx, double dy, const std::string& coalesce_key) {
  return doc.apply_top(
      "Move frame",
      [&](graph::Graph& g) {
        for (const auto& id : ids)
          if (const auto* n = g.find_node(id))
            if (auto st = g.set_ui(id, {n->ui.x + dx, n->ui.y + dy}); !st) return st;
        return graph::ok_status();
      },
      coalesce_key,
      [&](Layout& layout) -> graph::Status {
        if (index >= layout.frames.size())
          return graph::Error{"", "", "", "there is no frame " + std::to_string(index)};
        layout.frames[index].x += dx;
        layout.frames[index].y += dy;
        return graph::ok_status();
      });
}

graph::Status resize_frame(Document& doc, std::size_t index, double w, double h,
                           const std::string& coalesce_key) {
  return frame_edit(
      doc, index, "Resize frame",
      [&](Frame& f) {
        f.w = std::max(w, kMinFrameSize);
        f.h = std::max(h, kMinFrameSize);
      },
      coalesce_key);
}

graph::Status edit_frame(Document& doc, std::size_t index, const std::string& title,
                         std::uint32_t rgb) {
  if (auto st = check_title(title); !st) return st;
  return frame_edit(doc, index, "Edit frame", [&](Frame& f) {
    f.title = title;
    f.rgb = rgb & 0xffffff;
  });
}

graph::Status remove_frame(Document& doc, std::size_t index) {
  return doc.apply_layout("Delete frame", [&](Layout& layout) -> graph::Status {
    if (index >= layout.frames.size())
      return graph::Error{"", "", "", "there is no frame " + std::to_string(index)};
    layout.frames.erase(layout.frames.begin() + static_cast<std::ptrdiff_t>(index));
    return graph::ok_status();
  });
}

}  // namespace grotto::editor
