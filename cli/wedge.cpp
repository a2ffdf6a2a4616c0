#include "cli/wedge.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include "cli/render_command.hpp"
#include "graph/serialize.hpp"
#include "nodes/register_all.hpp"

namespace grotto::cli {
namespace {

using nlohmann::json;

graph::Error usage(std::string message) { return graph::Error{"", "", "", std::move(message)}; }

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i)
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  return out;
}

bool parse_int(const std::string& s, long long& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && end == s.c_str() + s.size();
}

// A value as it may appear in a file name: no path separators, spaces or shell specials.
std::string file_safe(const std::string& value) {
  std::string out;
  for (char c : value) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  return out;
}

}  // namespace

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

graph::Expected<Wedge> parse_wedge(const std::string& text) {
  auto o = parse_override(text);
  if (!o) return usage("--wedge " + o.error().message);
  Wedge w{o.value().node, o.value().param, {}};
  const std::string& spec = o.value().value;
  if (const auto dots = spec.find(".."); dots != std::string::npos) {
    std::string hi_text = spec.substr(dots + 2), step_text = "1";
    if (const auto colon = hi_text.find(':'); colon != std::string::npos) {
      step_text = hi_text.substr(colon + 1);
      hi_text = hi_text.substr(0, colon);
    }
    long long lo = 0, hi = 0, step = 0;
    if (!parse_int(spec.substr(0, dots), lo) || !parse_int(hi_text, hi) ||
        !parse_int(step_text, step) || step <= 0 || hi < lo)
      return usage("--wedge " + w.key() + ": \"" + spec +
                   "\" must be A..B or A..B:STEP with whole numbers A <= B and STEP > 0");
    if (static_cast<unsigned long long>((hi - lo) / step) >= kMaxVariants)
      return usage("--wedge " + w.key() + ": more than " + std::to_string(kMaxVariants) +
                   " values");
    for (long long v = lo; v <= hi; v += step) w.values.push_back(std::to_string(v));
  } else {
    w.values = split(spec, spec.find(';') != std::string::npos ? ';' : ',');
    for (const auto& v : w.values)
      if (v.empty()) return usage("--wedge " + w.key() + ": empty value in \"" + spec + "\"");
    if (w.values.size() > kMaxVariants)
      return usage("--wedge " + w.key() + ": more than " + std::to_string(kMaxVariants) +
                   " values");
  }
  return w;
}

graph::Expected<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  long long i = 0, n = 0;
  if (slash == std::string::npos || !parse_int(text.substr(0, slash), i) ||
      !parse_int(text.substr(slash + 1), n) || n < 1 || n > 1000000 || i < 0 || i >= n)
    return usage("--shard \"" + text + "\" must be I/N with 0 <= I < N (e.g. 0/4)");
  return Shard{static_cast<int>(i), static_cast<int>(n)};
}

graph::Expected<std::vector<Variant>> expand_wedges(const std::vector<Wedge>& wedges,
                                                    const std::string& output_template,
                                                    const Shard& shard) {
  std::size_t total = 1;
  std::map<std::string, int> seen;
  for (const auto& w : wedges) {
    if (seen[w.key()]++) return usage("--wedge " + w.key() + " is given twice");
    if (w.values.empty() || total > kMaxVariants / w.values.size())
      return usage("the wedges give more than " + std::to_string(kMaxVariants) + " variants");
    total *= w.values.size();
  }
  if (total > 1 && output_template.find("{index}") == std::string::npos)
    for (const auto& w : wedges)
      if (w.values.size() > 1 && output_template.find("{" + w.key() + "}") == std::string::npos)
        return usage("-o \"" + output_template + "\" must contain {" + w.key() +
                     "} (or {index}) so each variant gets its own file");
  std::vector<Variant> out;
  for (std::size_t k = static_cast<std::size_t>(shard.index); k < total;
       k += static_cast<std::size_t>(shard.count)) {
    Variant v;
    v.index = k;
    v.output_path = output_template;
    std::size_t rest = k, stride = total;
    for (const auto& w : wedges) {
      stride /= w.values.size();
      const std::string& value = w.values[rest / stride];
      rest %= stride;
      v.overrides.push_back(Override{w.node, w.param, value});
      for (std::size_t at; (at = v.output_path.find("{" + w.key() + "}")) != std::string::npos;)
        v.output_path.replace(at, w.key().size() + 2, file_safe(value));
    }
    for (std::size_t at; (at = v.output_path.find("{index}")) != std::string::npos;)
      v.output_path.replace(at, 7, std::to_string(k));
    out.push_back(std::move(v));
  }
  return out;
}

