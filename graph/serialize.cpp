#include "graph/serialize.hpp"

#include <algorithm>

#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "graph/compose.hpp"

namespace grotto::graph {
namespace {

using nlohmann::json;

Error file_error(std::string message) { return Error{"", "", "", std::move(message)}; }

constexpr const char* kViewMustBeObject =
    "\"view\" must be an object of editor layout (reroutes, frames)";

std::string clip(const std::string& s) { return s.size() > 64 ? s.substr(0, 64) + "..." : s; }

// Splits "node.port"; node ids cannot contain '.', port names cannot either.
Expected<Endpoint> parse_endpoint(const json& j, const std::string& where) {
  if (!j.is_string()) return file_error(where + " must be a string \"node.port\"");
  const std::string s = j.get<std::string>();
  const auto dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == s.size() ||
      s.find('.', dot + 1) != std::string::npos)
    return file_error(where + " \"" + clip(s) + "\" must look like \"node.port\"");
  return Endpoint{s.substr(0, dot), s.substr(dot + 1)};
}

// Each step takes the JSON from version v to v + 1, so old files keep loading
// (docs/graph-format.md).
// 1 -> 2: interfaces, bypass, groups and subgraphs were added. A version 1 file has none of them
//         and means the same in version 2: only the version changes.
Status migrate(json& doc, int from_version) {
  for (int v = from_version; v < kGraphVersion; ++v) {
    if (v == 1) {
      doc["version"] = 2;
      continue;
    }
    return file_error("no migration from version " + std::to_string(v));
  }
  return ok_status();
}

// Where a graph being read comes from: its file context and the chain of files including it.
struct LoadContext {
  const Registry& registry;
  FileContext files;
  std::vector<std::string> chain;  // absolute paths, outermost first
  std::size_t depth = 0;  // groups and files inside each other
};

Expected<Graph> load_body(const json& doc, const LoadContext& ctx, bool is_top);
Expected<Graph> parse_document(std::string_view json_text, const LoadContext& ctx);
Expected<std::string> read_graph_text(const std::string& path);

std::string chain_text(const std::vector<std::string>& chain, const std::string& top_dir) {
  std::string out;
  for (const auto& f : chain) {
    const auto rel = std::filesystem::path(f).lexically_relative(top_dir.empty() ? "." : top_dir);
    out += (out.empty() ? "" : " -> ") + (rel.empty() ? f : rel.generic_string());
  }
  return out;
}

Expected<std::shared_ptr<const Composite>> load_subgraph(const std::string& id,
                                                         const std::string& raw,
                                                         const LoadContext& ctx) {
  if (raw.empty()) return param_error(id, "path", "is empty: give the graph file this node runs");
  auto resolved = resolve_file_path(ctx.files, ctx.files.dir, raw);
  if (!resolved) return param_error(id, "path", resolved.error().message);
  const std::string& file = resolved.value();
  if (std::find(ctx.chain.begin(), ctx.chain.end(), file) != ctx.chain.end()) {
    auto chain = ctx.chain;
    chain.push_back(file);
    return param_error(
        id, "path",
        "graph files include each other in a cycle: " + chain_text(chain, ctx.files.top_dir));
  }
  if (ctx.depth >= kMaxNestingDepth)
    return param_error(
        id, "path",
        "subgraphs and groups are nested more than " + std::to_string(kMaxNestingDepth) + " deep");
  auto text = read_graph_text(file);
  if (!text) return param_error(id, "path", "\"" + raw + "\": " + text.error().message);
  LoadContext inner{ctx.registry, ctx.files, ctx.chain, ctx.depth + 1};
  inner.files.dir = std::filesystem::path(file).parent_path().string();
  inner.chain.push_back(file);
  auto body = parse_document(text.value(), inner);
  if (!body) return param_error(id, "path", "\"" + raw + "\": " + body.error().to_string());
  return make_composite(std::make_shared<const Graph>(std::move(body).value()), kSubgraphType, raw);
}

Status load_params(Graph& graph, const std::string& id, const json& params) {
  const Node& node = *graph.find_node(id);
  const NodeDecl& decl = graph.decl(node);
  if (!params.is_object()) return node_error(id, "\"params\" must be an object");
  for (auto it = params.begin(); it != params.end(); ++it) {
    if (node.composite && node.type == kSubgraphType && it.key() == "path") continue;
    const ParamDecl* p = decl.find_param(it.key());
    if (!p) {
      std::string known;
      for (const auto& q : decl.params) known += (known.empty() ? "" : ", ") + q.name;
      return param_error(
          id, clip(it.key()),
          node.type + " has no such parameter (known: " + (known.empty() ? "none" : known) + ")");
    }
    auto value = param_from_json(*p, it.value());
    if (!value) return param_error(id, p->name, value.error().message);
    if (auto s = graph.set_param(id, p->name, std::move(value).value()); !s) return s;
  }
  return ok_status();
}

Status load_node(Graph& graph, const std::string& id, const json& j, const LoadContext& ctx) {
  if (!j.is_object()) return node_error(clip(id), "must be an object with \"type\" and \"params\"");
  if (!is_valid_node_id(id))
    return node_error(clip(id),
                      id.find('/') != std::string::npos
                          ? "node ids cannot contain '/' (it joins a group's id to its "
                            "inner nodes' ids)"
                          : "node ids are 1-64 characters of letters, digits, '_' or '-'");
  auto type = j.find("type");
  if (type == j.end() || !type->is_string())
    return node_error(clip(id), "needs \"type\", a node type name such as \"Spline\"");
  const std::string type_id = type->get<std::string>();
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& k = it.key();
    const bool is_known = k == "type" || k == "params" || k == "ui" || k == "bypass" ||
                          (k == "graph" && type_id == kGroupType);
    if (!is_known)
      return node_error(clip(id), "unknown key \"" + clip(k) +
                                      "\" (expected \"type\", \"params\", " + "\"ui\", \"bypass\"" +
                                      (type_id == kGroupType ? ", \"graph\")" : ")"));
  }
  auto params = j.find("params");
  if (type_id == kSubgraphType) {
    const json* path = params != j.end() && params->is_object() && params->contains("path")
                           ? &(*params)["path"]
                           : nullptr;
    if (!path || !path->is_string())
      return param_error(id, "path", "a Subgraph needs \"path\", the graph file it runs");
    auto composite = load_subgraph(id, path->get<std::string>(), ctx);
    if (!composite) return composite.error();
    if (auto s = graph.add_composite_node(id, std::move(composite).value()); !s) return s;
  } else if (type_id == kGroupType) {
    auto inner = j.find("graph");
    if (inner == j.end() || !inner->is_object())
      return node_error(id, "a Group needs \"graph\", the nodes and links inside it");
    if (ctx.depth >= kMaxNestingDepth)
      return node_error(id, "groups and subgraphs are nested more than " +
                                std::to_string(kMaxNestingDepth) + " deep");
    LoadContext deeper{ctx.registry, ctx.files, ctx.chain, ctx.depth + 1};
    auto body = load_body(*inner, deeper, false);
    if (!body) return node_error(id, "inside the group: " + body.error().to_string());
    auto composite =
        make_composite(std::make_shared<const Graph>(std::move(body).value()), kGroupType, "");
    if (auto s = graph.add_composite_node(id, std::move(composite)); !s) return s;
  } else if (auto s = graph.add_node(id, type_id); !s) {
    return s;
  }
  if (params != j.end())
    if (auto s = load_params(graph, id, *params); !s) return s;
  if (auto bypass = j.find("bypass"); bypass != j.end()) {
    if (!bypass->is_boolean()) return node_error(id, "\"bypass\" must be true or false");
    if (auto s = graph.set_bypassed(id, bypass->get<bool>()); !s) return s;
  }
  if (auto ui = j.find("ui"); ui != j.end()) {
    if (!ui->is_object()) return node_error(id, "\"ui\" must be an object {\"x\": .., \"y\": ..}");
    NodeUi view;
    for (auto it = ui->begin(); it != ui->end(); ++it) {
      if ((it.key() != "x" && it.key() != "y") || !it->is_number())
        return node_error(id, "\"ui\" holds only numbers \"x\" and \"y\"");
      const double v = it->get<double>();
      if (!std::isfinite(v) || std::fabs(v) > 1e9)
        return node_error(id, "\"ui\" position is out of range");
      (it.key() == "x" ? view.x : view.y) = v;
    }
    graph.set_ui(id, view);
  }
  return ok_status();
}

