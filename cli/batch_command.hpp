// `grotto batch PATH... -o OUTDIR [--report report.json] [--junit report.xml] [--cache DIR]`:
// evaluates every graph file of the given folders (*.json, sorted, not recursive) and files,
// keeps going past failures, and writes one JSON report and optionally a JUnit XML report.
#pragma once

#include <string>
#include <vector>

namespace grotto::cli {

struct BatchArgs {
  std::vector<std::string> inputs;  // folders and/or graph files
  std::string out_dir, report_path, junit_path, cache_dir;
  std::vector<std::string> sets;    // NODE.PARAM=VALUE applied to every graph that has NODE
};

// Each graph writes OUTDIR/<file stem>.glb. Exit: 0 all ok, 2 if any graph was bad input (or
// the arguments were), else 1 if any evaluation failed.
int run_batch(const BatchArgs& args);

// The graph files a batch would evaluate, in order; folders expand to their *.json files.
std::vector<std::string> batch_files(const std::vector<std::string>& inputs, std::string& error);

}  // namespace grotto::cli
