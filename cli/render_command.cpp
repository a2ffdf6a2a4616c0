#include "cli/render_command.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/progress.hpp"
#include "graph/evaluator.hpp"
#include "graph/serialize.hpp"

namespace grotto::cli {
namespace {

constexpr int kExitOk = 0;
constexpr int kExitEvalFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kMaxSheetFrames = 16;

int usage_error(const std::string& where, const std::string& message) {
  std::cerr << "error: " << where << ": " << message << "\n";
  return kExitBadInput;
}

// Adds a Render node wired to `s`, with the size from the flags.
graph::Status add_render(graph::Graph& g, const std::string& id, const Sources& s, const RenderArgs& args) {
  if (auto st = g.add_node(id, "Render"); !st) return st;
  if (auto st = g.connect({s.mesh, {id, "mesh"}}); !st) return st;
  for (const auto& from : s.instances)
    if (auto st = g.connect({from, {id, "instances"}}); !st) return st;
  if (s.curve)
    if (auto st = g.connect({*s.curve, {id, "curve"}}); !st) return st;
  if (args.width > 0)
    if (auto st = g.set_param(id, "width", std::int64_t{args.width}); !st) return st;
  if (args.height > 0)
    if (auto st = g.set_param(id, "height", std::int64_t{args.height}); !st) return st;
  return graph::ok_status();
}

// Sets the camera params from a --camera value: inside, outside or along:T.
int set_camera(graph::Graph& g, const std::string& id, const std::string& camera, const std::string& where) {
  const std::string flag = "--camera \"" + camera + "\"";
  std::string mode = camera, t_text;
  if (camera.rfind("along:", 0) == 0) {
    mode = "along";
    t_text = camera.substr(6);
    if (t_text.empty()) return usage_error(where, flag + ": give T after along:, e.g. along:0.5");
  } else if (camera != "inside" && camera != "outside") {
    return usage_error(where, flag + ": use inside, outside or along:T with T from 0 to 1");
  }
  if (auto st = g.set_param(id, "camera", mode); !st) return usage_error(where, flag + ": " + st.error().to_string());
  if (!t_text.empty()) {
    const graph::ParamDecl* decl = g.decl(*g.find_node(id)).find_param("t");
    auto t = graph::param_from_text(*decl, t_text);
    if (!t) return usage_error(where, flag + ": " + graph::param_error(id, "t", t.error().message).to_string());
    if (auto st = g.set_param(id, "t", std::move(t).value()); !st)
      return usage_error(where, flag + ": " + st.error().to_string());
  }
  return kExitOk;
}

// Evaluates `target` and writes its picture to `path` atomically.
int evaluate_and_write(const graph::Graph& g, graph::Cache& cache, const std::string& target,
                       const std::string& path, const RenderArgs& args) {
  Progress progress(Progress::should_show(args.is_quiet));
  graph::EvalOptions options;
  options.targets = {target};
  progress.attach(options);
  const graph::EvalResult result = graph::evaluate(g, cache, options);
  if (!result.ok()) {
    for (const auto& n : result.nodes)
      if (n.status == graph::NodeStatus::kFailed)
        std::cerr << "error: " << args.graph_path << ": " << n.error.to_string() << "\n";
    return result.has_bad_input() ? kExitBadInput : kExitEvalFailed;
  }
  const graph::Value file = result.output(target, "image", g);
  const std::string_view bytes = file.type->file_bytes(file.data.get());
  std::error_code ec;
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent, ec);
  if (auto s = graph::write_file_atomic(path, bytes); !s) {
    std::cerr << "error: " << s.error().to_string() << "\n";
    return kExitEvalFailed;
  }
  const graph::NodeReport* r = result.report(target);
  std::printf("grotto render %s -> %s (%zu bytes, %.1f ms render, %.1f ms total)\n",
              args.graph_path.c_str(), path.c_str(), bytes.size(), r ? r->ms : 0.0, result.total_ms);
  return kExitOk;
}

// OUT.png -> OUT_0007.png
std::string frame_path(const std::string& out, int index) {
  const std::filesystem::path p(out);
  char suffix[16];
  std::snprintf(suffix, sizeof suffix, "_%04d", index);
  const std::string ext = p.has_extension() ? p.extension().string() : ".png";
  return (p.parent_path() / (p.stem().string() + suffix + ext)).string();
}

// Frame i of n sits at the middle of its share of the curve, so no frame stands on an end cap.
double frame_t(int i, int n) { return (i + 0.5) / n; }

int run_frames(graph::Graph& g, const std::string& id, const Sources& sources, const RenderArgs& args) {
  const std::string& where = args.graph_path;
  graph::Cache cache;  // the mesh stages run once; each frame only re-renders
  for (int i = 0; i < args.frame_count; ++i) {
    if (auto st = g.set_param(id, "t", frame_t(i, args.frame_count)); !st) return usage_error(where, st.error().to_string());
    if (int code = evaluate_and_write(g, cache, id, frame_path(args.out_path, i), args); code != kExitOk) return code;
  }
  if (args.contact_sheet_path.empty()) return kExitOk;

  // The sheet's frames are Render nodes with the same params and inputs as frames already
  // rendered, so their cache keys match and they are not rendered again.
  const int n = args.frame_count, count = std::min(n, kMaxSheetFrames);
  const std::string sheet = unused_id(g, "contact_sheet");
  if (auto st = g.add_node(sheet, "ContactSheet"); !st) return usage_error(where, st.error().to_string());
  for (int k = 0; k < count; ++k) {
    const int frame = count == 1 ? 0 : static_cast<int>((static_cast<long long>(k) * (n - 1) + (count - 1) / 2) / (count - 1));
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "_%04d", k);
    const std::string frame_id = unused_id(g, "sheet_frame" + std::string(suffix));
    graph::Status st = add_render(g, frame_id, sources, args);
    if (st) st = g.set_param(frame_id, "camera", std::string("along"));
    if (st) st = g.set_param(frame_id, "t", frame_t(frame, n));
    if (st) st = g.connect({{frame_id, "image"}, {sheet, "images"}});
    if (!st) return usage_error(where, st.error().to_string());
  }
  return evaluate_and_write(g, cache, sheet, args.contact_sheet_path, args);
}

}  // namespace