Expected<std::vector<std::string>> string_list(const json& j, const std::string& where) {
  if (j.is_string()) return std::vector<std::string>{j.get<std::string>()};
  if (!j.is_array() || j.empty() || j.size() > kMaxLinks)
    return file_error(where + " must be \"node.name\" or a non-empty array of them");
  std::vector<std::string> out;
  for (const auto& e : j) {
    if (!e.is_string()) return file_error(where + " must hold strings \"node.name\"");
    out.push_back(e.get<std::string>());
  }
  return out;
}

Status check_keys(const json& j, const std::string& where,
                  std::initializer_list<const char*> keys) {
  if (!j.is_object()) return file_error(where + " must be an object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool is_known = false;
    std::string expected;
    for (const char* k : keys) {
      is_known = is_known || it.key() == k;
      expected += (expected.empty() ? "" : ", ") + std::string(k);
    }
    if (!is_known)
      return file_error(where + ": unknown key \"" + clip(it.key()) + "\" (expected " + expected +
                        ")");
  }
  return ok_status();
}

Expected<double> bound_from_json(const json& j, const std::string& where) {
  if (!j.is_number() || !std::isfinite(j.get<double>()))
    return file_error(where + " must be a finite number");
  return j.get<double>();
}

Status load_exposed_param(Graph& graph, const std::string& name, const json& j,
                          const json& nodes_json) {
  const std::string at = "interface.params." + clip(name);
  if (auto s = check_keys(
          j, at,
          {"default", "doc", "drives", "max", "min", "soft_max", "soft_min", "type", "unit"});
      !s)
    return s;
  if (!j.contains("drives")) return file_error(at + " needs \"drives\": the node params it sets");
  auto drives = string_list(j["drives"], at + ".drives");
  if (!drives) return drives.error();
  ExposedParam exposed;
  for (std::size_t i = 0; i < drives.value().size(); ++i) {
    auto e = parse_endpoint(json(drives.value()[i]), at + ".drives[" + std::to_string(i) + "]");
    if (!e) return e.error();
    exposed.targets.push_back({e.value().node, e.value().port});
    const json* node = nodes_json.contains(e.value().node) ? &nodes_json[e.value().node] : nullptr;
    if (node && node->is_object() && node->contains("params") && (*node)["params"].is_object() &&
        (*node)["params"].contains(e.value().port))
      return param_error(e.value().node, e.value().port,
                         "is driven by the exposed parameter \"" + name +
                             "\"; give its value as that parameter's \"default\" in \"interface\", "
                             "not here");
  }
  const ParamTarget& first = exposed.targets.front();
  const Node* node = graph.find_node(first.node);
  const ParamDecl* base = node ? graph.decl(*node).find_param(first.param) : nullptr;
  if (!base)
    return file_error(at + ".drives: \"" + clip(first.to_string()) +
                      "\" is not a param of a node in this graph");
  exposed.decl = *base;
  exposed.decl.name = name;
  exposed.decl.default_value = node->params.at(first.param);
  if (!j.contains("type") || !j["type"].is_string() ||
      j["type"].get<std::string>() != param_type_name(base->type))
    return file_error(at + ".type must be \"" + param_type_name(base->type) + "\", the type of " +
                      first.to_string());
  for (const char* key : {"doc", "unit"})
    if (j.contains(key)) {
      if (!j[key].is_string() || j[key].get<std::string>().size() > 1000)
        return file_error(at + "." + key + " must be a string of at most 1000 characters");
      (std::string_view(key) == "doc" ? exposed.decl.doc : exposed.decl.unit) =
          j[key].get<std::string>();
    }
  for (auto [key, field] :
       {std::pair{"min", &exposed.decl.min}, std::pair{"max", &exposed.decl.max},
        std::pair{"soft_min", &exposed.soft_min}, std::pair{"soft_max", &exposed.soft_max}})
    if (j.contains(key)) {
      auto v = bound_from_json(j[key], at + "." + key);
      if (!v) return v.error();
      *field = v.value();
    }
  if (j.contains("default")) {
    auto v = param_from_json(exposed.decl, j["default"]);
    if (!v) return file_error(at + ".default: " + v.error().message);
    exposed.decl.default_value = std::move(v).value();
  }
  return graph.expose_param(std::move(exposed));
}