int run_wedge(const WedgeArgs& args) {
  std::vector<Wedge> wedges;
  for (const auto& text : args.wedges) {
    auto w = parse_wedge(text);
    if (!w) {
      std::cerr << "error: " << w.error().to_string() << "\n";
      return kExitBadInput;
    }
    wedges.push_back(std::move(w).value());
  }
  auto parsed = parse_overrides(args.sets);
  if (!parsed) {
    std::cerr << "error: " << parsed.error().to_string() << "\n";
    return kExitBadInput;
  }
  const std::vector<Override> sets = std::move(parsed).value();
  auto shard = parse_shard(args.shard);
  if (!shard) {
    std::cerr << "error: " << shard.error().to_string() << "\n";
    return kExitBadInput;
  }
  auto variants = expand_wedges(wedges, args.output_template, shard.value());
  if (!variants) {
    std::cerr << "error: " << variants.error().to_string() << "\n";
    return kExitBadInput;
  }
  // Check every wedged value once, up front, so a typo fails before hours of evaluation.
  {
    auto g = load_with_overrides(args.graph_path, sets);
    if (!g) {
      std::cerr << "error: " << args.graph_path << ": " << g.error().to_string() << "\n";
      return kExitBadInput;
    }
    for (const auto& w : wedges)
      for (const auto& v : w.values)
        if (auto s = apply_overrides(g.value(), {Override{w.node, w.param, v}}); !s) {
          std::cerr << "error: " << args.graph_path << ": --wedge: " << s.error().to_string()
                    << "\n";
          return kExitBadInput;
        }
  }

  graph::Cache cache;
  auto attached = attach_disk_cache(cache, args.cache_dir);
  if (!attached) {
    std::cerr << "error: " << attached.error().to_string() << "\n";
    return kExitBadInput;
  }
  const std::shared_ptr<graph::DiskCache> disk = attached.value();

  int exit_code = kExitOk;
  json metrics = json::array();
  for (const auto& v : variants.value()) {
    Job job;
    job.graph_path = args.graph_path;
    job.overrides = sets;
    job.overrides.insert(job.overrides.end(), v.overrides.begin(), v.overrides.end());
    job.node_id = args.node_id;
    job.output_path = v.output_path;
    job.cache = &cache;
    const Outcome o = run_job(job);
    std::string label;
    for (const auto& ov : v.overrides) label += (label.empty() ? "" : " ") + ov.text();
    if (o.exit_code == kExitOk) {
      std::printf("[%zu] %s -> %s (%lld triangles, %.1f ms)\n", v.index, label.c_str(),
                  o.output_path.c_str(), static_cast<long long>(o.triangles), o.ms);
    } else {
      for (const auto& e : o.errors)
        std::cerr << "error: [" << v.index << "] " << label << ": " << e.to_string() << "\n";
      exit_code =
          std::max(exit_code, o.exit_code == kExitBadInput ? kExitBadInput : kExitEvalFailed);
    }
    json row = {{"index", v.index},
                {"output", o.output_path},
                {"ok", o.exit_code == kExitOk},
                {"vertices", o.vertices},
                {"triangles", o.triangles},
                {"nodes", o.nodes},
                {"instances", o.instances},
                {"volume_l", o.volume_l},
                {"bytes", o.bytes},
                {"ms", o.ms},
                {"graph_hash", o.graph_hash}};
    for (const auto& ov : v.overrides) row["params"][ov.key()] = ov.value;
    if (!o.errors.empty()) row["error"] = o.errors.front().to_string();
    metrics.push_back(std::move(row));
  }
  if (!args.contact_sheet_path.empty() && exit_code == kExitOk) {
    std::vector<graph::Graph> graphs;
    for (const auto& v : variants.value()) {
      if (graphs.size() == 16) break;
      std::vector<Override> overrides = sets;
      overrides.insert(overrides.end(), v.overrides.begin(), v.overrides.end());
      auto g = load_for_eval(args.graph_path, overrides);
      if (g) graphs.push_back(std::move(g).value());
    }
    RenderArgs render;
    render.graph_path = args.graph_path;
    render.width = 320;
    render.height = 180;
    render.is_quiet = true;
    if (int code = write_variant_sheet(graphs, args.contact_sheet_path, render); code != kExitOk)
      exit_code = code;
  }
  if (!args.metrics_path.empty()) {
    std::string text;
    if (args.metrics_path.size() >= 4 &&
        args.metrics_path.substr(args.metrics_path.size() - 4) == ".csv") {
      text = "index,output,ok";
      for (const auto& w : wedges) text += "," + csv_field(w.key());
      text += ",vertices,triangles,instances,volume_l,bytes,ms,error\n";
      for (const auto& row : metrics) {
        text += std::to_string(row["index"].get<std::size_t>()) + "," +
                csv_field(row["output"].get<std::string>()) + "," +
                (row["ok"].get<bool>() ? "1" : "0");
        for (const auto& w : wedges)
          text += "," + csv_field(row["params"][w.key()].get<std::string>());
        char nums[160];
        std::snprintf(nums, sizeof nums, ",%lld,%lld,%lld,%lld,%zu,%.3f,",
                      row["vertices"].get<long long>(), row["triangles"].get<long long>(),
                      row["instances"].get<long long>(), row["volume_l"].get<long long>(),
                      row["bytes"].get<std::size_t>(), row["ms"].get<double>());
        text += nums + csv_field(row.value("error", std::string())) + "\n";
      }
    } else {
      text =
          json{{"graph", args.graph_path}, {"shard", args.shard}, {"variants", metrics}}.dump(2) +
          "\n";
    }
    if (auto s = graph::write_file_atomic(args.metrics_path, text); !s) {
      std::cerr << "error: --metrics: " << s.error().to_string() << "\n";
      return kExitEvalFailed;
    }
  }
  return exit_code;
}

}  // namespace grotto::cli