std::optional<Sources> find_sources(const graph::Graph& g, std::string& problem) {
  const graph::Node* exporter = nullptr;
  for (const auto& [id, node] : g.nodes()) {
    const graph::NodeDecl& d = g.decl(node);
    bool is_file = false;
    for (const auto& port : d.outputs) {
      const auto* type = g.registry().find_port_type(port.type);
      is_file = is_file || (type && type->file_bytes && type->file_extension != ".png");
    }
    if (is_file && d.find_input("mesh")) {
      exporter = &node;
      break;
    }
  }
  if (!exporter) {
    problem = "the graph has no export node to take the cave mesh from; add an ExportGltf node "
              "and connect the cave mesh to it";
    return std::nullopt;
  }
  const auto mesh_links = g.links_into(exporter->id, "mesh");
  if (mesh_links.empty()) {
    problem = "node \"" + exporter->id + "\", port \"mesh\": nothing is connected; connect the cave mesh";
    return std::nullopt;
  }
  Sources s{mesh_links.front().from, {}, std::nullopt, {}};
  if (g.decl(*exporter).find_input("instances"))
    for (const auto& l : g.links_into(exporter->id, "instances")) s.instances.push_back(l.from);
  for (const auto& [id, node] : g.nodes())
    if (node.type == "Spline") {
      if (!s.curve) s.curve = graph::Endpoint{id, "curve"};
      s.curves.push_back(graph::Endpoint{id, "curve"});
    }
  return s;
}

std::string unused_id(const graph::Graph& g, const std::string& base) {
  if (!g.find_node(base)) return base;
  for (int i = 1;; ++i)
    if (!g.find_node(base + "_" + std::to_string(i))) return base + "_" + std::to_string(i);
}