Status load_interface_port(Graph& graph, const std::string& name, const json& j, bool is_input) {
  const std::string at =
      std::string("interface.") + (is_input ? "inputs." : "outputs.") + clip(name);
  const char* bound_key = is_input ? "to" : "from";
  if (auto s = check_keys(j, at, {"doc", bound_key, "type"}); !s) return s;
  if (!j.contains("type") || !j["type"].is_string())
    return file_error(at + ".type must be a port type name such as \"Mesh\"");
  if (!j.contains(bound_key))
    return file_error(at + " needs \"" + bound_key + "\": the inner port it is bound to");
  if (j.contains("doc") && (!j["doc"].is_string() || j["doc"].get<std::string>().size() > 1000))
    return file_error(at + ".doc must be a string of at most 1000 characters");
  auto ends = string_list(j[bound_key], at + "." + bound_key);
  if (!ends) return ends.error();
  InterfacePort port{name, j["type"].get<std::string>(), j.value("doc", std::string()), {}};
  for (std::size_t i = 0; i < ends.value().size(); ++i) {
    auto e =
        parse_endpoint(json(ends.value()[i]), at + "." + bound_key + "[" + std::to_string(i) + "]");
    if (!e) return e.error();
    port.bound.push_back(e.value());
  }
  return is_input ? graph.add_interface_input(std::move(port))
                  : graph.add_interface_output(std::move(port));
}

