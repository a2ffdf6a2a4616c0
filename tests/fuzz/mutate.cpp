#include "tests/fuzz/mutate.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

namespace grotto::fuzz {

using nlohmann::json;

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

std::uint64_t Rng::below(std::uint64_t count) { return next() % count; }

bool Rng::chance(double p) { return uniform() < p; }

NodeDecls parse_node_decls(const json& nodes_json) {
  NodeDecls decls;
  for (const json& node : nodes_json.at("nodes")) {
    auto& params = decls[node.at("type").get<std::string>()];
    for (const json& p : node.at("params")) params[p.at("name").get<std::string>()] = p;
  }
  return decls;
}

namespace {

constexpr const char* kAxes[3] = {"x", "y", "z"};

// Coordinates a designer types or drags to (issue 11: 65536 crashed the Boolean), all inside the
// Spline's declared +-1e7 cm.
constexpr double kFarCoords[] = {65536.0, -65536.0, 100000.0, -250000.0, 1e6, 1e7, -1e7};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Four significant digits: what a slider shows, and regression files stay readable.
double round_to_display(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return std::strtod(buf, nullptr);
}

std::string text_of(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

// A node of the graph, possibly inside groups (format version 2): where its JSON is, and its
// id path for edit descriptions ("passage_main/spline").
struct NodeRef {
  json::json_pointer at;  // the node object
  std::string label;
};

// One fuzzed param of one node of the graph.
struct ParamRef {
  NodeRef node;
  std::string param;
};

// Which params each node type exposes to the fuzzer. Rock, Stalactite, LoadMesh and ExportGltf
// are not fuzzed: they do not shape the cave (docs/fuzz.md).
const std::map<std::string, std::vector<std::string>>& fuzzed_params() {
  static const std::map<std::string, std::vector<std::string>> params = {
      {"Spline", {"subdivisions", "tangent_mode"}},
      {"Sweep", {"resolution", "outer_radius", "inner_radius", "texture_size", "ends"}},
      {"Noise", {"amplitude", "scale", "seed", "octaves"}},
      {"Scatter",
       {"spacing", "candidates", "inner_radius", "offset_fraction", "floor_density",
        "ceiling_density", "floor_scale", "ceiling_scale", "floor_up_blend", "ceiling_up_blend",
        "max_slope_deg", "seed"}},
      {"Boolean", {"enabled", "min_fragment"}},
  };
  return params;
}

class Mutator {
 public:
  Mutator(json graph, const NodeDecls& decls, Rng& rng)
      : graph_(std::move(graph)), decls_(decls), rng_(rng) {
    collect(json::json_pointer(), "", 0);
  }

  bool has_targets() const { return !splines_.empty() || !params_.empty(); }

  // One edit, described in `edits`. Point edits are a little over half of all edits.
  void edit_once(std::vector<std::string>& edits) {
    const bool is_point_edit = !splines_.empty() && (params_.empty() || rng_.chance(0.55));
    if (is_point_edit) return edits.push_back(point_edit());
    if (!sweeps_.empty() && rng_.chance(0.12)) return edits.push_back(sweep_radii_edit());
    edits.push_back(param_edit());
  }

  const json& graph() const { return graph_; }
  json take() && { return std::move(graph_); }

 private:
  // Every node of the graph at `body` (the file, or a group's "graph"), groups entered.
  void collect(const json::json_pointer& body, const std::string& prefix, int depth) {
    if (depth > 8 || !graph_[body].contains("nodes")) return;
    for (const auto& [id, node] : graph_[body].at("nodes").items()) {
      const json::json_pointer at = body / "nodes" / id;
      const std::string type = node.at("type").get<std::string>();
      if (type == "Group" && node.contains("graph")) {
        collect(at / "graph", prefix + id + "/", depth + 1);
        continue;
      }
      if (!decls_.count(type)) continue;
      const NodeRef ref{at, prefix + id};
      if (type == "Spline") splines_.push_back(ref);
      if (fuzzed_params().count(type)) {
        for (const std::string& p : fuzzed_params().at(type)) {
          if (decls_.at(type).count(p)) params_.push_back({ref, p});
        }
      }
      if (type == "Sweep") sweeps_.push_back(ref);
    }
  }

  // Where a param's value lives: in its node's params, or, when an exposed param of the
  // enclosing graph drives it, where that one's value lives (a group node's params, or the
  // file's interface default), so the edit is one a designer can make and the loader accepts.
  json& slot(const json::json_pointer& node_at, const std::string& param, const json& fallback) {
    const json::json_pointer body = node_at.parent_pointer().parent_pointer();
    const std::string target = node_at.back() + "." + param;
    json& graph_json = graph_[body];
    if (graph_json.contains("interface") && graph_json["interface"].contains("params")) {
      for (auto& [name, e] : graph_json["interface"]["params"].items()) {
        const json& drives = e.at("drives");
        const bool is_driver =
            drives.is_string() ? drives == target
                               : std::find(drives.begin(), drives.end(), target) != drives.end();
        if (!is_driver) continue;
        if (body.empty()) {
          if (!e.contains("default")) e["default"] = fallback;
          return e["default"];
        }
        const json def = e.contains("default") ? e["default"] : fallback;
        return slot(body.parent_pointer(), name, def);  // body is the group node's "graph"
      }
    }
    json& node = graph_[node_at];
    if (!node.contains("params")) node["params"] = json::object();
    if (!node["params"].contains(param)) node["params"][param] = fallback;
    return node["params"][param];
  }

  const json& decl_of(const NodeRef& node, const std::string& param) const {
    const std::string type = graph_[node.at].at("type").get<std::string>();
    return decls_.at(type).at(param);
  }

  // The declaration of one column of the Spline's `points` table.
  const json& column_of(const NodeRef& spline, const std::string& name) const {
    for (const json& col : decl_of(spline, "points").at("columns")) {
      if (col.at("name") == name) return col;
    }
    throw std::runtime_error("Spline points have no column \"" + name + "\"");
  }

  // The param's value in the graph, else its declared default.
  json& value_of(const NodeRef& node, const std::string& param) {
    return slot(node.at, param, decl_of(node, param).at("default"));
  }
  json current(const NodeRef& node, const std::string& param) { return value_of(node, param); }

  json& points_of(const NodeRef& spline) { return value_of(spline, "points"); }

  // A number in [lo, hi]: log-uniform when the range spans decades, so small values are reached.
  double spread(double lo, double hi) {
    if (lo > 0 && hi / lo > 100) return std::exp(rng_.uniform(std::log(lo), std::log(hi)));
    if (lo == 0 && hi > 100)
      return rng_.chance(0.1) ? 0.0 : std::exp(rng_.uniform(std::log(hi * 1e-6), std::log(hi)));
    return rng_.uniform(lo, hi);
  }

  // A new value for a numeric slider: a nudge, anywhere in range, or one of its ends.
  double slide(double now, double lo, double hi, bool is_int) {
    double v = now;
    const double pick = rng_.uniform();
    if (pick < 0.35) {
      v = is_int ? now + (rng_.chance(0.5) ? 1.0 : -1.0) * static_cast<double>(1 + rng_.below(3))
                 : now * rng_.uniform(0.5, 2.0) + (now == 0 ? rng_.uniform(0, 1) : 0.0);
    } else if (pick < 0.70) {
      v = spread(lo, hi);
    } else if (pick < 0.85) {
      v = lo;
    } else if (pick < 0.95 || hi < 65536) {
      v = hi;
    } else {
      v = 65536;  // issue 11: Noise amplitude 65536 on branching.json ran for minutes
    }
    v = std::clamp(is_int ? v : round_to_display(v), lo, hi);
    return is_int ? std::round(v) : v;
  }

  std::string param_edit() {
    const ParamRef& t = params_[rng_.below(params_.size())];
    const std::string& param = t.param;
    const json& decl = decl_of(t.node, param);
    const std::string kind = decl.at("type").get<std::string>();
    const json before = current(t.node, param);
    json after;
    if (kind == "bool") {
      after = !before.get<bool>();
    } else if (kind == "enum") {
      std::vector<json> others;  // never the current choice: every edit changes something
      for (const json& choice : decl.at("choices")) {
        if (choice != before) others.push_back(choice);
      }
      after = others.empty() ? before : others[rng_.below(others.size())];
    } else if (kind == "range") {
      const double lo = decl.at("min").get<double>(), hi = decl.at("max").get<double>();
      double a = slide(before[0].get<double>(), lo, hi, false);
      double b = slide(before[1].get<double>(), lo, hi, false);
      if (a > b) std::swap(a, b);
      after = json::array({a, b});
    } else {
      const bool is_int = kind == "int";
      const double lo = decl.at("min").get<double>(), hi = decl.at("max").get<double>();
      double v = before.get<double>();
      // A nudge of 0 below its min, or a pick that lands on the value, is not an edit.
      for (int attempt = 0; attempt < 4 && v == before.get<double>(); ++attempt)
        v = slide(before.get<double>(), lo, hi, is_int);
      if (is_int) {
        after = static_cast<std::int64_t>(v);
      } else {
        after = v;
      }
    }
    value_of(t.node, param) = after;
    return t.node.label + ": " + param + " " + text_of(before) + " -> " + text_of(after);
  }

  // Both radii at once, inner below outer, so thick or huge tubes are reached without the
  // loader refusing inner >= outer.
  std::string sweep_radii_edit() {
    const NodeRef& id = sweeps_[rng_.below(sweeps_.size())];
    const double outer_max = decl_of(id, "outer_radius").at("max").get<double>();
    const double outer =
        std::round(rng_.chance(0.8) ? rng_.uniform(20, 2000) : spread(2, outer_max));
    const double inner = std::max(0.5, std::round(outer * rng_.uniform(0.3, 0.98)));
    const std::string before =
        text_of(current(id, "inner_radius")) + "/" + text_of(current(id, "outer_radius"));
    value_of(id, "outer_radius") = outer;
    value_of(id, "inner_radius") = inner;
    return id.label + ": inner_radius/outer_radius " + before + " -> " + number(inner) + "/" +
           number(outer);
  }

  std::string point_edit() {
    const NodeRef& id = splines_[rng_.below(splines_.size())];
    json& points = points_of(id);
    const std::size_t n = points.size();
    const std::size_t i = rng_.below(n);
    const std::string at = id.label + ": points[" + std::to_string(i) + "]";
    json& point = points[i];
    json& pos = point["position"];
    const std::size_t axis = rng_.below(3);
    const double pick = rng_.uniform();
    if (pick < 0.22) {  // a small drag of a yellow point
      const double reach = std::array<double, 3>{20, 100, 400}[rng_.below(3)];
      const json before = pos;
      for (int k = 0; k < 3; ++k)
        pos[k] = std::round(pos[k].get<double>() + rng_.uniform(-reach, reach));
      return at + ".position " + before.dump() + " -> " + pos.dump();
    }
    const double before = pos[axis].get<double>();
    const std::string coord = at + ".position " + kAxes[axis] + " " + number(before) + " -> ";
    if (pick < 0.40) {  // a big jump along one axis
      const double v = std::round(before + (rng_.chance(0.5) ? 1 : -1) * rng_.uniform(1000, 8000));
      pos[axis] = v;
      return coord + number(v);
    }
    if (pick < 0.50) {  // far from the origin
      const double v = kFarCoords[rng_.below(std::size(kFarCoords))];
      pos[axis] = v;
      return coord + number(v);
    }
    if (pick < 0.58) {  // snapped: typed 0, or another point's coordinate
      const double v =
          rng_.chance(0.5) ? 0.0 : points[rng_.below(n)]["position"][axis].get<double>();
      pos[axis] = v;
      return coord + number(v);
    }
    if (pick < 0.68) {  // two coordinates of one point swapped
      const std::size_t other = (axis + 1 + rng_.below(2)) % 3;
      const json before_pos = pos;
      std::swap(pos[axis], pos[other]);
      return at + ".position " + kAxes[axis] + "<->" + kAxes[other] + " " + before_pos.dump() +
             " -> " + pos.dump();
    }
    if (pick < 0.75 && n >= 2) {  // two points swapped
      const std::size_t j = (i + 1 + rng_.below(n - 1)) % n;
      std::swap(points[i]["position"], points[j]["position"]);
      return id.label + ": points[" + std::to_string(i) + "] <-> points[" + std::to_string(j) +
             "] positions swapped";
    }
    if (pick < 0.86) {  // local radius
      const json& col = column_of(id, "radius_scale");
      const double lo = col.at("min").get<double>(), hi = col.at("max").get<double>();
      const double now = point.contains("radius_scale") ? point["radius_scale"].get<double>() : 1.0;
      const double v = slide(now, lo, hi, false);
      point["radius_scale"] = v;
      return at + ".radius_scale " + number(now) + " -> " + number(v);
    }
    if (point.contains("tangent") && rng_.chance(0.3)) {
      point.erase("tangent");
      return at + ".tangent cleared";
    }
    // An explicit tangent: random direction, length from zero to the declared max.
    const double max_len = column_of(id, "tangent").at("max").get<double>();
    const double lengths[] = {0.0, 1.0, 1000.0, 5000.0, 65536.0, max_len};
    const double len = rng_.chance(0.5) ? lengths[rng_.below(std::size(lengths))] : spread(1, 1e5);
    double d[3] = {rng_.uniform(-1, 1), rng_.uniform(-1, 1), rng_.uniform(-1, 1)};
    const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) + 1e-12;
    json t = json::array();
    for (double c : d) t.push_back(std::clamp(std::round(c / norm * len), -max_len, max_len));
    point["tangent"] = t;
    return at + ".tangent -> " + t.dump();
  }

  json graph_;
  const NodeDecls& decls_;
  Rng& rng_;
  std::vector<NodeRef> splines_;
  std::vector<NodeRef> sweeps_;
  std::vector<ParamRef> params_;
};

}  // namespace

json inline_subgraphs(const json& graph, const std::string& dir, int depth) {
  json out = graph;
  if (depth > 8 || !out.contains("nodes")) return out;
  for (auto& [id, node] : out["nodes"].items()) {
    const std::string type = node.value("type", "");
    if (type == "Group" && node.contains("graph")) {
      node["graph"] = inline_subgraphs(node["graph"], dir, depth + 1);
      continue;
    }
    if (type != "Subgraph") continue;
    json params = node.value("params", json::object());
    const std::string path =
        (std::filesystem::path(dir) / params.at("path").get<std::string>()).string();
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot read subgraph \"" + path + "\"");
    json inner = json::parse(in);
    json body =
        inline_subgraphs(inner, std::filesystem::path(path).parent_path().string(), depth + 1);
    body.erase("format");
    body.erase("version");
    params.erase("path");
    node["type"] = "Group";
    node["params"] = params;
    node["graph"] = std::move(body);
  }
  return out;
}

FuzzCase mutate_graph(const json& graph, const NodeDecls& decls, std::uint64_t seed,
                      std::uint64_t case_index) {
  // Mix the seed before adding the index, so seed s + 1 is not case 1 of seed s shifted.
  Rng seeder(seed);
  Rng rng(seeder.next() ^ (case_index * 0xD1B54A32D192ED03ull));
  rng.next();
  Mutator m(graph, decls, rng);
  FuzzCase c;
  if (m.has_targets()) {
    const double pick = rng.uniform();
    const int edit_count = pick < 0.5 ? 1 : pick < 0.8 ? 2 : 3;
    for (int k = 0; k < edit_count; ++k) {
      const json before = m.graph();
      m.edit_once(c.edits);
      c.patches.push_back(json::diff(before, m.graph()));
    }
  }
  c.graph = std::move(m).take();
  return c;
}

}  // namespace grotto::fuzz