int write_variant_sheet(const std::vector<graph::Graph>& variants, const std::string& path,
                        const RenderArgs& args) {
  const std::string& where = args.graph_path;
  if (variants.empty()) return usage_error(where, "--contact-sheet: no variants to show");
  graph::Graph all(variants.front().registry());
  const std::string sheet = "contact_sheet";
  if (auto st = all.add_node(sheet, "ContactSheet"); !st) return usage_error(where, st.error().to_string());
  const std::size_t count = std::min<std::size_t>(variants.size(), kMaxSheetFrames);
  for (std::size_t k = 0; k < count; ++k) {
    const graph::Graph& g = variants[k];
    const std::string prefix = "v" + std::to_string(k) + "_";
    auto moved = [&](const graph::Endpoint& e) { return graph::Endpoint{prefix + e.node, e.port}; };
    graph::Status st = graph::ok_status();
    for (const auto& [id, node] : g.nodes()) {
      if (st) st = all.add_node(prefix + id, node.type);
      for (const auto& [name, value] : node.params)
        if (st) st = all.set_param(prefix + id, name, value);
    }
    for (const auto& l : g.links())
      if (st) st = all.connect({moved(l.from), moved(l.to)});
    std::string problem;
    const auto sources = find_sources(g, problem);
    if (!sources) return usage_error(where, problem);
    Sources s{moved(sources->mesh), {}, std::nullopt, {}};
    for (const auto& e : sources->instances) s.instances.push_back(moved(e));
    if (sources->curve) s.curve = moved(*sources->curve);
    const std::string render = prefix + "render";
    if (st) st = add_render(all, render, s, args);
    if (st) st = all.set_param(render, "camera", std::string("outside"));
    if (st) st = all.connect({{render, "image"}, {sheet, "images"}});
    if (!st) return usage_error(where, "--contact-sheet: " + st.error().to_string());
  }
  graph::Cache cache;
  return evaluate_and_write(all, cache, sheet, path, args);
}

CLI::App* add_render_command(CLI::App& app, RenderArgs& args) {
  auto* render = app.add_subcommand("render", "Render a preview picture (.png) of a graph's cave");
  render->add_option("graph", args.graph_path, "Graph file (.json)")->required();
  render->add_option("-o,--output", args.out_path, "Output .png path (with --frames: OUT_0000.png ...)")->required();
  render->add_option("--set", args.sets, "Override a parameter: NODE.PARAM=VALUE (repeatable)");
  render->add_option("--width", args.width, "Picture width in pixels (default 640)");
  render->add_option("--height", args.height, "Picture height in pixels (default 360)");
  render->add_option("--camera", args.camera, "inside (default), outside, or along:T with T in [0, 1]");
  render->add_option("--frames", args.frame_count, "Fly-through: N frames along the first spline")
      ->check(CLI::Range(1, 100000));
  render->add_option("--contact-sheet", args.contact_sheet_path,
                     "With --frames: also tile up to 16 of the frames into this .png");
  render->add_flag("--quiet", args.is_quiet, "No progress on stderr");
  return render;
}

int run_render(const RenderArgs& args, const LoadGraphFn& load) {
  const std::string& where = args.graph_path;
  if (args.width < 0) return usage_error(where, "--width must be a positive number of pixels");
  if (args.height < 0) return usage_error(where, "--height must be a positive number of pixels");
  if (!args.contact_sheet_path.empty() && args.frame_count == 0)
    return usage_error(where, "--contact-sheet tiles fly-through frames; add --frames N");
  if (args.frame_count > 0 && !args.camera.empty())
    return usage_error(where, "--frames flies along the spline; leave out --camera");

  int code = kExitOk;
  std::optional<graph::Graph> g = load(args.graph_path, args.sets, code);
  if (!g) return code;
  std::string problem;
  const auto sources = find_sources(*g, problem);
  if (!sources) return usage_error(where, problem);
  const std::string id = unused_id(*g, "render");
  if (auto st = add_render(*g, id, *sources, args); !st) {
    const std::string flag = st.error().param == "width" ? "--width: " : st.error().param == "height" ? "--height: " : "";
    return usage_error(where, flag + st.error().to_string());
  }
  if (args.frame_count > 0) {
    if (auto st = g->set_param(id, "camera", std::string("along")); !st) return usage_error(where, st.error().to_string());
    return run_frames(*g, id, *sources, args);
  }
  if (!args.camera.empty())
    if (int c = set_camera(*g, id, args.camera, where); c != kExitOk) return c;
  graph::Cache cache;
  return evaluate_and_write(*g, cache, id, args.out_path, args);
}

}  // namespace grotto::cli