Status load_interface(Graph& graph, const json& j, const json& nodes_json) {
  if (auto s = check_keys(j, "interface", {"inputs", "outputs", "params"}); !s) return s;
  for (const char* section : {"inputs", "outputs", "params"}) {
    if (!j.contains(section)) continue;
    const json& items = j[section];
    if (!items.is_object())
      return file_error(std::string("interface.") + section + " must be an object keyed by name");
    if (items.size() > 1000)
      return file_error(std::string("interface.") + section + " has more than 1000 entries");
    for (auto it = items.begin(); it != items.end(); ++it) {
      const std::string_view which(section);
      Status s = which == "params"
                     ? load_exposed_param(graph, it.key(), it.value(), nodes_json)
                     : load_interface_port(graph, it.key(), it.value(), which == "inputs");
      if (!s) return s;
    }
  }
  return ok_status();
}

// The nodes, links and interface of a graph: a whole file (is_top) or a group's "graph".
Expected<Graph> load_body(const json& doc, const LoadContext& ctx, bool is_top) {
  if (!doc.is_object()) return file_error("a graph must be a JSON object");
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string& k = it.key();
    const bool is_known = k == "nodes" || k == "links" || k == "interface" ||
                          (is_top && (k == "format" || k == "version" || k == "view"));
    if (!is_known)
      return file_error("unknown " + std::string(is_top ? "top-level " : "") + "key \"" + clip(k) +
                        "\" (expected " + (is_top ? "format, version, view, " : "") +
                        "nodes, links, interface)");
  }
  Graph graph(ctx.registry);
  graph.set_file_context(ctx.files);
  auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_object())
    return file_error("\"nodes\" must be an object mapping node ids to nodes");
  if (nodes->size() > kMaxNodes)
    return file_error("the file has " + std::to_string(nodes->size()) + " nodes; at most " +
                      std::to_string(kMaxNodes) + " are allowed");
  for (auto it = nodes->begin(); it != nodes->end(); ++it)
    if (auto s = load_node(graph, it.key(), it.value(), ctx); !s) return s.error();

  if (auto links = doc.find("links"); links != doc.end()) {
    if (!links->is_array()) return file_error("\"links\" must be an array");
    if (links->size() > kMaxLinks) return file_error("the file has too many links");
    for (std::size_t i = 0; i < links->size(); ++i) {
      const json& l = (*links)[i];
      const std::string where = "links[" + std::to_string(i) + "]";
      if (!l.is_object() || l.size() != 2 || !l.contains("from") || !l.contains("to"))
        return file_error(where + " must be {\"from\": \"node.port\", \"to\": \"node.port\"}");
      auto from = parse_endpoint(l["from"], where + ".from");
      if (!from) return from.error();
      auto to = parse_endpoint(l["to"], where + ".to");
      if (!to) return to.error();
      if (auto s = graph.connect(Link{from.value(), to.value()}); !s) return s.error();
    }
  }
  if (auto iface = doc.find("interface"); iface != doc.end())
    if (auto s = load_interface(graph, *iface, *nodes); !s) return s.error();
  // The editor's layout (reroutes, frames): read by load_view, never by the graph.
  if (auto view = doc.find("view"); is_top && view != doc.end() && !view->is_object())
    return file_error(kViewMustBeObject);
  return graph;
}

