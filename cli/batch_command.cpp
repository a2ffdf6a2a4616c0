#include "cli/batch_command.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "cli/eval_core.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace grotto::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 forbids most control characters even when escaped.
        if (static_cast<unsigned char>(c) >= 0x20 || c == '\n' || c == '\t') out += c;
    }
  }
  return out;
}

const char* status_of(int exit_code) {
  return exit_code == kExitOk ? "ok" : exit_code == kExitBadInput ? "bad_input" : "failed";
}

}  // namespace

std::vector<std::string> batch_files(const std::vector<std::string>& inputs, std::string& error) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    std::error_code ec;
    if (fs::is_directory(in, ec)) {
      std::vector<std::string> found;
      for (const auto& e : fs::directory_iterator(in, ec))
        if (e.is_regular_file() && e.path().extension() == ".json") found.push_back(e.path().string());
      std::sort(found.begin(), found.end());
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(in, ec)) {
      files.push_back(in);
    } else {
      error = "\"" + in + "\" is neither a graph file nor a folder";
      return {};
    }
  }
  return files;
}

int run_batch(const BatchArgs& args) {
  std::string error;
  const auto files = batch_files(args.inputs, error);
  if (!error.empty()) {
    std::cerr << "error: " << error << "\n";
    return kExitBadInput;
  }
  // Two graphs with the same file name would overwrite each other's output.
  std::map<std::string, std::string> outputs;
  for (const auto& f : files) {
    const std::string out = (fs::path(args.out_dir) / (fs::path(f).stem().string() + ".glb")).string();
    if (outputs.count(out)) {
      std::cerr << "error: " << f << " and " << outputs[out] << " would both write " << out << "\n";
      return kExitBadInput;
    }
    outputs[out] = f;
  }
  auto parsed = parse_overrides(args.sets);
  if (!parsed) {
    std::cerr << "error: " << parsed.error().to_string() << "\n";
    return kExitBadInput;
  }
  const std::vector<Override> sets = std::move(parsed).value();
  graph::Cache cache;
  auto attached = attach_disk_cache(cache, args.cache_dir);
  if (!attached) {
    std::cerr << "error: " << attached.error().to_string() << "\n";
    return kExitBadInput;
  }
  const std::shared_ptr<graph::DiskCache> disk = attached.value();

  int exit_code = kExitOk;
  json graphs = json::array();
  std::string cases;
  int failures = 0;
  double total_ms = 0;
  for (const auto& f : files) {
    Job job;
    job.graph_path = f;
    job.output_path = (fs::path(args.out_dir) / (fs::path(f).stem().string() + ".glb")).string();
    job.cache = &cache;
    // A --set applies to graphs that have that node (or expose that param); others are left alone.
    if (auto g = graph::load_graph_file(f, nodes::builtin_registry(), {"", asset_roots()}))
      for (const auto& o : sets)
        if (o.node.empty() ? g.value().interface().find_param(o.param) != nullptr
                           : g.value().find_node(o.node) != nullptr)
          job.overrides.push_back(o);
    const Outcome o = run_job(job);
    total_ms += o.ms;
    json entry = {{"graph", f}, {"status", status_of(o.exit_code)}, {"exit_code", o.exit_code},
                  {"output", o.output_path}, {"ms", o.ms}, {"vertices", o.vertices},
                  {"triangles", o.triangles}, {"nodes", o.nodes}, {"bytes", o.bytes},
                  {"instances", o.instances}, {"volume_l", o.volume_l},
                  {"graph_hash", o.graph_hash}};
    if (!o.errors.empty()) {
      const graph::Error& e = o.errors.front();
      entry["error"] = {{"message", e.to_string()}, {"node", e.node}, {"port", e.port}, {"param", e.param}};
    }
    if (o.result) {
      json timings = json::object();
      for (const auto& n : o.result->nodes) timings[n.id] = n.ms;
      entry["node_ms"] = std::move(timings);
    }
    graphs.push_back(std::move(entry));

    char time[32];
    std::snprintf(time, sizeof time, "%.3f", o.ms / 1000.0);
    cases += "    <testcase classname=\"grotto.batch\" name=\"" + xml_escape(f) + "\" time=\"" + time + "\"";
    if (o.exit_code == kExitOk) {
      cases += "/>\n";
      std::printf("ok      %s -> %s (%.1f ms)\n", f.c_str(), o.output_path.c_str(), o.ms);
    } else {
      ++failures;
      const std::string message = o.errors.empty() ? "failed" : o.errors.front().to_string();
      cases += ">\n      <failure type=\"" + std::string(status_of(o.exit_code)) + "\" message=\"" +
               xml_escape(message) + "\">" + xml_escape(message) + "</failure>\n    </testcase>\n";
      std::printf("%-7s %s: %s\n", status_of(o.exit_code), f.c_str(), message.c_str());
      exit_code = std::max(exit_code, o.exit_code == kExitBadInput ? kExitBadInput : kExitEvalFailed);
    }
  }
  std::printf("%zu graphs, %d failed, %.1f ms\n", files.size(), failures, total_ms);

  if (!args.report_path.empty()) {
    json report = {{"graphs", std::move(graphs)},
                   {"summary", {{"total", files.size()}, {"failed", failures}, {"ms", total_ms}}}};
    if (disk) {
      const auto d = disk->stats();
      report["disk_cache"] = {{"hits", d.hits}, {"misses", d.misses}, {"corrupt", d.corrupt}};
    }
    if (auto s = graph::write_file_atomic(args.report_path, report.dump(2) + "\n"); !s) {
      std::cerr << "error: --report: " << s.error().to_string() << "\n";
      return kExitEvalFailed;
    }
  }
  if (!args.junit_path.empty()) {
    char time[32];
    std::snprintf(time, sizeof time, "%.3f", total_ms / 1000.0);
    const std::string xml = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"grotto batch\" tests=\"" +
                            std::to_string(files.size()) + "\" failures=\"" + std::to_string(failures) +
                            "\" errors=\"0\" time=\"" + time + "\">\n" + cases + "  </testsuite>\n</testsuites>\n";
    if (auto s = graph::write_file_atomic(args.junit_path, xml); !s) {
      std::cerr << "error: --junit: " << s.error().to_string() << "\n";
      return kExitEvalFailed;
    }
  }
  return exit_code;
}

}  // namespace grotto::cli
