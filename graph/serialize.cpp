#include "graph/serialize.hpp"

#include <algorithm>

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace grotto::graph {
namespace {

using nlohmann::json;

Error file_error(std::string message) { return Error{"", "", "", std::move(message)}; }

std::string clip(const std::string& s) { return s.size() > 64 ? s.substr(0, 64) + "..." : s; }

// Splits "node.port"; node ids cannot contain '.', port names cannot either.
Expected<Endpoint> parse_endpoint(const json& j, const char* field, std::size_t link_index) {
  const std::string where = "links[" + std::to_string(link_index) + "]." + field;
  if (!j.is_string()) return file_error(where + " must be a string \"node.port\"");
  const std::string s = j.get<std::string>();
  const auto dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == s.size() ||
      s.find('.', dot + 1) != std::string::npos)
    return file_error(where + " \"" + clip(s) + "\" must look like \"node.port\"");
  return Endpoint{s.substr(0, dot), s.substr(dot + 1)};
}

// Future format versions add a step here, each taking the JSON from version v to v + 1, so old
// files keep loading (docs/graph-format.md). Version 1 is the first.
Status migrate(json& /*doc*/, int from_version) {
  if (from_version == kGraphVersion) return ok_status();
  return file_error("no migration from version " + std::to_string(from_version));
}

Status load_node(Graph& graph, const std::string& id, const json& j) {
  if (!j.is_object()) return node_error(clip(id), "must be an object with \"type\" and \"params\"");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "type" && it.key() != "params" && it.key() != "ui")
      return node_error(clip(id), "unknown key \"" + clip(it.key()) +
                                      "\" (expected \"type\", \"params\", \"ui\")");
  auto type = j.find("type");
  if (type == j.end() || !type->is_string())
    return node_error(clip(id), "needs \"type\", a node type name such as \"Spline\"");
  if (auto s = graph.add_node(id, type->get<std::string>()); !s) return s;
  const Node& node = *graph.find_node(id);
  const NodeDecl& decl = graph.decl(node);

  if (auto params = j.find("params"); params != j.end()) {
    if (!params->is_object()) return node_error(id, "\"params\" must be an object");
    for (auto it = params->begin(); it != params->end(); ++it) {
      const ParamDecl* p = decl.find_param(it.key());
      if (!p) {
        std::string known;
        for (const auto& q : decl.params) known += (known.empty() ? "" : ", ") + q.name;
        return param_error(id, clip(it.key()),
                           node.type + " has no such parameter (known: " +
                               (known.empty() ? "none" : known) + ")");
      }
      auto value = param_from_json(*p, it.value());
      if (!value) return param_error(id, p->name, value.error().message);
      if (auto s = graph.set_param(id, p->name, std::move(value).value()); !s) return s;
    }
  }
  if (auto ui = j.find("ui"); ui != j.end()) {
    if (!ui->is_object()) return node_error(id, "\"ui\" must be an object {\"x\": .., \"y\": ..}");
    NodeUi view;
    for (auto it = ui->begin(); it != ui->end(); ++it) {
      if ((it.key() != "x" && it.key() != "y") || !it->is_number())
        return node_error(id, "\"ui\" holds only numbers \"x\" and \"y\"");
      const double v = it->get<double>();
      if (!std::isfinite(v) || std::fabs(v) > 1e9) return node_error(id, "\"ui\" position is out of range");
      (it.key() == "x" ? view.x : view.y) = v;
    }
    graph.set_ui(id, view);
  }
  return ok_status();
}

Expected<Graph> load_document(json& doc, const Registry& registry) {
  if (!doc.is_object()) return file_error("a graph file must be a JSON object");
  for (auto it = doc.begin(); it != doc.end(); ++it)
    if (it.key() != "format" && it.key() != "version" && it.key() != "nodes" && it.key() != "links")
      return file_error("unknown top-level key \"" + clip(it.key()) +
                        "\" (expected format, version, nodes, links)");
  auto format = doc.find("format");
  if (format == doc.end() || !format->is_string() || format->get<std::string>() != kGraphFormat)
    return file_error(std::string("not a Grotto graph: \"format\" must be \"") + kGraphFormat + "\"");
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

  Graph graph(registry);
  auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_object())
    return file_error("\"nodes\" must be an object mapping node ids to nodes");
  if (nodes->size() > kMaxNodes)
    return file_error("the file has " + std::to_string(nodes->size()) + " nodes; at most " +
                      std::to_string(kMaxNodes) + " are allowed");
  for (auto it = nodes->begin(); it != nodes->end(); ++it)
    if (auto s = load_node(graph, it.key(), it.value()); !s) return s.error();

  if (auto links = doc.find("links"); links != doc.end()) {
    if (!links->is_array()) return file_error("\"links\" must be an array");
    if (links->size() > kMaxLinks) return file_error("the file has too many links");
    for (std::size_t i = 0; i < links->size(); ++i) {
      const json& l = (*links)[i];
      if (!l.is_object() || l.size() != 2 || !l.contains("from") || !l.contains("to"))
        return file_error("links[" + std::to_string(i) + "] must be {\"from\": \"node.port\", \"to\": \"node.port\"}");
      auto from = parse_endpoint(l["from"], "from", i);
      if (!from) return from.error();
      auto to = parse_endpoint(l["to"], "to", i);
      if (!to) return to.error();
      if (auto s = graph.connect(Link{from.value(), to.value()}); !s) return s.error();
    }
  }
  return graph;
}

}  // namespace

Expected<Graph> load_graph(std::string_view json_text, const Registry& registry) {
  if (json_text.size() > kMaxGraphFileBytes)
    return file_error("the file is larger than " + std::to_string(kMaxGraphFileBytes >> 20) + " MB");
  try {
    json doc = json::parse(json_text.begin(), json_text.end());
    return load_document(doc, registry);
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

Expected<Graph> load_graph_file(const std::string& path, const Registry& registry) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return file_error("cannot open \"" + path + "\": " + std::strerror(errno));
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
  return load_graph(text, registry);
}

std::string save_graph(const Graph& graph) {
  json doc = json::object();
  doc["format"] = kGraphFormat;
  doc["version"] = kGraphVersion;
  json nodes = json::object();
  for (const auto& [id, node] : graph.nodes()) {
    const NodeDecl& decl = graph.decl(node);
    json params = json::object();
    for (const auto& p : decl.params) params[p.name] = param_to_json(p, node.params.at(p.name));
    json n = {{"type", node.type}, {"params", params}};
    n["ui"] = {{"x", node.ui.x}, {"y", node.ui.y}};
    nodes[id] = std::move(n);
  }
  doc["nodes"] = std::move(nodes);
  json links = json::array();
  for (const auto& l : graph.links())
    links.push_back({{"from", l.from.to_string()}, {"to", l.to.to_string()}});
  doc["links"] = std::move(links);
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