Expected<Graph> load_document(json& doc, const LoadContext& ctx) {
  if (!doc.is_object()) return file_error("a graph file must be a JSON object");
  auto format = doc.find("format");
  if (format == doc.end() || !format->is_string() || format->get<std::string>() != kGraphFormat)
    return file_error(std::string("not a Grotto graph: \"format\" must be \"") + kGraphFormat +
                      "\"");
  auto version = doc.find("version");
  if (version == doc.end() || !version->is_number_integer())
    return file_error("\"version\" must be a whole number");
  const auto v = version->get<std::int64_t>();
  if (v > kGraphVersion)
    return file_error("this file is format version " + std::to_string(v) +
                      ", written by a newer Grotto; this build reads versions up to " +
                      std::to_string(kGraphVersion));
  if (v < 1) return file_error("\"version\" must be at least 1");
  if (auto s = migrate(doc, static_cast<int>(v)); !s) return s.error();
  return load_body(doc, ctx, true);
}

Expected<Graph> parse_document(std::string_view json_text, const LoadContext& ctx) {
  if (json_text.size() > kMaxGraphFileBytes)
    return file_error("the file is larger than " + std::to_string(kMaxGraphFileBytes >> 20) +
                      " MB");
  try {
    json doc = json::parse(json_text.begin(), json_text.end());
    return load_document(doc, ctx);
  } catch (const json::parse_error& e) {
    // Where an editor shows it: line and column (1-based) of the byte the parser stopped at.
    const std::size_t at = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, json_text.size());
    const std::string_view before = json_text.substr(0, at);
    const std::size_t line =
        1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
    const std::size_t line_start = before.rfind('\n');
    const std::size_t column = at - (line_start == std::string_view::npos ? 0 : line_start + 1) + 1;
    return file_error("malformed JSON at byte " + std::to_string(e.byte) + " (line " +
                      std::to_string(line) + ", column " + std::to_string(column) +
                      "): " + std::string(e.what()).substr(0, 200));
  } catch (const json::out_of_range& e) {
    return file_error(std::string("a number is too large to represent: ") + e.what());
  } catch (const std::exception& e) {
    return file_error(std::string("could not read the graph: ") + e.what());
  }
}

Expected<std::string> read_graph_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return file_error("cannot open \"" + path + "\": " + std::strerror(errno));
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return file_error("\"" + path + "\" is a folder");
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size < 0) return file_error("cannot read \"" + path + "\"");
  if (static_cast<std::size_t>(size) > kMaxGraphFileBytes)
    return file_error("\"" + path + "\" is larger than " +
                      std::to_string(kMaxGraphFileBytes >> 20) + " MB");
  in.seekg(0);
  std::string text(static_cast<std::size_t>(size), '\0');
  in.read(text.data(), size);
  if (!in) return file_error("cannot read \"" + path + "\"");
  return text;
}

std::string absolute_path(const std::string& path) {
  std::error_code ec;
  auto abs = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return abs.lexically_normal().string();
}

FileContext top_context(const std::string& dir, const LoadOptions& options) {
  FileContext files;
  files.dir = dir;
  files.top_dir = dir;
  for (const auto& r : options.asset_roots) files.asset_roots.push_back(absolute_path(r));
  return files;
}

json interface_json(const Interface& iface) {
  json params = json::object();
  for (const auto& p : iface.params) {
    json drives = json::array();
    for (const auto& t : p.targets) drives.push_back(t.to_string());
    json j = {{"type", param_type_name(p.decl.type)},
              {"default", param_to_json(p.decl, p.decl.default_value)},
              {"doc", p.decl.doc},
              {"unit", p.decl.unit},
              {"drives", std::move(drives)}};
    for (auto [key, v] : {std::pair{"min", p.decl.min}, std::pair{"max", p.decl.max},
                          std::pair{"soft_min", p.soft_min}, std::pair{"soft_max", p.soft_max}})
      if (std::isfinite(v) && p.decl.type != ParamType::kBool && p.decl.type != ParamType::kEnum)
        j[key] = v;
    params[p.decl.name] = std::move(j);
  }
  auto ports = [](const std::vector<InterfacePort>& list, const char* bound_key) {
    json out = json::object();
    for (const auto& port : list) {
      json ends = json::array();
      for (const auto& e : port.bound) ends.push_back(e.to_string());
      json j = {{"type", port.type}, {"doc", port.doc}};
      j[bound_key] = std::string(bound_key) == "from" ? ends.front() : ends;
      out[port.name] = std::move(j);
    }
    return out;
  };
  json out = json::object();
  if (!iface.params.empty()) out["params"] = std::move(params);
  if (!iface.inputs.empty()) out["inputs"] = ports(iface.inputs, "to");
  if (!iface.outputs.empty()) out["outputs"] = ports(iface.outputs, "from");
  return out;
}

json body_json(const Graph& graph) {
  json doc = json::object();
  json nodes = json::object();
  for (const auto& [id, node] : graph.nodes()) {
    const NodeDecl& decl = graph.decl(node);
    json params = json::object();
    for (const auto& p : decl.params)
      if (!graph.interface().driver_of(id, p.name))  // the interface holds its value
        params[p.name] = param_to_json(p, node.params.at(p.name));
    json n = {{"type", node.type}, {"params", params}};
    n["ui"] = {{"x", node.ui.x}, {"y", node.ui.y}};
    if (node.is_bypassed) n["bypass"] = true;
    if (node.composite && node.type == kGroupType) n["graph"] = body_json(*node.composite->body);
    nodes[id] = std::move(n);
  }
  doc["nodes"] = std::move(nodes);
  json links = json::array();
  for (const auto& l : graph.links())
    links.push_back({{"from", l.from.to_string()}, {"to", l.to.to_string()}});
  doc["links"] = std::move(links);
  if (!graph.interface().empty()) doc["interface"] = interface_json(graph.interface());
  return doc;
}

}  // namespace

Expected<Graph> load_graph(std::string_view json_text, const Registry& registry,
                           const LoadOptions& options) {
  LoadContext ctx{registry, top_context(options.dir, options), {}, 0};
  return parse_document(json_text, ctx);
}

Expected<Graph> load_graph_file(const std::string& path, const Registry& registry,
                                const LoadOptions& options) {
  auto text = read_graph_text(path);
  if (!text) return text.error();
  const std::string file = absolute_path(path);
  LoadContext ctx{registry,
                  top_context(std::filesystem::path(file).parent_path().string(), options),
                  {file},
                  0};
  return parse_document(text.value(), ctx);
}

Status set_subgraph_path(Graph& graph, const std::string& id, const std::string& path) {
  const Node* node = graph.find_node(id);
  if (!node || !node->composite || node->type != kSubgraphType)
    return node_error(id, "is not a Subgraph node");
  LoadContext ctx{graph.registry(), graph.file_context(), {}, 0};
  auto composite = load_subgraph(id, path, ctx);
  if (!composite) return composite.error();
  return graph.replace_composite(id, std::move(composite).value());
}

Expected<std::string> load_view(std::string_view json_text) {
  const json doc = json::parse(json_text.begin(), json_text.end(), nullptr, false);
  if (!doc.is_object()) return file_error("a graph file must be a JSON object");
  const auto view = doc.find("view");
  if (view == doc.end()) return std::string();
  if (!view->is_object()) return file_error(kViewMustBeObject);
  return view->empty() ? std::string() : view->dump();
}

std::string save_graph(const Graph& graph, const std::string& view_json) {
  json doc = body_json(graph);
  if (!view_json.empty()) {
    json view = json::parse(view_json, nullptr, false);
    assert(view.is_object() && "save_graph: view_json must be a JSON object's text");
    if (view.is_object() && !view.empty()) doc["view"] = std::move(view);
  }
  doc["format"] = kGraphFormat;
  doc["version"] = kGraphVersion;
  return doc.dump(2) + "\n";
}

Status write_file_atomic(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return file_error("cannot write \"" + path + "\": " + std::strerror(errno));
  const bool written = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool flushed = std::fflush(f) == 0 && ::fsync(::fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return file_error("cannot write \"" + path + "\": " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return file_error("cannot write \"" + path + "\": " + why);
  }
  return ok_status();
}

}  // namespace grotto::graph
